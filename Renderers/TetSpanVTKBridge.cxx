// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanVTKBridge.h"

#include "TetSpanScene.h"
#include "TetSpanTypes.h"

#include "vtkArrayDispatch.h"
#include "vtkCamera.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkDataArray.h"
#include "vtkDataArrayRange.h"
#include "vtkDataSetAttributes.h"
#include "vtkIdTypeArray.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"

#include <algorithm>
#include <cmath>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <memory>
#include <vector>

namespace tetspan
{
namespace bridge
{

std::shared_ptr<Mesh> BuildMesh(
  vtkUnstructuredGrid* grid, int numThreads, std::string* error, bool skipGhostCells)
{
  auto fail = [&](const std::string& why) -> std::shared_ptr<Mesh> {
    if (error)
    {
      *error = why;
    }
    return nullptr;
  };
  if (!grid)
  {
    return fail("no input grid");
  }
  const vtkIdType numPoints = grid->GetNumberOfPoints();
  const vtkIdType numCells = grid->GetNumberOfCells();
  if (numPoints == 0 || numCells == 0 || !grid->GetPoints())
  {
    return fail("the input grid is empty");
  }
  vtkCellArray* cells = grid->GetCells();
  std::vector<int64_t> tets(4 * static_cast<size_t>(numCells));
  vtkIdType nonTets = 0;
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    vtkIdType npts;
    const vtkIdType* pts;
    cells->GetCellAtId(c, npts, pts);
    if (grid->GetCellType(c) != VTK_TETRA || npts != 4)
    {
      ++nonTets;
      continue;
    }
    for (int k = 0; k < 4; ++k)
    {
      tets[4 * c + k] = pts[k];
    }
  }
  if (nonTets)
  {
    return fail(std::to_string(nonTets) + " of " + std::to_string(numCells) +
      " cells are not linear tetrahedra; split them first (vtkTetSpanTetrahedralConnectivity or "
      "vtkDataSetTriangleFilter)");
  }
  std::vector<double> points(3 * static_cast<size_t>(numPoints));
  for (vtkIdType i = 0; i < numPoints; ++i)
  {
    grid->GetPoints()->GetPoint(i, &points[3 * i]);
  }
  // Reuse the adjacency of vtkTetSpanTetrahedralConnectivity when it is there.
  std::vector<int64_t> nb;
  std::vector<uint8_t> nbf;
  auto* nbArray = vtkIdTypeArray::SafeDownCast(grid->GetCellData()->GetArray("TetSpanNeighbors"));
  auto* nbfArray =
    vtkUnsignedCharArray::SafeDownCast(grid->GetCellData()->GetArray("TetSpanNeighborFaces"));
  if (nbArray && nbfArray && nbArray->GetNumberOfComponents() == 4 &&
    nbfArray->GetNumberOfComponents() == 4 && nbArray->GetNumberOfTuples() == numCells &&
    nbfArray->GetNumberOfTuples() == numCells)
  {
    nb.assign(nbArray->GetPointer(0), nbArray->GetPointer(0) + 4 * numCells);
    nbf.assign(nbfArray->GetPointer(0), nbfArray->GetPointer(0) + 4 * numCells);
  }
  std::vector<uint8_t> hidden;
  vtkUnsignedCharArray* ghosts = skipGhostCells ? grid->GetCellGhostArray() : nullptr;
  if (ghosts && ghosts->GetNumberOfTuples() == numCells)
  {
    hidden.resize(static_cast<size_t>(numCells));
    bool any = false;
    for (vtkIdType c = 0; c < numCells; ++c)
    {
      hidden[c] = (ghosts->GetValue(c) & vtkDataSetAttributes::DUPLICATECELL) ? 1 : 0;
      any = any || hidden[c];
    }
    if (!any)
    {
      hidden.clear();
    }
  }
  auto mesh = std::make_shared<Mesh>();
  std::string why;
  if (!mesh->Build(points.data(), numPoints, tets.data(), numCells,
        nb.empty() ? nullptr : nb.data(), nbf.empty() ? nullptr : nbf.data(), numThreads, &why,
        hidden.empty() ? nullptr : hidden.data()))
  {
    return fail(why);
  }
  return mesh;
}

namespace
{
/// vtkArrayDispatch worker: one component of every tuple, or the Euclidean norm of every tuple
/// (Component < 0), converted to double.
struct CopyComponentWorker
{
  int Component;
  double* Out;

