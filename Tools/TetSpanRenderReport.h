// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanRenderReport.h
 * @brief tetspan-render's report: the summary lines on stdout and the --stats JSON (options,
 * input, mesh, times, the core's statistics in the schema of TetSpanTypes.h, memory). The
 * benchmark scripts (Testing/Benchmarks) read the JSON's keys.
 */
#ifndef TetSpanRenderReport_h
#define TetSpanRenderReport_h

#include <string>

namespace tetspan
{
namespace tools
{
struct MemorySample;
struct RenderScene;
struct RenderToolOptions;
struct RenderTransferFunctions;
struct RunResult;

/// The median, min and max of the times, and the --interleave, --tf-edits and Melting Cells
/// lines where they apply.
void PrintSummary(const RenderToolOptions& o, const RenderScene& scene, const RunResult& r);

bool WriteStats(const std::string& path, const RenderToolOptions& o, const RenderScene& scene,
  const RenderTransferFunctions& tf, const MemorySample& loaded, const RunResult& r,
  std::string* error);

} // namespace tools
} // namespace tetspan

#endif
