// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanCrossingCache.h
 * @brief What a transfer-function change leaves valid: every ray's crossings of the cells.
 *
 * A ray's colour depends on the transfer function only through the calls
 * SegmentIntegrator::Integrate(sa, sb, t0, t1); which cells it meets, where it enters and leaves
 * them, the clamps, the clips at opaque geometry and the skipped overlaps do not. So after a
 * transfer-function change on an unchanged view the renderer records, once, the crossings of
 * every ray by Koyamada's walk without early termination and without any integration, and from
 * then on renders that view by replaying them: integration and compositing only, early ray
 * termination applied exactly where the walk would apply it. The replayed image is the walk's
 * bit for bit, whatever algorithm was asked for (they all give Koyamada's image to 1e-6).
 *
 * Layout: per image row, per pixel its followed segments; a segment is one start crossing
 * (t0, s0), then one crossing (t1, s) per cell, s the exit scalar (with cell scalars: the cell's
 * scalar, used for both ends). t is the distance along the ray, so that t0 of a step is t1 of the
 * one before, exactly as in the walk. 16 bytes per crossing plus 8 per pixel.
 */
#ifndef TetSpanCrossingCache_h
#define TetSpanCrossingCache_h

#include "TetSpanScene.h"
#include "TetSpanTransferFunction.h"
#include "TetSpanTypes.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

namespace tetspan
{

struct BandContext;
struct WalkCounters;
class ThreadPool;

struct Crossing
{
  double T; ///< distance along the ray (world units)
  double S; ///< scalar the integrator gets at T
};

/// The crossings of one image row, appended pixel by pixel from left to right.
struct CrossingRow
{
  std::vector<Crossing> Crossings;
  std::vector<uint32_t> SegmentSteps;  ///< per segment: its crossings after the start one
  std::vector<uint32_t> PixelCrossing; ///< Width + 1 offsets into Crossings
  std::vector<uint32_t> PixelSegment;  ///< Width + 1 offsets into SegmentSteps

  void Clear();
  void BeginPixel(int i)
  {
    this->PixelCrossing[i] = static_cast<uint32_t>(this->Crossings.size());
    this->PixelSegment[i] = static_cast<uint32_t>(this->SegmentSteps.size());
  }
  void BeginSegment(double t0, double s0)
  {
    this->Crossings.push_back({ t0, s0 });
    this->SegmentSteps.push_back(0);
  }
  void Step(double t1, double s)
  {
    this->Crossings.push_back({ t1, s });
    ++this->SegmentSteps.back();
  }
  void EndRow(int width) { this->BeginPixel(width); }
  int64_t Bytes() const;
};

/**
 * The recorded crossings of one view. CrossingCacheController decides when to record and replay;
 * recording itself is RecordFrameKoyamada.
 */
class CrossingCache
{
public:
  /// Everything the crossings depend on besides the transfer function.
  struct Key
  {
    const void* MeshPtr = nullptr;
    uint64_t SceneGeneration = 0; ///< bumped by Renderer::SetMesh and SetScalars
    Camera View;
    std::vector<float> MaxDepth; ///< copy of the opaque-geometry depths (empty: none)

    bool operator==(const Key& o) const;
    bool operator!=(const Key& o) const { return !(*this == o); }
  };

  void Clear();
  bool Holds(const Key& key) const { return this->Ready && this->ViewKey == key; }
  int64_t Bytes() const { return this->RecordedBytes.load(); }

  /// Prepares Height empty rows for a recording of `key`, under a memory limit.
  void BeginRecording(const Key& key, int64_t byteLimit);
  /// Row j, to be filled by one thread; null once the recording went over the limit.
  CrossingRow* RowToRecord(int j);
  /// Adds a finished row to the total; the recording fails when the total passes the limit.
  void FinishRow(int j);
  /// Ends the recording: true when the cache now holds the view (then it can be replayed).
  bool EndRecording(bool aborted);

  /**
   * Renders the held view with ctx's integrator, termination and output image, rows in
   * parallel, per-thread counters in `counters` (Pixels, RaySegments, Intersections, Samples,
   * Terminated). Progress and abort as in ForEachBand; returns false when aborted.
   */
  bool Replay(const BandContext& ctx, ThreadPool& pool, std::vector<WalkCounters>& counters,
    const std::function<bool(double)>& progress) const;

private:
  Key ViewKey;
  std::vector<CrossingRow> Rows;
  std::atomic<int64_t> RecordedBytes{ 0 };
  std::atomic<bool> OverLimit{ false };
  int64_t Limit = 0;
  bool Ready = false;
};


/**
 * When a frame records, replays or ignores the crossing cache: a transfer-function change is a
 * frame of the previous frame's view with other transfer-function nodes; the frame after it
 * records, and later frames of that view replay. A view whose recording went over the memory
 * limit is not tried again.
 */
class CrossingCacheController
{
public:
  enum class Plan
  {
    Render, ///< a full frame; the cache is not involved
    Replay, ///< the cache holds this view: integrate it
    Record  ///< record this view, then integrate it
  };

  /// The plan for a frame of `view` with `tf` (the cache is cleared unless it is replayed).
  Plan Begin(CrossingCache::Key view, const TransferFunction& tf, const RenderOptions& options);
  /// After Plan::Record: the recording did not become the cache (aborted or over the limit).
  void RecordingFailed(bool aborted) { this->LastViewOverLimit = !aborted; }
  CrossingCache& Cache() { return this->Crossings; }
  const CrossingCache::Key& View() const { return this->LastView; }

private:
  CrossingCache Crossings;
  CrossingCache::Key LastView;
  std::vector<TransferFunction::Node> LastNodes;
  bool LastClamping = true;
  bool LastViewOverLimit = false;
};

} // namespace tetspan

#endif
