// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanTypes.h
 * @brief The core's vocabulary, below everything else: algorithms and sampling modes (one table
 * of value, name, key, label and help that the mapper, the plugin XML and the CLI share), the
 * render options, the image, and the one statistics schema with its visitor and JSON writer.
 *
 * Adding a statistic: one line in TETSPAN_FRAME_COUNTERS (per-thread counters, summed or
 * maximised over the threads) or TETSPAN_FRAME_FIGURES (set once per frame); the struct member,
 * the per-thread merge, the JSON of the mapper and of tetspan-render all follow from it.
 */
#ifndef TetSpanTypes_h
#define TetSpanTypes_h

#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace tetspan
{

/**
 * The algorithms: X(Identifier, value, key, label, help). The key is what the CLI and scripts
 * type, the label what ParaView shows; Parse accepts the identifier, the key or the label. The
 * plugin's XML enumeration is generated from these lines by CMake (Plugin/CMakeLists.txt), so
 * keep each entry on one line. A frame algorithm's factory is Create<Identifier>Algorithm()
 * (TetSpanFrameAlgorithm.h).
 */
#define TETSPAN_FRAME_ALGORITHMS(X)                                                              \
  X(Koyamada, 0, "koyamada", "Koyamada", "walks each ray from cell to cell through face adjacency, entering at the front boundary faces (Koyamada's connectivity ray casting)") \
  X(SBRC, 1, "sbrc", "SBRC", "Span-Buffer Ray Casting: each cell met by a ray is activated once and its exits along a scanline are stepped as spans") \
  X(HSBRC_EA, 2, "hsbrc-ea", "H-SBRC EA", "Hybrid SBRC: per cell, spans or Koyamada's exit test by the cost model, with the cell's exact projected area") \
  X(HSBRC_BBA, 3, "hsbrc-bba", "H-SBRC BBA", "Hybrid SBRC with the projected bounding-box area in the cost model") \
  X(MeltingCells, 4, "mc", "Melting Cells", "cells in visibility order per screen tile, each back face scan-converted over the rays waiting at it")
/// Auto is no frame algorithm of its own: it picks one of the above by timing them.
#define TETSPAN_AUTO_ALGORITHM(X)                                                                \
  X(Auto, 5, "auto", "Auto", "the first frames of a scene (mesh, image size, sampling, threads) try Koyamada, H-SBRC BBA and Melting Cells; later frames use the fastest")

#define TETSPAN_SAMPLING_MODES(X)                                                                \
  X(MidPoint, 0, "midpoint", "MidPoint", "one sample at the middle of each ray segment (the thesis's scheme)") \
  X(Equidistant, 1, "equidistant", "Equidistant", "a sample every Sample Distance world units, at fixed ray distances") \
  X(Exact, 2, "exact", "Exact", "analytic integration of the linear scalar through the piecewise-linear transfer functions")

#define TETSPAN_ENUM_ENTRY(id, value, key, label, help) id = value,
enum class Algorithm : int
{
  TETSPAN_FRAME_ALGORITHMS(TETSPAN_ENUM_ENTRY) TETSPAN_AUTO_ALGORITHM(TETSPAN_ENUM_ENTRY)
};
enum class SamplingMode : int
{
  TETSPAN_SAMPLING_MODES(TETSPAN_ENUM_ENTRY)
};
#undef TETSPAN_ENUM_ENTRY

/// One word of the vocabulary.
struct VocabularyEntry
{
  int Value;
  const char* Name;  ///< identifier (RenderStatistics::AlgorithmUsed, VTK's GetXAsString)
  const char* Key;   ///< command-line key
  const char* Label; ///< ParaView's label
  const char* Help;
};

/// The table of an enumeration, in value order.
struct Vocabulary
{
  const VocabularyEntry* Entries;
  int Size;
  const VocabularyEntry* Find(int value) const;
  /// The entry whose name, key or label is `text` (ASCII case-insensitive), or null.
  const VocabularyEntry* Parse(const std::string& text) const;
  /// "key1|key2|..." for usage messages.
  std::string Keys() const;
};
const Vocabulary& AlgorithmVocabulary();
const Vocabulary& SamplingModeVocabulary();

const char* AlgorithmName(Algorithm a);
const char* AlgorithmKey(Algorithm a);
const char* AlgorithmLabel(Algorithm a);
bool ParseAlgorithm(const std::string& text, Algorithm& out);
const char* SamplingModeName(SamplingMode m);
const char* SamplingModeKey(SamplingMode m);
bool ParseSamplingMode(const std::string& text, SamplingMode& out);

/// Equidistant sampling's step when none is given: the bounding-box diagonal over this (1 for an
/// empty box).
constexpr double DefaultSampleDistanceDivisor = 200.0;
inline double DefaultSampleDistance(double boundingBoxDiagonal)
{
  const double d = boundingBoxDiagonal / DefaultSampleDistanceDivisor;
  return d > 0.0 ? d : 1.0;
}

/**
 * H-SBRC's cost model (thesis Eqs. 10-11): a cell is rendered with Koyamada's test when
 * 2 * Delta * a <= Kappa + Lambda * a + Mu * h, a its projected area in pixels (Exact Area or
 * Bounding Box Area heuristic) and h the scanlines it spans. Units: nanoseconds. The defaults
 * were measured on a 2-core machine; `tetspan-render --calibrate` fits them on the running
 * machine and writes a file that Load reads.
 */
struct HybridCost
{
  double Delta = 9.0;   ///< one Koyamada intersection test (half an exit search)
  double Kappa = 250.0; ///< activating a cell
  double Lambda = 6.0;  ///< one span pixel (creation and look-up)
  double Mu = 45.0;     ///< one span (edge look-ups, face setup)

  /// Reads "delta kappa lambda mu" (whitespace separated, '#' comments); false if unreadable.
  bool Load(const std::string& path);
  bool Save(const std::string& path) const;
};

/// Melting Cells' settings (thesis 3.5, 3.6.2). None changes the image.
struct MeltingCellsOptions
{
  /// The memory variant of thesis 3.6.2: no ray lists, one (ZDepth, SValue, Sample) entry per
  /// pixel, front external cells fed to the CellQueue from the SortedExternalCells list in
  /// per-pixel depth order, no external dependencies. Where one entry per pixel cannot follow
  /// the mesh's re-entries in order the frame falls back to the ray lists (SecFallbacks).
  bool SortedExternalCells = false;
  /// CellQueue discipline: false = FIFO (breadth first), true = LIFO (depth first).
  bool Lifo = false;
  /// Rows per screen tile; 0 = automatic (as many rows as keep the tile's pixel states within
  /// about 2 MB, and at least four tiles per thread over the rows the mesh covers).
  int TileRows = 0;
  /// Reuse the visibility preprocessing between frames (ViewBuilds, ImageBuilds count rebuilds).
  bool CachePreprocessing = true;
  /// Step the rows of a back face on vector lanes (AVX-512 or AVX2), where the CPU has them and
  /// the frame is the usual MidPoint or Exact one: the same operations as the per-pixel steps.
  bool Vectorized = true;
  /// With Vectorized: eight pixels at a time with AVX-512 where the CPU has it (else four with
  /// AVX2); off, four at a time everywhere. The same image either way.
  bool Avx512 = true;
};
/// Whether MeltingCellsOptions::Vectorized can take effect here (an x86-64 build, AVX2 CPU).
bool MeltingCellsHasVectorSteps();
/// And MeltingCellsOptions::Avx512 (an x86-64 build, a CPU with AVX-512 F, DQ, VL and BW).
bool MeltingCellsHasWideVectorSteps();

struct RenderOptions
{
  Algorithm Method = Algorithm::Koyamada;
  SamplingMode Sampling = SamplingMode::MidPoint;
  double SampleDistance = 0.0;           ///< Equidistant step in world units (> 0)
  double EarlyRayTermination = 0.99;     ///< stop a ray at this alpha; >= 1 disables
  int NumberOfThreads = 0;               ///< 0: all hardware threads
  const float* MaxDepth = nullptr;       ///< per-pixel depth limit (opaque geometry) or null
  /// World box (xmin, xmax, ymin, ymax, zmin, zmax) or null: only the part of each ray inside it
  /// is integrated. Rank boxes that tile space give images that composite, front to back, into
  /// the image of the whole mesh (sort-last rendering of a mesh whose cells straddling the
  /// boxes' faces are held by both ranks). The crossing cache is not used with it.
  const double* ClipBounds = nullptr;
  /// With ClipBounds, the box that it is one part of (the union of the rank boxes), or null:
  /// the image then marks in Image::Behind the pixels whose ray enters ClipBounds behind
  /// another part, where the rank's image is blended under another's.
  const double* WholeBounds = nullptr;
  bool CountTouchedCells = false;        ///< distinct cells touched (costs a byte per cell)
  bool Dissect = false;                  ///< split the walk time into T_I and T_S (slower)
  int BandHeight = 8;                    ///< rows per work item
  /// Ray casters: build the Screen one scanline at a time from an active list of front boundary
  /// faces (thesis 3.6.1) instead of a band at a time; same image, a one-row Screen.
  bool ScanlineScreen = false;
  MeltingCellsOptions MeltingCells;
  HybridCost Cost;                       ///< H-SBRC's schema choice
  /// Memory the crossing cache may take (TetSpanCrossingCache.h): after a transfer-function
  /// change on an unchanged view every ray's crossings are recorded once, and later frames of
  /// that view only integrate them (same image). 0 disables it.
  int64_t CrossingCacheBytes = int64_t(512) << 20;
  /// Called on the calling thread with the fraction done; return true to abort the frame.
  std::function<bool(double)> Progress;
};

/// Premultiplied RGBA, row-major from the bottom row, 4 floats per pixel.
struct Image
{
  int Width = 0, Height = 0;
  std::vector<float> RGBA;
  /// Per pixel, 1 where the ray enters RenderOptions::ClipBounds behind another part of
  /// RenderOptions::WholeBounds; empty without WholeBounds.
  std::vector<uint8_t> Behind;
};

/**
 * Per-thread counters of a frame: X(Name, Sum|Max, description). Max marks peaks (the largest
 * over the threads), Sum counts.
 */
#define TETSPAN_FRAME_COUNTERS(X)                                                                \
  X(Pixels, Sum, "P: pixels with at least one ray segment")                                      \
  X(RaySegments, Sum, "R: ray segments (entries into the mesh)")                                 \
  X(Intersections, Sum, "I: ray-cell intersections")                                             \
  X(EdgeTests, Sum, "exact edge-sign evaluations in exit tests")                                 \
  X(Samples, Sum, "transfer-function evaluations / exact pieces")                                \
  X(TerminatedRays, Sum, "rays stopped by early ray termination")                                \
  X(DepthClippedRays, Sum, "rays stopped by opaque geometry")                                    \
  X(SkippedOverlaps, Sum, "entries behind the previous exit (broken meshes only)")               \
  X(WalkFailures, Sum, "cells without an exit face (degenerate projections)")                    \
  X(CellsActivated, Sum, "SBRC: cells activated")                                                \
  X(SpansCreated, Sum, "SBRC: spans created")                                                    \
  X(SpanLookups, Sum, "SBRC: span look-ups")                                                     \
  X(EdgesInserted, Sum, "SBRC: edges inserted in the edge hash")                                 \
  X(EdgeLookups, Sum, "SBRC: edge look-ups")                                                     \
  X(KoyamadaCells, Sum, "H-SBRC: intersections done with Koyamada's test")                       \
  X(SpanCells, Sum, "H-SBRC: intersections done with spans")                                     \
  X(PeakHashEntries, Max, "SBRC: largest edge hash")                                             \
  X(PeakMainBuffer, Max, "SBRC: largest span buffer (bytes)")                                    \
  X(PeakActiveCells, Max, "SBRC: most cells active at once")                                     \
  X(CellsInCycles, Sum, "Melting Cells: cells in visibility cycles")                             \
  X(SkippedOpaqueSamples, Sum, "Melting Cells: samples skipped behind finished pixels")          \
  X(SkippedOpaqueCells, Sum, "Melting Cells: cells over finished pixels only, not scanned")      \
  X(PeakQueue, Max, "Melting Cells: longest cell queue")                                         \
  X(VectorIntersections, Sum, "Melting Cells: intersections stepped on vector lanes")            \
  X(WideVectorIntersections, Sum, "Melting Cells: of those, on eight AVX-512 lanes")             \
  X(MeltingCellsBytes, Max, "Melting Cells: own arrays (pixel entries, in-degrees, tiles)")      \
  X(MeltingCellsScreenBytes, Max, "Melting Cells: the flattened Screen")                         \
  X(SecPasses, Sum, "3.6.2 variant: passes over the SortedExternalCells list")                   \
  X(SecRecomputes, Sum, "3.6.2 variant: per-pixel next-entry recomputations")                    \
  X(SecFallbacks, Sum, "3.6.2 variant: frames rendered with ray lists instead")                  \
  X(ViewBuilds, Sum, "Melting Cells: face orientations (internal dependencies) recomputed")      \
  X(ImageBuilds, Sum, "Melting Cells: Screen, tiles and external dependencies recomputed")       \
  X(Stalls, Sum, "Melting Cells: tiles whose queue ran empty with cells left")                   \
  X(ForcedCells, Sum, "Melting Cells: cells processed out of order to break a cycle")            \
  X(WalkedPixels, Sum, "Melting Cells: pixels advanced by Koyamada's walk (cycles, stragglers)") \
  X(WalkSteps, Sum, "Melting Cells: cell steps done by that walk")                               \
  X(StragglerTiles, Sum, "Melting Cells: tiles that walked their last rays instead of melting")

/**
 * Figures set once per frame: X(type, Name, description). Times are in seconds; the phase times
 * are per-thread CPU sums divided by the threads (the wall-clock share of each phase).
 */
#define TETSPAN_FRAME_FIGURES(X)                                                                 \
  X(std::string, AlgorithmUsed, "the algorithm that rendered the frame")                         \
  X(double, TimeTotal, "whole Render call")                                                      \
  X(double, TimeProjection, "vertex transformation")                                             \
  X(double, TimeRayGeneration, "T_R: scan conversion of front boundary faces (Screen)")          \
  X(double, TimeWalk, "T_I + T_S measured together")                                             \
  X(double, TimeIntersection, "T_I (only with Dissect)")                                         \
  X(double, TimeSampling, "T_S (only with Dissect)")                                             \
  X(double, TimeSpanLookup, "SBRC: T_I' (only with Dissect)")                                    \
  X(double, TimeCellActivation, "SBRC: T_CA (only with Dissect)")                                \
  X(double, TimeSpanCreation, "SBRC: T_SC (only with Dissect)")                                  \
  X(double, TimePreprocessing, "Melting Cells: T_Pre")                                           \
  X(int64_t, CellsTouched, "distinct cells touched (only with CountTouchedCells)")               \
  X(int64_t, FrontBoundaryFaces, "front-facing boundary faces")                                  \
  X(std::string, CrossingCache, "recorded, replayed, or empty for a full frame")                 \
  X(int64_t, CrossingCacheBytes, "held by the crossing cache after the frame")                   \
  X(int64_t, CoreBytes, "mesh arrays")                                                           \
  X(int64_t, FrameBytes, "projected vertices")                                                   \
  X(int64_t, ScreenBytes, "peak Screen (ray lists, Melting Cells' flattened copy included)")     \
  X(int64_t, TransferFunctionNodes, "transfer-function nodes (Exact splits segments at each)")   \
  X(double, TransferFunctionError, "its model error (largest, as a fraction of full scale)")     \
  X(int, Threads, "threads that rendered the frame")                                             \
  X(bool, Aborted, "the frame was aborted by the progress callback")

/// The counters of TETSPAN_FRAME_COUNTERS.
struct FrameCounters
{
#define TETSPAN_DECLARE_COUNTER(name, merge, help) int64_t name = 0;
  TETSPAN_FRAME_COUNTERS(TETSPAN_DECLARE_COUNTER)
#undef TETSPAN_DECLARE_COUNTER

  /// Merges another thread's counters (sums, or maxima for peaks). Inline: a walk's local
  /// counters then stay in registers (an out-of-line call makes them escape to memory, which
  /// cost Koyamada's walk 2% more instructions per frame).
  void Add(const FrameCounters& o)
  {
#define TETSPAN_MERGE_Sum(name) this->name += o.name;
#define TETSPAN_MERGE_Max(name) this->name = this->name > o.name ? this->name : o.name;
#define TETSPAN_MERGE_COUNTER(name, merge, help) TETSPAN_MERGE_##merge(name)
    TETSPAN_FRAME_COUNTERS(TETSPAN_MERGE_COUNTER)
#undef TETSPAN_MERGE_COUNTER
#undef TETSPAN_MERGE_Max
#undef TETSPAN_MERGE_Sum
  }
};

/// The thesis's figures for one frame: the counters summed over the threads and the figures.
struct RenderStatistics : FrameCounters
{
#define TETSPAN_DECLARE_FIGURE(type, name, help) type name{};
  TETSPAN_FRAME_FIGURES(TETSPAN_DECLARE_FIGURE)
#undef TETSPAN_DECLARE_FIGURE
  RenderStatistics() { this->Threads = 1; }
};

/// Calls visit(name, value, help) for every field of the schema, figures first.
template <class Visitor>
void VisitStatistics(const RenderStatistics& s, Visitor&& visit)
{
#define TETSPAN_VISIT_FIGURE(type, name, help) visit(#name, s.name, help);
#define TETSPAN_VISIT_COUNTER(name, merge, help) visit(#name, s.name, help);
  TETSPAN_FRAME_FIGURES(TETSPAN_VISIT_FIGURE)
  TETSPAN_FRAME_COUNTERS(TETSPAN_VISIT_COUNTER)
#undef TETSPAN_VISIT_FIGURE
#undef TETSPAN_VISIT_COUNTER
}

/// JSON values as every TetSpan writer formats them: the shorter of %.15g / %.17g that reads back
/// as the same double (null where not finite), and a quoted string with quotes, backslashes and
/// control characters escaped.
std::string JSONNumber(double v);
std::string JSONString(const std::string& s);

/// Writes the statistics as the members of a JSON object, one per line after `indent` (no
/// braces), in the schema's order.
void WriteStatisticsJSON(std::ostream& out, const RenderStatistics& s, const std::string& indent);

} // namespace tetspan

#endif
