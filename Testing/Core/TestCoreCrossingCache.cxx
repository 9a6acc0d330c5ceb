// SPDX-License-Identifier: BSD-3-Clause
// The crossing cache (TetSpanCrossingCache.h): after a transfer-function change on an unchanged
// view the frame is recorded and integrated, later frames of the view are replayed, and every
// such image is bit-identical to a fresh renderer's Koyamada image with the same transfer
// function: every sampling mode, point and cell scalars, NaN scalars, a non-convex mesh with
// several segments per pixel, early ray termination reached earlier and later than in the
// recorded frame, opaque geometry, perspective, 1 and 3 threads. A changed camera, depth buffer,
// mesh or scalars invalidate it; over the memory limit nothing is kept and the frame is still
// right; an abort leaves nothing behind.
#include "TetSpanCoreMeshes.h"
#include "TetSpanFrame.h"
#include "TetSpanRenderer.h"
#include "TetSpanTestChecks.h"
#include "TetSpanThreadPool.h"

#include <cstdio>
#include <string>

using namespace tetspan;
using namespace tetspan_test;

namespace
{
TransferFunction RampTF(double tauScale, double shift = 0.0)
{
  TransferFunction tf;
  tf.AddNode(-1.2 + shift, 0.1, 0.3, 1.0, 0.2 * tauScale);
  tf.AddNode(0.0 + shift, 1.0, 1.0, 0.9, 1.8 * tauScale);
  tf.AddNode(0.2 + shift, 1.0, 0.6, 0.1, 0.3 * tauScale);
  tf.AddNode(1.4 + shift, 0.9, 0.1, 0.1, 2.4 * tauScale);
  tf.Finalize();
  return tf;
}

struct Scene
{
  std::shared_ptr<Mesh> M;
  std::vector<double> Scalars;
  bool CellScalars = false;
};

Scene MakeScene(const RawMesh& raw, bool cellScalars, bool withNaN)
{
  Scene s;
  s.M = BuildMesh(raw);
  s.CellScalars = cellScalars;
  const int64_t n = cellScalars ? s.M->NumTets : static_cast<int64_t>(raw.Points.size() / 3);
  s.Scalars.resize(n);
  for (int64_t i = 0; i < n; ++i)
  {
    const double* p = &raw.Points[3 * (cellScalars ? raw.Tets[4 * i] : i)];
    s.Scalars[i] = std::sin(1.9 * p[0]) * std::cos(1.1 * p[1]) + 0.5 * p[2];
  }
  if (withNaN)
  {
    for (int64_t i = 0; i < n; i += 37)
    {
      s.Scalars[i] = std::nan("");
    }
  }
  return s;
}

bool Setup(Renderer& r, const Scene& s)
{
  r.SetMesh(s.M);
  std::string error;
  return r.SetScalars(s.Scalars.data(), static_cast<int64_t>(s.Scalars.size()), s.CellScalars,
    &error);
}

/// A fresh renderer's Koyamada image: what every cached frame must equal bit for bit.
Image Reference(const Scene& s, const Camera& cam, const TransferFunction& tf, RenderOptions opt)
{
  Renderer r;
  TETSPAN_CHECK(Setup(r, s));
  opt.Method = Algorithm::Koyamada;
  opt.CrossingCacheBytes = 0;
  return Render(r, cam, tf, opt);
}

/// Renders tf, then each of `edits` on the same renderer and view; checks how each frame was made
/// and that each image is the reference.
void CheckSequence(const char* what, const Scene& s, const Camera& cam, RenderOptions opt,
  const std::vector<TransferFunction>& tfs)
{
  Renderer r;
  TETSPAN_CHECK(Setup(r, s));
  for (size_t k = 0; k < tfs.size(); ++k)
  {
    RenderStatistics st;
    const Image img = Render(r, cam, tfs[k], opt, &st);
    const char* expected = k == 0 ? "" : k == 1 ? "recorded" : "replayed";
    const double d = MaxDiff(img, Reference(s, cam, tfs[k], opt));
    if (st.CrossingCache != expected || d != 0.0)
    {
      std::fprintf(stderr, "%s, frame %zu: crossing cache '%s' (expected '%s'), max diff %g\n",
        what, k, st.CrossingCache.c_str(), expected, d);
    }
    TETSPAN_CHECK(st.CrossingCache == expected);
    TETSPAN_CHECK(d == 0.0);
    if (k > 0)
    {
      TETSPAN_CHECK(st.CrossingCacheBytes > 0);
      TETSPAN_CHECK(st.Intersections > 0 && st.Pixels > 0);
    }
  }
}
}

