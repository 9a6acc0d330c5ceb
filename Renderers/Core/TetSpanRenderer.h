// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanRenderer.h
 * @brief Entry point of the VTK-free core: mesh + scalars + camera + transfer function -> RGBA.
 *
 * The renderer owns its thread pool and the caches that survive between frames: the mesh and its
 * adjacency (until the caller replaces it), the scalars (until they change), and per-frame
 * scratch buffers, so a transfer-function change re-renders without any preprocessing and a
 * camera change redoes only the vertex projection and the Screen.
 */
#ifndef TetSpanRenderer_h
#define TetSpanRenderer_h

#include "TetSpanIntegrator.h"
#include "TetSpanScene.h"
#include "TetSpanThreadPool.h"
#include "TetSpanTransferFunction.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace tetspan
{

enum class Algorithm : int
{
  Koyamada = 0,
  SBRC = 1,
  HSBRC_EA = 2,
  HSBRC_BBA = 3,
  MeltingCells = 4,
  Auto = 5
};

const char* AlgorithmName(Algorithm a);
/// Whether the core implements the algorithm; the others render with Koyamada (same image).
bool IsAlgorithmAvailable(Algorithm a);
const char* SamplingModeName(SamplingMode m);

/**
 * H-SBRC's cost model (thesis Eqs. 10-11): a cell is rendered with Koyamada's test when
 * 2 * Delta * a <= Kappa + Lambda * a + Mu * h, a its projected area in pixels (Exact Area or
 * Bounding Box Area heuristic) and h the scanlines it spans. Units: nanoseconds. The defaults
 * were measured on the 2-core development machine; `tetspan-calibrate` fits them on the running
 * machine and writes a file that LoadHybridCost reads.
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

struct RenderOptions
{
  Algorithm Method = Algorithm::Koyamada;
  SamplingMode Sampling = SamplingMode::MidPoint;
  double SampleDistance = 0.0;           ///< Equidistant step in world units (> 0)
  double EarlyRayTermination = 0.99;     ///< stop a ray at this alpha; >= 1 disables
  int NumberOfThreads = 0;               ///< 0: all hardware threads
  const float* MaxDepth = nullptr;       ///< per-pixel depth limit (opaque geometry) or null
  bool CountTouchedCells = false;        ///< distinct cells touched (costs a byte per cell)
  bool Dissect = false;                  ///< split the walk time into T_I and T_S (slower)
  int BandHeight = 8;                    ///< rows per work item
  /// Ray casters: build the Screen one scanline at a time from an active list of front boundary
  /// faces (thesis 3.6.1) instead of a band at a time; same image, a one-row Screen.
  bool ScanlineScreen = false;
  /// Melting Cells only: the memory variant of thesis 3.6.2. No ray lists: one (ZDepth, SValue,
  /// Sample) entry per pixel, front external cells fed to the CellQueue from the
  /// SortedExternalCells list in per-pixel depth order, no external dependencies. Same image;
  /// where one entry per pixel cannot follow the mesh's re-entries in order (see
  /// TetSpanMeltingCells.h) the frame falls back to the ray lists (RenderStatistics::SecFallbacks).
  bool MeltingCellsSortedExternalCells = false;
  HybridCost Cost;                       ///< H-SBRC's schema choice
  /// Memory the crossing cache may take (TetSpanCrossingCache.h): after a transfer-function
  /// change on an unchanged view every ray's crossings are recorded once, and later frames of
  /// that view only integrate them (same image). 0 disables it.
  int64_t CrossingCacheBytes = int64_t(512) << 20;
  /// Called on the calling thread with the fraction done; return true to abort the frame.
  std::function<bool(double)> Progress;
};

/// The thesis's figures for one frame (times in seconds).
struct RenderStatistics
{
  std::string AlgorithmUsed;
  double TimeTotal = 0;        ///< whole Render call
  double TimeProjection = 0;   ///< vertex transformation
  double TimeRayGeneration = 0; ///< T_R: scan conversion of front boundary faces (Screen)
  double TimeWalk = 0;         ///< T_I + T_S measured together
  double TimeIntersection = 0; ///< T_I (only with Dissect; CPU time summed over threads)
  double TimeSampling = 0;     ///< T_S (only with Dissect; CPU time summed over threads)
  int64_t Pixels = 0;          ///< P: pixels with at least one ray segment
  int64_t RaySegments = 0;     ///< R
  int64_t Intersections = 0;   ///< I: ray-cell intersections
  int64_t EdgeTests = 0;       ///< exact edge-sign evaluations in exit tests
  int64_t Samples = 0;         ///< transfer-function evaluations / exact pieces
  int64_t CellsTouched = 0;    ///< distinct cells (only with CountTouchedCells)
  int64_t TerminatedRays = 0;  ///< rays stopped by early ray termination
  int64_t DepthClippedRays = 0; ///< rays stopped by opaque geometry
  int64_t SkippedOverlaps = 0; ///< entries behind the previous exit (broken meshes only)
  int64_t WalkFailures = 0;    ///< cells without an exit face (degenerate projections)
  int64_t FrontBoundaryFaces = 0;
  // SBRC / H-SBRC (thesis 3.3-3.4); times summed over threads / threads, only with Dissect.
  double TimeSpanLookup = 0;      ///< T_I'
  double TimeCellActivation = 0;  ///< T_CA
  double TimeSpanCreation = 0;    ///< T_SC
  int64_t CellsActivated = 0;
  int64_t SpansCreated = 0;
  int64_t SpanLookups = 0;
  int64_t EdgesInserted = 0;
  int64_t EdgeLookups = 0;
  int64_t KoyamadaCells = 0;      ///< H-SBRC: intersections done with Koyamada's test
  int64_t SpanCells = 0;          ///< H-SBRC: intersections done with spans
  int64_t PeakHashEntries = 0;
  int64_t PeakMainBuffer = 0;     ///< bytes
  int64_t PeakActiveCells = 0;
  // Melting Cells (thesis 3.5).
  double TimePreprocessing = 0;   ///< T_Pre
  int64_t CellsInCycles = 0;
  int64_t SkippedOpaqueSamples = 0;
  int64_t SkippedOpaqueCells = 0; ///< cells over finished pixels only: not scan-converted
  int64_t PeakQueue = 0;
  int64_t MeltingCellsBytes = 0; ///< MC's own arrays: pixel entries, in-degrees, tiles, queues
  int64_t SecPasses = 0;         ///< 3.6.2 variant: passes over the SortedExternalCells list
  int64_t SecRecomputes = 0;     ///< 3.6.2 variant: per-pixel next-entry recomputations
  int64_t SecFallbacks = 0;      ///< 3.6.2 variant: frames rendered with ray lists instead
  /// "recorded" (crossings recorded by a geometry-only walk, then integrated), "replayed"
  /// (integrated from the crossing cache: no projection, no walk), or empty (a full frame).
  std::string CrossingCache;
  int64_t CrossingCacheBytes = 0; ///< held by the crossing cache after the frame
  int64_t CoreBytes = 0;       ///< mesh arrays
  int64_t FrameBytes = 0;      ///< projected vertices
  int64_t ScreenBytes = 0;     ///< peak Screen (ray lists, MC's flattened copy included)
  int Threads = 1;
  bool Aborted = false;
};

/// Premultiplied RGBA, row-major from the bottom row, 4 floats per pixel.
struct Image
{
  int Width = 0, Height = 0;
  std::vector<float> RGBA;
};

class Renderer
{
public:
  Renderer();
  ~Renderer();

  /// Replaces the mesh (topology cache). Scalars must be set again.
  void SetMesh(std::shared_ptr<const Mesh> mesh);
  const Mesh* GetMesh() const { return this->MeshPtr.get(); }

  /// Point scalars (NumPoints values) or cell scalars (NumTets values). NaN and +-Inf are
  /// transparent: every segment touching such a value contributes nothing.
  bool SetScalars(const double* values, int64_t count, bool cellScalars, std::string* error);

  /// Renders one frame. Returns false (and sets error) on invalid input; the image is then
  /// cleared to transparent black.
  bool Render(const Camera& camera, const TransferFunction& tf, const RenderOptions& options,
    Image& image, RenderStatistics& stats, std::string* error);

  struct Context;

private:
  std::shared_ptr<const Mesh> MeshPtr;
  std::vector<double> Scalars;
  bool CellScalars = false;
  uint64_t SceneGeneration = 0; ///< bumped by SetMesh and SetScalars (keys of the caches)
  std::unique_ptr<ThreadPool> Pool;
  Frame CurrentFrame;
  /// What CurrentFrame was projected for: a frame of the same scene and camera (a transfer
  /// function edit, a redraw) reuses it.
  bool FrameValid = false;
  bool FrameProjected = false; ///< Frame::Project's answer
  uint64_t FrameGeneration = 0;
  Camera FrameCamera;
  struct Scratch;
  std::unique_ptr<Scratch> Work;
};

/**
 * Measures H-SBRC's cost model on this machine, as the thesis did (least squares over
 * instrumented renders): the scene is rendered on one thread with Koyamada and with SBRC, with
 * the time dissection on, at 0.5, 1, 1.5 and 2 times the camera's image size. Delta is T_I per
 * exit test counted two per intersection (Eq. 10), Kappa T_CA per activated cell, and Lambda, Mu
 * the least-squares fit of T_SC + T_I' = Lambda I + Mu H over the sizes. A report of the fit is
 * appended to `report` when given.
 */
HybridCost CalibrateHybridCost(Renderer& renderer, const Camera& camera,
  const TransferFunction& tf, const RenderOptions& options, std::string* report);

} // namespace tetspan

#endif