  template <class ArrayT>
  void operator()(ArrayT* array) const
  {
    double* out = this->Out;
    if (this->Component >= 0)
    {
      for (const auto tuple : vtk::DataArrayTupleRange(array))
      {
        *out++ = static_cast<double>(tuple[this->Component]);
      }
      return;
    }
    for (const auto tuple : vtk::DataArrayTupleRange(array))
    {
      double sum = 0.0;
      for (const auto v : tuple)
      {
        sum += static_cast<double>(v) * static_cast<double>(v);
      }
      *out++ = std::sqrt(sum);
    }
  }
};
}

bool CopyScalars(vtkDataArray* array, int component, std::vector<double>& out)
{
  if (!array || component < MagnitudeComponent || component >= array->GetNumberOfComponents())
  {
    return false;
  }
  out.resize(static_cast<size_t>(array->GetNumberOfTuples()));
  CopyComponentWorker worker{ component, out.data() };
  // Arrays outside the dispatch list (e.g. implicit arrays) go through the generic range.
  if (!vtkArrayDispatch::Dispatch::Execute(array, worker))
  {
    worker(array);
  }
  return true;
}

bool CameraFromVTK(vtkRenderer* renderer, vtkVolume* volume, int width, int height,
  bool vtkPixelCorners, Camera& out, std::string* error)
{
  vtkCamera* cam = renderer ? renderer->GetActiveCamera() : nullptr;
  if (!cam || width <= 0 || height <= 0)
  {
    if (error)
    {
      *error = "no camera or empty image";
    }
    return false;
  }
  int vw, vh;
  renderer->GetTiledSize(&vw, &vh);
  const double aspect = vh > 0 ? double(vw) / double(vh) : 1.0;
  vtkMatrix4x4* view = cam->GetViewTransformMatrix();
  vtkNew<vtkMatrix4x4> model;
  if (volume)
  {
    volume->GetMatrix(model);
  }
  vtkNew<vtkMatrix4x4> eyeFromModel;
  vtkMatrix4x4::Multiply4x4(view, model, eyeFromModel);
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      out.EyeFromWorld[4 * r + c] = eyeFromModel->GetElement(r, c);
    }
  }
  out.Width = width;
  out.Height = height;
  const double* wc = cam->GetWindowCenter();
  // Ray i at viewport fraction i / width (VTK's corner convention) or (i + 1/2) / width.
  const double offset = vtkPixelCorners ? 0.5 : 0.0;
  out.Cx = 0.5 * width * (1.0 - wc[0]) + offset;
  out.Cy = 0.5 * height * (1.0 - wc[1]) + offset;
  if (cam->GetParallelProjection())
  {
    const double scale = cam->GetParallelScale();
    out.Perspective = false;
    out.Fx = 0.5 * width / (scale * aspect);
    out.Fy = 0.5 * height / scale;
    out.NearDepth = -1e300;
  }
  else
  {
    const double halfAngle = 0.5 * cam->GetViewAngle() * 3.14159265358979323846 / 180.0;
    const double t = std::tan(halfAngle);
    out.Perspective = true;
    if (cam->GetUseHorizontalViewAngle())
    {
      out.Fx = 0.5 * width / t;
      out.Fy = 0.5 * height * aspect / t;
    }
    else
    {
      out.Fx = 0.5 * width / (t * aspect);
      out.Fy = 0.5 * height / t;
    }
    out.NearDepth = 1e-9 * std::max(1e-300, cam->GetDistance());
  }
  if (!(out.Fx > 0) || !(out.Fy > 0) || !std::isfinite(out.Fx) || !std::isfinite(out.Fy))
  {
    if (error)
    {
      *error = "degenerate camera projection";
    }
    return false;
  }
  return true;
}

namespace
{
/// Window depth in [0, 1] -> depth along the view direction (world units).
double WindowDepthToViewDepth(double zb, vtkCamera* cam)
{
  const double* range = cam->GetClippingRange();
  const double n = range[0], f = range[1];
  if (cam->GetParallelProjection())
  {
    return n + zb * (f - n);
  }
  const double ndc = 2.0 * zb - 1.0;
  return 2.0 * f * n / ((f + n) - ndc * (f - n));
}
}

