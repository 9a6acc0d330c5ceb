// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanAlgorithms.h
 * @brief What the algorithms share inside the core: the band context and the counters. Each
 * algorithm's file holds only what makes it different (here: how a ray finds its exit face).
 */
#ifndef TetSpanAlgorithms_h
#define TetSpanAlgorithms_h

#include "TetSpanIntegrator.h"
#include "TetSpanRenderer.h"
#include "TetSpanScene.h"
#include "TetSpanScreen.h"
#include "TetSpanThreadPool.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#if defined(__x86_64__) || defined(_M_X64)
#include <x86intrin.h>
/// Time-stamp counter for the optional time dissection (T_I, T_S, ...).
#define TETSPAN_TICKS() __rdtsc()
#else
#define TETSPAN_TICKS() 0ull
#endif

namespace tetspan
{

/// Per-thread counters; summed into RenderStatistics after the frame.
struct WalkCounters
{
  int64_t Pixels = 0, RaySegments = 0, Intersections = 0, EdgeTests = 0, Samples = 0;
  int64_t Terminated = 0, DepthClipped = 0, Overlaps = 0, Failures = 0;
  uint64_t TicksIntersection = 0, TicksSampling = 0;
  // SBRC / H-SBRC (thesis 3.3-3.4).
  int64_t CellsActivated = 0, SpansCreated = 0, SpanLookups = 0, EdgesInserted = 0,
          EdgeLookups = 0, KoyamadaCells = 0, SpanCells = 0;
  int64_t PeakHashEntries = 0, PeakMainBuffer = 0, PeakActiveCells = 0; // maxima, not sums
  uint64_t TicksActivation = 0, TicksSpanCreation = 0, TicksSpanLookup = 0;
  // Melting Cells (thesis 3.5).
  int64_t CellsInCycles = 0, SkippedOpaqueSamples = 0, SkippedOpaqueCells = 0, PeakQueue = 0;
  int64_t SecPasses = 0, SecRecomputes = 0, SecFallbacks = 0;
  int64_t MeltingScreenBytes = 0, MeltingBytes = 0; // maxima, not sums
  uint64_t TicksPreprocessing = 0;

  void Add(const WalkCounters& o)
  {
    CellsActivated += o.CellsActivated;
    SpansCreated += o.SpansCreated;
    SpanLookups += o.SpanLookups;
    EdgesInserted += o.EdgesInserted;
    EdgeLookups += o.EdgeLookups;
    KoyamadaCells += o.KoyamadaCells;
    SpanCells += o.SpanCells;
    PeakHashEntries = std::max(PeakHashEntries, o.PeakHashEntries);
    PeakMainBuffer = std::max(PeakMainBuffer, o.PeakMainBuffer);
    PeakActiveCells = std::max(PeakActiveCells, o.PeakActiveCells);
    TicksActivation += o.TicksActivation;
    TicksSpanCreation += o.TicksSpanCreation;
    TicksSpanLookup += o.TicksSpanLookup;
    CellsInCycles += o.CellsInCycles;
    SkippedOpaqueSamples += o.SkippedOpaqueSamples;
    SkippedOpaqueCells += o.SkippedOpaqueCells;
    PeakQueue = std::max(PeakQueue, o.PeakQueue);
    SecPasses += o.SecPasses;
    SecRecomputes += o.SecRecomputes;
    SecFallbacks += o.SecFallbacks;
    MeltingScreenBytes = std::max(MeltingScreenBytes, o.MeltingScreenBytes);
    MeltingBytes = std::max(MeltingBytes, o.MeltingBytes);
    TicksPreprocessing += o.TicksPreprocessing;
    Pixels += o.Pixels;
    RaySegments += o.RaySegments;
    Intersections += o.Intersections;
    EdgeTests += o.EdgeTests;
    Samples += o.Samples;
    Terminated += o.Terminated;
    DepthClipped += o.DepthClipped;
    Overlaps += o.Overlaps;
    Failures += o.Failures;
    TicksIntersection += o.TicksIntersection;
    TicksSampling += o.TicksSampling;
  }
};

struct BandContext
{
  const Mesh& M;
  const Frame& F;
  const Camera& C;
  const double* CellScalars; ///< null when scalars are per point (then in the frame's vertices)
  const SegmentIntegrator& Integrator;
  double TerminationAlpha; ///< > 1 when early ray termination is off
  const float* MaxDepth;   ///< per image pixel, or null
  uint8_t* Touched;        ///< per cell, or null
  bool Dissect;
  Image& Out;
  double OverlapTolerance; ///< depth rounding allowed between an exit and the next entry
};

/// What a frame's algorithm gets from Renderer::Render: the per-pixel context, the threads, the
/// front boundary faces binned by band (on request), and per-thread scratch and counters.
struct FrameContext
{
  const BandContext& Band;
  ThreadPool& Pool;
  LazyFaceBins& Bins;
  std::vector<BandScreen>& Screens;   ///< one per thread (Melting Cells)
  std::vector<BandRays>& Rays;        ///< one per thread (the ray casters)
  bool ScanlineScreen;                ///< BandRays per scanline (thesis 3.6.1)
  std::vector<WalkCounters>& Counters; ///< one per thread
  std::vector<double>& RayGenSeconds; ///< per thread: building Screens (T_R)
  std::vector<double>& WalkSeconds;   ///< per thread: everything else
  const std::function<bool(double)>& Progress;
  std::atomic<bool>& Abort;
  /// Per-algorithm caches that live as long as the renderer (Renderer::Scratch), or null.
  std::shared_ptr<void>* Cache = nullptr;
  /// Melting Cells: RenderOptions::MeltingCellsSortedExternalCells.
  bool MeltingCellsSortedExternalCells = false;
  /// The renderer's count of mesh and scalar changes (caches of interpolated scalars check it).
  uint64_t SceneGeneration = 0;
};

/// Prepares each band's ray segments and calls walk(rays, counters, thread) on them, bands in
/// parallel, with progress reported on the calling thread and abort honoured between bands.
void ForEachBand(
  FrameContext& frame, const std::function<void(BandRays&, WalkCounters&, int)>& walk);

/// Koyamada's ray caster over one band, rows top-down.
void RenderBandKoyamada(const BandContext& ctx, BandRays& rays, WalkCounters& counters);

class CrossingCache;
/// Records every ray's crossings of the frame into the cache (TetSpanCrossingCache.h) with
/// Koyamada's walk; the image is not written. Returns false when aborted.
bool RecordFrameKoyamada(FrameContext& frame, CrossingCache& cache);

/// The algorithms' frame entry points.
void RenderFrameKoyamada(FrameContext& frame);
void RenderFrameMeltingCells(FrameContext& frame);

/// Writes the accumulated ray into the output image.
inline void StorePixel(Image& out, int i, int j, const RayAccumulator& acc)
{
  float* p = &out.RGBA[4 * (static_cast<size_t>(j) * out.Width + i)];
  p[0] = static_cast<float>(acc.R);
  p[1] = static_cast<float>(acc.G);
  p[2] = static_cast<float>(acc.B);
  p[3] = static_cast<float>(acc.Alpha());
}

} // namespace tetspan

#endif
