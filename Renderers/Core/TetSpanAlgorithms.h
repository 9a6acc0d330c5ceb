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

#include <cstdint>

namespace tetspan
{

struct WalkCounters
{
  int64_t Pixels = 0, RaySegments = 0, Intersections = 0, EdgeTests = 0, Samples = 0;
  int64_t Terminated = 0, DepthClipped = 0, Overlaps = 0, Failures = 0;
  uint64_t TicksIntersection = 0, TicksSampling = 0;

  void Add(const WalkCounters& o)
  {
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
};

/// Koyamada's ray caster over one band of the Screen.
void RenderBandKoyamada(const BandContext& ctx, const BandScreen& screen, WalkCounters& counters);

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
