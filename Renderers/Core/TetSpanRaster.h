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
 * (eps, eps^2): sign(ya - yb) if the edge is not horizontal, otherwise sign(xb - xa). A pixel is
 * inside a counter-clockwise (front-facing) triangle when all three directed signs are +1, inside
 * a clockwise (back-facing) one when all are -1.
 */
#ifndef TetSpanRaster_h
#define TetSpanRaster_h

#include "TetSpanFrame.h"

#include <cmath>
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
  const int64_t ax = pv[u].FX(), ay = pv[u].FY();
  return Int(pv[v].FX() - ax) * Int(py - ay) - Int(pv[v].FY() - ay) * Int(px - ax);
}

/// Twice the signed area of the projected triangle (u, v, w), exact: the edge function of u->v at
/// w (> 0: counter-clockwise, i.e. front-facing; 0: seen edge-on).
template <typename Int = WideInt>
inline Int TriangleArea2(const ProjectedVertex* pv, int32_t u, int32_t v, int32_t w)
{
  return EdgeFunction<Int>(pv, u, v, pv[w].FX(), pv[w].FY());
}

/// Sign given to a zero edge function of u->v (a pixel centre on the edge's line): the sign the
/// function takes at the centre moved by (eps, eps^2), sign(ya - yb), or sign(xb - xa) for a
/// horizontal edge; 0 for an edge of zero length. Antisymmetric like the edge function itself.
/// (dx, dy) = (xb - xa, yb - ya), the edge's fixed-point differences.
inline int TieSign(int64_t dx, int64_t dy)
{
  if (dy != 0)
  {
    return dy < 0 ? 1 : -1;
  }
  return (dx > 0) - (dx < 0);
}

/// TieSign of the edge u->v, from its fixed-point differences (dx, dy) = v - u.
inline int TieSign(const ProjectedVertex* pv, int32_t u, int32_t v)
{
  return TieSign(pv[v].FX() - pv[u].FX(), pv[v].FY() - pv[u].FY());
}

/// Edge function of u->v at the double pixel centre (px, py), for interpolation weights. The
/// unsnapped coordinates keep faces of one plane (cracks, re-entries) at one depth.
inline double EdgeValue(const ProjectedVertex* pv, int32_t u, int32_t v, double px, double py)
{
  const ProjectedVertex& a = pv[u];
  const ProjectedVertex& b = pv[v];
  return (b.X() - a.X()) * (py - a.Y()) - (b.Y() - a.Y()) * (px - a.X());
}

/// Depth and scalar at the point of the frame's projected triangle (a, b, c) with the
/// unnormalised barycentric weights wa, wb, wc (edge values; sum = wa + wb + wc, not 0),
/// perspective-correct when perspective. Returns false when the perspective weights vanish.
inline bool BlendOnFace(const Frame& frame, bool perspective, int32_t a, int32_t b, int32_t c,
  double wa, double wb, double wc, double sum, double& depth, double& scalar)
{
  const double* s = frame.Scalars;
  if (perspective)
  {
    const double* inv = frame.InvDepth.data();
    wa *= inv[a];
    wb *= inv[b];
    wc *= inv[c];
    const double q = wa + wb + wc;
    if (q == 0.0)
    {
      return false;
    }
    depth = sum / q;
    scalar = (wa * s[a] + wb * s[b] + wc * s[c]) / q;
    return true;
  }
  const ProjectedVertex* pv = frame.Vertices.data();
  const double inv = 1.0 / sum;
  depth = (wa * pv[a].Depth + wb * pv[b].Depth + wc * pv[c].Depth) * inv;
  scalar = (wa * s[a] + wb * s[b] + wc * s[c]) * inv;
  return true;
}

