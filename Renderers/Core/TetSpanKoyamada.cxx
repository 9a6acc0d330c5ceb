// SPDX-License-Identifier: BSD-3-Clause
// Koyamada's ray caster (thesis 3.2, appendix 6.1): every ray starts at a front boundary face from
// the Screen and walks cell to cell through face neighbours. The exit face is found by a 2D test
// of the pixel centre against the projected faces; here the test is done on the three edges that
// join the entry face to the opposite vertex, with the exact edge signs of TetSpanRaster.h, so
// that on average 2.67 edge signs (rather than two 2x2 solves) decide the exit, and a ray through
// a shared edge or vertex can neither leak nor count a cell twice.
#include "TetSpanAlgorithms.h"
#include "TetSpanRaster.h"
#include "TetSpanTopology.h"

#include <cmath>
#include <limits>

#if defined(__x86_64__) || defined(_M_X64)
#include <x86intrin.h>
#define TETSPAN_TICKS() __rdtsc()
#else
#define TETSPAN_TICKS() 0ull
#endif

namespace tetspan
{

namespace
{
/// For an entry face fin: the three candidate exit faces, each with its two non-apex vertices
/// and the sign sigma(apex -> x) must have for the face to be a back face containing the pixel.
struct ExitCandidates
{
  int Face[3];
  int Other[3][2];    // local vertex ids x of the candidate's two apex edges
  int Required[3][2]; // required sigma(apex -> x)
};

struct ExitTable
{
  ExitCandidates ByEntry[4];
  ExitTable()
  {
    for (int fin = 0; fin < 4; ++fin)
    {
      const int apex = fin;
      int c = 0;
      for (int j = 0; j < 4; ++j)
      {
        if (j == fin)
        {
          continue;
        }
        ExitCandidates& e = this->ByEntry[fin];
        e.Face[c] = j;
        int k = 0;
        for (int x = 0; x < 4; ++x)
        {
          if (x == j || x == apex)
          {
            continue;
          }
          // Direction in which face j's outward cycle runs along the edge apex-x.
          const int* fv = TetFaceVertices[j];
          int dir = 0;
          for (int m = 0; m < 3; ++m)
          {
            if (fv[m] == apex && fv[(m + 1) % 3] == x)
            {
              dir = 1;
            }
            if (fv[m] == x && fv[(m + 1) % 3] == apex)
            {
              dir = -1;
            }
          }
          e.Other[c][k] = x;
          // A back face has every directed edge at -1, so sigma(apex->x) must be -dir.
          e.Required[c][k] = -dir;
          ++k;
        }
        ++c;
      }
    }
  }
};
const ExitTable Exits;

/// Index (0..2) of local vertex x among the three non-apex vertices of entry face fin.
inline int SlotOf(int fin, int x)
{
  return (x - fin + 3) & 3; // x = fin+1, fin+2, fin+3 (mod 4) -> 0, 1, 2
}
}

void RenderBandKoyamada(const BandContext& ctx, const BandScreen& screen, WalkCounters& counters)
{
  const Mesh& mesh = ctx.M;
  const CellRecord* cells = mesh.Cells.data();
  const ProjectedVertex* pv = ctx.F.Vertices.data();
  const double inf = std::numeric_limits<double>::infinity();
  WalkCounters cnt;

  for (int j = screen.Y0; j < screen.Y1; ++j)
  {
    const int64_t py = PixelCenterFixed(j);
    for (int i = 0; i < screen.Width; ++i)
    {
      const int local = (j - screen.Y0) * screen.Width + i;
      const int32_t first = screen.Start[local], last = screen.Start[local + 1];
      if (first == last)
      {
        continue;
      }
      ++cnt.Pixels;
      const int64_t px = PixelCenterFixed(i);
      const double pxd = i + 0.5, pyd = j + 0.5;
      const double lengthPerDepth = ctx.C.LengthPerDepth(pxd, pyd);
      const double maxDepth =
        ctx.MaxDepth ? static_cast<double>(ctx.MaxDepth[static_cast<size_t>(j) * ctx.C.Width + i])
                     : inf;
      RayAccumulator acc;
      double lastExit = -inf;
      bool rayDone = false;
      for (int32_t k = first; k < last && !rayDone; ++k)
      {
        const Fragment& frag = screen.Sorted[k];
        if (frag.Depth < lastExit)
        {
          ++cnt.Overlaps;
          continue;
        }
        if (frag.Depth >= maxDepth)
        {
          ++cnt.DepthClipped;
          break;
        }
        ++cnt.RaySegments;
        int32_t cell = frag.Face >> 2;
        int fin = frag.Face & 3;
        double z0 = frag.Depth, s0 = frag.Scalar;
        for (;;)
        {
          ++cnt.Intersections;
          if (ctx.Touched)
          {
            ctx.Touched[cell] = 1;
          }
          const uint64_t t0 = ctx.Dissect ? TETSPAN_TICKS() : 0;
          const int32_t* tv = cells[cell].Vertex;
          const int32_t apex = tv[fin];
          const ExitCandidates& cand = Exits.ByEntry[fin];
          int sigma[3] = { 2, 2, 2 }; // 2 = not evaluated yet
          int exitFace = -1;
          for (int c = 0; c < 3 && exitFace < 0; ++c)
          {
            bool ok = true;
            for (int m = 0; m < 2 && ok; ++m)
            {
              const int x = cand.Other[c][m];
              int& sg = sigma[SlotOf(fin, x)];
              if (sg == 2)
              {
                sg = EdgeSign(pv, apex, tv[x], px, py);
                ++cnt.EdgeTests;
              }
              ok = sg == cand.Required[c][m];
            }
            if (ok)
            {
              exitFace = cand.Face[c];
            }
          }
          if (exitFace < 0)
          {
            ++cnt.Failures;
            lastExit = z0;
            break;
          }
          const int* fv = TetFaceVertices[exitFace];
          double z1, s1;
          if (!InterpolateOnFace(ctx.F, tv[fv[0]], tv[fv[1]], tv[fv[2]], pxd, pyd, z1, s1))
          {
            z1 = z0;
            s1 = s0;
          }
          // The exit cannot lie in front of the entry; rounding on slivers could say so.
          if (z1 < z0)
          {
            z1 = z0;
          }
          const uint64_t t1 = ctx.Dissect ? TETSPAN_TICKS() : 0;
          bool clipped = false;
          if (z1 > maxDepth)
          {
            const double w = z1 > z0 ? (maxDepth - z0) / (z1 - z0) : 0.0;
            s1 = s0 + (s1 - s0) * w;
            z1 = maxDepth;
            clipped = true;
          }
          double sa = s0, sb = s1;
          if (ctx.CellScalars)
          {
            sa = sb = ctx.CellScalars[cell];
          }
          if (!std::isnan(sa) && !std::isnan(sb))
          {
            cnt.Samples += ctx.Integrator.Integrate(
              sa, sb, z0 * lengthPerDepth, z1 * lengthPerDepth, acc);
          }
          if (ctx.Dissect)
          {
            const uint64_t t2 = TETSPAN_TICKS();
            cnt.TicksIntersection += t1 - t0;
            cnt.TicksSampling += t2 - t1;
          }
          if (acc.Alpha() >= ctx.TerminationAlpha)
          {
            ++cnt.Terminated;
            rayDone = true;
            break;
          }
          if (clipped)
          {
            ++cnt.DepthClipped;
            rayDone = true;
            break;
          }
          const int32_t next = cells[cell].Next[exitFace];
          if (next < 0)
          {
            lastExit = z1;
            break;
          }
          fin = next & 3;
          cell = next >> 2;
          z0 = z1;
          s0 = s1;
        }
      }
      StorePixel(ctx.Out, i, j, acc);
    }
  }
  counters.Add(cnt);
}

} // namespace tetspan
