// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanImageDisplay.h
 * @brief Draws the mapper's RGBA8 image into the renderer's viewport, one texel per pixel.
 *
 * vtkOpenGLRayCastImageDisplayHelper (VTK 9.2) maps the texel centres 0.5 .. n - 0.5 across the
 * n pixels of the quad and filters linearly, so every displayed pixel is a blend of two texels
 * (up to 22/255 on the Blunt Fin at 600x600). This helper maps texel edges to pixel edges: at
 * full resolution every pixel shows its own texel, unfiltered (the displayed image is the
 * rounded float image); a reduced interactive image is magnified with linear filtering.
 * Premultiplied colour, blended with GL_ONE, GL_ONE_MINUS_SRC_ALPHA; the depth buffer is
 * tested, not written. Private to TetSpan::Renderers.
 */
#ifndef TetSpanImageDisplay_h
#define TetSpanImageDisplay_h

#include "vtkNew.h"

class vtkOpenGLHelper;
class vtkRenderer;
class vtkTextureObject;
class vtkWindow;

namespace tetspan
{
namespace bridge
{

class ImageDisplay
{
public:
  ImageDisplay();
  ~ImageDisplay();
  ImageDisplay(const ImageDisplay&) = delete;
  ImageDisplay& operator=(const ImageDisplay&) = delete;

  /**
   * Draws a width x height RGBA8 image (rows from the bottom) over the renderer's whole
   * viewport at normalized device depth ndcDepth (-1 .. 1).
   */
  void Draw(vtkRenderer* ren, int width, int height, const unsigned char* rgba, float ndcDepth);

  void ReleaseGraphicsResources(vtkWindow* win);

private:
  vtkNew<vtkTextureObject> Texture;
  vtkOpenGLHelper* Quad = nullptr;
};

} // namespace bridge
} // namespace tetspan

#endif
