// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanMeltingCells.h
 * @brief The Melting Cells renderer (thesis 3.5), private to the core: its outline.
 *
 * Reached through Renderer::Render with Algorithm::MeltingCells (the frame algorithm made by
 * CreateMeltingCellsAlgorithm); its settings are RenderOptions::MeltingCells, its counters part
 * of RenderStatistics (ViewBuilds, ImageBuilds, Stalls, ForcedCells, WalkedPixels, ...).
 *
 * Summary of the implementation:
 * - the Screen (every front boundary face scan-converted, per-pixel lists sorted by depth) is the
 *   one of the ray casters (BandScreen), flattened over the whole image;
 * - InDegree(c) = internal dependencies (front internal faces, exact fixed-point orientation,
 *   edge-on faces give none) + external ones (one per ray segment that is not its pixel's first,
 *   released when the previous segment leaves the volume), counted per screen tile over the cells
 *   whose pixel bounding box contains a pixel centre of the tile;
 * - a cell is processed by scan-converting its back faces with the fill rule of TetSpanRaster.h
 *   (the reversed vertex order of a clockwise face is counter-clockwise), so a pixel is covered by
 *   exactly the back face that Koyamada's exit test would choose, and the per-pixel sequence of
 *   (depth, scalar) pairs and integrations is Koyamada's (the exits from the face's plane, equal
 *   to Koyamada's interpolation up to rounding);
 * - a visibility cycle shows up as an empty queue with unprocessed cells: the strongly connected
 *   components of the remaining dependency graph are counted (CellsInCycles), one cell of a
 *   source component is forced (the pixels it covers that have not reached it yet are walked up
 *   to it with Koyamada's exit test) and melting resumes; pixels left active at the end are walked
 *   to completion, so the image is always Koyamada's;
 * - a tile whose rays have all ended (early ray termination) stops: its cells left are skipped
 *   (SkippedOpaqueCells), and a cycle among them is neither broken nor counted; so does a tile
 *   whose rays still going on are fewer than 1/32 of its cells left, after walking those rays to
 *   their end with Koyamada's walk (the cells behind early-terminated rays cost queue and
 *   dependency work that a walk does not);
 * - MidPoint and Exact frames step a back face's pixels eight at a time (AVX-512) or four at a
 *   time (AVX2), where the CPU has it, with the scalar steps' operations in the same order (one
 *   lane code for both widths): the image is the same to the bit;
 * - tiles (row bands) are independent (own pixels, own in-degrees, own queue) and run in
 *   parallel; the image does not depend on the tiling or the number of threads;
 * - MeltingCellsOptions::SortedExternalCells selects the memory variant of thesis 3.6.2:
 *   no Screen and no external dependencies; each pixel holds one entry (ZDepth, SValue, Sample)
 *   and, between segments, the first front boundary face still waiting over it. A front external
 *   cell of in-degree 0 is admitted from the tile's SortedExternalCells only where it is that
 *   face on every pixel it covers (repeated passes, the entries recomputed once per layer of
 *   boundary faces), its front faces start the segments, then it melts as usual. So every pixel
 *   gets the Screen's segments in the Screen's order; where that order cannot be reached (cyclic
 *   overlaps of boundary cells, pixels held by a cycle) the frame falls back to the ray lists
 *   (RenderStatistics::SecFallbacks).
 *
 * The layers, one file each: TetSpanMeltingCells.cxx (the frame: the caches kept or rebuilt, the
 * tiles melted in parallel), TetSpanMeltingCellsPreprocess.cxx (the visibility preprocessing:
 * face orientations, the flattened Screen, tiles and in-degrees), TetSpanMeltingCellsTile.h and
 * TetSpanMeltingCellsTile.cxx (one tile: queue, melting, cycles, the walk fallback),
 * TetSpanMeltingCellsSec.cxx (3.6.2's admission of front external cells) and
 * TetSpanMeltingCellsKernels.cxx and TetSpanMeltingCellsKernels512.cxx (the AVX2 and AVX-512 span
 * kernels, one lane code: TetSpanMeltingCellsLanes.txx). This header holds what they share:
 * the per-pixel state, the caches and the functions one layer calls in another.
 */
#ifndef TetSpanMeltingCells_h
#define TetSpanMeltingCells_h

#include "TetSpanFrameAlgorithm.h"
#include "TetSpanInline.h"
#include "TetSpanRaster.h"
#include "TetSpanScreen.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

// The span kernels are built where TETSPAN_AVX2 (TetSpanCpu.h) and chosen at run time.
#include "TetSpanCpu.h"
#if TETSPAN_AVX2
#include <emmintrin.h>
#endif

namespace tetspan
{
namespace mc
{

/// The pixels whose centres a cell's faces can cover (the bounding box's rounding of
/// ScanConvertFrontTriangle), clipped to columns [0, width) and rows [y0, y1).
inline PixelBox CellPixelBox(
  const ProjectedVertex* pv, const int32_t* tv, int width, int y0, int y1)
{
  int64_t x0 = pv[tv[0]].FX(), x1 = x0, yLo = pv[tv[0]].FY(), yHi = yLo;
  for (int q = 1; q < 4; ++q)
  {
    x0 = std::min(x0, pv[tv[q]].FX());
    x1 = std::max(x1, pv[tv[q]].FX());
    yLo = std::min(yLo, pv[tv[q]].FY());
    yHi = std::max(yHi, pv[tv[q]].FY());
  }
  return { std::max<int64_t>(0, FirstPixelFrom(x0)),
    std::min<int64_t>(width - 1, LastPixelTo(x1)), std::max<int64_t>(y0, FirstPixelFrom(yLo)),
    std::min<int64_t>(y1 - 1, LastPixelTo(yHi)) };
}

// ---- Per-pixel state ----

/// A fragment of the Screen: where one of a pixel's ray segments enters the mesh.
struct Frag
{
  double Depth, Scalar; // the Screen's InterpolateOnFace at the pixel centre: the segment's entry
  int32_t Face;  // tet * 4 + local face of the front boundary face
  int32_t Entry; // the tet's entry in the tile of the fragment's pixel (BuildDependencies)
};

constexpr int32_t PixelDone = -1;    // between segments (3.6.2: Z is the last exit depth)
constexpr int32_t PixelOpaque = -2;  // early ray termination: later cells skip it
constexpr int32_t PixelStopped = -3; // opaque geometry or a failed walk: nothing more to add
constexpr int32_t PixelEmpty = -4;   // 3.6.2 only: no segment has entered yet

/// The state of one pixel's ray (the thesis's first ray segment with its Sample), one cache line.
struct alignas(64) PixelState
{
  RayAccumulator Acc;
  double Z, S;           // current position: depth and scalar where the ray entered Code's cell
  double LengthPerDepth;
  int32_t Code = PixelDone; // 4 * cell + entry face, or PixelDone / PixelOpaque
  int32_t Frag;             // index (into Frags) of the current segment's fragment
};
inline bool Finished(int32_t code)
{
  return code == PixelOpaque || code == PixelStopped;
}

static_assert(offsetof(PixelState, Acc) == 0 && offsetof(PixelState, Z) == 32 &&
    offsetof(PixelState, S) == 40 && offsetof(PixelState, LengthPerDepth) == 48,
  "the span kernel loads Acc and (Z, S, LengthPerDepth) as 4 doubles each");

/// The pixels of a back face in scan order (columns, rows, and their states' offsets in the tile),
/// with room for eight past the end (where Offset repeats the last pixel's, for a vector's lanes
/// past the end). Reserved for a whole
/// tile once, so that a span's stores check nothing.
struct FacePixels
{
  std::vector<int32_t> Column, Row, Offset;
  int Count = 0;
  void Reserve(size_t n)
  {
    if (this->Column.size() < n + 8)
    {
      const size_t size = std::max(2 * this->Column.size(), n + 8);
      this->Column.resize(size, 0);
      this->Row.resize(size, 0);
      this->Offset.resize(size, 0);
    }
  }
};

/// A pixel of a melted face whose ray did not go on into the neighbour: it terminated, or it left
/// the mesh at depth Z1 (then the melter advances it to its next segment).
struct StoppedPixel
{
  int Column, Row;
  bool Terminated;
  double Z1;
};

/// What a melted face adds to the WalkCounters.
struct FaceCounts
{
  int64_t Intersections = 0, Samples = 0, Terminated = 0, SkippedOpaque = 0;
};

// ---- The span kernels (TetSpanMeltingCellsKernels.cxx) ----
//
// That file is compiled for AVX2 as a whole: its functions run only where CpuHasAvx2().

/// A transfer function of at most five nodes (four pieces) as four-lane tables, so that the
/// piece of each lane is a count of node comparisons and a permutation (the span kernels).
struct LaneTable
{
  bool Valid = false;
  int Interior = 0; // nodes strictly between the first and the last
  double FirstS = 0.0, LastS = 0.0, InteriorS[3] = { 0.0, 0.0, 0.0 };
  alignas(32) double S[4] = {}, R[4] = {}, G[4] = {}, B[4] = {}, Tau[4] = {};
  alignas(32) double NextS[4] = {}; // each piece's end node
  alignas(32) double DR[4] = {}, DG[4] = {}, DB[4] = {}, DTau[4] = {};
};

/// The widest box (columns) NarrowTriangleSpans takes: eight vectors of four a row.
constexpr int64_t NarrowSpanColumns = 32;
/// And its most vector tests (vectors a row times rows): beyond, the stepped bounds' setup costs
/// less (A/B on the three datasets: 40 against 24 and against no limit).
constexpr int64_t NarrowSpanTests = 40;

#if TETSPAN_AVX2

/// Appends the spans of a back face to FacePixels, for MeltFaceMidPoint (the columns, rows and
/// tile offsets of their pixels in scan order).
struct FaceSpanAppender
{
  int32_t* Columns;
  int32_t* Rows;
  int32_t* Offsets;
  int Count; // pixels so far
  int Y0, W; // the tile's first row, the image's width

  TETSPAN_STEP_INLINE void operator()(int j, int first, int last)
  {
    const int n = last - first + 1;
    const int32_t rowOffset = (j - this->Y0) * this->W;
    int32_t* columns = this->Columns + this->Count;
    int32_t* rows = this->Rows + this->Count;
    int32_t* offsets = this->Offsets + this->Count;
    // Eight at a time, into the room past the end: spans are short (2 to 5 pixels on average),
    // and a loop whose trip count varies from span to span mispredicts its exit.
    const __m128i ramp = _mm_setr_epi32(0, 1, 2, 3), four = _mm_set1_epi32(4);
    const __m128i row = _mm_set1_epi32(j);
    __m128i column = _mm_add_epi32(_mm_set1_epi32(first), ramp);
    __m128i offset = _mm_add_epi32(_mm_set1_epi32(rowOffset + first), ramp);
    int k = 0;
    do
    {
      for (int h = 0; h < 8; h += 4) // unrolled
      {
        _mm_storeu_si128(reinterpret_cast<__m128i*>(columns + k + h), column);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(rows + k + h), row);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(offsets + k + h), offset);
        column = _mm_add_epi32(column, four);
        offset = _mm_add_epi32(offset, four);
      }
      k += 8;
    } while (k < n);
    this->Count += n;
  }
};

/// tf's LaneTable (not Valid beyond five nodes: then each lane finds its piece).
LaneTable MakeLaneTable(const TransferFunction& tf);

/**
 * ScanConvertFrontTriangleSpans's spans of the counter-clockwise triangle (u, v, w) in a narrow
 * frame, over its box (FrontTriangleBox) when that is at most NarrowSpanColumns wide: the same
 * exact int64 edges and tie-break (detail::DirectedEdge), each row's columns tested four at a
 * time, so the span of a row is the lowest and the highest column inside (a row of a triangle is
 * an interval). No division and no data-dependent loop, which the stepped
 * bounds' setup and the per-pixel tests cost on the many small back faces.
 */
void NarrowTriangleSpans(const ProjectedVertex* pv, int32_t u, int32_t v, int32_t w,
  const PixelBox& box, FaceSpanAppender& emitSpan);

/**
 * TileMelter::Step for the pixels `face` of a back face of `cell` (tilePixels: the tile's pixel
 * states), four at a time whatever their rows, where Step<UsualFrame<MidPoint>> applies without
 * opaque geometry and the exits come from the face's plane: bit-identical to stepping them one by
 * one (each operation is the scalar one, in the same order). Pixels not in the cell keep their
 * state. A pixel whose ray goes on takes code `next`; the others are listed in ends (in scan
 * order), for the melter to terminate or advance. Returns their number.
 */
int MeltFaceMidPoint(PixelState* tilePixels, const FacePixels& face, int32_t cell,
  int32_t next, const FaceInterpolator::AffineTerms& plane, const TransferFunction& tf,
  const LaneTable& table, double terminationAlpha, StoppedPixel* ends, FaceCounts& counts);

/// MeltFaceMidPoint for Step<UsualFrame<Exact>>: the same pixels, exits and stores, again
/// bit-identical. A segment inside one transfer-function interval whose piece is thin (the
/// integrator's usual case) is integrated on four lanes, ThinPiece and CompositePieceTerms
/// operation by operation; any other lane by SegmentIntegrator::IntegrateExact.
int MeltFaceExact(PixelState* tilePixels, const FacePixels& face, int32_t cell, int32_t next,
  const FaceInterpolator::AffineTerms& plane, const SegmentIntegrator& integrator,
  const LaneTable& table, double terminationAlpha, StoppedPixel* ends, FaceCounts& counts);
#endif

#if TETSPAN_AVX512
// ---- The eight-lane kernels (TetSpanMeltingCellsKernels512.cxx, compiled for AVX-512) ----

/// MeltFaceMidPoint eight pixels at a time, where CpuHasAvx512(): the same pixels, exits and
/// stores, bit for bit (the same lane code, TetSpanMeltingCellsLanes.txx, on wider vectors).
int MeltFaceMidPoint512(PixelState* tilePixels, const FacePixels& face, int32_t cell,
  int32_t next, const FaceInterpolator::AffineTerms& plane, const TransferFunction& tf,
  const LaneTable& table, double terminationAlpha, StoppedPixel* ends, FaceCounts& counts);

/// MeltFaceExact eight pixels at a time, likewise.
int MeltFaceExact512(PixelState* tilePixels, const FacePixels& face, int32_t cell,
  int32_t next, const FaceInterpolator::AffineTerms& plane, const SegmentIntegrator& integrator,
  const LaneTable& table, double terminationAlpha, StoppedPixel* ends, FaceCounts& counts);
#endif

// ---- What the preprocessing builds and the tiles read ----

/// Tiles [T0, T1] whose rows meet the cell's pixel bounding box; ImageCache::EntryOf[Base + t -
/// T0] is its entry in tile t.
struct CellTiles
{
  int32_t Base;
  int32_t T0, T1; // T1 < T0: the bounding box holds no pixel centre
};

/// What melting a cell in a tile reads, in one record per entry instead of a lookup per array
/// and neighbour (a closed cell, over finished pixels only, then costs about half the cache
/// lines): the entries of the neighbours behind its back faces in the same tile, its cell, its
/// face mask and its pixel box.
struct alignas(32) EntryInfo
{
  int32_t Behind[4]; // entry of the neighbour behind back face f in this tile, else -1
  int32_t Cell;
  uint16_t I0, I1, J0, J1; // CellPixelBox over the image (unless NoBox)
  uint8_t Mask;            // ViewCache::Mask
  uint8_t Flags;           // Degenerate, NoBox
  static constexpr uint8_t Degenerate = 1, NoBox = 2;
};
static_assert(sizeof(EntryInfo) == 32, "one entry record in half a cache line");

/// A mesh as the caches know it: its arrays, and a hash of a sample of them (for a replaced mesh
/// at the same address).
struct MeshKey
{
  const Mesh* Ptr = nullptr;
  const void* CellsData = nullptr;
  const void* PointsData = nullptr;
  int64_t NumTets = 0, NumPoints = 0;
  uint64_t Hash = 0;
  bool operator==(const MeshKey& o) const
  {
    return Ptr == o.Ptr && CellsData == o.CellsData && PointsData == o.PointsData &&
      NumTets == o.NumTets && NumPoints == o.NumPoints && Hash == o.Hash;
  }
};

/// What depends on the mesh alone.
struct MeshCache
{
  bool Valid = false;
  MeshKey Mesh_;
  /// Per cell: zero volume (relative to the mesh size, as OrientTetsPositive counts it). Its
  /// faces' orientations say nothing reliable, so each pixel is checked with the exit test.
  std::vector<uint8_t> Degenerate;
};

struct ViewCache
{
  bool Valid = false;
  MeshKey Mesh_;
  std::vector<double> Key;
  uint64_t Generation = 0;
  /// Per cell: bit f = face f front (counter-clockwise), bit 4 + f = back (clockwise).
  std::vector<uint8_t> Mask;
  /// Per cell: bit f = face f is a front boundary face the Screen would scan (3.6.2's front
  /// external cells are the cells with a bit set).
  std::vector<uint8_t> FrontBoundary;
};

struct ImageCache
{
  bool Valid = false;
  MeshKey Mesh_;
  std::vector<double> Key;
  uint64_t ViewGeneration = 0;
  uint64_t SceneGeneration = 0; // FrameContext's: the scalars of the fragments' entries
  int Width = 0, Height = 0, TileRows = 0, NumTiles = 0;
  int64_t FrontFaces = 0; // the face bins' count when the Screen was built
  std::vector<int32_t> FragStart; // per image pixel (row-major) + 1
  // Per image row: the columns [RowBegin, RowEnd) hold all of its pixels that have fragments.
  std::vector<int32_t> RowBegin, RowEnd;
  std::vector<Frag> Frags;
  std::vector<CellTiles> Tiles;   // per cell
  // The entries (in-degree, entry record) tile by tile: tile t's are [TileStart[t],
  // TileStart[t + 1]), entry e being cell TileCells[e] (in cell order), so that a tile's
  // in-degrees and records are its own cache lines (two threads' tiles shared the lines of
  // their in-degrees when entries went cell by cell).
  std::vector<int32_t> TileStart; // NumTiles + 1
  std::vector<int32_t> TileCells;
  std::vector<int32_t> EntryOf; // per cell and tile it meets (CellTiles): the entry
  std::vector<int32_t> InitDeg;   // per entry: internal + external in-degree in that tile
  std::vector<EntryInfo> Info;    // per entry
  // Per tile (SeedStart: NumTiles + 1): the entries of its cells with in-degree 0, in cell order,
  // that seed the CellQueue (3.6.2: not the front external ones, they come through
  // SortedExternalCells).
  std::vector<int32_t> SeedStart, Seeds;
  // The tiles by decreasing cell count, the order the threads take them in: the largest go
  // first and the small ones fill the gaps at the end (the tiles take from 0 to a seventh of a
  // frame, and a thread left with the last large one idled while the other waited).
  std::vector<int32_t> TileOrder;
  /// The cell's entry in tile `tile`, or -1 when it does not meet the tile.
  int32_t EntryIn(int32_t cell, int tile) const
  {
    const CellTiles& t = this->Tiles[cell];
    return (tile >= t.T0 && tile <= t.T1) ? this->EntryOf[t.Base + (tile - t.T0)] : -1;
  }
  bool Sec = false;       // built for the 3.6.2 variant: no Screen, internal in-degrees only
  bool SecFailed = false; // 3.6.2 was asked for but fell back to the ray lists for this image
  int64_t Bytes() const
  {
    return static_cast<int64_t>(this->Tiles.capacity() * sizeof(CellTiles) +
      this->Info.capacity() * sizeof(EntryInfo) +
      (this->TileStart.capacity() + this->TileCells.capacity() + this->EntryOf.capacity() +
        this->InitDeg.capacity() + this->SeedStart.capacity() + this->Seeds.capacity() +
        this->TileOrder.capacity()) *
        sizeof(int32_t));
  }
  int64_t ScreenBytes() const
  {
    return static_cast<int64_t>(
      (this->FragStart.capacity() + this->RowBegin.capacity() + this->RowEnd.capacity()) *
        sizeof(int32_t) +
      this->Frags.capacity() * sizeof(Frag));
  }
};

struct ThreadScratch
{
  // Between tiles every code is PixelDone (a tile resets the pixels it used as it stores them),
  // so that a tile initialises only its covered columns (an aborted tile stores and resets too);
  // Dirty: a tile gave up before that (3.6.2, whose frame then falls back to the ray lists).
  std::vector<PixelState> Pixels;
  bool Dirty = false;
  std::vector<int32_t> Queue; // entries
  std::vector<uint8_t> QueueCover; // per Queue slot: TileMelter::Cover
  std::vector<int32_t> CycleCells;
  std::vector<int32_t> Sec; // 3.6.2: the tile's SortedExternalCells still waiting
  std::vector<int32_t> OpenPixels; // per 8x8 block of the tile: pixels whose ray goes on
  FacePixels Face; // MeltFace's
  std::vector<StoppedPixel> StoppedPixels;
  // Strongly connected components.
  std::vector<int32_t> NodeCell, EdgeSrc, EdgeDst, AdjStart, Adj, Index, Low, Comp, Stack,
    CallNode, CallEdge, ForceOrder;
  std::vector<uint8_t> OnStack;
  int64_t Bytes() const
  {
    return static_cast<int64_t>(this->Pixels.capacity() * sizeof(PixelState) +
      (this->Queue.capacity() + this->Sec.capacity() + this->OpenPixels.capacity()) *
        sizeof(int32_t) +
      this->QueueCover.capacity());
  }
};

struct MeltingCellsCache
{
  MeshCache Mesh; // kept by --mc-no-cache too: a new view's frame does not redo it
  ViewCache View;
  ImageCache Image;
  uint64_t NextGeneration = 1;
  // Per entry: the working copy of InitDeg while the cell waits, then Taken (queued or
  // processed), in one array so that a release reads one cache line.
  std::vector<int32_t> Deg;
  std::vector<int32_t> NodeOf; // per entry, SCC node index during a stall
  std::vector<ThreadScratch> Threads;
};

// ---- The visibility preprocessing (TetSpanMeltingCellsPreprocess.cxx) ----

MeshKey MakeMeshKey(const Mesh& m);
/// What the view cache depends on: the projection's rotation (and, in perspective, the eye).
std::vector<double> ViewKey(const Camera& c);

/// What the image cache depends on besides the view: the image, the tiles asked for (automatic
/// tiles depend on the thread count, not on the frame: the same camera covers the same rows) and
/// the bands of its Screen. A frame whose key matches needs no face bins.
std::vector<double> ImageKey(
  const Camera& c, int requestedTileRows, int numThreads, int bandHeight, bool sec);
bool SameKey(const std::vector<double>& a, const std::vector<double>& b);
/// MeshCache: what the cells are, whatever the view.
void BuildMesh(const Mesh& mesh, ThreadPool& pool, MeshCache& cache);
/// ViewCache: the faces' orientations and the front boundary faces.
void BuildView(const Mesh& mesh, const Frame& frame, ThreadPool& pool, ViewCache& view);
/// The Screen of the whole image (flattened BandScreens). Returns false if it is too large for
/// 32-bit fragment indices.
bool BuildScreen(FrameContext& fc, ImageCache& img);
/// The fragments' entry scalars for the frame's scalars, as the Screen interpolates them.
void RefreshEntryScalars(FrameContext& fc, ImageCache& img);
/// Tiles of each cell (pixel bounding box) and the per-tile in-degrees; the external ones only
/// when the image has a Screen (not in the 3.6.2 variant).
void BuildDependencies(FrameContext& fc, const std::vector<uint8_t>& degenerate,
  const ViewCache& view, ImageCache& img);

} // namespace mc
} // namespace tetspan

#endif