void DepthLimitsFromWindowDepth(const float* zbuffer, int bufferWidth, int bufferHeight,
  float raySpacing, vtkCamera* camera, int width, int height, std::vector<float>& out)
{
  out.resize(static_cast<size_t>(width) * height);
  for (int j = 0; j < height; ++j)
  {
    // float products, as the ray caster takes its z-buffer samples.
    const int zy = std::min(bufferHeight - 1, static_cast<int>(j * raySpacing));
    for (int i = 0; i < width; ++i)
    {
      const int zx = std::min(bufferWidth - 1, static_cast<int>(i * raySpacing));
      const float zb = zbuffer[static_cast<size_t>(zy) * bufferWidth + zx];
      out[static_cast<size_t>(j) * width + i] = zb >= 1.0f
        ? std::numeric_limits<float>::infinity()
        : static_cast<float>(WindowDepthToViewDepth(zb, camera));
    }
  }
}

bool DepthLimitsFromRenderer(
  vtkRenderer* renderer, float raySpacing, int width, int height, std::vector<float>& out)
{
  vtkRenderWindow* window = renderer ? renderer->GetRenderWindow() : nullptr;
  if (!window || width <= 0 || height <= 0)
  {
    return false;
  }
  int vw, vh;
  renderer->GetTiledSize(&vw, &vh);
  const double* vp = renderer->GetViewport();
  const int* winSize = window->GetActualSize();
  const int x0 = static_cast<int>(vp[0] * winSize[0]);
  const int y0 = static_cast<int>(vp[1] * winSize[1]);
  std::unique_ptr<float[]> zbuffer(window->GetZbufferData(x0, y0, x0 + vw - 1, y0 + vh - 1));
  if (!zbuffer)
  {
    return false;
  }
  DepthLimitsFromWindowDepth(
    zbuffer.get(), vw, vh, raySpacing, renderer->GetActiveCamera(), width, height, out);
  return true;
}

void PackTextureRGBA8(const Image& image, std::vector<unsigned char>& texture, int textureSize[2])
{
  const size_t count = 4 * static_cast<size_t>(image.Width) * image.Height;
  textureSize[0] = image.Width;
  textureSize[1] = image.Height;
  texture.resize(count);
  const float* src = image.RGBA.data();
  unsigned char* dst = texture.data();
  size_t k = 0;
#if defined(__SSE2__)
  // Sixteen channels at a time, the scalar loop's operations lane by lane (GCC vectorises
  // neither form of it): max(v, 0) takes 0 for NaN as the scalar test does, then the same
  // multiply, add and truncation, and saturating packs of values already in [0, 255].
  const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
  const __m128 scale = _mm_set1_ps(255.0f), half = _mm_set1_ps(0.5f);
  auto level = [&](const float* p) {
    const __m128 v = _mm_min_ps(_mm_max_ps(_mm_loadu_ps(p), zero), one);
    return _mm_cvttps_epi32(_mm_add_ps(_mm_mul_ps(v, scale), half));
  };
  for (; k + 16 <= count; k += 16)
  {
    const __m128i lo = _mm_packs_epi32(level(src + k), level(src + k + 4));
    const __m128i hi = _mm_packs_epi32(level(src + k + 8), level(src + k + 12));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + k), _mm_packus_epi16(lo, hi));
  }
#endif
  auto clamped = [](float v) { return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; };
  for (; k < count; ++k)
  {
    // Rounded to the nearest 8-bit value; NaN (never produced) gives 0.
    dst[k] = static_cast<unsigned char>(clamped(src[k]) * 255.0f + 0.5f);
  }
  if (image.Behind.size() * 4 != count)
  {
    return;
  }
  // Under another part's image, IceT's 8-bit blend, back * (255 - front alpha) / 255 + front,
  // truncates: less than a level each time, half a level on average. The pixels it will blend
  // under another part (those this rank draws) are rounded half a level up to cancel that.
  for (size_t p = 0; p < image.Behind.size(); ++p)
  {
    if (image.Behind[p] && src[4 * p + 3] > 0.0f)
    {
      for (size_t c = 4 * p; c < 4 * p + 4; ++c)
      {
        dst[c] = static_cast<unsigned char>(std::min(255.0f, clamped(src[c]) * 255.0f + 1.0f));
      }
    }
  }
}

} // namespace bridge
} // namespace tetspan
