// SPDX-License-Identifier: BSD-3-Clause
// Template implementation of the scan conversion (included by TetSpanScreen.h).
#include "TetSpanRaster.h"

#include <algorithm>

namespace tetspan
{

namespace detail
{
/// Incremental edge function of a directed edge: inside when E > 0, or E == 0 and the tie-break
/// (TieSign) favours this side. Int: see EdgeFunction (the values over a narrow frame's pixels
/// stay below 2^62).
template <typename Int>
struct DirectedEdge
{
  Int E;     // edge function at the current pixel, in the face's direction
  Int StepX; // change per pixel to the right
  Int StepY; // change per pixel up
  bool TieInside;

  void Setup(const ProjectedVertex* pv, int32_t u, int32_t v, int64_t px, int64_t py)
  {
    this->E = EdgeFunction<Int>(pv, u, v, px, py);
    this->StepX = -Int(pv[v].FY - pv[u].FY) * Frame::SubPixel;
    this->StepY = Int(pv[v].FX - pv[u].FX) * Frame::SubPixel;
    this->TieInside = TieSign(pv, u, v) > 0;
  }
  bool Inside(Int e) const { return e > 0 || (e == 0 && this->TieInside); }
};
}

template <typename Int, typename Emit>
void ScanConvertFrontTriangle(
  const ProjectedVertex* pv, int32_t u, int32_t v, int32_t w, int width, int y0, int y1, Emit emit)
{
  const int64_t ux = pv[u].FX, uy = pv[u].FY;
  const int64_t vx = pv[v].FX, vy = pv[v].FY;
  const int64_t wx = pv[w].FX, wy = pv[w].FY;
  if (TriangleArea2<Int>(pv, u, v, w) <= 0)
  {
    return;
  }
  const int64_t minX = std::min({ ux, vx, wx }), maxX = std::max({ ux, vx, wx });
  const int64_t minY = std::min({ uy, vy, wy }), maxY = std::max({ uy, vy, wy });
  const int64_t i0 = std::max<int64_t>(0, FirstPixelFrom(minX));
  const int64_t i1 = std::min<int64_t>(width - 1, LastPixelTo(maxX));
  const int64_t j0 = std::max<int64_t>(y0, FirstPixelFrom(minY));
  const int64_t j1 = std::min<int64_t>(y1 - 1, LastPixelTo(maxY));
  if (i0 > i1 || j0 > j1)
  {
    return;
  }
  detail::DirectedEdge<Int> e0, e1, e2;
  const int64_t px0 = PixelCenterFixed(static_cast<int>(i0));
  const int64_t py0 = PixelCenterFixed(static_cast<int>(j0));
  e0.Setup(pv, u, v, px0, py0);
  e1.Setup(pv, v, w, px0, py0);
  e2.Setup(pv, w, u, px0, py0);
  Int r0 = e0.E, r1 = e1.E, r2 = e2.E;
  for (int64_t j = j0; j <= j1; ++j)
  {
    Int a0 = r0, a1 = r1, a2 = r2;
    bool entered = false;
    for (int64_t i = i0; i <= i1; ++i)
    {
      if (e0.Inside(a0) && e1.Inside(a1) && e2.Inside(a2))
      {
        emit(static_cast<int>(i), static_cast<int>(j));
        entered = true;
      }
      else if (entered)
      {
        break; // a triangle's pixels on one row are contiguous
      }
      a0 += e0.StepX;
      a1 += e1.StepX;
      a2 += e2.StepX;
    }
    r0 += e0.StepY;
    r1 += e1.StepY;
    r2 += e2.StepY;
  }
}

} // namespace tetspan
