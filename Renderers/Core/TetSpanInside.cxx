// SPDX-License-Identifier: BSD-3-Clause
// Koyamada's walk for a perspective camera inside the mesh (or with mesh vertices behind the
// eye). Projected 2D tests do not hold for vertices behind the eye, so this walk decides exits in
// 3D: for a ray from the eye (the origin of eye space) with direction d, the side of an edge
// a->b is the Plücker product d . (A x B), which for vertices in front of the eye has the sign of
// the 2D edge function times -1 (so the same exit pattern as FindExitFace applies) and which is
// evaluated with the lower vertex id first, so both faces sharing an edge see the same value.
// The weights of the exit face's vertices are these products too (perspective-correct).
// Every ray starts at the eye in the cell that contains it (point location); a ray that leaves
// the mesh re-enters through the front boundary faces of the Screen, as in Koyamada's walk.
#include "TetSpanInside.h"

#include "TetSpanTopology.h"
#include "TetSpanWalk.h"

#include <cmath>
#include <limits>

namespace tetspan
{

namespace
{
/// Edge function analogue of u->v for the ray direction d (same sign convention as EdgeValue).
inline double EdgeValue3D(const double* eye, int32_t u, int32_t v, const double d[3])
{
  const bool flip = u > v;
  const double* a = eye + 3 * (flip ? v : u);
  const double* b = eye + 3 * (flip ? u : v);
  const double p = d[0] * (a[1] * b[2] - a[2] * b[1]) + d[1] * (a[2] * b[0] - a[0] * b[2]) +
    d[2] * (a[0] * b[1] - a[1] * b[0]);
  return flip ? p : -p;
}

/**
 * Sign of EdgeValue3D with the fill rule's tie-break: a zero (the ray meets the edge's line, as
 * along projected edges through pixel centres) is resolved as if the pixel were moved by
 * (eps, eps^2), i.e. the direction by (eps / Fx, eps^2 / Fy, 0).
 */
inline int EdgeSign3D(const double* eye, int32_t u, int32_t v, const double d[3])
{
  const bool flip = u > v;
  const double* a = eye + 3 * (flip ? v : u);
  const double* b = eye + 3 * (flip ? u : v);
  const double n[3] = { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
    a[0] * b[1] - a[1] * b[0] };
  const double p = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
  // The edge value is -p; Fx, Fy > 0 do not change the signs of the perturbation terms.
  const double key = p != 0.0 ? p : (n[0] != 0.0 ? n[0] : n[1]);
  const int s = key > 0.0 ? -1 : (key < 0.0 ? 1 : 0);
  return flip ? -s : s;
}

/// FindExitFace with 3D edge signs (see TetSpanWalk.h for the pattern).
int FindExitFace3D(const CellRecord& cell, int fin, const double* eye, const double d[3],
  int64_t& edgeTests)
{
  const int la = (fin + 1) & 3, lb = (fin + 2) & 3, lc = (fin + 3) & 3;
  const int32_t apex = cell.Vertex[fin];
  const int s = (fin & 1) ? -1 : 1;
  const int ta = s * EdgeSign3D(eye, apex, cell.Vertex[la], d);
  const int tb = s * EdgeSign3D(eye, apex, cell.Vertex[lb], d);
  edgeTests += 2;
  if (ta > 0 && tb < 0)
  {
    return lc;
  }
  const int tc = s * EdgeSign3D(eye, apex, cell.Vertex[lc], d);
  ++edgeTests;
  if (tb > 0 && tc < 0)
  {
    return la;
  }
  if (tc > 0 && ta < 0)
  {
    return lb;
  }
  return -1;
}

/// Exit of a ray that starts inside the cell: the face whose outward edges all have the back
/// sign.
int FirstExitFace3D(
  const CellRecord& cell, const double* eye, const double d[3], int64_t& edgeTests)
{
  for (int f = 0; f < 4; ++f)
  {
    const int* fv = TetFaceVertices[f];
    bool back = true;
    for (int k = 0; k < 3 && back; ++k)
    {
      back = EdgeSign3D(eye, cell.Vertex[fv[k]], cell.Vertex[fv[(k + 1) % 3]], d) < 0;
      ++edgeTests;
    }
    if (back)
    {
      return f;
    }
  }
  return -1;
}

/// Depth and scalar where the ray d crosses the plane of face f of the cell.
bool Interpolate3D(const Frame& frame, const CellRecord& cell, int f, const double d[3],
  double& depth, double& scalar)
{
  const int* fv = TetFaceVertices[f];
  const int32_t u = cell.Vertex[fv[0]], v = cell.Vertex[fv[1]], w = cell.Vertex[fv[2]];
  const double* eye = frame.Eye.data();
  const double eu = EdgeValue3D(eye, v, w, d);
  const double ev = EdgeValue3D(eye, w, u, d);
  const double ew = EdgeValue3D(eye, u, v, d);
  const double sum = eu + ev + ew;
  if (sum == 0.0)
  {
    return false;
  }
  const ProjectedVertex* pv = frame.Vertices.data();
  depth = (eu * pv[u].Depth + ev * pv[v].Depth + ew * pv[w].Depth) / sum;
  scalar = (eu * frame.ScalarAt(u) + ev * frame.ScalarAt(v) + ew * frame.ScalarAt(w)) / sum;
  return true;
}
}

bool LocateEye(const Mesh& mesh, const Frame& frame, const double eyeLocal[3], InsideStart& out)
{
  out = InsideStart();
  const double* pts = mesh.Points.data();
  double best = -1e-9;
  for (int64_t t = 0; t < mesh.NumTets; ++t)
  {
    const CellRecord& c = mesh.Cells[t];
    const double* p[4];
    for (int k = 0; k < 4; ++k)
    {
      p[k] = pts + 3 * c.Vertex[k];
    }
    const double vol = TetSignedVolume(p[0], p[1], p[2], p[3]);
    if (!(vol > 0.0))
    {
      continue;
    }
    double b[4];
    double lowest = std::numeric_limits<double>::max();
    for (int k = 0; k < 4; ++k)
    {
      const double* q[4] = { p[0], p[1], p[2], p[3] };
      q[k] = eyeLocal;
      b[k] = TetSignedVolume(q[0], q[1], q[2], q[3]) / vol;
      lowest = std::min(lowest, b[k]);
    }
    if (lowest > best)
    {
      best = lowest;
      out.Cell = static_cast<int32_t>(t);
      double s = 0.0;
      for (int k = 0; k < 4; ++k)
      {
        s += b[k] * frame.ScalarAt(c.Vertex[k]);
      }
      out.Scalar = s;
    }
  }
  return out.Cell >= 0;
}

void RenderBandKoyamadaInside(const BandContext& ctx, BandRays& rays,
  const InsideStart& start, WalkCounters& counters)
{
  const CellRecord* cells = ctx.M.Cells.data();
  const double* eye = ctx.F.Eye.data();
  WalkCounters cnt;
  const SegmentStart fromEye{ start.Cell, -1, 0.0, start.Scalar };
  double d[3];
  auto step = [&](const PixelRay& ray, int32_t cell, int fin, double z0, double s0, int& exitFace,
                double& z1, double& s1, RayAccumulator& acc) {
    const CellRecord& c = cells[cell];
    exitFace = fin < 0 ? FirstExitFace3D(c, eye, d, cnt.EdgeTests)
                       : FindExitFace3D(c, fin, eye, d, cnt.EdgeTests);
    if (exitFace < 0)
    {
      return StepEnd::Continue;
    }
    double zExit, sExit;
    if (!Interpolate3D(ctx.F, c, exitFace, d, zExit, sExit))
    {
      zExit = z0;
      sExit = s0;
    }
    return IntegrateToExit(ctx, ray, cell, z0, s0, zExit, sExit, z1, s1, acc, cnt);
  };
  ForEachBandPixel(rays, [&](const BandScreen& screen, int i, int j) {
    d[0] = (i + 0.5 - ctx.C.Cx) / ctx.C.Fx;
    d[1] = (j + 0.5 - ctx.C.Cy) / ctx.C.Fy;
    d[2] = -1.0;
    WalkPixel(ctx, screen, i, j, start.Cell >= 0 ? &fromEye : nullptr, cnt, step);
  });
  counters.Add(cnt);
}

void RenderFrameInside(FrameContext& fc, const InsideStart& start)
{
  ForEachBand(fc, [&](BandRays& rays, WalkCounters& counters, int) {
    RenderBandKoyamadaInside(fc.Band, rays, start, counters);
  });
}

} // namespace tetspan
