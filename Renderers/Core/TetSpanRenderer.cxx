// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanRenderer.h"

#include "TetSpanAlgorithms.h"
#include "TetSpanCrossingCache.h"
#include "TetSpanInside.h"
#include "TetSpanSBRC.h"
#include "TetSpanScreen.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <sstream>
#include <cmath>
#include <cstring>
#include <limits>

#if defined(__x86_64__) || defined(_M_X64)
#include <x86intrin.h>
#endif

namespace tetspan
{

const char* AlgorithmName(Algorithm a)
{
  switch (a)
  {
    case Algorithm::Koyamada:
      return "Koyamada";
    case Algorithm::SBRC:
      return "SBRC";
    case Algorithm::HSBRC_EA:
      return "HSBRC_EA";
    case Algorithm::HSBRC_BBA:
      return "HSBRC_BBA";
    case Algorithm::MeltingCells:
      return "MeltingCells";
    case Algorithm::Auto:
      return "Auto";
  }
  return "Unknown";
}

bool IsAlgorithmAvailable(Algorithm a)
{
  switch (a)
  {
    case Algorithm::Koyamada:
    case Algorithm::SBRC:
    case Algorithm::HSBRC_EA:
    case Algorithm::HSBRC_BBA:
    case Algorithm::Auto:
      return true;
    case Algorithm::MeltingCells:
      return true;
    default:
      return false;
  }
}

const char* SamplingModeName(SamplingMode m)
{
  switch (m)
  {
    case SamplingMode::MidPoint:
      return "MidPoint";
    case SamplingMode::Equidistant:
      return "Equidistant";
    case SamplingMode::Exact:
      return "Exact";
  }
  return "Unknown";
}

namespace
{
using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double>(b - a).count();
}

/// Cycles per second of the time-stamp counter, measured once against the steady clock.
double TicksPerSecond()
{
#if defined(__x86_64__) || defined(_M_X64)
  static const double rate = [] {
    const auto c0 = Clock::now();
    const uint64_t t0 = __rdtsc();
    while (Seconds(c0, Clock::now()) < 0.02)
    {
    }
    const uint64_t t1 = __rdtsc();
    return static_cast<double>(t1 - t0) / Seconds(c0, Clock::now());
  }();
  return rate;
#else
  return 1.0;
#endif
}

/// Cycles of one empty TETSPAN_TICKS() pair, subtracted from every timed region.
double TickPairOverhead()
{
  static const double overhead = [] {
    uint64_t best = ~0ull;
    for (int i = 0; i < 2000; ++i)
    {
      const uint64_t a = TETSPAN_TICKS();
      const uint64_t b = TETSPAN_TICKS();
      best = std::min<uint64_t>(best, b - a);
    }
    return static_cast<double>(best);
  }();
  return overhead;
}
}

/**
 * Auto's rule. The benchmark's tables (Testing/Benchmarks/RESULTS.md) show Koyamada fastest on
 * most scenes, H-SBRC BBA on large images of coarse meshes (long spans) and Melting Cells on a
 * few, by margins that depend on the scene more than any static predictor captured. So Auto
 * measures: the first frames of a scene (same mesh, image size, sampling, threads) try the
 * candidates, Koyamada once more at the end because the very first frame also pays for cold
 * buffers, and later frames use the fastest. The images are the same whichever is used.
 */
class AutoChooser
{
public:
  static constexpr int NumCandidates = 3;
  static constexpr Algorithm Candidates[NumCandidates] = { Algorithm::Koyamada,
    Algorithm::HSBRC_BBA, Algorithm::MeltingCells };
  static constexpr int ExploreFrames = 4;
  static constexpr int Explore[ExploreFrames] = { 0, 1, 2, 0 };

  /// The candidate (index) to render this frame with.
  int Choose(const Mesh* mesh, const Camera& camera, const RenderOptions& options)
  {
    const Key key{ mesh, camera.Width, camera.Height, camera.Perspective, options.Sampling,
      options.SampleDistance, options.NumberOfThreads };
    if (!(key == this->Scene))
    {
      *this = AutoChooser();
      this->Scene = key;
    }
    if (this->Explored < ExploreFrames)
    {
      return Explore[this->Explored];
    }
    return static_cast<int>(std::min_element(this->Seconds, this->Seconds + NumCandidates) -
      this->Seconds);
  }

