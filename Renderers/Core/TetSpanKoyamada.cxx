// SPDX-License-Identifier: BSD-3-Clause
// Koyamada's ray caster (thesis 3.2, appendix 6.1): every ray starts at a front boundary face from
// the Screen and walks cell to cell through face neighbours. The exit face is found by a 2D test
// of the pixel centre against the projected faces; here the test is done on the three edges that
// join the entry face to the opposite vertex, with the exact edge signs of TetSpanRaster.h, so
// that on average 2.67 edge signs (rather than two 2x2 solves) decide the exit, and a ray through
// a shared edge or vertex can neither leak nor count a cell twice; in int64 arithmetic whenever the
// frame is narrow.
#include "TetSpanCrossingCache.h"
#include "TetSpanWalk.h"

#include <type_traits>

namespace tetspan
{

namespace
{
template <typename Int, bool Dissect, typename Frames, typename Deferred>
void RenderBand(const BandContext& ctx, BandRays& rays, WalkCounters& counters)
{
  const CellRecord* cells = ctx.M.Cells.data();
  WalkCounters cnt;
  Deferred deferred;
  auto step = [&](const PixelRay& ray, int32_t cell, int fin, double z0, double s0,
                int& exitFace, double& z1, double& s1, RayAccumulator& acc) {
    const uint64_t t0 = Dissect ? TETSPAN_TICKS() : 0;
    double zExit, sExit;
    exitFace = KoyamadaExit<Int, Frames>(
      ctx, ray, cells[cell], fin, z0, s0, zExit, sExit, cnt.EdgeTests);
    if (exitFace < 0)
    {
      return StepEnd::Continue;
    }
    const uint64_t t1 = Dissect ? TETSPAN_TICKS() : 0;
    StepEnd end;
    if constexpr (Deferred::Enabled)
    {
      end = DeferToExit<Frames>(ctx, ray, cell, z0, s0, zExit, sExit, z1, s1, acc, cnt, deferred);
    }
    else
    {
      end = IntegrateToExit<Frames>(ctx, ray, cell, z0, s0, zExit, sExit, z1, s1, acc, cnt);
    }
    if constexpr (Dissect)
    {
      const uint64_t t2 = TETSPAN_TICKS();
      cnt.TicksIntersection += t1 - t0;
      cnt.TicksSampling += t2 - t1;
    }
    return end;
  };
  ForEachBandPixel(rays, [&](const BandScreen& screen, int i, int j) {
    WalkPixel<Frames>(ctx, screen, i, j, nullptr, cnt, step, NoSegmentHook(), &deferred);
  });
  counters.Add(cnt);
}

/// RenderBand<Int, false, Frames, ...> with its integration deferred where that fits ctx: always
/// in the usual Exact frame, never in the usual MidPoint frame (its step's integration is one
/// predictable evaluation, which the batches slowed), as DeferredSegments::Fits says in others.
template <typename Int, typename Frames>
void RenderBandDeferring(const BandContext& ctx, BandRays& rays, WalkCounters& counters)
{
  if constexpr (std::is_same<Frames, UsualFrame<SamplingMode::Exact>>::value)
  {
    RenderBand<Int, false, Frames, DeferredSegments>(ctx, rays, counters);
  }
  else if constexpr (std::is_same<Frames, UsualFrame<SamplingMode::MidPoint>>::value)
  {
    RenderBand<Int, false, Frames, NoDeferral>(ctx, rays, counters);
  }
  else if (DeferredSegments::Fits(ctx))
  {
    RenderBand<Int, false, Frames, DeferredSegments>(ctx, rays, counters);
  }
  else
  {
    RenderBand<Int, false, Frames, NoDeferral>(ctx, rays, counters);
  }
}

/// Koyamada's walk without integration and without early termination, recording each pixel's
/// crossings into the cache's rows (the arguments IntegrateToExit would integrate).
template <typename Int>
void RecordBand(
  const BandContext& ctx, BandRays& rays, CrossingCache& cache, WalkCounters& counters)
{
  const CellRecord* cells = ctx.M.Cells.data();
  WalkCounters cnt;
  CrossingRow* row = nullptr;
  auto step = [&](const PixelRay& ray, int32_t cell, int fin, double z0, double s0,
                int& exitFace, double& z1, double& s1, RayAccumulator&) {
    double zExit, sExit;
    exitFace = KoyamadaExit<Int>(ctx, ray, cells[cell], fin, z0, s0, zExit, sExit, cnt.EdgeTests);
    if (exitFace < 0)
    {
      return StepEnd::Continue;
    }
    const bool clipped = ClampExit(ray, z0, s0, zExit, sExit, z1, s1);
    row->Step(z1 * ray.LengthPerDepth, ctx.CellScalars ? ctx.CellScalars[cell] : s1);
    return clipped ? StepEnd::Clipped : StepEnd::Continue;
  };
  auto onSegment = [&](const PixelRay& ray, double z0, double s0) {
    row->BeginSegment(z0 * ray.LengthPerDepth, s0);
  };
  size_t previous = 0; // crossings of the row above: neighbouring rows are alike
  for (int j = rays.Y1 - 1; j >= rays.Y0; --j)
  {
    row = cache.RowToRecord(j);
    if (!row)
    {
      break; // over the memory limit: the recording is dropped
    }
    row->Crossings.reserve(previous + previous / 8 + 16);
    const BandScreen& screen = rays.Row(j);
    for (int i = 0; i < rays.Width; ++i)
    {
      row->BeginPixel(i);
      WalkPixel(ctx, screen, i, j, nullptr, cnt, step, onSegment);
    }
    row->EndRow(rays.Width);
    previous = row->Crossings.size();
    cache.FinishRow(j);
  }
  counters.Add(cnt);
}
}

bool RecordFrameKoyamada(FrameContext& fc, CrossingCache& cache)
{
  ForEachBand(fc, [&](BandRays& rays, WalkCounters& counters, int) {
    if (fc.Band.F.Narrow)
    {
      RecordBand<int64_t>(fc.Band, rays, cache, counters);
    }
    else
    {
      RecordBand<WideInt>(fc.Band, rays, cache, counters);
    }
  });
  return !fc.Abort.load();
}

void RenderBandKoyamada(const BandContext& ctx, BandRays& rays, WalkCounters& counters)
{
  // The dissection timers are compiled out of the usual frame (three tests a step), and so are
  // the frame's other per-step tests where it is the usual one (UsualFrame).
  if (!ctx.F.Narrow)
  {
    ctx.Dissect ? RenderBand<WideInt, true, AnyFrame, NoDeferral>(ctx, rays, counters)
                : RenderBandDeferring<WideInt, AnyFrame>(ctx, rays, counters);
  }
  else if (ctx.Dissect)
  {
    RenderBand<int64_t, true, AnyFrame, NoDeferral>(ctx, rays, counters);
  }
  else
  {
    ForFrames(ctx, [&](auto frames) {
      RenderBandDeferring<int64_t, decltype(frames)>(ctx, rays, counters);
    });
  }
}

void RenderFrameKoyamada(FrameContext& fc)
{
  ForEachBand(fc, [&](BandRays& rays, WalkCounters& counters, int) {
    RenderBandKoyamada(fc.Band, rays, counters);
  });
}

namespace
{
class KoyamadaAlgorithm final : public FrameAlgorithm
{
public:
  void RenderFrame(FrameContext& fc) override { RenderFrameKoyamada(fc); }
};
}

std::unique_ptr<FrameAlgorithm> CreateKoyamadaAlgorithm()
{
  return std::unique_ptr<FrameAlgorithm>(new KoyamadaAlgorithm);
}

} // namespace tetspan
