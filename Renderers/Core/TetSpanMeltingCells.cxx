// SPDX-License-Identifier: BSD-3-Clause
// Melting Cells (thesis 3.5, appendix 6.2): object-space visibility ordering built on the fly by a
// topological sort over in-degrees, on the Screen, fill rule and integrators of the ray casters,
// with the cycle handling the thesis lacked. See TetSpanMeltingCells.h for the outline.
//
// This file is the frame: the visibility preprocessing kept or rebuilt (its caches outlive the
// frame in the algorithm's instance), then the tiles melted in parallel, and the fallbacks where
// the frame's structures cannot hold it (to the ray lists for 3.6.2, to Koyamada's walk).
#include "TetSpanMeltingCells.h"
#include "TetSpanMeltingCellsTile.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

namespace tetspan
{
namespace mc
{

namespace
{
/// Melting Cells' frame: the visibility preprocessing (kept between frames in Cache while the
/// mesh, the view and the image stay), then the tiles melted in parallel.
class MeltingCellsAlgorithm final : public FrameAlgorithm
{
public:
  void RenderFrame(FrameContext& fc) override;

private:
  MeltingCellsCache Cache;
};
}

void MeltingCellsAlgorithm::RenderFrame(FrameContext& fc)
{
  const BandContext& ctx = fc.Band;
  const MeltingCellsOptions& settings = fc.Options.MeltingCells;
  const int numThreads = fc.Pool.GetNumberOfThreads();
  const int W = ctx.C.Width, H = ctx.C.Height;
  MeltingCellsCache* cache = &this->Cache;
  if (!settings.CachePreprocessing)
  {
    cache->View.Valid = false;
    cache->Image.Valid = false;
  }
  const MeshKey meshKey = MakeMeshKey(ctx.M);
  uint64_t prepTicks = 0;

  if (!(cache->Mesh.Valid && cache->Mesh.Mesh_ == meshKey))
  {
    const uint64_t t0 = TETSPAN_TICKS();
    BuildMesh(ctx.M, fc.Pool, cache->Mesh);
    prepTicks += TETSPAN_TICKS() - t0;
    cache->Mesh.Valid = true;
    cache->Mesh.Mesh_ = meshKey;
  }

  // Visibility preprocessing, step 1: face orientations (the internal dependencies). Independent
  // of the transfer function and of the image size.
  ViewCache& view = cache->View;
  const std::vector<double> viewKey = ViewKey(ctx.C);
  if (!(view.Valid && view.Mesh_ == meshKey && SameKey(view.Key, viewKey)))
  {
    const uint64_t t0 = TETSPAN_TICKS();
    BuildView(ctx.M, ctx.F, fc.Pool, view);
    prepTicks += TETSPAN_TICKS() - t0;
    view.Valid = true;
    view.Mesh_ = meshKey;
    view.Key = viewKey;
    view.Generation = cache->NextGeneration++;
    ++fc.Counters[0].ViewBuilds;
  }

  // Step 2: the Screen, the tiles and the external dependencies (3.6.2: the tiles and the
  // internal in-degrees only). Independent of the transfer function.
  ImageCache& img = cache->Image;
  const bool secWanted = settings.SortedExternalCells;
  const std::vector<double> imageKey =
    ImageKey(ctx.C, settings.TileRows, numThreads, fc.Bins.BandHeight(), secWanted);
  const bool imageCached = img.Valid && img.Mesh_ == meshKey &&
    img.ViewGeneration == view.Generation && SameKey(img.Key, imageKey);
  int tileRows = img.TileRows;
  if (imageCached)
  {
    fc.Bins.FrontFaces = img.FrontFaces;
    if (img.SceneGeneration != fc.SceneGeneration)
    {
      RefreshEntryScalars(fc, img); // new scalars, same geometry
    }
  }
  else
  {
    // Automatic tiles: the FIFO melts a tile in waves that sweep all of its pixels, so their
    // states should stay in a core's cache (about 2 MB of them; 900x900 in one tile: 1.2x
    // slower), and about four tiles per thread over the rows the mesh covers (the bands with
    // front boundary faces) balance the load: the LOX Post seen end-on covers 108 rows of 900.
    const FaceBins& bins = fc.Bins.Get();
    const int64_t stateRowBytes = int64_t(std::max(1, W)) * int64_t(sizeof(PixelState));
    const int cacheRows =
      static_cast<int>(std::max<int64_t>(8, (int64_t(2) << 20) / stateRowBytes));
    int firstBand = -1, lastBand = -1;
    for (int b = 0; b < bins.NumBands; ++b)
    {
      if (bins.BandStart[b + 1] > bins.BandStart[b])
      {
        firstBand = firstBand < 0 ? b : firstBand;
        lastBand = b;
      }
    }
    const int coveredRows = firstBand < 0
      ? H
      : std::min(H, (lastBand + 1) * bins.BandHeight) - firstBand * bins.BandHeight;
    const int balanceRows = numThreads <= 1
      ? H
      : std::max(8, (coveredRows + 4 * numThreads - 1) / (4 * numThreads));
    tileRows = settings.TileRows > 0 ? settings.TileRows : std::min(cacheRows, balanceRows);
    tileRows = std::min(std::max(1, tileRows), H);
  }
  const int numTiles = (H + tileRows - 1) / tileRows;
  auto buildImage = [&](bool sec) {
    img.Valid = false;
    img.Width = W;
    img.Height = H;
    img.TileRows = tileRows;
    img.NumTiles = numTiles;
    img.Sec = sec;
    img.SecFailed = secWanted && !sec;
    img.FrontFaces = fc.Bins.Get().FrontFaces;
    if (sec)
    {
      // No ray lists at all: neither the flattened Screen nor the band Screens it is built from.
      std::vector<int32_t>().swap(img.FragStart);
      std::vector<int32_t>().swap(img.RowBegin);
      std::vector<int32_t>().swap(img.RowEnd);
      std::vector<Frag>().swap(img.Frags);
      for (BandScreen& screen : fc.Screens)
      {
        screen = BandScreen();
      }
    }
    else if (!BuildScreen(fc, img))
    {
      return false;
    }
    const uint64_t t0 = TETSPAN_TICKS();
    BuildDependencies(fc, cache->Mesh.Degenerate, view, img);
    prepTicks += TETSPAN_TICKS() - t0;
    img.Valid = true;
    img.Mesh_ = meshKey;
    img.Key = imageKey;
    img.ViewGeneration = view.Generation;
    img.SceneGeneration = fc.SceneGeneration;
    ++fc.Counters[0].ImageBuilds;
    return true;
  };
  if (!imageCached && !buildImage(secWanted))
  {
    // More ray segments than 32-bit indices: render with Koyamada's walk (same image).
    RenderFrameKoyamada(fc);
    return;
  }

  // Rendering: each tile melts its cells with its own queue; the in-degrees are copied.
  cache->Threads.resize(numThreads);
  auto melt = [&]() {
    cache->Deg.resize(img.InitDeg.size()); // each tile copies its own entries' in-degrees
    cache->NodeOf.resize(img.InitDeg.size());
    for (ThreadScratch& ts : cache->Threads)
    {
      ts.CycleCells.clear();
    }
    std::atomic<int64_t> tilesDone(0);
    std::atomic<bool> gaveUp(false);
    fc.Pool.ParallelFor(numTiles, [&](int64_t item, int thread) {
      if (fc.Abort.load(std::memory_order_relaxed) || gaveUp.load(std::memory_order_relaxed))
      {
        return;
      }
      const int32_t tile = img.TileOrder[item];
      const auto a = Clock::now();
      TileMelter melter(ctx, view, img, *cache, cache->Threads[thread], fc.Counters[thread],
        tile, settings.Lifo, fc, thread, tilesDone.load(), img.Sec);
      if (!melter.Run())
      {
        gaveUp.store(true);
      }
      fc.WalkSeconds[thread] += Seconds(a, Clock::now());
      const int64_t done = tilesDone.fetch_add(1) + 1;
      if (thread == 0 && fc.Progress && fc.Progress(double(done) / numTiles))
      {
        fc.Abort.store(true);
      }
    });
    return !gaveUp.load();
  };
  const std::vector<WalkCounters> countersBefore = fc.Counters;
  if (!melt())
  {
    // The 3.6.2 variant cannot order this mesh's segments with one entry per pixel: the frame
    // (and, while the view and size stay, the next ones) use the ray lists. The counters of the
    // attempt are dropped; its time stays in the frame's.
    fc.Counters = countersBefore;
    if (!buildImage(false))
    {
      RenderFrameKoyamada(fc);
      return;
    }
    melt();
  }
  if (img.SecFailed)
  {
    ++fc.Counters[0].SecFallbacks;
  }
  // Wall-clock ticks; the renderer divides the sum over threads by the thread count.
  fc.Counters[0].TicksPreprocessing += prepTicks * static_cast<uint64_t>(numThreads);
  int64_t bytes = img.Bytes() +
    static_cast<int64_t>(cache->Deg.capacity() * sizeof(int32_t) +
      cache->NodeOf.capacity() * sizeof(int32_t) + view.Mask.capacity() +
      cache->Mesh.Degenerate.capacity() + view.FrontBoundary.capacity());
  for (const ThreadScratch& ts : cache->Threads)
  {
    bytes += ts.Bytes();
  }
  fc.Counters[0].MeltingCellsBytes = bytes;
  fc.Counters[0].MeltingCellsScreenBytes = img.ScreenBytes();

  // Distinct cells found in cycles (a cell can be in a cycle of several tiles).
  std::vector<int32_t> cycle;
  for (ThreadScratch& ts : cache->Threads)
  {
    cycle.insert(cycle.end(), ts.CycleCells.begin(), ts.CycleCells.end());
  }
  std::sort(cycle.begin(), cycle.end());
  fc.Counters[0].CellsInCycles +=
    static_cast<int64_t>(std::unique(cycle.begin(), cycle.end()) - cycle.begin());
  if (!settings.CachePreprocessing)
  {
    cache->View = ViewCache();
    cache->Image = ImageCache();
  }
}

} // namespace mc

bool MeltingCellsHasVectorSteps()
{
#if TETSPAN_AVX2
  return CpuHasAvx2();
#else
  return false;
#endif
}

bool MeltingCellsHasWideVectorSteps()
{
#if TETSPAN_AVX512
  return MeltingCellsHasVectorSteps() && CpuHasAvx512();
#else
  return false;
#endif
}

std::unique_ptr<FrameAlgorithm> CreateMeltingCellsAlgorithm()
{
  return std::unique_ptr<FrameAlgorithm>(new mc::MeltingCellsAlgorithm);
}

} // namespace tetspan