  /// A finished (not aborted) frame's time with candidate c.
  void Record(int c, double seconds)
  {
    this->Seconds[c] = std::min(this->Seconds[c], seconds);
    if (this->Explored < ExploreFrames && Explore[this->Explored] == c)
    {
      ++this->Explored;
    }
  }

private:
  struct Key
  {
    const Mesh* M = nullptr;
    int Width = 0, Height = 0;
    bool Perspective = false;
    SamplingMode Sampling = SamplingMode::MidPoint;
    double SampleDistance = 0.0;
    int Threads = 0;
    bool operator==(const Key& o) const
    {
      return M == o.M && Width == o.Width && Height == o.Height &&
        Perspective == o.Perspective && Sampling == o.Sampling &&
        SampleDistance == o.SampleDistance && Threads == o.Threads;
    }
  };
  Key Scene;
  int Explored = 0;
  double Seconds[NumCandidates] = { HUGE_VAL, HUGE_VAL, HUGE_VAL };
};

struct Renderer::Scratch
{
  AutoChooser Auto;
  FaceBins Bins;
  std::vector<BandScreen> Screens; // one per thread (Melting Cells)
  std::vector<BandRays> Rays;      // one per thread (the ray casters)
  std::vector<WalkCounters> Counters;
  std::vector<uint8_t> Touched;
  std::shared_ptr<void> AlgorithmCache[8]; // per-algorithm state kept between frames
  // The crossing cache, and what the previous frame showed (a transfer-function change is a
  // frame of the previous frame's view with other transfer-function nodes).
  CrossingCache Crossings;
  CrossingCache::Key LastView;
  std::vector<TransferFunction::Node> LastNodes;
  bool LastClamping = true;
  bool LastViewOverLimit = false; // its recording did not fit: do not try again
};

namespace
{
bool SameTransferFunction(
  const TransferFunction& tf, const std::vector<TransferFunction::Node>& nodes, bool clamping)
{
  const auto& n = tf.GetNodes();
  return tf.GetClamping() == clamping && n.size() == nodes.size() &&
    (n.empty() || std::memcmp(n.data(), nodes.data(), n.size() * sizeof(n[0])) == 0);
}
/// The per-frame counters, summed over the threads, into the statistics.
void StoreWalkCounters(const WalkCounters& total, RenderStatistics& stats)
{
  stats.Pixels = total.Pixels;
  stats.RaySegments = total.RaySegments;
  stats.Intersections = total.Intersections;
  stats.EdgeTests = total.EdgeTests;
  stats.Samples = total.Samples;
  stats.TerminatedRays = total.Terminated;
  stats.DepthClippedRays = total.DepthClipped;
  stats.SkippedOverlaps = total.Overlaps;
  stats.WalkFailures = total.Failures;
  stats.CellsActivated = total.CellsActivated;
  stats.SpansCreated = total.SpansCreated;
  stats.SpanLookups = total.SpanLookups;
  stats.EdgesInserted = total.EdgesInserted;
  stats.EdgeLookups = total.EdgeLookups;
  stats.KoyamadaCells = total.KoyamadaCells;
  stats.SpanCells = total.SpanCells;
  stats.PeakHashEntries = total.PeakHashEntries;
  stats.PeakMainBuffer = total.PeakMainBuffer;
  stats.PeakActiveCells = total.PeakActiveCells;
  stats.CellsInCycles = total.CellsInCycles;
  stats.SkippedOpaqueSamples = total.SkippedOpaqueSamples;
  stats.SkippedOpaqueCells = total.SkippedOpaqueCells;
  stats.PeakQueue = total.PeakQueue;
  stats.MeltingCellsBytes = total.MeltingBytes;
  stats.SecPasses = total.SecPasses;
  stats.SecRecomputes = total.SecRecomputes;
  stats.SecFallbacks = total.SecFallbacks;
}
}

Renderer::Renderer()
  : Pool(new ThreadPool(1))
  , Work(new Scratch)
{
}

Renderer::~Renderer() = default;

