// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanRenderBackends.h
 * @brief tetspan-render's back ends: the TetSpan core (with --calibrate, --interleave,
 * --dissect and --tf-edits) and VTK's unstructured-grid volume mappers offscreen, timed the
 * same way, with the resident memory sampled around the timed renders.
 */
#ifndef TetSpanRenderBackends_h
#define TetSpanRenderBackends_h

#include "TetSpanScene.h"
#include "TetSpanTransferFunction.h"
#include "TetSpanTypes.h"

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace tetspan
{
namespace tools
{
struct RenderScene;
struct RenderToolOptions;
struct RenderTransferFunctions;

using Clock = std::chrono::steady_clock;

inline double Seconds(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double>(b - a).count();
}

/// Resident set size and its high-water mark in bytes (Linux /proc/self/status), -1 if unknown.
struct MemorySample
{
  int64_t Rss = -1;
  int64_t Peak = -1;
};
MemorySample ReadMemory();

struct RunResult
{
  std::vector<double> Times;
  std::vector<float> RGBA; ///< bottom row first, premultiplied
  tetspan::RenderStatistics Stats;
  bool HaveStats = false;
  tetspan::RenderStatistics DissectStats; ///< --dissect: one more frame with Dissect on
  bool HaveDissect = false;
  int64_t CoveredPixels = 0;
  std::string AlgorithmUsed;
  MemorySample BeforeRender; ///< just before the first timed render, peak reset
  MemorySample AfterRender;  ///< after the timed renders (Peak: their high-water mark)
  bool PeakReset = false;
  std::vector<double> TfEditTimes;     ///< --tf-edits
  std::vector<double> InterleaveTimes; ///< --interleave: the second algorithm's, per repeat
  std::string InterleaveUsed;
  std::vector<std::string> TfEditModes; ///< full, recorded, replayed
  int64_t CrossingCacheBytes = 0;
};

/// Starts the render-phase memory measurement: the peak so far is the loading peak.
void StartMemory(RunResult& r);

/// Renders with the TetSpan core: the timed repeats, then the --dissect and --tf-edits frames.
bool RenderWithCore(const RenderToolOptions& o, const RenderScene& scene,
  const tetspan::TransferFunction& tf, const tetspan::Camera& camera, RunResult& result,
  std::string* error);

/// Renders with the vtk-* mapper of --algorithm in an offscreen window (needs DISPLAY).
bool RenderWithVTK(const RenderToolOptions& o, const RenderScene& scene,
  const RenderTransferFunctions& tf, const tetspan::Camera& camera, RunResult& result,
  std::string* error);

} // namespace tools
} // namespace tetspan

#endif