/// Depth and scalar (of the frame's point scalars) where the ray of pixel (px, py) crosses the
/// plane of triangle (u, v, w), perspective-correct when the frame is perspective. Returns false
/// for a degenerate triangle.
inline bool InterpolateOnFace(const Frame& frame, int32_t u, int32_t v, int32_t w, double px,
  double py, double& depth, double& scalar)
{
  const ProjectedVertex* pv = frame.Vertices.data();
  const double eu = EdgeValue(pv, v, w, px, py);
  const double ev = EdgeValue(pv, w, u, px, py);
  const double ew = EdgeValue(pv, u, v, px, py);
  const double sum = eu + ev + ew;
  return sum != 0.0 &&
    BlendOnFace(frame, frame.Perspective, u, v, w, eu, ev, ew, sum, depth, scalar);
}

/**
 * InterpolateOnFace for the many pixels of one face (object-order scan conversion). Where depth
 * and scalar are affine in the pixel position (parallel projection, finite scalars) and the
 * projected face covers at least half a pixel, they are evaluated from the face's plane, anchored
 * at its first vertex: a few operations a pixel, within ~1e-15 relative of InterpolateOnFace
 * (the plane's gradient is well conditioned at that area). Otherwise each pixel performs exactly
 * InterpolateOnFace's operations on the same operands, with the face's data loaded once, so the
 * results are bit-identical to it (slivers, perspective, infinite scalars).
 */
class FaceInterpolator
{
public:
  /// The plane operator() evaluates, when it does: depth = Z0 + (ZX (px - AX) + ZY (py - AY)),
  /// scalar = S0 + (SX (px - AX) + SY (py - AY)), in that order of operations.
  struct AffineTerms
  {
    double AX, AY, Z0, ZX, ZY, S0, SX, SY;
  };

  /// The face's plane alone, the one operator() evaluates (without the per-pixel fallback's
  /// data): false where operator() would not use a plane.
  static bool ComputePlane(const Frame& frame, int32_t u, int32_t v, int32_t w, AffineTerms& t)
  {
    const ProjectedVertex* pv = frame.Vertices.data();
    const ProjectedVertex& p0 = pv[u];
    const ProjectedVertex& p1 = pv[v];
    const ProjectedVertex& p2 = pv[w];
    // Edge k runs from vertex k + 1 to vertex k + 2 (weight k, as in InterpolateOnFace).
    const double dx1 = p0.X() - p2.X(), dy1 = p0.Y() - p2.Y();
    const double dx2 = p1.X() - p0.X(), dy2 = p1.Y() - p0.Y();
    // Twice the signed area; the weights' sum at every pixel.
    const double area2 = dx2 * (p2.Y() - p0.Y()) - dy2 * (p2.X() - p0.X());
    const double s0 = frame.ScalarAt(u), s1 = frame.ScalarAt(v), s2 = frame.ScalarAt(w);
    if (frame.Perspective || !(std::fabs(area2) >= 1.0) || !std::isfinite(s0 + s1 + s2))
    {
      return false;
    }
    // z(p) = z_u + grad . (p - u): the weights of v and w are the edge values of w -> u and
    // u -> v, zero at u, with gradients (-(u_y - w_y), u_x - w_x) and (-(v_y - u_y), v_x - u_x).
    const double dzv = p1.Depth - p0.Depth, dzw = p2.Depth - p0.Depth;
    const double dsv = s1 - s0, dsw = s2 - s0;
    const double gvx = -dy1, gvy = dx1; // edge w -> u
    const double gwx = -dy2, gwy = dx2; // edge u -> v
    t.AX = p0.X();
    t.AY = p0.Y();
    t.Z0 = p0.Depth;
    t.ZX = (gvx * dzv + gwx * dzw) / area2;
    t.ZY = (gvy * dzv + gwy * dzw) / area2;
    t.S0 = s0;
    t.SX = (gvx * dsv + gwx * dsw) / area2;
    t.SY = (gvy * dsv + gwy * dsw) / area2;
    return true;
  }

