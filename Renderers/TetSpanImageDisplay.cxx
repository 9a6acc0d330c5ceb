// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanImageDisplay.h"

#include "vtkOpenGLError.h"
#include "vtkOpenGLHelper.h"
#include "vtkOpenGLRenderUtilities.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"

#include "vtk_glew.h"

namespace tetspan
{
namespace bridge
{
namespace
{
const char* const QuadVS = "//VTK::System::Dec\n"
                           "in vec4 vertexMC;\n"
                           "in vec2 tcoordMC;\n"
                           "out vec2 tcoordVC;\n"
                           "void main()\n"
                           "{\n"
                           "  tcoordVC = tcoordMC;\n"
                           "  gl_Position = vertexMC;\n"
                           "}\n";
const char* const QuadFS = "//VTK::System::Dec\n"
                           "//VTK::Output::Dec\n"
                           "in vec2 tcoordVC;\n"
                           "uniform sampler2D source;\n"
                           "void main()\n"
                           "{\n"
                           "  gl_FragData[0] = texture2D(source, tcoordVC);\n"
                           "}\n";
}

ImageDisplay::ImageDisplay()
{
  this->Texture->SetWrapS(vtkTextureObject::ClampToEdge);
  this->Texture->SetWrapT(vtkTextureObject::ClampToEdge);
}

ImageDisplay::~ImageDisplay()
{
  delete this->Quad;
}

void ImageDisplay::Draw(
  vtkRenderer* ren, int width, int height, const unsigned char* rgba, float ndcDepth)
{
  vtkOpenGLRenderWindow* ctx = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  if (!ctx || width <= 0 || height <= 0)
  {
    return;
  }
  vtkOpenGLClearErrorMacro();
  int viewport[2];
  ren->GetTiledSize(&viewport[0], &viewport[1]);
  // Full resolution: pixel centres fall on texel centres, and nearest filtering shows each texel
  // exactly (linear filtering there would depend on the rasterizer's interpolation precision).
  const bool magnified = width != viewport[0] || height != viewport[1];
  const int filter = magnified ? vtkTextureObject::Linear : vtkTextureObject::Nearest;
  this->Texture->SetContext(ctx);
  this->Texture->SetMinificationFilter(filter);
  this->Texture->SetMagnificationFilter(filter);
  this->Texture->Create2DFromRaw(
    width, height, 4, VTK_UNSIGNED_CHAR, const_cast<unsigned char*>(rgba));

  if (!this->Quad)
  {
    this->Quad = new vtkOpenGLHelper;
    this->Quad->Program = ctx->GetShaderCache()->ReadyShaderProgram(QuadVS, QuadFS, "");
    this->Quad->VAO->ShaderProgramChanged();
    this->Quad->ShaderSourceTime.Modified();
  }
  else
  {
    ctx->GetShaderCache()->ReadyShaderProgram(this->Quad->Program);
  }
  if (!this->Quad->Program)
  {
    return;
  }

  vtkOpenGLState* state = ctx->GetState();
  vtkOpenGLState::ScopedglDepthMask depthMask(state);
  vtkOpenGLState::ScopedglBlendFuncSeparate blendFunc(state);
  vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
  state->vtkglDepthMask(GL_FALSE);
  state->vtkglEnable(GL_BLEND);
  state->vtkglBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);

  // Texel edges on pixel edges: the quad is the viewport, the texture coordinates 0 .. 1.
  const float z = ndcDepth;
  const float verts[12] = { -1.0f, -1.0f, z, 1.0f, -1.0f, z, 1.0f, 1.0f, z, -1.0f, 1.0f, z };
  const float tcoords[8] = { 0.0f, 0.0f, 1.0f, 0.0f, 1.0f, 1.0f, 0.0f, 1.0f };
  this->Texture->Activate();
  this->Quad->Program->SetUniformi("source", this->Texture->GetTextureUnit());
  // RenderQuad takes non-const arrays and only reads them.
  vtkOpenGLRenderUtilities::RenderQuad(const_cast<float*>(verts), const_cast<float*>(tcoords),
    this->Quad->Program, this->Quad->VAO);
  this->Texture->Deactivate();
  vtkOpenGLStaticCheckErrorMacro("failed after drawing the TetSpan image");
}

void ImageDisplay::ReleaseGraphicsResources(vtkWindow* win)
{
  this->Texture->ReleaseGraphicsResources(win);
  if (this->Quad)
  {
    this->Quad->ReleaseGraphicsResources(win);
    delete this->Quad;
    this->Quad = nullptr;
  }
}

} // namespace bridge
} // namespace tetspan
