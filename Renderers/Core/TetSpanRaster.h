// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanRaster.h
 * @brief The one fill rule of TetSpan: exact edge functions on snapped vertices, a single
 * tie-break, and face interpolation. Used by the boundary-face scan conversion and by every
 * cell-exit test, so that the rasterizer and the walks can never disagree.
 *
 * For a directed edge a->b and a pixel centre p the edge function is
 *   E(p) = (xb - xa) (py - ya) - (yb - ya) (px - xa),
 * positive when p is left of a->b. It is always evaluated with the lower vertex id first and
 * negated for the other direction, so both faces sharing an edge see bit-identical values. A zero
 * is resolved as if p were moved by (eps, eps^2): sign(ya - yb) if the edge is not horizontal,
 * otherwise sign(xb - xa). A pixel is inside a counter-clockwise (front-facing) triangle when all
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

/// Sign (+1 / -1, or 0 for a projected edge of zero length) of the directed edge u->v at the
/// fixed-point pixel centre (px, py).
inline int EdgeSign(const int64_t* fixedXY, int32_t u, int32_t v, int64_t px, int64_t py)
{
  const bool flip = u > v;
  const int32_t a = flip ? v : u;
  const int32_t b = flip ? u : v;
  const int64_t xa = fixedXY[2 * a], ya = fixedXY[2 * a + 1];
  const int64_t dx = fixedXY[2 * b] - xa, dy = fixedXY[2 * b + 1] - ya;
  const WideInt e = WideInt(dx) * (py - ya) - WideInt(dy) * (px - xa);
  int s;
  if (e != 0)
  {
    s = e > 0 ? 1 : -1;
  }
  else if (dy != 0)
  {
    s = dy < 0 ? 1 : -1;
  }
  else if (dx != 0)
  {
    s = dx > 0 ? 1 : -1;
  }
  else
  {
    return 0;
  }
  return flip ? -s : s;
}

/// Edge function of u->v at the double pixel centre (px, py), for interpolation weights.
inline double EdgeValue(const double* xy, int32_t u, int32_t v, double px, double py)
{
  const bool flip = u > v;
  const int32_t a = flip ? v : u;
  const int32_t b = flip ? u : v;
  const double xa = xy[2 * a], ya = xy[2 * a + 1];
  const double e = (xy[2 * b] - xa) * (py - ya) - (xy[2 * b + 1] - ya) * (px - xa);
  return flip ? -e : e;
}

/// Depth and scalar where the ray of pixel (px, py) crosses the plane of triangle (u, v, w),
/// perspective-correct when the frame is perspective. Returns false for a degenerate triangle.
inline bool InterpolateOnFace(const Frame& frame, const double* scalars, int32_t u, int32_t v,
  int32_t w, double px, double py, double& depth, double& scalar)
{
  const double* xy = frame.XY.data();
  double eu = EdgeValue(xy, v, w, px, py);
  double ev = EdgeValue(xy, w, u, px, py);
  double ew = EdgeValue(xy, u, v, px, py);
  const double sum = eu + ev + ew;
  if (sum == 0.0)
  {
    return false;
  }
  if (frame.Perspective)
  {
    const double* inv = frame.InvDepth.data();
    eu *= inv[u];
    ev *= inv[v];
    ew *= inv[w];
    const double q = eu + ev + ew;
    if (q == 0.0)
    {
      return false;
    }
    depth = sum / q;
    scalar = scalars ? (eu * scalars[u] + ev * scalars[v] + ew * scalars[w]) / q : 0.0;
    return true;
  }
  const double* d = frame.Depth.data();
  depth = (eu * d[u] + ev * d[v] + ew * d[w]) / sum;
  scalar = scalars ? (eu * scalars[u] + ev * scalars[v] + ew * scalars[w]) / sum : 0.0;
  return true;
}

/// Fixed-point coordinate of the centre of pixel column/row i.
inline int64_t PixelCenterFixed(int i)
{
  return static_cast<int64_t>(i) * Frame::SubPixel + Frame::SubPixel / 2;
}

} // namespace tetspan

#endif
