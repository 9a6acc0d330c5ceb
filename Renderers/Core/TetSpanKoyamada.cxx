// SPDX-License-Identifier: BSD-3-Clause
// Koyamada's ray caster (thesis 3.2, appendix 6.1): every ray starts at a front boundary face from
// the Screen and walks cell to cell through face neighbours. The exit face is found by a 2D test
// of the pixel centre against the projected faces; here the test is done on the three edges that
// join the entry face to the opposite vertex, with the exact edge signs of TetSpanRaster.h, so
// that on average 2.67 edge signs (rather than two 2x2 solves) decide the exit, and a ray through
// a shared edge or vertex can neither leak nor count a cell twice.
#include "TetSpanWalk.h"

namespace tetspan
{

void RenderBandKoyamada(const BandContext& ctx, const BandScreen& screen, WalkCounters& counters)
{
  const CellRecord* cells = ctx.M.Cells.data();
  const ProjectedVertex* pv = ctx.F.Vertices.data();
  WalkCounters cnt;
  for (int j = screen.Y0; j < screen.Y1; ++j)
  {
    for (int i = 0; i < screen.Width; ++i)
    {
      const int local = (j - screen.Y0) * screen.Width + i;
      const int32_t first = screen.Start[local], last = screen.Start[local + 1];
      if (first == last)
      {
        continue;
      }
      ++cnt.Pixels;
      const PixelRay ray(ctx, i, j);
      RayAccumulator acc;
      double lastExit = -HUGE_VAL;
      bool rayDone = false;
      for (int32_t k = first; k < last && !rayDone; ++k)
      {
        const Fragment& frag = screen.Sorted[k];
        if (EntryBehindExit(frag.Depth, lastExit, ctx.OverlapTolerance))
        {
          ++cnt.Overlaps;
          continue;
        }
        if (frag.Depth >= ray.MaxDepth)
        {
          ++cnt.DepthClipped;
          break;
        }
        ++cnt.RaySegments;
        int32_t cell = frag.Face >> 2;
        int fin = frag.Face & 3;
        double z0 = frag.Depth, s0 = frag.Scalar;
        // A straight ray meets a tet once: more steps than cells means a broken mesh.
        int64_t stepsLeft = ctx.M.NumTets + 1;
        for (;;)
        {
          if (--stepsLeft < 0)
          {
            ++cnt.Failures;
            break;
          }
          ++cnt.Intersections;
          if (ctx.Touched)
          {
            ctx.Touched[cell] = 1;
          }
          const CellRecord& c = cells[cell];
          const uint64_t t0 = ctx.Dissect ? TETSPAN_TICKS() : 0;
          const int exitFace = FindExitFace(c, fin, pv, ray.FX, ray.FY, cnt.EdgeTests);
          if (exitFace < 0)
          {
            ++cnt.Failures;
            lastExit = z0;
            break;
          }
          const uint64_t t1 = ctx.Dissect ? TETSPAN_TICKS() : 0;
          double z1, s1;
          const StepEnd end =
            IntegrateCellStep(ctx, ray, c, cell, exitFace, z0, s0, z1, s1, acc, cnt);
          if (ctx.Dissect)
          {
            const uint64_t t2 = TETSPAN_TICKS();
            cnt.TicksIntersection += t1 - t0;
            cnt.TicksSampling += t2 - t1;
          }
          if (end != StepEnd::Continue)
          {
            rayDone = true;
            break;
          }
          const int32_t next = c.Next[exitFace];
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
