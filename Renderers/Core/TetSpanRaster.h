// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanRaster.h
 * @brief The one fill rule of TetSpan: exact edge functions on snapped vertices, a single
 * tie-break, and face interpolation. Used by the boundary-face scan conversion and by every
 * cell-exit test, so that the rasterizer and the walks can never disagree.
 *
 * For a directed edge a->b and a pixel centre p the edge function is
 *   E(p) = (xb - xa) (py - ya) - (yb - ya) (px - xa),
 * positive when p is left of a->b. It is evaluated exactly in integers, so both faces sharing an
 * edge see the same value up to the sign. A zero is resolved as if p were moved by
 * (eps, eps^2): sign(ya - yb) if the edge is not horizontal, otherwise sign(xb - xa). A pixel is inside a counter-clockwise (front-facing) triangle when all
 * three directed signs are +1, inside a clockwise (back-facing) one when all are -1.
 */
#ifndef TetSpanRaster_h
#define TetSpanRaster_h

#include "TetSpanScene.h"

#include <cstdint>

namespace tetspan
{

/// Exact product/difference type for edge functions of fixed-point coordinates.
using WideInt = __int128;

/**
 * Edge function of the directed edge u->v at the fixed-point pixel centre (px, py), exact in the
 * integer type Int: WideInt always, int64_t when the frame is narrow (Frame::Narrow). Being exact,
 * E(v->u) = -E(u->v) bit for bit, so the two faces that share an edge always agree.
 */
template <typename Int = WideInt>
inline Int EdgeFunction(const ProjectedVertex* pv, int32_t u, int32_t v, int64_t px, int64_t py)
{
  const ProjectedVertex& a = pv[u];
  const ProjectedVertex& b = pv[v];
  return Int(b.FX - a.FX) * Int(py - a.FY) - Int(b.FY - a.FY) * Int(px - a.FX);
}

/// Sign given to a zero edge function of u->v (a pixel centre on the edge's line): the sign the
/// function takes at the centre moved by (eps, eps^2), sign(ya - yb), or sign(xb - xa) for a
/// horizontal edge; 0 for an edge of zero length. Antisymmetric like the edge function itself.
inline int TieSign(const ProjectedVertex* pv, int32_t u, int32_t v)
{
  const int64_t dx = pv[v].FX - pv[u].FX, dy = pv[v].FY - pv[u].FY;
  if (dy != 0)
  {
    return dy < 0 ? 1 : -1;
  }
  return (dx > 0) - (dx < 0);
}

/// Sign (+1 / -1, or 0 for a projected edge of zero length) of an edge function value e of the
/// directed edge u->v, the tie-break applied.
template <typename Int>
inline int EdgeSignOf(Int e, const ProjectedVertex* pv, int32_t u, int32_t v)
{
  const int s = (e > 0) - (e < 0);
  return s != 0 ? s : TieSign(pv, u, v);
}

/// Sign (+1 / -1, or 0 for a projected edge of zero length) of the directed edge u->v at the
/// fixed-point pixel centre (px, py).
template <typename Int = WideInt>
inline int EdgeSign(const ProjectedVertex* pv, int32_t u, int32_t v, int64_t px, int64_t py)
{
  return EdgeSignOf(EdgeFunction<Int>(pv, u, v, px, py), pv, u, v);
}

/// An exact integer as a double (the int64 conversion when it fits, as it almost always does).
inline double ToDouble(int64_t v)
{
  return static_cast<double>(v);
}
inline double ToDouble(WideInt v)
{
  const int64_t narrow = static_cast<int64_t>(v);
  return WideInt(narrow) == v ? static_cast<double>(narrow) : static_cast<double>(v);
}

/**
 * Depth and scalar (the vertices' Scalar) at a pixel of triangle (u, v, w) from the exact
 * barycentric numerators wu = E(v->w), wv = E(w->u), ww = E(u->v) at the pixel (their sum is
 * twice the triangle's signed area, which must not be zero), perspective-correct when the frame
 * is perspective. Exact weights keep the point inside the triangle whenever the fill rule says
 * the pixel is.
 */
template <typename Int>
inline void InterpolateWeighted(const Frame& frame, int32_t u, int32_t v, int32_t w, Int wu,
  Int wv, Int ww, double& depth, double& scalar)
{
  const ProjectedVertex* pv = frame.Vertices.data();
  const ProjectedVertex &a = pv[u], &b = pv[v], &c = pv[w];
  double eu = ToDouble(wu), ev = ToDouble(wv), ew = ToDouble(ww);
  const double sum = eu + ev + ew;
  if (frame.Perspective)
  {
    eu *= a.InvDepth;
    ev *= b.InvDepth;
    ew *= c.InvDepth;
    const double inv = 1.0 / (eu + ev + ew);
    depth = sum * inv;
    scalar = (eu * a.Scalar + ev * b.Scalar + ew * c.Scalar) * inv;
    return;
  }
  const double inv = 1.0 / sum;
  depth = (eu * a.Depth + ev * b.Depth + ew * c.Depth) * inv;
  scalar = (eu * a.Scalar + ev * b.Scalar + ew * c.Scalar) * inv;
}

/// Depth and scalar where the ray of the fixed-point pixel centre (px, py) crosses the plane of
/// triangle (u, v, w) (see InterpolateWeighted). Returns false for a triangle of zero projected
/// area.
inline bool InterpolateOnFace(const Frame& frame, int32_t u, int32_t v, int32_t w, int64_t px,
  int64_t py, double& depth, double& scalar)
{
  const ProjectedVertex* pv = frame.Vertices.data();
  const WideInt wu = EdgeFunction(pv, v, w, px, py);
  const WideInt wv = EdgeFunction(pv, w, u, px, py);
  const WideInt ww = EdgeFunction(pv, u, v, px, py);
  if (wu + wv + ww == 0)
  {
    return false;
  }
  InterpolateWeighted(frame, u, v, w, wu, wv, ww, depth, scalar);
  return true;
}

/// Fixed-point coordinate of the centre of pixel column/row i.
inline int64_t PixelCenterFixed(int i)
{
  return static_cast<int64_t>(i) * Frame::SubPixel + Frame::SubPixel / 2;
}

} // namespace tetspan

#endif