void Renderer::SetMesh(std::shared_ptr<const Mesh> mesh)
{
  this->MeshPtr = std::move(mesh);
  this->Scalars.clear();
  this->Work->Auto = AutoChooser(); // a new mesh is a new scene, even at a reused address
  ++this->SceneGeneration;
}

bool Renderer::SetScalars(const double* values, int64_t count, bool cellScalars, std::string* error)
{
  const Mesh* mesh = this->MeshPtr.get();
  if (!mesh)
  {
    if (error)
    {
      *error = "no mesh set";
    }
    return false;
  }
  const int64_t expected = cellScalars ? mesh->NumTets : mesh->NumPoints;
  if (count != expected || !values)
  {
    if (error)
    {
      *error = "expected " + std::to_string(expected) + (cellScalars ? " cell" : " point") +
        " scalars, got " + std::to_string(count);
    }
    return false;
  }
  // Infinite scalars have no meaningful colour or opacity: like NaN they are transparent.
  this->Scalars.resize(count);
  for (int64_t i = 0; i < count; ++i)
  {
    this->Scalars[i] = std::isfinite(values[i]) ? values[i] : std::nan("");
  }
  this->CellScalars = cellScalars;
  ++this->SceneGeneration;
  return true;
}

bool Renderer::Render(const Camera& camera, const TransferFunction& tf,
  const RenderOptions& options, Image& image, RenderStatistics& stats, std::string* error)
{
  const auto tStart = Clock::now();
  stats = RenderStatistics();
  auto fail = [&](const std::string& why) {
    if (error)
    {
      *error = why;
    }
    std::fill(image.RGBA.begin(), image.RGBA.end(), 0.0f);
    return false;
  };
  if (camera.Width <= 0 || camera.Height <= 0 || camera.Width > 65536 || camera.Height > 65536)
  {
    return fail("invalid image size " + std::to_string(camera.Width) + "x" +
      std::to_string(camera.Height));
  }
  image.Width = camera.Width;
  image.Height = camera.Height;
  image.RGBA.resize(static_cast<size_t>(camera.Width) * camera.Height * 4); // cleared below
  const Mesh* mesh = this->MeshPtr.get();
  if (!mesh || mesh->NumTets == 0)
  {
    return fail("no mesh to render");
  }
  const int64_t expected = this->CellScalars ? mesh->NumTets : mesh->NumPoints;
  if (static_cast<int64_t>(this->Scalars.size()) != expected)
  {
    return fail("scalars are missing or do not match the mesh");
  }
  if (options.Sampling == SamplingMode::Equidistant && !(options.SampleDistance > 0.0))
  {
    return fail("equidistant sampling needs a positive sample distance");
  }
  if (!(camera.Fx > 0.0) || !(camera.Fy > 0.0) || !std::isfinite(camera.Cx) ||
    !std::isfinite(camera.Cy))
  {
    return fail("invalid camera projection");
  }
  const int autoCandidate = options.Method == Algorithm::Auto
    ? this->Work->Auto.Choose(mesh, camera, options)
    : -1;
  const Algorithm requested =
    autoCandidate >= 0 ? AutoChooser::Candidates[autoCandidate] : options.Method;
  Algorithm method = IsAlgorithmAvailable(requested) ? requested : Algorithm::Koyamada;
  stats.AlgorithmUsed = AlgorithmName(method);
  stats.CoreBytes = mesh->CoreBytes();

  this->Pool->SetNumberOfThreads(options.NumberOfThreads);
  const int numThreads = this->Pool->GetNumberOfThreads();
  stats.Threads = numThreads;
  {
    // By all threads: one thread's memset of a 900x900 image took 1.4 ms, a tenth of a short
    // frame (the LOX Post seen end-on), and the algorithms write only the pixels they cover.
    const int64_t size = static_cast<int64_t>(image.RGBA.size()), chunk = int64_t(1) << 18;
    float* rgba = image.RGBA.data();
    this->Pool->ParallelFor((size + chunk - 1) / chunk, [&](int64_t c, int) {
      std::fill(rgba + c * chunk, rgba + std::min(size, (c + 1) * chunk), 0.0f);
    });
  }

  if (tf.Empty() || tf.IsFullyTransparent())
  {
    // Nothing can be seen: no projection, no rays, no samples.
    stats.TimeTotal = Seconds(tStart, Clock::now());
    return true;
  }

  Scratch& work = *this->Work;
  const SegmentIntegrator integrator(tf, options.Sampling, options.SampleDistance);
  const double ert = options.EarlyRayTermination;
  const double terminationAlpha = (ert >= 1.0 || !(ert > 0.0)) ? 2.0 : ert;
  const double* cellScalars = this->CellScalars ? this->Scalars.data() : nullptr;
  // Integrates the crossing cache into the image; its counters replace the frame's.
  auto replayCrossings = [&](const BandContext& ctx) {
    const auto a = Clock::now();
    work.Counters.assign(numThreads, WalkCounters());
    stats.Aborted = !work.Crossings.Replay(ctx, *this->Pool, work.Counters, options.Progress);
    stats.TimeWalk += Seconds(a, Clock::now());
    stats.CrossingCacheBytes = work.Crossings.Bytes();
  };
  CrossingCache::Key view;
  bool recordCrossings = false;
  if (options.CrossingCacheBytes > 0 && !options.Dissect && !options.CountTouchedCells)
  {
    view.MeshPtr = mesh;
    view.SceneGeneration = this->SceneGeneration;
    view.View = camera;
    if (options.MaxDepth)
    {
      view.MaxDepth.assign(options.MaxDepth, options.MaxDepth + image.RGBA.size() / 4);
    }
    if (work.Crossings.Holds(view))
    {
      // A frame of the recorded view: integration only.
      const BandContext ctx{ *mesh, this->CurrentFrame, camera, cellScalars, integrator,
        terminationAlpha, options.MaxDepth, nullptr, false, image, 0.0 };
      stats.CrossingCache = "replayed";
      replayCrossings(ctx);
      WalkCounters total;
      for (const WalkCounters& c : work.Counters)
      {
        total.Add(c);
      }
      StoreWalkCounters(total, stats);
      stats.TimeTotal = Seconds(tStart, Clock::now());
      return true;
    }
    work.Crossings.Clear(); // another view: give the memory back
    const bool sameView = view == work.LastView;
    work.LastViewOverLimit = sameView && work.LastViewOverLimit;
    recordCrossings = sameView && !work.LastViewOverLimit &&
      !SameTransferFunction(tf, work.LastNodes, work.LastClamping);
    work.LastView = std::move(view);
    work.LastNodes = tf.GetNodes();
    work.LastClamping = tf.GetClamping();
  }
  else
  {
    work.Crossings.Clear();
    work.LastView = CrossingCache::Key();
  }

  // View-dependent work: vertex projection.
  auto t0 = Clock::now();
  Frame& frame = this->CurrentFrame;
  if (!(this->FrameValid && this->FrameGeneration == this->SceneGeneration &&
        SameCamera(this->FrameCamera, camera)))
  {
    this->FrameProjected = frame.Project(
      *mesh, camera, this->CellScalars ? nullptr : this->Scalars.data(), *this->Pool);
    this->FrameValid = true;
    this->FrameGeneration = this->SceneGeneration;
    this->FrameCamera = camera;
  }
  const bool projected = this->FrameProjected;
  bool inside = false;
  InsideStart insideStart;
  if (!projected)
  {
    if (frame.VerticesOutsideGuardBand == mesh->UsedPoints)
    {
      // The whole mesh is behind the camera or astronomically far off screen: nothing to see.
      stats.TimeTotal = Seconds(tStart, Clock::now());
      return true;
    }
    if (!camera.Perspective)
    {
      return fail(std::to_string(frame.VerticesOutsideGuardBand) +
        " mesh vertices project farther than 2^42 pixels off screen; zoom out");
    }
    // Vertices behind the eye: the camera is inside or very close to the mesh. Rays start at the
    // eye (point location) and walk with 3D edge tests, which only the Koyamada walk has (the
    // image is the same for any algorithm).
    inside = true;
    method = Algorithm::Koyamada;
    stats.AlgorithmUsed = AlgorithmName(method);
    const double* m = camera.EyeFromWorld;
    double eyeLocal[3];
    for (int k = 0; k < 3; ++k)
    {
      eyeLocal[k] = -(m[k] * m[3] + m[4 + k] * m[7] + m[8 + k] * m[11]) - mesh->Origin[k];
    }
    LocateEye(*mesh, frame, eyeLocal, insideStart);
  }
  auto t1 = Clock::now();
  stats.TimeProjection = Seconds(t0, t1);
  stats.FrameBytes = static_cast<int64_t>(frame.Vertices.size() * sizeof(ProjectedVertex));

  // SBRC's spans and activations pay off over many rows of a cell: taller bands (still several
  // per thread for load balance); Koyamada's rays are independent, so short bands balance best.
  const bool spans = method == Algorithm::SBRC || method == Algorithm::HSBRC_EA ||
    method == Algorithm::HSBRC_BBA;
  const int bandHeight = spans
    ? std::max(options.BandHeight, std::min(128, camera.Height / (8 * numThreads)))
    : options.BandHeight;
  LazyFaceBins bins(work.Bins, *mesh, frame, camera, bandHeight);
  work.Screens.resize(numThreads);
  work.Rays.resize(numThreads);
  work.Counters.assign(numThreads, WalkCounters());
  if (options.CountTouchedCells)
  {
    work.Touched.assign(mesh->NumTets, 0);
  }
  std::vector<double> rayGenSeconds(numThreads, 0.0), walkSeconds(numThreads, 0.0);

  const BandContext ctx{ *mesh, frame, camera, cellScalars, integrator, terminationAlpha,
    options.MaxDepth, options.CountTouchedCells ? work.Touched.data() : nullptr, options.Dissect,
    image, 1e-9 * (std::fabs(frame.DepthRange[0]) + std::fabs(frame.DepthRange[1])) };

  std::atomic<bool> abort(false);
  FrameContext fc{ ctx, *this->Pool, bins, work.Screens, work.Rays, options.ScanlineScreen,
    work.Counters, rayGenSeconds, walkSeconds, options.Progress, abort };
  fc.Cache = work.AlgorithmCache;
  fc.MeltingCellsSortedExternalCells = options.MeltingCellsSortedExternalCells;
  fc.SceneGeneration = this->SceneGeneration;
  if (recordCrossings && !inside)
  {
    // The first frame after a transfer-function change: record the view's crossings with a
    // geometry-only walk, then integrate them; later frames of the view only integrate. Over the
    // memory limit the recording is dropped and the frame rendered as usual.
    work.Crossings.BeginRecording(work.LastView, options.CrossingCacheBytes);
    const bool walked = RecordFrameKoyamada(fc, work.Crossings);
    if (work.Crossings.EndRecording(!walked))
    {
      // The statistics below are the replay's, with the recording's edge tests and times.
      int64_t edgeTests = 0;
      for (const WalkCounters& c : work.Counters)
      {
        edgeTests += c.EdgeTests;
      }
      stats.CrossingCache = "recorded";
      replayCrossings(ctx);
      work.Counters[0].EdgeTests = edgeTests;
    }
    else
    {
      work.Counters.assign(numThreads, WalkCounters());
      work.LastViewOverLimit = walked;
      if (!walked)
      {
        stats.Aborted = true;
        stats.FrontBoundaryFaces = std::max<int64_t>(0, bins.FrontFaces);
        stats.TimeTotal = Seconds(tStart, Clock::now());
        return true;
      }
      std::fill(rayGenSeconds.begin(), rayGenSeconds.end(), 0.0);
      std::fill(walkSeconds.begin(), walkSeconds.end(), 0.0);
    }
  }
  if (stats.CrossingCache.empty()) // not integrated from recorded crossings
  {
    switch (method)
    {
      case Algorithm::SBRC:
        RenderFrameSBRC(fc, SBRCVariant::SBRC, options.Cost);
        break;
      case Algorithm::HSBRC_EA:
        RenderFrameSBRC(fc, SBRCVariant::HybridExactArea, options.Cost);
        break;
      case Algorithm::HSBRC_BBA:
        RenderFrameSBRC(fc, SBRCVariant::HybridBoundingBoxArea, options.Cost);
        break;
      case Algorithm::Koyamada:
      default:
        if (inside)
        {
          ForEachBand(fc, [&](BandRays& rays, WalkCounters& counters, int) {
            RenderBandKoyamadaInside(fc.Band, rays, insideStart, counters);
          });
        }
        else
        {
          RenderFrameKoyamada(fc);
        }
        break;
      case Algorithm::MeltingCells:
        RenderFrameMeltingCells(fc);
        break;
    }
    stats.Aborted = abort.load();
  }

  stats.FrontBoundaryFaces = std::max<int64_t>(0, bins.FrontFaces);
  WalkCounters total;
  for (int t = 0; t < numThreads; ++t)
  {
    total.Add(work.Counters[t]);
    // Times are per-thread CPU sums divided by the threads: the wall-clock share of each phase.
    stats.TimeRayGeneration += rayGenSeconds[t] / numThreads;
    stats.TimeWalk += walkSeconds[t] / numThreads;
    stats.ScreenBytes += work.Screens[t].Bytes() + work.Rays[t].Bytes();
  }
  stats.ScreenBytes += work.Bins.Bytes() + total.MeltingScreenBytes;
  StoreWalkCounters(total, stats);
  if (options.Dissect || total.TicksPreprocessing)
  {
    // Only measured when used: the first call calibrates the counter for 20 ms.
    const double rate = TicksPerSecond() * numThreads;
    stats.TimePreprocessing = total.TicksPreprocessing / rate;
    if (options.Dissect)
    {
      // Each timed region pays one counter pair; take it out.
      const double o = TickPairOverhead();
      auto net = [&](uint64_t ticks, int64_t regions) {
        return std::max(0.0, double(ticks) - o * double(regions)) / rate;
      };
      const int64_t exitTests = method == Algorithm::Koyamada ? total.Intersections
                                                              : total.KoyamadaCells;
      stats.TimeIntersection = net(total.TicksIntersection, exitTests);
      stats.TimeSampling = net(total.TicksSampling, total.Intersections);
      stats.TimeSpanLookup = net(total.TicksSpanLookup, total.SpanLookups);
      stats.TimeCellActivation = net(total.TicksActivation, total.CellsActivated);
      stats.TimeSpanCreation = net(total.TicksSpanCreation, total.SpansCreated);
    }
  }
  if (options.CountTouchedCells)
  {
    int64_t touched = 0;
    for (uint8_t v : work.Touched)
    {
      touched += v;
    }
    stats.CellsTouched = touched;
  }
  stats.TimeTotal = Seconds(tStart, Clock::now());
  if (autoCandidate >= 0 && !stats.Aborted && stats.CrossingCache.empty())
  {
    work.Auto.Record(autoCandidate, stats.TimeTotal);
  }
  return true;
}

