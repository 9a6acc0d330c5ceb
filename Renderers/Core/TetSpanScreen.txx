// SPDX-License-Identifier: BSD-3-Clause
// Template implementation of the scan conversion (included by TetSpanScreen.h).
#include "TetSpanInline.h"
#include "TetSpanRaster.h"

#include <algorithm>
#include <type_traits>

namespace tetspan
{

namespace detail
{
/// Narrow frames: a triangle whose box has fewer columns tests its pixels (ScanConvertSpansClipped)
/// instead of stepping bounds (ScanConvertSpansStepped), whose setup divides.
constexpr int64_t NarrowTriangleColumns = 5;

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
    this->StepX = -Int(pv[v].FY() - pv[u].FY()) * Frame::SubPixel;
    this->StepY = Int(pv[v].FX() - pv[u].FX()) * Frame::SubPixel;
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

/// The spans of a counter-clockwise triangle, its box [i0, i1] x [j0, j1] already clipped, for
/// any integer width: each row's ends estimated from the edges and settled with exact tests.
template <typename Int, typename EmitSpan>
TETSPAN_STEP_INLINE void ScanConvertSpansClipped(const ProjectedVertex* pv, int32_t u, int32_t v,
  int32_t w, int64_t i0, int64_t i1, int64_t j0, int64_t j1, EmitSpan emitSpan)
{
  DirectedEdge<Int> e0, e1, e2;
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

/// floor(n / d) and its residue n - floor(n / d) d, for d > 0 a multiple of Frame::SubPixel and
/// |n| < 2^63 (a narrow frame's edge values): the quotient, below 2^45, is estimated in double to
/// within one and settled exactly (the residue in wrapping arithmetic, its true value being
/// small).
TETSPAN_STEP_INLINE void FloorDivide(int64_t n, int64_t d, int64_t& q, int64_t& r)
{
  const double estimate = static_cast<double>(n) / static_cast<double>(d);
  q = static_cast<int64_t>(estimate); // truncated: one below for negative non-integers
  q -= estimate < static_cast<double>(q);
  r = static_cast<int64_t>(static_cast<uint64_t>(n) - static_cast<uint64_t>(q) * uint64_t(d));
  while (r < 0)
  {
    --q;
    r += d;
  }
  while (r >= d)
  {
    ++q;
    r -= d;
  }
}

/// Where one edge's side holds along an axis, e + t step > threshold (the fill rule: threshold
/// -1 when the tie-break is inside, else 0). Returns +1 when it holds for
/// t >= floor(value / divisor) + 1, -1 when for t <= floor(value / divisor), and 0 when step is
/// 0 (then value 0: it holds everywhere, -1: nowhere).
TETSPAN_STEP_INLINE int SideBound(
  int64_t e, int64_t threshold, int64_t step, int64_t& value, int64_t& divisor)
{
  if (step > 0)
  {
    value = threshold - e; // inside for t > value / step
    divisor = step;
    return 1;
  }
  if (step < 0)
  {
    value = e - threshold - 1; // inside for t <= (e - threshold - 1) / -step
    divisor = -step;
    return -1;
  }
  value = e > threshold ? 0 : -1;
  divisor = 0;
  return 0;
}

/// One edge's bound on the columns of each row, stepped row by row without drift: Q is the
/// bound's floor quotient and R its residue; a row adds (DQ, DR) and carries.
struct RowBound
{
  int64_t Q = 0, R = 0, D = 1, DQ = 0, DR = 0;

  TETSPAN_STEP_INLINE void Setup(int64_t value, int64_t divisor, int64_t perRow, int64_t offset)
  {
    FloorDivide(value, divisor, this->Q, this->R);
    FloorDivide(perRow, divisor, this->DQ, this->DR);
    this->Q += offset;
    this->D = divisor;
  }
  TETSPAN_STEP_INLINE void NextRow()
  {
    this->Q += this->DQ;
    this->R += this->DR;
    const bool carry = this->R >= this->D;
    this->Q += carry;
    this->R -= carry ? this->D : 0;
  }
};

/// The spans of a counter-clockwise triangle in a narrow frame (int64 edge values), its box
/// [i0, i1] x [j0, j1] already clipped: each edge bounds the rows' columns from one side (an
/// edge with a row step bounds the rows), and each row's span is the intersection of those
/// bounds, the exact per-pixel test's pixels without testing pixels. A row whose centre is
/// above (below) the middle vertex needs only the two edges that meet its y: there the third
/// edge's side holds strictly wherever theirs do (the triangle is convex).
template <typename EmitSpan>
TETSPAN_STEP_INLINE void ScanConvertSpansStepped(const ProjectedVertex* pv, const int32_t* vertex,
  int64_t i0, int64_t i1, int64_t j0, int64_t j1, EmitSpan emitSpan)
{
  const int64_t px0 = PixelCenterFixed(static_cast<int>(i0));
  const int64_t last = i1 - i0;
  struct Edge
  {
    int64_t E, StepX, StepY, Threshold, YMin, YMax;
  } edges[3];
  int64_t rowFirst = j0, rowLast = j1;
  int sloped[3], numSloped = 0;
  for (int k = 0; k < 3; ++k)
  {
    const int32_t a = vertex[k], b = vertex[(k + 1) % 3];
    Edge& edge = edges[k];
    edge.E = EdgeFunction<int64_t>(pv, a, b, px0, PixelCenterFixed(static_cast<int>(j0)));
    edge.StepX = -(pv[b].FY() - pv[a].FY()) * Frame::SubPixel;
    edge.StepY = (pv[b].FX() - pv[a].FX()) * Frame::SubPixel;
    edge.Threshold = TieSign(pv, a, b) > 0 ? -1 : 0;
    edge.YMin = std::min(pv[a].FY(), pv[b].FY());
    edge.YMax = std::max(pv[a].FY(), pv[b].FY());
    if (edge.StepX != 0)
    {
      sloped[numSloped++] = k;
      continue;
    }
    // A horizontal edge: its side is a range of rows.
    int64_t value, divisor;
    const int kind = SideBound(edge.E, edge.Threshold, edge.StepY, value, divisor);
    if (kind == 0)
    {
      if (value < 0)
      {
        return;
      }
      continue;
    }
    int64_t q, r;
    FloorDivide(value, divisor, q, r);
    if (kind > 0)
    {
      rowFirst = std::max(rowFirst, j0 + q + 1);
    }
    else
    {
      rowLast = std::min(rowLast, j0 + q);
    }
  }
  if (rowFirst > rowLast || numSloped < 2)
  {
    return;
  }
  // The edge's bound on the columns from row j on; returns its side (+1 first, -1 last).
  auto setup = [&](const Edge& edge, int64_t j, RowBound& bound) TETSPAN_LAMBDA_INLINE {
    const int64_t e = edge.E + (j - j0) * edge.StepY;
    int64_t value, divisor;
    const int kind = SideBound(e, edge.Threshold, edge.StepX, value, divisor);
    // A row adds StepY to e: value falls by it (first) or rises by it (last).
    bound.Setup(value, divisor, kind > 0 ? -edge.StepY : edge.StepY, kind > 0 ? 1 : 0);
    return kind;
  };
  // Rows [from, to] bounded by one edge of each side (first, last), stepped in registers.
  auto rows = [&](int64_t from, int64_t to, RowBound& firstBound, RowBound& lastBound)
    TETSPAN_LAMBDA_INLINE {
      RowBound lower = firstBound, upper = lastBound;
      for (int64_t j = from; j <= to; ++j)
      {
        const int64_t lo = std::max(int64_t(0), lower.Q), hi = std::min(last, upper.Q);
        if (lo <= hi)
        {
          emitSpan(static_cast<int>(j), static_cast<int>(i0 + lo), static_cast<int>(i0 + hi));
        }
        lower.NextRow();
        upper.NextRow();
      }
      firstBound = lower;
      lastBound = upper;
    };
  // The edge that spans the rows (the first sloped edge beside a horizontal one, else the long
  // edge across the middle vertex's y) is set up once and steps through all of them; a row's
  // other edge is the other sloped one, or the chain's edge above or below the middle vertex.
  int spanning = sloped[0];
  if (numSloped == 3)
  {
    for (int k = 1; k < 3; ++k)
    {
      if (edges[k].YMax - edges[k].YMin > edges[spanning].YMax - edges[spanning].YMin)
      {
        spanning = k;
      }
    }
  }
  RowBound spanBound;
  const bool spanFirst = setup(edges[spanning], rowFirst, spanBound) > 0;
  auto along = [&](const Edge& chain, int64_t from, int64_t to) TETSPAN_LAMBDA_INLINE {
    RowBound chainBound;
    setup(chain, from, chainBound);
    if (spanFirst)
    {
      rows(from, to, spanBound, chainBound);
    }
    else
    {
      rows(from, to, chainBound, spanBound);
    }
  };
  if (numSloped == 2)
  {
    along(edges[sloped[1]], rowFirst, rowLast);
    return;
  }
  const Edge& upperChain = edges[(spanning + 1) % 3].YMin == edges[spanning].YMin
    ? edges[(spanning + 1) % 3]
    : edges[(spanning + 2) % 3];
  const Edge& lowerChain = &upperChain == &edges[(spanning + 1) % 3] ? edges[(spanning + 2) % 3]
                                                                     : edges[(spanning + 1) % 3];
  // Rows whose centre is above the middle vertex, then the others: a centre at its y counts as
  // below, as the tie-break moves it by (eps, eps^2).
  const int64_t middleRow = FirstPixelFrom(upperChain.YMax);
  if (rowFirst < middleRow)
  {
    along(upperChain, rowFirst, std::min(rowLast, middleRow - 1));
  }
  if (std::max(rowFirst, middleRow) <= rowLast)
  {
    along(lowerChain, std::max(rowFirst, middleRow), rowLast);
  }
}
}

template <typename Int>
TETSPAN_STEP_INLINE bool FrontTriangleBox(const ProjectedVertex* pv, int32_t u, int32_t v,
  int32_t w, int width, int y0, int y1, PixelBox& box)
{
  if (TriangleArea2<Int>(pv, u, v, w) <= 0)
  {
    return false;
  }
  const int64_t ux = pv[u].FX(), uy = pv[u].FY();
  const int64_t vx = pv[v].FX(), vy = pv[v].FY();
  const int64_t wx = pv[w].FX(), wy = pv[w].FY();
  const int64_t minX = std::min({ ux, vx, wx }), maxX = std::max({ ux, vx, wx });
  const int64_t minY = std::min({ uy, vy, wy }), maxY = std::max({ uy, vy, wy });
  box.I0 = std::max<int64_t>(0, FirstPixelFrom(minX));
  box.I1 = std::min<int64_t>(width - 1, LastPixelTo(maxX));
  box.J0 = std::max<int64_t>(y0, FirstPixelFrom(minY));
  box.J1 = std::min<int64_t>(y1 - 1, LastPixelTo(maxY));
  return !box.Empty();
}

template <typename Int, typename EmitSpan>
TETSPAN_STEP_INLINE void ScanConvertFrontTriangleBoxSpans(const ProjectedVertex* pv, int32_t u,
  int32_t v, int32_t w, const PixelBox& box, EmitSpan emitSpan)
{
  const int64_t i0 = box.I0, i1 = box.I1, j0 = box.J0, j1 = box.J1;
  if constexpr (std::is_same<Int, int64_t>::value)
  {
    if (i1 - i0 + 1 < detail::NarrowTriangleColumns) // slivers: a few pixel tests a row
    {
      detail::ScanConvertSpansClipped<Int>(pv, u, v, w, i0, i1, j0, j1, emitSpan);
      return;
    }
    const int32_t vertex[3] = { u, v, w };
    detail::ScanConvertSpansStepped(pv, vertex, i0, i1, j0, j1, emitSpan);
  }
  else
  {
    detail::ScanConvertSpansClipped<Int>(pv, u, v, w, i0, i1, j0, j1, emitSpan);
  }
}

template <typename Int, typename EmitSpan>
TETSPAN_STEP_INLINE void ScanConvertFrontTriangleSpans(const ProjectedVertex* pv, int32_t u,
  int32_t v, int32_t w, int width, int y0, int y1, EmitSpan emitSpan)
{
  PixelBox box;
  if (FrontTriangleBox<Int>(pv, u, v, w, width, y0, y1, box))
  {
    ScanConvertFrontTriangleBoxSpans<Int>(pv, u, v, w, box, emitSpan);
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

template <typename EmitSpan>
TETSPAN_STEP_INLINE void ScanConvertFrontTriangleSpans(const Frame& frame, int32_t u, int32_t v,
  int32_t w, int width, int y0, int y1, EmitSpan emitSpan)
{
  const ProjectedVertex* pv = frame.Vertices.data();
  if (frame.Narrow)
  {
    ScanConvertFrontTriangleSpans<int64_t>(pv, u, v, w, width, y0, y1, emitSpan);
  }
  else
  {
    ScanConvertFrontTriangleSpans<WideInt>(pv, u, v, w, width, y0, y1, emitSpan);
  }
}

template <typename Emit>
void ScanConvertFrontTriangle(
  const Frame& frame, int32_t u, int32_t v, int32_t w, int width, int y0, int y1, Emit emit)
{
  ScanConvertFrontTriangleSpans(frame, u, v, w, width, y0, y1,
    [&](int j, int first, int last) TETSPAN_LAMBDA_INLINE {
      for (int i = first; i <= last; ++i)
      {
        emit(i, j);
      }
    });
}

} // namespace tetspan
