// SPDX-License-Identifier: BSD-3-Clause
// The renderer: validates a frame, picks its algorithm (Auto's chooser), plans the crossing
// cache, projects (ProjectionCache), and hands the frame to a FrameAlgorithm through the seam of
// TetSpanFrameAlgorithm.h; then merges the per-thread counters into the statistics.
#include "TetSpanRenderer.h"

#include "TetSpanAutoChooser.h"
#include "TetSpanCrossingCache.h"
#include "TetSpanFrameAlgorithm.h"
#include "TetSpanInside.h"

#include <algorithm>
#include <cmath>

namespace tetspan
{

namespace
{
#define TETSPAN_COUNT(id, value, key, label, help) +1
constexpr int NumFrameAlgorithms = 0 TETSPAN_FRAME_ALGORITHMS(TETSPAN_COUNT);
#undef TETSPAN_COUNT

bool ValidImageSize(const Camera& camera)
{
  return camera.Width > 0 && camera.Height > 0 && camera.Width <= 65536 && camera.Height <= 65536;
}

/// The ray parameters [t0, t1] of the ray o + t d inside the world box (t0 > t1: it misses).
void SlabRange(const double box[6], const double o[3], const double d[3], double& t0, double& t1)
{
  t0 = -HUGE_VAL;
  t1 = HUGE_VAL;
  for (int k = 0; k < 3; ++k)
  {
    if (d[k] != 0.0)
    {
      const double a = (box[2 * k] - o[k]) / d[k], b = (box[2 * k + 1] - o[k]) / d[k];
      t0 = std::max(t0, std::min(a, b));
      t1 = std::min(t1, std::max(a, b));
    }
    else if (!(o[k] >= box[2 * k] && o[k] <= box[2 * k + 1]))
    {
      t0 = HUGE_VAL;
      t1 = -HUGE_VAL;
    }
  }
}

/**
 * The depth range of the part of each pixel-centre ray inside the world box `box`, its far end
 * no farther than maxDepth's (opaque geometry) when given; a ray that misses the box gets an
 * empty range. Two boxes that share a face give its rays the same depth there, bit for bit.
 * With `whole` (a box that contains `box`), behind[p] is 1 where the ray enters `box` after
 * `whole`: where the entry face is also the whole box's, both divisions are the same and equal.
 */
void ClipDepths(const Camera& camera, const double box[6], const double* whole,
  const float* maxDepth, ThreadPool& pool, std::vector<float>& nearDepth,
  std::vector<float>& farDepth, std::vector<uint8_t>& behind)
{
  const int w = camera.Width;
  nearDepth.resize(static_cast<size_t>(w) * camera.Height);
  farDepth.resize(nearDepth.size());
  behind.assign(whole ? nearDepth.size() : 0, 0);
  pool.ParallelFor(camera.Height, [&](int64_t j, int) {
    for (int i = 0; i < w; ++i)
    {
      double o[3], d[3];
      camera.PixelRay(i + 0.5, j + 0.5, o, d);
      double t0, t1;
      SlabRange(box, o, d, t0, t1);
      // PixelRay's direction is a unit vector: depth is distance over LengthPerDepth.
      const double perDepth = camera.LengthPerDepth(i + 0.5, j + 0.5);
      const size_t p = static_cast<size_t>(j) * w + i;
      const bool hit = t0 <= t1;
      nearDepth[p] = hit ? static_cast<float>(t0 / perDepth) : HUGE_VALF;
      farDepth[p] = hit ? static_cast<float>(t1 / perDepth) : -HUGE_VALF;
      if (maxDepth)
      {
        farDepth[p] = std::min(farDepth[p], maxDepth[p]);
      }
      if (whole && hit)
      {
        double w0, w1;
        SlabRange(whole, o, d, w0, w1);
        behind[p] = t0 > w0 ? 1 : 0;
      }
    }
  });
}

/// Why a frame cannot be rendered, or empty.
std::string ValidateFrame(const Camera& camera, const Mesh* mesh, int64_t scalars,
  bool cellScalars, const RenderOptions& options)
{
  if (!ValidImageSize(camera))
  {
    return "invalid image size " + std::to_string(camera.Width) + "x" +
      std::to_string(camera.Height);
  }
  if (!mesh || mesh->NumTets == 0)
  {
    return "no mesh to render";
  }
  if (scalars != (cellScalars ? mesh->NumTets : mesh->NumPoints))
  {
    return "scalars are missing or do not match the mesh";
  }
  if (options.Sampling == SamplingMode::Equidistant && !(options.SampleDistance > 0.0))
  {
    return "equidistant sampling needs a positive sample distance";
  }
  for (const double* b : { options.ClipBounds, options.WholeBounds })
  {
    for (int k = 0; b && k < 3; ++k)
    {
      if (std::isnan(b[2 * k]) || std::isnan(b[2 * k + 1]) || !(b[2 * k] <= b[2 * k + 1]))
      {
        return b == options.ClipBounds
          ? "invalid clip bounds (each minimum must be at most its maximum)"
          : "invalid whole bounds (each minimum must be at most its maximum)";
      }
    }
  }
  if (options.WholeBounds && !options.ClipBounds)
  {
    return "whole bounds without clip bounds";
  }
  if (!(camera.Fx > 0.0) || !(camera.Fy > 0.0) || !std::isfinite(camera.Cx) ||
    !std::isfinite(camera.Cy))
  {
    return "invalid camera projection";
  }
  return std::string();
}

/// Clears the image by all threads: one thread's memset of a 900x900 image took 1.4 ms, a tenth
/// of a short frame (the LOX Post seen end-on), and the algorithms write only the pixels they
/// cover.
void ClearImage(Image& image, ThreadPool& pool)
{
  const int64_t size = static_cast<int64_t>(image.RGBA.size()), chunk = int64_t(1) << 18;
  float* rgba = image.RGBA.data();
  pool.ParallelFor((size + chunk - 1) / chunk, [&](int64_t c, int) {
    std::fill(rgba + c * chunk, rgba + std::min(size, (c + 1) * chunk), 0.0f);
  });
}

/// The eye in the mesh's re-centred coordinates.
void EyeInMesh(const Camera& camera, const Mesh& mesh, double eye[3])
{
  const double* m = camera.EyeFromWorld;
  for (int k = 0; k < 3; ++k)
  {
    eye[k] = -(m[k] * m[3] + m[4 + k] * m[7] + m[8 + k] * m[11]) - mesh.Origin[k];
  }
}
}

struct Renderer::Internals
{
  std::shared_ptr<const Mesh> MeshPtr;
  std::vector<double> Scalars;
  bool CellScalars = false;
  uint64_t SceneGeneration = 0; ///< bumped by SetMesh and SetScalars (keys of the caches)
  uint64_t MeshGeneration = 0;  ///< bumped by SetMesh (the projection's key)
  ThreadPool Pool{ 1 };
  ProjectionCache Projection;
  AutoChooser Auto;
  CrossingCacheController Crossings;
  // Per-frame scratch, kept so that frames allocate nothing.
  FaceBins Bins;
  std::vector<BandScreen> Screens; ///< one per thread (Melting Cells)
  std::vector<BandRays> Rays;      ///< one per thread (the ray casters)
  std::vector<WalkCounters> Counters;
  std::vector<uint8_t> Touched;
  std::vector<float> ClipNear, ClipFar; ///< per pixel, from RenderOptions::ClipBounds
  std::unique_ptr<FrameAlgorithm> Algorithms[NumFrameAlgorithms];

