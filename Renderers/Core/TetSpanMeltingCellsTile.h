// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanMeltingCellsTile.h
 * @brief Melting Cells: one tile's melter (TileMelter), private to the core.
 *
 * A tile (a band of rows) has its own pixels, in-degrees and CellQueue: TileMelter::Run melts its
 * cells, breaks its visibility cycles and walks the rays left. Its members are defined in
 * TetSpanMeltingCellsTile.cxx, the 3.6.2 variant's admission in TetSpanMeltingCellsSec.cxx.
 */
#ifndef TetSpanMeltingCellsTile_h
#define TetSpanMeltingCellsTile_h

#include "TetSpanMeltingCells.h"
#include "TetSpanWalk.h"

#include <algorithm>
#include <cstdint>
#include <limits>

namespace tetspan
{
namespace mc
{

/// Deg of a cell queued or processed. A waiting cell's count stays far above it (at 0 at least:
/// each dependency is released once, and the 3.6.2 variant keeps a cell waiting at 0).
constexpr int32_t Taken = std::numeric_limits<int32_t>::min() / 2;
inline bool Waiting(int32_t deg)
{
  return deg > Taken / 2;
}

/// One tile: its own pixels, in-degrees and CellQueue, melted by one thread.
class TileMelter
{
public:
  TileMelter(const BandContext& ctx, const ViewCache& view, const ImageCache& image,
    MeltingCellsCache& cache, ThreadScratch& ts, WalkCounters& cnt, int tile, bool lifo,
    FrameContext& fc, int thread, int64_t tilesDone, bool sec);

  /// Returns false if the 3.6.2 variant gave up on this tile (nothing was stored).
  bool Run();

private:
  int32_t Entry(int32_t cell) const { return this->Img.EntryIn(cell, this->Tile); }
  PixelState& Pixel(int i, int j)
  {
    return this->TS.Pixels[static_cast<size_t>(j - this->Y0) * this->W + i];
  }
  /// Pixels whose ray goes on, per block of 2^BlockBits x 2^BlockBits pixels (ray lists only: there
  /// a negative code never turns back), so that a cell over finished pixels is not scan-converted.
  static constexpr int BlockBits = 3;
  int32_t& OpenPixels(int i, int j)
  {
    return this->TS.OpenPixels[static_cast<size_t>((j - this->Y0) >> BlockBits) * this->BlocksX +
      (i >> BlockBits)];
  }
  /// Ends the pixel's ray for good with the (negative) code.
  void Close(PixelState& P, int i, int j, int32_t code)
  {
    if (!this->Sec && P.Code >= 0)
    {
      --this->OpenPixels(i, j);
      --this->OpenTotal;
    }
    P.Code = code;
  }
  bool AnyOpenPixel(int32_t cell, const EntryInfo& info);
  size_t ImagePixel(int i, int j) const { return static_cast<size_t>(j) * this->W + i; }
  /// The columns of row j with fragments (3.6.2, no Screen: all of them).
  int ColumnBegin(int j) const { return this->Sec ? 0 : this->Img.RowBegin[j]; }
  int ColumnEnd(int j) const { return this->Sec ? this->W : this->Img.RowEnd[j]; }
  double MaxDepthAt(size_t p) const
  {
    return this->Ctx.MaxDepth ? static_cast<double>(this->Ctx.MaxDepth[p])
                              : std::numeric_limits<double>::infinity();
  }

