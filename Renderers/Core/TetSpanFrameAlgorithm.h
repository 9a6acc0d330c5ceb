// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanFrameAlgorithm.h
 * @brief The seam between the renderer and its algorithms (private to the core): what a frame's
 * algorithm gets (the band and frame contexts, per-thread counters), the interface it
 * implements, and the registry that makes one.
 *
 * Adding an algorithm: one line in TETSPAN_FRAME_ALGORITHMS (TetSpanTypes.h) and one file that
 * defines Create<Identifier>Algorithm(), returning a FrameAlgorithm. The renderer owns one
 * instance per algorithm for its lifetime, so whatever the algorithm keeps between frames (its
 * caches, its per-thread scratch) is a typed member of that instance. Each algorithm's file holds
 * only what makes it different; the Screen, the fill rule, the walk and the integrators are shared.
 */
#ifndef TetSpanFrameAlgorithm_h
#define TetSpanFrameAlgorithm_h

#include "TetSpanFrame.h"
#include "TetSpanIntegrator.h"
#include "TetSpanScreen.h"
#include "TetSpanThreadPool.h"
#include "TetSpanTiming.h"
#include "TetSpanTypes.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace tetspan
{

/// Per-thread counters: the schema's (TETSPAN_FRAME_COUNTERS) and the dissection's ticks.
struct WalkCounters : FrameCounters
{
  uint64_t TicksIntersection = 0, TicksSampling = 0;
  uint64_t TicksActivation = 0, TicksSpanCreation = 0, TicksSpanLookup = 0; // SBRC
  uint64_t TicksPreprocessing = 0;                                          // Melting Cells

  void Add(const WalkCounters& o)
  {
    this->FrameCounters::Add(o);
    this->TicksIntersection += o.TicksIntersection;
    this->TicksSampling += o.TicksSampling;
    this->TicksActivation += o.TicksActivation;
    this->TicksSpanCreation += o.TicksSpanCreation;
    this->TicksSpanLookup += o.TicksSpanLookup;
    this->TicksPreprocessing += o.TicksPreprocessing;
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
  const float* MinDepth;   ///< per image pixel (integration starts there), or null
  uint8_t* Touched;        ///< per cell, or null
  bool Dissect;
  Image& Out;
  double OverlapTolerance; ///< depth rounding allowed between an exit and the next entry
};

/// What a frame's algorithm gets from Renderer::Render: the per-pixel context, the threads, the
/// front boundary faces binned by band (on request), per-thread scratch and counters, and the
/// options.
struct FrameContext
{
  const BandContext& Band;
  ThreadPool& Pool;
  LazyFaceBins& Bins;
  std::vector<BandScreen>& Screens;   ///< one per thread (Melting Cells)
  std::vector<BandRays>& Rays;        ///< one per thread (the ray casters)
  std::vector<WalkCounters>& Counters; ///< one per thread
  std::vector<double>& RayGenSeconds; ///< per thread: building Screens (T_R)
  std::vector<double>& WalkSeconds;   ///< per thread: everything else
  const std::function<bool(double)>& Progress;
  std::atomic<bool>& Abort;
  const RenderOptions& Options;
  /// The renderer's count of mesh and scalar changes (caches of interpolated scalars check it).
  uint64_t SceneGeneration = 0;
};

/**
 * One algorithm of the renderer. RenderFrame writes the covered pixels of Band.Out (cleared by
 * the renderer), sums its counters into Counters and its phase times into RayGenSeconds and
 * WalkSeconds, and honours Abort (set it when Progress asks to stop).
 */
class FrameAlgorithm
{
public:
  virtual ~FrameAlgorithm() = default;
  /// Rows per band (work item) of the Screen for this frame.
  virtual int BandHeight(const RenderOptions& options, int imageHeight, int threads) const
  {
    (void)imageHeight;
    (void)threads;
    return options.BandHeight;
  }
  virtual void RenderFrame(FrameContext& frame) = 0;
};

/// The registry: a new instance of a frame algorithm; null for Algorithm::Auto.
std::unique_ptr<FrameAlgorithm> CreateFrameAlgorithm(Algorithm a);

/// The frame driver (TetSpanFrameDriver.cxx): prepares each band's ray segments and calls
/// walk(rays, counters, thread) on them, bands in parallel, with progress reported on the calling
/// thread and abort honoured between bands.
void ForEachBand(
  FrameContext& frame, const std::function<void(BandRays&, WalkCounters&, int)>& walk);

/// Koyamada's ray caster over one band, rows top-down.
void RenderBandKoyamada(const BandContext& ctx, BandRays& rays, WalkCounters& counters);

class CrossingCache;
/// Records every ray's crossings of the frame into the cache (TetSpanCrossingCache.h) with
/// Koyamada's walk; the image is not written. Returns false when aborted.
bool RecordFrameKoyamada(FrameContext& frame, CrossingCache& cache);

/// Koyamada's frame: every band walked with RenderBandKoyamada (also the other algorithms'
/// fallback where their own structures cannot hold a frame).
void RenderFrameKoyamada(FrameContext& frame);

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