  FrameAlgorithm& Get(Algorithm a)
  {
    std::unique_ptr<FrameAlgorithm>& slot = this->Algorithms[static_cast<int>(a)];
    if (!slot)
    {
      slot = CreateFrameAlgorithm(a);
    }
    return *slot;
  }

  /// Integrates the crossing cache into the image; its counters replace the frame's.
  void Replay(const BandContext& ctx, const RenderOptions& options, RenderStatistics& stats)
  {
    const auto a = Clock::now();
    this->Counters.assign(this->Pool.GetNumberOfThreads(), WalkCounters());
    stats.Aborted =
      !this->Crossings.Cache().Replay(ctx, this->Pool, this->Counters, options.Progress);
    stats.TimeWalk += Seconds(a, Clock::now());
    stats.CrossingCacheBytes = this->Crossings.Cache().Bytes();
  }

  /// The per-thread counters' sum into the statistics, with the dissection's times.
  void StoreCounters(Algorithm method, const RenderOptions& options, RenderStatistics& stats)
  {
    WalkCounters total;
    for (const WalkCounters& c : this->Counters)
    {
      total.Add(c);
    }
    static_cast<FrameCounters&>(stats) = total;
    const int numThreads = this->Pool.GetNumberOfThreads();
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
        const int64_t exitTests =
          method == Algorithm::Koyamada ? total.Intersections : total.KoyamadaCells;
        stats.TimeIntersection = net(total.TicksIntersection, exitTests);
        stats.TimeSampling = net(total.TicksSampling, total.Intersections);
        stats.TimeSpanLookup = net(total.TicksSpanLookup, total.SpanLookups);
        stats.TimeCellActivation = net(total.TicksActivation, total.CellsActivated);
        stats.TimeSpanCreation = net(total.TicksSpanCreation, total.SpansCreated);
      }
    }
  }
};