  /// What a queued entry's pixels were found to be as it neared the head of the queue (the FIFO's
  /// prefetch): a finished pixel never opens again (ray lists), so Closed stays true; Open may
  /// be out of date by the time the cell is melted, which only costs its scan conversion.
  enum Cover : uint8_t
  {
    CoverUnknown,
    CoverOpen,
    CoverClosed
  };
  void Push(int32_t e)
  {
    this->Deg[e] = Taken;
    this->TS.QueueCover[this->Tail] = CoverUnknown;
    this->TS.Queue[this->Tail++] = e;
    this->Cnt.PeakQueue = std::max<int64_t>(this->Cnt.PeakQueue, this->Tail - this->Head);
  }
  /// Removes one dependency (internal or external) of the cell of entry e in this tile (-1:
  /// none); enqueues it when none are left.
  void Release(int32_t e)
  {
    if (e >= 0 && Waiting(this->Deg[e]) && --this->Deg[e] <= 0)
    {
      if (this->Sec && this->FrontBoundary[this->Info[e].Cell])
      {
        // Else it waits for a pass over the SortedExternalCells.
        this->Admit(this->Info[e].Cell, e);
      }
      else
      {
        this->Push(e);
      }
    }
  }
  void ReleaseFrom(size_t p, int32_t k)
  {
    if (this->Sec)
    {
      return; // no external dependencies
    }
    const int32_t end = this->Img.FragStart[p + 1];
    for (; k < end; ++k)
    {
      this->Release(this->Img.Frags[k].Entry);
    }
  }
  void StartSegment(PixelState& P, int32_t k)
  {
    const Frag& f = this->Img.Frags[k];
    ++this->Cnt.RaySegments;
    P.Frag = k;
    P.Code = f.Face;
    P.Z = f.Depth;
    P.S = f.Scalar;
  }
  /// The ray left the volume at depth lastExit: continue with the next fragment (Koyamada's
  /// overlap and depth-limit rules), releasing the cells of the fragments passed.
  void Advance(PixelState& P, int i, int j, double lastExit)
  {
    if (this->Sec)
    {
      // The next segment, if any, starts when its front external cell is admitted.
      P.Code = PixelDone;
      P.Z = lastExit;
      return;
    }
    const size_t p = this->ImagePixel(i, j);
    const int32_t end = this->Img.FragStart[p + 1];
    const double maxDepth = this->MaxDepthAt(p);
    for (int32_t k = P.Frag + 1; k < end; ++k)
    {
      const Frag& f = this->Img.Frags[k];
      this->Release(f.Entry);
      if (EntryBehindExit(f.Depth, lastExit, this->Ctx.OverlapTolerance))
      {
        ++this->Cnt.SkippedOverlaps;
        continue;
      }
      if (f.Depth >= maxDepth)
      {
        ++this->Cnt.DepthClippedRays;
        this->ReleaseFrom(p, k + 1);
        this->Close(P, i, j, PixelStopped);
        return;
      }
      this->StartSegment(P, k);
      return;
    }
    this->Close(P, i, j, PixelDone);
  }
  /// The pixel's ray, in cell, leaves it through face at (zExit, sExit) (KoyamadaExit, or the
  /// face's FaceInterpolator): Koyamada's integration step. Frames: as for IntegrateToExit.
  template <typename Frames>
  TETSPAN_STEP_INLINE void Step(
    PixelState& P, int i, int j, int32_t cell, int face, double zExit, double sExit);
  /// Koyamada's walk from the pixel's state until it is in cell target (or done); Int and
  /// Frames as in Koyamada's own walk (WalkFor picks them for the frame).
  template <typename Int, typename Frames>
  void WalkAs(PixelState& P, int i, int j, int32_t target);
  using WalkFunction = void (TileMelter::*)(PixelState&, int, int, int32_t);
  void Walk(PixelState& P, int i, int j, int32_t target)
  {
    (this->*(this->WalkFn))(P, i, j, target);
  }
  static WalkFunction WalkFor(const BandContext& ctx);
  /// Melts one cell; Frames as for IntegrateToExit (ProcessCell is the one that fits the frame).
  /// knownOpen: the cover was found open (else it is tested here).
  template <typename Frames>
  void Process(int32_t cell, int32_t e, bool knownOpen);
  /// A cell over finished pixels only (early termination, mostly): its back faces have nothing
  /// to add; it releases the cells behind them.
  void ReleaseBehind(int32_t e)
  {
    this->Deg[e] = Taken;
    ++this->ProcessedCells;
    ++this->Cnt.SkippedOpaqueCells;
    const EntryInfo& info = this->Info[e];
    for (int f = 0; f < 4; ++f)
    {
      if ((info.Mask & (0x10 << f)) && info.Behind[f] >= 0)
      {
        this->Release(info.Behind[f]);
      }
    }
  }
  /// Inlined: GCC deems an out-of-line function of prefetches pure and drops its calls.
  TETSPAN_STEP_INLINE void PrefetchQueued();
  using ProcessFunction = void (TileMelter::*)(int32_t, int32_t, bool);
  void ProcessCell(int32_t cell, int32_t e, bool knownOpen = false)
  {
    (this->*(this->ProcessFn))(cell, e, knownOpen);
  }
  static ProcessFunction ProcessFor(const BandContext& ctx);
  void Force(int32_t cell, int32_t e);
  void ComputeComponents();
  bool Admit(int32_t cell, int32_t e);
  void RecomputeNextEntries();
  bool SecPass(bool& blocked);
  bool IsSecCell(int32_t cell) const { return this->Sec && this->FrontBoundary[cell] != 0; }
  template <typename Emit>
  void ForEachFrontBoundaryPixel(int32_t cell, Emit emit)
  {
    const int32_t* tv = this->Cells[cell].Vertex;
    for (int f = 0; f < 4; ++f)
    {
      if (this->FrontBoundary[cell] & (1u << f))
      {
        const int* fv = TetFaceVertices[f];
        // The Screen's vertex order: the same pixels, depths and scalars as its fragments.
        const int32_t a = tv[fv[0]], b = tv[fv[1]], c = tv[fv[2]];
        ScanConvertFrontTriangle(this->Ctx.F, a, b, c, this->W, this->Y0, this->Y1,
          [&](int i, int j) { emit(i, j, 4 * cell + f, a, b, c); });
      }
    }
  }
  template <typename EmitSpan>
  void ForEachBackFaceSpan(int32_t cell, int face, EmitSpan emitSpan)
  {
    const int32_t* tv = this->Cells[cell].Vertex;
    const int* fv = TetFaceVertices[face];
    // Reversed, the clockwise back face is counter-clockwise: same fill rule, same pixels.
    ScanConvertFrontTriangleSpans(
      this->Ctx.F, tv[fv[2]], tv[fv[1]], tv[fv[0]], this->W, this->Y0, this->Y1, emitSpan);
  }
  template <typename Emit>
  void ForEachBackFacePixel(int32_t cell, int face, Emit emit)
  {
    this->ForEachBackFaceSpan(cell, face, [&](int j, int first, int last) TETSPAN_LAMBDA_INLINE {
      for (int i = first; i <= last; ++i)
      {
        emit(i, j);
      }
    });
  }
  /// Steps the pixels in cell through its back face f (MeltFaceMidPoint or MeltFaceExact, on the
  /// face's plane), then terminates or advances those whose ray does not go on into the
  /// neighbour. False, with nothing done, for a face with pixels but no plane
  /// (FaceInterpolator::ComputePlane). Inlined into its callers (Process for the usual frames):
  /// it runs once per back face.
  TETSPAN_STEP_INLINE bool MeltFace(int32_t cell, int f);

