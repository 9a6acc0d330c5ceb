// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanCrossingCache.h"

#include "TetSpanFrameAlgorithm.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace tetspan
{

namespace
{
/// Crossings a replay integrates together (SegmentIntegrator::IntegrateSegments' batches).
constexpr uint32_t ReplayBatch = 16;
}

bool CrossingCache::Key::operator==(const Key& o) const
{
  return this->MeshPtr == o.MeshPtr && this->SceneGeneration == o.SceneGeneration &&
    SameCamera(this->View, o.View) && this->MaxDepth.size() == o.MaxDepth.size() &&
    (this->MaxDepth.empty() ||
      std::memcmp(this->MaxDepth.data(), o.MaxDepth.data(), this->MaxDepth.size() * sizeof(float)) ==
        0);
}

void CrossingRow::Clear()
{
  // Release, not just empty: a dropped recording must give its memory back.
  std::vector<Crossing>().swap(this->Crossings);
  std::vector<uint32_t>().swap(this->SegmentSteps);
  std::vector<uint32_t>().swap(this->PixelCrossing);
  std::vector<uint32_t>().swap(this->PixelSegment);
}

int64_t CrossingRow::Bytes() const
{
  return static_cast<int64_t>(this->Crossings.capacity() * sizeof(Crossing) +
    (this->SegmentSteps.capacity() + this->PixelCrossing.capacity() +
      this->PixelSegment.capacity()) *
      sizeof(uint32_t));
}

void CrossingCache::Clear()
{
  std::vector<CrossingRow>().swap(this->Rows);
  this->ViewKey = Key();
  this->RecordedBytes = 0;
  this->Ready = false;
}

void CrossingCache::BeginRecording(const Key& key, int64_t byteLimit)
{
  this->Clear();
  this->ViewKey = key;
  this->Limit = byteLimit;
  this->OverLimit = false;
  this->Rows.resize(key.View.Height);
}

CrossingRow* CrossingCache::RowToRecord(int j)
{
  if (this->OverLimit.load(std::memory_order_relaxed))
  {
    return nullptr;
  }
  CrossingRow& row = this->Rows[j];
  row.Crossings.clear();
  row.SegmentSteps.clear();
  row.PixelCrossing.assign(this->ViewKey.View.Width + 1, 0);
  row.PixelSegment.assign(this->ViewKey.View.Width + 1, 0);
  return &row;
}

void CrossingCache::FinishRow(int j)
{
  CrossingRow& row = this->Rows[j];
  // 2^32 crossings per row is far beyond any limit, but the offsets are 32-bit.
  const bool tooMany = row.Crossings.size() >= (uint64_t(1) << 32);
  const int64_t total = this->RecordedBytes.fetch_add(row.Bytes()) + row.Bytes();
  if (total > this->Limit || tooMany)
  {
    this->OverLimit.store(true);
  }
}

bool CrossingCache::EndRecording(bool aborted)
{
  if (aborted || this->OverLimit.load())
  {
    this->Clear();
    return false;
  }
  this->Ready = true;
  return true;
}

bool CrossingCache::Replay(const BandContext& ctx, ThreadPool& pool,
  std::vector<WalkCounters>& counters, const std::function<bool(double)>& progress) const
{
  const int width = this->ViewKey.View.Width, height = this->ViewKey.View.Height;
  const bool cellScalars = ctx.CellScalars != nullptr;
  std::atomic<bool> abort(false);
  std::atomic<int64_t> rowsDone(0);
  if (progress && progress(0.0))
  {
    return false;
  }
  pool.ParallelFor(height, [&](int64_t row, int thread) {
    if (abort.load(std::memory_order_relaxed))
    {
      return;
    }
    const int j = static_cast<int>(row);
    const CrossingRow& r = this->Rows[j];
    WalkCounters& cnt = counters[thread];
    const Crossing* crossings = r.Crossings.data();
    for (int i = 0; i < width; ++i)
    {
      uint32_t c = r.PixelCrossing[i];
      const uint32_t segEnd = r.PixelSegment[i + 1];
      uint32_t seg = r.PixelSegment[i];
      if (seg == segEnd)
      {
        continue; // no segment: the pixel stays transparent black
      }
      ++cnt.Pixels;
      RayAccumulator acc;
      for (bool done = false; seg < segEnd && !done; ++seg)
      {
        ++cnt.RaySegments;
        const Crossing* from = crossings + c; // the segment's start, then one crossing a step
        const uint32_t steps = r.SegmentSteps[seg];
        c += 1 + steps;
        // IntegrateToExit's integration, on the walk's own arguments, a batch at a time.
        for (uint32_t k0 = 0; k0 < steps && !done; k0 += ReplayBatch)
        {
          RaySegment batch[ReplayBatch];
          const int n = static_cast<int>(std::min<uint32_t>(ReplayBatch, steps - k0));
          for (int q = 0; q < n; ++q)
          {
            const Crossing &a = from[k0 + q], &b = from[k0 + q + 1];
            batch[q] = RaySegment{ cellScalars ? b.S : a.S, b.S, a.T, b.T };
          }
          const int taken = ctx.Integrator.IntegrateSegments(
            batch, n, ctx.TerminationAlpha, acc, cnt.Samples, done);
          cnt.Intersections += taken;
          cnt.TerminatedRays += done ? 1 : 0;
        }
      }
      StorePixel(ctx.Out, i, j, acc);
    }
    const int64_t finished = rowsDone.fetch_add(1, std::memory_order_relaxed) + 1;
    if (thread == 0 && progress && progress(double(finished) / height))
    {
      abort.store(true);
    }
  });
  return !abort.load();
}

CrossingCacheController::Plan CrossingCacheController::Begin(
  CrossingCache::Key view, const TransferFunction& tf, const RenderOptions& options)
{
  // The recording walk integrates from each segment's entry: no near clip (ClipBounds).
  if (options.CrossingCacheBytes <= 0 || options.Dissect || options.CountTouchedCells ||
    options.ClipBounds)
  {
    this->Crossings.Clear();
    this->LastView = CrossingCache::Key();
    return Plan::Render;
  }
  if (this->Crossings.Holds(view))
  {
    return Plan::Replay;
  }
  this->Crossings.Clear(); // another view: give the memory back
  const bool sameView = view == this->LastView;
  this->LastViewOverLimit = sameView && this->LastViewOverLimit;
  const auto& nodes = tf.GetNodes();
  const bool sameTF = tf.GetClamping() == this->LastClamping &&
    nodes.size() == this->LastNodes.size() &&
    (nodes.empty() ||
      std::memcmp(nodes.data(), this->LastNodes.data(), nodes.size() * sizeof(nodes[0])) == 0);
  const bool record = sameView && !this->LastViewOverLimit && !sameTF;
  this->LastView = std::move(view);
  this->LastNodes = nodes;
  this->LastClamping = tf.GetClamping();
  return record ? Plan::Record : Plan::Render;
}

} // namespace tetspan