Renderer::Renderer()
  : Internal(new Internals)
{
}

Renderer::~Renderer() = default;

const Mesh* Renderer::GetMesh() const
{
  return this->Internal->MeshPtr.get();
}

void Renderer::SetMesh(std::shared_ptr<const Mesh> mesh)
{
  Internals& in = *this->Internal;
  in.MeshPtr = std::move(mesh);
  in.Scalars.clear();
  in.Auto = AutoChooser(); // a new mesh is a new scene, even at a reused address
  ++in.SceneGeneration;
  ++in.MeshGeneration;
}

bool Renderer::SetScalars(const double* values, int64_t count, bool cellScalars, std::string* error)
{
  Internals& in = *this->Internal;
  const Mesh* mesh = in.MeshPtr.get();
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
  in.Scalars.resize(count);
  for (int64_t i = 0; i < count; ++i)
  {
    in.Scalars[i] = std::isfinite(values[i]) ? values[i] : std::nan("");
  }
  in.CellScalars = cellScalars;
  ++in.SceneGeneration;
  return true;
}

bool Renderer::Render(const Camera& camera, const TransferFunction& tf,
  const RenderOptions& options, Image& image, RenderStatistics& stats, std::string* error)
{
  Internals& in = *this->Internal;
  const auto tStart = Clock::now();
  stats = RenderStatistics();
  stats.TransferFunctionNodes = static_cast<int64_t>(tf.GetNodes().size());
  stats.TransferFunctionError = tf.GetModelError();
  auto fail = [&](const std::string& why) {
    if (error)
    {
      *error = why;
    }
    std::fill(image.RGBA.begin(), image.RGBA.end(), 0.0f);
    return false;
  };
  auto finish = [&]() {
    stats.TimeTotal = Seconds(tStart, Clock::now());
    return true;
  };
  const Mesh* mesh = in.MeshPtr.get();
  const std::string invalid = ValidateFrame(
    camera, mesh, static_cast<int64_t>(in.Scalars.size()), in.CellScalars, options);
  if (ValidImageSize(camera))
  {
    image.Width = camera.Width;
    image.Height = camera.Height;
    image.RGBA.resize(static_cast<size_t>(camera.Width) * camera.Height * 4); // cleared below
  }
  image.Behind.clear(); // filled with the clip depths, when asked
  if (!invalid.empty())
  {
    return fail(invalid);
  }
  const int autoCandidate =
    options.Method == Algorithm::Auto ? in.Auto.Choose(mesh, camera, options) : -1;
  Algorithm method =
    autoCandidate >= 0 ? AutoChooser::Candidates[autoCandidate] : options.Method;
  if (!(static_cast<int>(method) >= 0 && static_cast<int>(method) < NumFrameAlgorithms))
  {
    return fail("unknown algorithm " + std::to_string(static_cast<int>(method)));
  }
  stats.AlgorithmUsed = AlgorithmName(method);
  stats.CoreBytes = mesh->CoreBytes();

  in.Pool.SetNumberOfThreads(options.NumberOfThreads);
  const int numThreads = in.Pool.GetNumberOfThreads();
  stats.Threads = numThreads;
  ClearImage(image, in.Pool);
  if (tf.Empty() || tf.IsFullyTransparent())
  {
    return finish(); // nothing can be seen: no projection, no rays, no samples
  }

  const SegmentIntegrator integrator(tf, options.Sampling, options.SampleDistance);
  const double ert = options.EarlyRayTermination;
  const double terminationAlpha = (ert >= 1.0 || !(ert > 0.0)) ? 2.0 : ert;
  const double* cellScalars = in.CellScalars ? in.Scalars.data() : nullptr;

  CrossingCache::Key view;
  view.MeshPtr = mesh;
  view.SceneGeneration = in.SceneGeneration;
  view.View = camera;
  if (options.MaxDepth && options.CrossingCacheBytes > 0)
  {
    view.MaxDepth.assign(options.MaxDepth, options.MaxDepth + image.RGBA.size() / 4);
  }
  const CrossingCacheController::Plan plan = in.Crossings.Begin(std::move(view), tf, options);

  // View-dependent work: vertex projection.
  const auto t0 = Clock::now();
  bool projected = false;
  const Frame& frame = in.Projection.Update(*mesh, camera,
    in.CellScalars ? nullptr : in.Scalars.data(), in.MeshGeneration, in.Pool, projected);
  if (plan == CrossingCacheController::Plan::Replay)
  {
    // A frame of the recorded view: integration only (the projection above is the view's own,
    // kept from the recording, so it costs nothing).
    const BandContext ctx{ *mesh, frame, camera, cellScalars, integrator, terminationAlpha,
      options.MaxDepth, nullptr, nullptr, false, image, 0.0 };
    stats.CrossingCache = "replayed";
    in.Replay(ctx, options, stats);
    in.StoreCounters(method, options, stats);
    return finish();
  }
  bool inside = false;
  InsideStart insideStart;
  if (!projected)
  {
    if (frame.VerticesOutsideGuardBand == mesh->UsedPoints)
    {
      return finish(); // behind the camera or astronomically far off screen: nothing to see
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
    in.Projection.ProjectEye(*mesh, in.Pool);
    double eye[3];
    EyeInMesh(camera, *mesh, eye);
    LocateEye(*mesh, frame, eye, insideStart);
  }
  stats.TimeProjection = Seconds(t0, Clock::now());
  stats.FrameBytes = frame.Bytes();

  FrameAlgorithm& algorithm = in.Get(method);
  LazyFaceBins bins(in.Bins, *mesh, frame, camera,
    algorithm.BandHeight(options, camera.Height, numThreads));
  in.Screens.resize(numThreads);
  in.Rays.resize(numThreads);
  in.Counters.assign(numThreads, WalkCounters());
  if (options.CountTouchedCells)
  {
    in.Touched.assign(mesh->NumTets, 0);
  }
  std::vector<double> rayGenSeconds(numThreads, 0.0), walkSeconds(numThreads, 0.0);
  const float* maxDepth = options.MaxDepth;
  const float* minDepth = nullptr;
  if (options.ClipBounds)
  {
    ClipDepths(camera, options.ClipBounds, options.WholeBounds, options.MaxDepth, in.Pool,
      in.ClipNear, in.ClipFar, image.Behind);
    minDepth = in.ClipNear.data();
    maxDepth = in.ClipFar.data();
  }
  const BandContext ctx{ *mesh, frame, camera, cellScalars, integrator, terminationAlpha,
    maxDepth, minDepth, options.CountTouchedCells ? in.Touched.data() : nullptr, options.Dissect,
    image, 1e-9 * (std::fabs(frame.DepthRange[0]) + std::fabs(frame.DepthRange[1])) };
  std::atomic<bool> abort(false);
  FrameContext fc{ ctx, in.Pool, bins, in.Screens, in.Rays, in.Counters, rayGenSeconds,
    walkSeconds, options.Progress, abort, options, in.SceneGeneration };

  if (plan == CrossingCacheController::Plan::Record && !inside)
  {
    // The first frame after a transfer-function change: record the view's crossings with a
    // geometry-only walk, then integrate them; later frames of the view only integrate. Over the
    // memory limit the recording is dropped and the frame rendered as usual.
    CrossingCache& cache = in.Crossings.Cache();
    cache.BeginRecording(in.Crossings.View(), options.CrossingCacheBytes);
    const bool walked = RecordFrameKoyamada(fc, cache);
    if (cache.EndRecording(!walked))
    {
      // The statistics are the replay's, with the recording's edge tests and times.
      int64_t edgeTests = 0;
      for (const WalkCounters& c : in.Counters)
      {
        edgeTests += c.EdgeTests;
      }
      stats.CrossingCache = "recorded";
      in.Replay(ctx, options, stats);
      in.Counters[0].EdgeTests = edgeTests;
    }
    else
    {
      in.Crossings.RecordingFailed(!walked);
      in.Counters.assign(numThreads, WalkCounters());
      if (!walked)
      {
        stats.Aborted = true;
        stats.FrontBoundaryFaces = std::max<int64_t>(0, bins.FrontFaces);
        return finish();
      }
      std::fill(rayGenSeconds.begin(), rayGenSeconds.end(), 0.0);
      std::fill(walkSeconds.begin(), walkSeconds.end(), 0.0);
    }
  }
  if (stats.CrossingCache.empty()) // not integrated from recorded crossings
  {
    if (inside)
    {
      RenderFrameInside(fc, insideStart);
    }
    else
    {
      algorithm.RenderFrame(fc);
    }
    stats.Aborted = abort.load();
  }

  stats.FrontBoundaryFaces = std::max<int64_t>(0, bins.FrontFaces);
  for (int t = 0; t < numThreads; ++t)
  {
    // Times are per-thread CPU sums divided by the threads: the wall-clock share of each phase.
    stats.TimeRayGeneration += rayGenSeconds[t] / numThreads;
    stats.TimeWalk += walkSeconds[t] / numThreads;
    stats.ScreenBytes += in.Screens[t].Bytes() + in.Rays[t].Bytes();
  }
  in.StoreCounters(method, options, stats);
  stats.ScreenBytes += in.Bins.Bytes() + stats.MeltingCellsScreenBytes;
  if (options.CountTouchedCells)
  {
    int64_t touched = 0;
    for (uint8_t v : in.Touched)
    {
      touched += v;
    }
    stats.CellsTouched = touched;
  }
  finish();
  if (autoCandidate >= 0 && !stats.Aborted && stats.CrossingCache.empty())
  {
    const bool exploring = in.Auto.Exploring();
    in.Auto.Record(autoCandidate, stats.TimeTotal);
    if (exploring && !in.Auto.Exploring())
    {
      // The candidates that no remembered scene chose drop what they keep (Melting Cells'
      // arrays are twice the 24.1M-tet grid's mesh); a new scene's trials make them again.
      for (int c = 0; c < AutoChooser::NumCandidates; ++c)
      {
        if (!in.Auto.Chosen(c))
        {
          in.Algorithms[static_cast<int>(AutoChooser::Candidates[c])].reset();
        }
      }
    }
  }
  return true;
}

} // namespace tetspan