  /// allowPlane: false where exits must be InterpolateOnFace's to the bit (Equidistant samples
  /// sit at fixed ray distances, so rounding at a cell boundary can move a whole sample).
  FaceInterpolator(const Frame& frame, int32_t u, int32_t v, int32_t w, bool allowPlane)
    : Perspective(frame.Perspective)
  {
    this->Plane = allowPlane && ComputePlane(frame, u, v, w, this->Terms);
    if (this->Plane)
    {
      return; // the per-pixel data below is not used
    }
    const ProjectedVertex* pv = frame.Vertices.data();
    const int32_t id[3] = { u, v, w };
    const ProjectedVertex* p[3] = { &pv[u], &pv[v], &pv[w] };
    for (int k = 0; k < 3; ++k)
    {
      // Weight k is the edge value of the edge opposite vertex k, (k+1) -> (k+2), as in
      // InterpolateOnFace.
      const ProjectedVertex& a = *p[(k + 1) % 3];
      const ProjectedVertex& b = *p[(k + 2) % 3];
      this->OX[k] = a.X();
      this->OY[k] = a.Y();
      this->DX[k] = b.X() - a.X();
      this->DY[k] = b.Y() - a.Y();
      this->Depth[k] = p[k]->Depth;
      this->Scalar[k] = frame.ScalarAt(id[k]);
      this->InvDepth[k] = this->Perspective ? frame.InvDepth[id[k]] : 1.0;
    }
  }

  /// Depth and scalar at the pixel centre (px, py); false for a degenerate face.
  bool operator()(double px, double py, double& depth, double& scalar) const
  {
    if (this->Plane)
    {
      const AffineTerms& t = this->Terms;
      const double dx = px - t.AX, dy = py - t.AY;
      depth = t.Z0 + (t.ZX * dx + t.ZY * dy);
      scalar = t.S0 + (t.SX * dx + t.SY * dy);
      return true;
    }
    double e[3];
    for (int k = 0; k < 3; ++k)
    {
      e[k] = this->DX[k] * (py - this->OY[k]) - this->DY[k] * (px - this->OX[k]);
    }
    const double sum = e[0] + e[1] + e[2];
    if (sum == 0.0)
    {
      return false;
    }
    if (this->Perspective)
    {
      e[0] *= this->InvDepth[0];
      e[1] *= this->InvDepth[1];
      e[2] *= this->InvDepth[2];
      const double q = e[0] + e[1] + e[2];
      if (q == 0.0)
      {
        return false;
      }
      depth = sum / q;
      scalar = (e[0] * this->Scalar[0] + e[1] * this->Scalar[1] + e[2] * this->Scalar[2]) / q;
      return true;
    }
    const double inv = 1.0 / sum;
    depth = (e[0] * this->Depth[0] + e[1] * this->Depth[1] + e[2] * this->Depth[2]) * inv;
    scalar = (e[0] * this->Scalar[0] + e[1] * this->Scalar[1] + e[2] * this->Scalar[2]) * inv;
    return true;
  }

private:
  bool Perspective;
  bool Plane;
  double OX[3], OY[3], DX[3], DY[3];
  double Depth[3], Scalar[3], InvDepth[3];
  AffineTerms Terms = {};
};

/// Fixed-point coordinate of the centre of pixel column/row i.
inline int64_t PixelCenterFixed(int i)
{
  return static_cast<int64_t>(i) * Frame::SubPixel + Frame::SubPixel / 2;
}

/// The first column/row whose centre is at or after the fixed-point coordinate lo: the rounding
/// of every scan conversion's bounding box (centre i*S + S/2, so ceil((lo - S/2) / S)).
inline int64_t FirstPixelFrom(int64_t lo)
{
  const int64_t S = Frame::SubPixel;
  const int64_t n = lo - S / 2;
  return n >= 0 ? (n + S - 1) / S : -((-n) / S);
}

/// The last column/row whose centre is at or before the fixed-point coordinate hi.
inline int64_t LastPixelTo(int64_t hi)
{
  const int64_t S = Frame::SubPixel;
  const int64_t n = hi - S / 2;
  return n >= 0 ? n / S : -((-n + S - 1) / S);
}

} // namespace tetspan

#endif