int main()
{
  const double lo[3] = { -1, -0.8, -0.7 }, hi[3] = { 1.1, 0.9, 0.8 };
  const double bounds[6] = { lo[0], hi[0], lo[1], hi[1], lo[2], hi[2] };
  // A U-shaped (non-convex) grid: two segments per pixel through the arms.
  auto keepU = [](int i, int j, int) { return !(i >= 2 && i <= 3 && j >= 2); };
  const RawMesh u = MakeBoxGrid(lo, hi, 6, 5, 4, keepU);
  const Camera parallel = Camera::Orbit(bounds, 15, 25, 5, 61, 47);
  const Camera perspective = Camera::Orbit(bounds, -20, 35, 10, 53, 41, 40.0);
  // Opaque, transparent and back: early termination before, after and as in the first frame.
  const std::vector<TransferFunction> edits = { RampTF(1.0), RampTF(4.0), RampTF(0.3, 0.2),
    RampTF(40.0, -0.1), RampTF(1.0) };

  for (SamplingMode mode : { SamplingMode::MidPoint, SamplingMode::Equidistant,
         SamplingMode::Exact })
  {
    for (int threads : { 1, 3 })
    {
      RenderOptions opt;
      opt.Sampling = mode;
      opt.SampleDistance = 0.05;
      opt.NumberOfThreads = threads;
      opt.EarlyRayTermination = 0.9;
      const std::string tag = std::string(SamplingModeName(mode)) + ", " +
        std::to_string(threads) + " threads";
      CheckSequence(("point scalars, " + tag).c_str(), MakeScene(u, false, false), parallel, opt,
        edits);
      CheckSequence(("cell scalars and NaN, " + tag).c_str(), MakeScene(u, true, true),
        perspective, opt, edits);
      opt.Method = Algorithm::MeltingCells; // any algorithm: the image is Koyamada's
      CheckSequence(("Melting Cells, NaN, " + tag).c_str(), MakeScene(u, false, true), perspective,
        opt, edits);
    }
  }

  const Scene scene = MakeScene(u, false, false);
  RenderOptions opt;
  opt.Sampling = SamplingMode::Exact;
  // Opaque geometry: a depth buffer halfway through the mesh, then another one.
  {
    std::vector<float> depth(static_cast<size_t>(parallel.Width) * parallel.Height);
    tetspan::Frame frame;
    ThreadPool pool(1);
    frame.Project(*scene.M, parallel, nullptr, pool);
    const double mid = 0.5 * (frame.DepthRange[0] + frame.DepthRange[1]);
    for (size_t p = 0; p < depth.size(); ++p)
    {
      depth[p] = static_cast<float>(p % 3 ? mid : mid + 0.3);
    }
    RenderOptions clip = opt;
    clip.MaxDepth = depth.data();
    CheckSequence("opaque geometry", scene, parallel, clip, edits);
    Renderer r;
    TETSPAN_CHECK(Setup(r, scene));
    Render(r, parallel, edits[0], clip);
    RenderStatistics s1, s2;
    Render(r, parallel, edits[1], clip, &s1);
    // The clipped rays are counted by the walk, not by the recording.
    TETSPAN_CHECK(s1.CrossingCache == "recorded" && s1.DepthClippedRays == 0);
    std::vector<float> other = depth;
    other[other.size() / 2] -= 0.2f;
    clip.MaxDepth = other.data();
    const Image moved = Render(r, parallel, edits[2], clip, &s2);
    TETSPAN_CHECK(s2.CrossingCache.empty()); // another depth buffer is another view
    TETSPAN_CHECK(MaxDiff(moved, Reference(scene, parallel, edits[2], clip)) == 0.0);
  }
  // Invalidation: camera, scalars, mesh.
  {
    Renderer r;
    TETSPAN_CHECK(Setup(r, scene));
    RenderStatistics st;
    Render(r, parallel, edits[0], opt);
    Render(r, parallel, edits[1], opt, &st);
    TETSPAN_CHECK(st.CrossingCache == "recorded");
    Render(r, parallel, edits[1], opt, &st); // the same scene again: replayed
    TETSPAN_CHECK(st.CrossingCache == "replayed");
    Camera moved = parallel;
    moved.Cx += 0.25;
    Render(r, moved, edits[2], opt, &st);
    TETSPAN_CHECK(st.CrossingCache.empty() && st.CrossingCacheBytes == 0);
    Render(r, moved, edits[3], opt, &st);
    TETSPAN_CHECK(st.CrossingCache == "recorded");
    Scene shifted = scene;
    for (double& v : shifted.Scalars)
    {
      v += 0.05;
    }
    std::string error;
    TETSPAN_CHECK(r.SetScalars(shifted.Scalars.data(), static_cast<int64_t>(shifted.Scalars.size()),
      false, &error));
    const Image img = Render(r, moved, edits[3], opt, &st);
    TETSPAN_CHECK(st.CrossingCache.empty());
    TETSPAN_CHECK(MaxDiff(img, Reference(shifted, moved, edits[3], opt)) == 0.0);
    r.SetMesh(scene.M);
    TETSPAN_CHECK(r.SetScalars(
      scene.Scalars.data(), static_cast<int64_t>(scene.Scalars.size()), false, &error));
    Render(r, moved, edits[3], opt, &st);
    TETSPAN_CHECK(st.CrossingCache.empty());
  }
  // Over the memory limit: nothing kept, the frame rendered as usual; disabled: never used.
  {
    for (int64_t limit : { int64_t(64), int64_t(0) })
    {
      Renderer r;
      TETSPAN_CHECK(Setup(r, scene));
      RenderOptions small = opt;
      small.CrossingCacheBytes = limit;
      RenderStatistics st;
      Render(r, parallel, edits[0], small);
      const Image img = Render(r, parallel, edits[1], small, &st);
      TETSPAN_CHECK(st.CrossingCache.empty() && st.CrossingCacheBytes == 0);
      TETSPAN_CHECK(st.Intersections > 0);
      TETSPAN_CHECK(MaxDiff(img, Reference(scene, parallel, edits[1], opt)) == 0.0);
      // The next edit of that view is still a right full frame.
      const Image again = Render(r, parallel, edits[2], small, &st);
      TETSPAN_CHECK(st.CrossingCache.empty() && st.Intersections > 0);
      TETSPAN_CHECK(MaxDiff(again, Reference(scene, parallel, edits[2], opt)) == 0.0);
    }
  }
  // Abort while recording or replaying: the frame reports it, nothing half-recorded is replayed.
  {
    Renderer r;
    TETSPAN_CHECK(Setup(r, scene));
    Render(r, parallel, edits[0], opt);
    RenderOptions stop = opt;
    stop.Progress = [](double) { return true; };
    RenderStatistics st;
    Render(r, parallel, edits[1], stop, &st);
    TETSPAN_CHECK(st.Aborted && st.CrossingCache.empty());
    Render(r, parallel, edits[2], opt, &st);
    TETSPAN_CHECK(st.CrossingCache == "recorded");
    Render(r, parallel, edits[3], stop, &st);
    TETSPAN_CHECK(st.Aborted && st.CrossingCache == "replayed");
    const Image img = Render(r, parallel, edits[3], opt, &st);
    TETSPAN_CHECK(st.CrossingCache == "replayed");
    TETSPAN_CHECK(MaxDiff(img, Reference(scene, parallel, edits[3], opt)) == 0.0);
  }
  return tetspan_test::TestResult("TestCoreCrossingCache");
}
