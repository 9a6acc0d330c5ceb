// SPDX-License-Identifier: BSD-3-Clause
// The frame driver the algorithms share: bands in parallel, progress and abort, phase times; and
// the calibration of the time-stamp counter for the time dissection.
#include "TetSpanFrameAlgorithm.h"

namespace tetspan
{

double TicksPerSecond()
{
#if defined(__x86_64__) || defined(_M_X64)
  static const double rate = [] {
    const auto c0 = Clock::now();
    const uint64_t t0 = __rdtsc();
    while (Seconds(c0, Clock::now()) < 0.02)
    {
    }
    const uint64_t t1 = __rdtsc();
    return static_cast<double>(t1 - t0) / Seconds(c0, Clock::now());
  }();
  return rate;
#else
  return 1.0;
#endif
}

double TickPairOverhead()
{
  static const double overhead = [] {
    uint64_t best = ~0ull;
    for (int i = 0; i < 2000; ++i)
    {
      const uint64_t a = TETSPAN_TICKS();
      const uint64_t b = TETSPAN_TICKS();
      best = std::min<uint64_t>(best, b - a);
    }
    return static_cast<double>(best);
  }();
  return overhead;
}

void ForEachBand(
  FrameContext& fc, const std::function<void(BandRays&, WalkCounters&, int)>& walk)
{
  const BandContext& ctx = fc.Band;
  std::atomic<int64_t> bandsDone(0);
  const FaceBins& bins = fc.Bins.Get();
  const int numBands = bins.NumBands;
  // Progress (and with it the abort check) runs on the calling thread only, after its bands; on a
  // short frame the other threads may take every band, so check once before the first as well.
  if (fc.Progress && fc.Progress(0.0))
  {
    fc.Abort.store(true);
    return;
  }
  fc.Pool.ParallelFor(numBands, [&](int64_t band, int thread) {
    if (fc.Abort.load(std::memory_order_relaxed))
    {
      return;
    }
    BandRays& rays = fc.Rays[thread];
    const auto a = Clock::now();
    rays.Begin(ctx.M, ctx.F, ctx.C, bins, static_cast<int>(band), fc.Options.ScanlineScreen);
    const auto b = Clock::now();
    walk(rays, fc.Counters[thread], thread);
    const auto c = Clock::now();
    fc.RayGenSeconds[thread] += Seconds(a, b) + rays.RowBuildSeconds;
    fc.WalkSeconds[thread] += Seconds(b, c) - rays.RowBuildSeconds;
    const int64_t done = bandsDone.fetch_add(1, std::memory_order_relaxed) + 1;
    if (thread == 0 && fc.Progress && fc.Progress(double(done) / numBands))
    {
      fc.Abort.store(true);
    }
  });
}

} // namespace tetspan
