// SPDX-License-Identifier: BSD-3-Clause
// Template implementation of the scan conversion (included by TetSpanScreen.h).
#include "TetSpanInline.h"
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
  double RootScale = 0.0; // -1 / StepX, for the estimate of a row's zero crossing (PrepareClip)
  bool TieInside;

  TETSPAN_STEP_INLINE void Setup(
    const ProjectedVertex* pv, int32_t u, int32_t v, int64_t px, int64_t py)
  {
    this->E = EdgeFunction<Int>(pv, u, v, px, py);
    this->StepX = -Int(pv[v].FY - pv[u].FY) * Frame::SubPixel;
    this->StepY = Int(pv[v].FX - pv[u].FX) * Frame::SubPixel;
    this->TieInside = TieSign(pv, u, v) > 0;
  }
  /// Before ClipRow (a division, which the per-pixel tests of narrow triangles do not need).
  TETSPAN_STEP_INLINE void PrepareClip()
  {
    this->RootScale = this->StepX != 0 ? -1.0 / static_cast<double>(this->StepX) : 0.0;
  }
  TETSPAN_STEP_INLINE bool Inside(Int e) const { return e > 0 || (e == 0 && this->TieInside); }

  /// Narrows the row's span [lo, hi] (pixel offsets from the bounding box's first column, whose
  /// value is e) to where this edge's side holds: the side is a half-line of the row, its end
  /// estimated in double and settled with exact tests, so the span is the per-pixel test's.
  TETSPAN_STEP_INLINE void ClipRow(Int e, int64_t& lo, int64_t& hi) const
  {
    if (this->StepX == 0)
    {
      if (!this->Inside(e))
      {
        hi = lo - 1;
      }
      return;
    }
    const int64_t last = hi;
    auto inside = [&](int64_t t) { return this->Inside(e + Int(t) * this->StepX); };
    // The zero crossing of e + t StepX, clamped to the row (and so to exact-arithmetic range;
    // lo >= 0, so truncation is the floor).
    const double root = static_cast<double>(e) * this->RootScale;
    int64_t t = root <= double(lo) ? lo : root >= double(last) ? last : static_cast<int64_t>(root);
    if (this->StepX > 0)
    {
      // Inside from some t on: the first one.
      while (t > lo && inside(t - 1))
      {
        --t;
      }
      while (t <= last && !inside(t))
      {
        ++t;
      }
      lo = std::max(lo, t);
    }
    else
    {
      // Inside up to some t: the last one.
      while (t < last && inside(t + 1))
      {
        ++t;
      }
      while (t >= lo && !inside(t))
      {
        --t;
      }
      hi = std::min(hi, t);
    }
  }
};
}

template <typename Int, typename EmitSpan>
TETSPAN_STEP_INLINE void ScanConvertFrontTriangleSpans(const ProjectedVertex* pv, int32_t u,
  int32_t v, int32_t w, int width, int y0, int y1, EmitSpan emitSpan)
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
  // A row of the triangle is the span where all three edges' sides hold. Finding its ends from
  // the edges costs about as much as testing a few pixels, so narrow triangles test the pixels.
  const bool fromEdges = i1 - i0 >= 8;
  if (fromEdges)
  {
    e0.PrepareClip();
    e1.PrepareClip();
    e2.PrepareClip();
  }
  for (int64_t j = j0; j <= j1; ++j)
  {
    int64_t lo = 0, hi = i1 - i0;
    if (fromEdges)
    {
      e0.ClipRow(r0, lo, hi);
      e1.ClipRow(r1, lo, hi);
      e2.ClipRow(r2, lo, hi);
    }
    else
    {
      Int a0 = r0, a1 = r1, a2 = r2;
      auto inside = [&]() { return e0.Inside(a0) && e1.Inside(a1) && e2.Inside(a2); };
      auto step = [&]() {
        a0 += e0.StepX;
        a1 += e1.StepX;
        a2 += e2.StepX;
      };
      while (lo <= hi && !inside())
      {
        ++lo;
        step();
      }
      int64_t end = lo;
      while (end <= hi && inside())
      {
        ++end;
        step();
      }
      hi = end - 1;
    }
    if (lo <= hi)
    {
      emitSpan(static_cast<int>(j), static_cast<int>(i0 + lo), static_cast<int>(i0 + hi));
    }
    r0 += e0.StepY;
    r1 += e1.StepY;
    r2 += e2.StepY;
  }
}

template <typename Int, typename Emit>
void ScanConvertFrontTriangle(
  const ProjectedVertex* pv, int32_t u, int32_t v, int32_t w, int width, int y0, int y1, Emit emit)
{
  ScanConvertFrontTriangleSpans<Int>(pv, u, v, w, width, y0, y1,
    [&](int j, int first, int last) TETSPAN_LAMBDA_INLINE {
      for (int i = first; i <= last; ++i)
      {
        emit(i, j);
      }
    });
}

} // namespace tetspan