bool HybridCost::Load(const std::string& path)
{
  std::ifstream in(path);
  if (!in)
  {
    return false;
  }
  std::string line, text;
  while (std::getline(in, line))
  {
    text += line.substr(0, line.find('#')) + " ";
  }
  std::istringstream values(text);
  HybridCost c;
  if (!(values >> c.Delta >> c.Kappa >> c.Lambda >> c.Mu) || !(c.Delta > 0) || c.Kappa < 0 ||
    c.Lambda < 0 || c.Mu < 0)
  {
    return false;
  }
  *this = c;
  return true;
}

bool HybridCost::Save(const std::string& path) const
{
  std::ofstream out(path);
  out << "# TetSpan H-SBRC cost model (ns): delta kappa lambda mu\n"
      << this->Delta << " " << this->Kappa << " " << this->Lambda << " " << this->Mu << "\n";
  return static_cast<bool>(out);
}

HybridCost CalibrateHybridCost(Renderer& renderer, const Camera& camera,
  const TransferFunction& tf, const RenderOptions& options, std::string* report)
{
  HybridCost cost;
  RenderOptions opt = options;
  opt.NumberOfThreads = 1;
  opt.Dissect = true;
  opt.Progress = nullptr;
  double deltaSum = 0, kappaSum = 0;
  int deltaN = 0, kappaN = 0;
  // Normal equations of y = Lambda x1 + Mu x2.
  double s11 = 0, s12 = 0, s22 = 0, s1y = 0, s2y = 0;
  std::ostringstream log;
  for (const double scale : { 0.5, 1.0, 1.5, 2.0 })
  {
    Camera cam = camera;
    cam.Width = std::max(8, static_cast<int>(camera.Width * scale));
    cam.Height = std::max(8, static_cast<int>(camera.Height * scale));
    cam.Fx *= double(cam.Width) / camera.Width;
    cam.Fy *= double(cam.Height) / camera.Height;
    cam.Cx *= double(cam.Width) / camera.Width;
    cam.Cy *= double(cam.Height) / camera.Height;
    Image img;
    RenderStatistics k, s;
    std::string error;
    opt.Method = Algorithm::Koyamada;
    if (!renderer.Render(cam, tf, opt, img, k, &error) || k.Intersections == 0)
    {
      continue;
    }
    opt.Method = Algorithm::SBRC;
    if (!renderer.Render(cam, tf, opt, img, s, &error) || s.CellsActivated == 0)
    {
      continue;
    }
    const double delta = 1e9 * k.TimeIntersection / (2.0 * k.Intersections);
    const double kappa = 1e9 * s.TimeCellActivation / s.CellsActivated;
    const double y = 1e9 * (s.TimeSpanCreation + s.TimeSpanLookup);
    const double x1 = double(s.Intersections), x2 = double(s.SpansCreated);
    deltaSum += delta;
    ++deltaN;
    kappaSum += kappa;
    ++kappaN;
    s11 += x1 * x1;
    s12 += x1 * x2;
    s22 += x2 * x2;
    s1y += x1 * y;
    s2y += x2 * y;
    log << cam.Width << "x" << cam.Height << ": delta " << delta << " ns, kappa " << kappa
        << " ns, T_SC+T_I' " << y * 1e-6 << " ms over I " << x1 << ", H " << x2 << "\n";
  }
  if (deltaN > 0)
  {
    cost.Delta = deltaSum / deltaN;
    cost.Kappa = kappaSum / kappaN;
    const double det = s11 * s22 - s12 * s12;
    if (std::fabs(det) > 1e-12 * s11 * s22 && deltaN >= 2)
    {
      cost.Lambda = std::max(0.0, (s1y * s22 - s2y * s12) / det);
      cost.Mu = std::max(0.0, (s2y * s11 - s1y * s12) / det);
    }
  }
  log << "fit: delta " << cost.Delta << " kappa " << cost.Kappa << " lambda " << cost.Lambda
      << " mu " << cost.Mu << " (ns)\n";
  if (report)
  {
    *report += log.str();
  }
  return cost;
}