  const BandContext& Ctx;
  const CellRecord* Cells;
  const ProjectedVertex* PV;
  const uint8_t* Projectable; ///< Frame::Projectable
  const uint8_t* Mask;
  const ImageCache& Img;
  const EntryInfo* Info;
  int32_t* Deg;
  int32_t* NodeOf;
  ThreadScratch& TS;
  WalkCounters& Cnt;
  int Tile;
  bool Lifo;
  FrameContext& FC;
  int Thread;
  int64_t TilesDone;
  bool Sec;
  const uint8_t* FrontBoundary;
  bool StalePixels = false; // 3.6.2: some pixel's next entry must be recomputed
  int W = 0, Y0 = 0, Y1 = 0, BlocksX = 0;
  int64_t OpenTotal = 0; // ray lists: the tile's pixels whose ray goes on
  int64_t Head = 0, Tail = 0;
  int64_t Deferred = 0; // cells over finished pixels set aside, in Queue[0, Deferred) (FIFO)
  int64_t ProcessedCells = 0, TileCount = 0;
  bool ComponentsDone = false;
  size_t ForcePos = 0;
  ProcessFunction ProcessFn = &TileMelter::Process<AnyFrame>;
  WalkFunction WalkFn = &TileMelter::WalkAs<WideInt, AnyFrame>;
  bool SpanKernel = false;  // MeltFace applies (usual frame, no opaque geometry, AVX2)
  bool ExactKernel = false; // with Exact sampling (MeltFaceExact), else MidPoint
  bool WideKernel = false;  // eight lanes (MeltFaceMidPoint512, MeltFaceExact512)
  LaneTable Table;          // its transfer function, when small
};

} // namespace mc
} // namespace tetspan

#endif
