// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanRenderBackends.h"

#include "TetSpanRenderOptions.h"
#include "TetSpanRenderScene.h"
#include "TetSpanRenderer.h"
#include "TetSpanTransferFunction.h"

#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <cstdio>
#include <fstream>

namespace tetspan
{
namespace tools
{
namespace
{

/// Resets the high-water mark to the current resident set size (Linux >= 4.0).
bool ResetPeakMemory()
{
  std::ofstream f("/proc/self/clear_refs");
  f << "5";
  f.close();
  return static_cast<bool>(f);
}

tetspan::RenderOptions CoreOptions(const RenderToolOptions& o)
{
  tetspan::RenderOptions options;
  options.Method = o.Method;
  options.Sampling = o.Sampling;
  options.SampleDistance = o.SampleDistance;
  options.EarlyRayTermination = o.Ert;
  options.NumberOfThreads = o.Threads;
  options.ScanlineScreen = o.ScanlineScreen;
  options.ClipBounds = o.Crop ? o.CropBounds : nullptr;
  options.CrossingCacheBytes = static_cast<int64_t>(o.CrossingCacheMB * 1048576.0);
  options.MeltingCells.SortedExternalCells = o.MeltingCellsSec;
  options.MeltingCells.CachePreprocessing = !o.MeltingCellsNoCache;
  options.MeltingCells.Lifo = o.MeltingCellsLifo;
  options.MeltingCells.Vectorized = !o.MeltingCellsScalar;
  options.MeltingCells.Avx512 = !o.MeltingCellsAvx2;
  options.MeltingCells.TileRows = o.MeltingCellsTileRows;
  return options;
}

/// --cost and --calibrate: the H-SBRC cost model read, or fitted here and written.
bool SetCostModel(const RenderToolOptions& o, tetspan::Renderer& renderer,
  const tetspan::Camera& camera, const tetspan::TransferFunction& tf,
  tetspan::RenderOptions& options, std::string* error)
{
  if (!o.CostFile.empty() && !options.Cost.Load(o.CostFile))
  {
    *error = "cannot read the H-SBRC cost model " + o.CostFile;
    return false;
  }
  if (o.CalibrateFile.empty())
  {
    return true;
  }
  std::string report;
  const tetspan::HybridCost cost =
    tetspan::CalibrateHybridCost(renderer, camera, tf, options, &report);
  std::printf("%s", report.c_str());
  if (!cost.Save(o.CalibrateFile))
  {
    *error = "cannot write " + o.CalibrateFile;
    return false;
  }
  std::printf("tetspan-render: H-SBRC cost model written to %s\n", o.CalibrateFile.c_str());
  options.Cost = cost;
  return true;
}

/// The timed repeats; with --interleave each is paired with a frame of the other algorithm,
/// alternately before and after it, so that both see the same machine load (and the same
/// camera, turned by --orbit before each pair).
bool RenderTimed(const RenderToolOptions& o, tetspan::Renderer& renderer,
  const tetspan::Camera& base, const double center[3], const tetspan::TransferFunction& tf,
  const tetspan::RenderOptions& options, tetspan::Image& image, RunResult& result,
  std::string* error)
{
  tetspan::Camera camera = base;
  tetspan::RenderOptions other = options;
  other.Method = o.InterleaveMethod;
  tetspan::Image otherImage;
  tetspan::RenderStatistics otherStats;
  auto renderOther = [&]() {
    const auto t0 = Clock::now();
    if (!renderer.Render(camera, tf, other, otherImage, otherStats, error))
    {
      return false;
    }
    result.InterleaveTimes.push_back(Seconds(t0, Clock::now()));
    result.InterleaveUsed = otherStats.AlgorithmUsed;
    return true;
  };
  for (int r = 0; r < o.Repeat; ++r)
  {
    if (o.Orbit != 0.0)
    {
      camera = base.TurnedAboutViewUp(center, (r + 1) * o.Orbit);
    }
    const bool otherFirst = !o.Interleave.empty() && r % 2 == 1;
    if (otherFirst && !renderOther())
    {
      return false;
    }
    const auto t0 = Clock::now();
    if (!renderer.Render(camera, tf, options, image, result.Stats, error))
    {
      return false;
    }
    result.Times.push_back(Seconds(t0, Clock::now()));
    if (!o.Interleave.empty() && !otherFirst && !renderOther())
    {
      return false;
    }
  }
  return true;
}

/// --tf-edits: frames of the same view after transfer-function edits (the crossing cache's case).
bool RenderTfEdits(const RenderToolOptions& o, tetspan::Renderer& renderer,
  const tetspan::Camera& camera, const tetspan::TransferFunction& tf,
  const tetspan::RenderOptions& options, RunResult& result, std::string* error)
{
  for (int k = 1; k <= o.TfEdits; ++k)
  {
    // The same nodes with the opacity scaled, alternately up and down (rays end earlier or
    // later than in the timed frames) and never twice the same.
    const double factor = (k % 2 ? 1.25 : 0.8) * (1.0 + 0.01 * k);
    tetspan::TransferFunction edited;
    for (const auto& n : tf.GetNodes())
    {
      edited.AddNode(n.S, n.R, n.G, n.B, n.Tau * factor);
    }
    edited.SetBelowRange(tf.GetBelowRange());
    edited.SetAboveRange(tf.GetAboveRange());
    edited.Finalize();
    tetspan::Image scratch;
    tetspan::RenderStatistics st;
    const auto t0 = Clock::now();
    if (!renderer.Render(camera, edited, options, scratch, st, error))
    {
      return false;
    }
    result.TfEditTimes.push_back(Seconds(t0, Clock::now()));
    result.TfEditModes.push_back(st.CrossingCache.empty() ? "full" : st.CrossingCache);
    result.CrossingCacheBytes = st.CrossingCacheBytes;
  }
  return true;
}
} // namespace

MemorySample ReadMemory()
{
  MemorySample m;
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
  {
    long long kb = 0;
    if (std::sscanf(line.c_str(), "VmRSS: %lld kB", &kb) == 1)
    {
      m.Rss = 1024LL * kb;
    }
    else if (std::sscanf(line.c_str(), "VmHWM: %lld kB", &kb) == 1)
    {
      m.Peak = 1024LL * kb;
    }
  }
  return m;
}

void StartMemory(RunResult& r)
{
  // The heap pages that loading freed go back to the system first, or the renders would reuse
  // them without growing the resident set.
#ifdef __GLIBC__
  malloc_trim(0);
#endif
  r.PeakReset = ResetPeakMemory();
  r.BeforeRender = ReadMemory();
}

bool RenderWithCore(const RenderToolOptions& o, const RenderScene& scene,
  const tetspan::TransferFunction& tf, const tetspan::Camera& orbit, RunResult& result,
  std::string* error)
{
  tetspan::Camera camera = orbit;
  if (o.VTKPixelConvention)
  {
    // Ray i through x = i, where VTK's ray caster and ZSweep put it.
    camera.Cx += 0.5;
    camera.Cy += 0.5;
  }
  tetspan::Renderer renderer;
  renderer.SetMesh(scene.Mesh);
  const ScalarField& scalars = scene.Scalars;
  if (!renderer.SetScalars(scalars.Values.data(), static_cast<int64_t>(scalars.Values.size()),
        scalars.CellData, error))
  {
    return false;
  }
  tetspan::RenderOptions options = CoreOptions(o);
  if (!SetCostModel(o, renderer, camera, tf, options, error))
  {
    return false;
  }
  tetspan::Image image;
  StartMemory(result);
  if (!RenderTimed(o, renderer, camera, scene.Center, tf, options, image, result, error))
  {
    return false;
  }
  result.AfterRender = ReadMemory();
  if (o.Dissect)
  {
    tetspan::RenderOptions dissect = options;
    dissect.Dissect = true;
    tetspan::Image scratch;
    if (!renderer.Render(camera, tf, dissect, scratch, result.DissectStats, error))
    {
      return false;
    }
    result.HaveDissect = true;
  }
  if (!RenderTfEdits(o, renderer, camera, tf, options, result, error))
  {
    return false;
  }
  result.HaveStats = true;
  result.AlgorithmUsed = result.Stats.AlgorithmUsed;
  result.RGBA = std::move(image.RGBA);
  for (size_t p = 3; p < result.RGBA.size(); p += 4)
  {
    result.CoveredPixels += result.RGBA[p] > 0.0f ? 1 : 0;
  }
  return true;
}

} // namespace tools
} // namespace tetspan