void ForEachBand(
  FrameContext& fc, const std::function<void(BandRays&, WalkCounters&, int)>& walk)
{
  const BandContext& ctx = fc.Band;
  std::atomic<int64_t> bandsDone(0);
  const FaceBins& bins = fc.Bins.Get();
  const int numBands = bins.NumBands;
  // Progress (and with it the abort check) runs on the calling thread only, after its bands; on a
  // short frame the other threads may take every band, so check once before the first as well.
  if (fc.Progress && fc.Progress(0.0))
  {
    fc.Abort.store(true);
    return;
  }
  fc.Pool.ParallelFor(numBands, [&](int64_t band, int thread) {
    if (fc.Abort.load(std::memory_order_relaxed))
    {
      return;
    }
    BandRays& rays = fc.Rays[thread];
    const auto a = Clock::now();
    rays.Begin(ctx.M, ctx.F, ctx.C, bins, static_cast<int>(band), fc.ScanlineScreen);
    const auto b = Clock::now();
    walk(rays, fc.Counters[thread], thread);
    const auto c = Clock::now();
    fc.RayGenSeconds[thread] += Seconds(a, b) + rays.RowBuildSeconds;
    fc.WalkSeconds[thread] += Seconds(b, c) - rays.RowBuildSeconds;
    const int64_t done = bandsDone.fetch_add(1, std::memory_order_relaxed) + 1;
    if (thread == 0 && fc.Progress && fc.Progress(double(done) / numBands))
    {
      fc.Abort.store(true);
    }
  });
}

void RenderFrameKoyamada(FrameContext& fc)
{
  ForEachBand(fc, [&](BandRays& rays, WalkCounters& counters, int) {
    RenderBandKoyamada(fc.Band, rays, counters);
  });
}

} // namespace tetspan
