// SPDX-License-Identifier: BSD-3-Clause
// Melting Cells against Koyamada (the reference walk): the same image, to 1e-6 on the float RGBA
// (bit-identical in practice: MC's exits from a face's plane differ from Koyamada's per-pixel
// interpolation by rounding), for every sampling mode. Each comparison runs every variant of the
// equivalence harness (TetSpanSameImage.h) on fresh renderers, and checks Melting Cells' own
// counters on its two main variants (ray lists, and the memory variant of thesis 3.6.2,
// MeltingCells.SortedExternalCells), on
// - box meshes under random parallel and perspective views, point and cell scalars, NaN scalars,
//   a per-pixel depth limit, with and without early ray termination;
// - non-convex unions (U shape, ring) and an SPX-like jittered non-convex mesh with holes under
//   random views (several ray segments per pixel: external dependencies);
// - meshes with real visibility cycles: three interlocking tets (a cyclic overlap of three
//   separate components), a twisted curvilinear grid seen across its axis, a grid swept around
//   an oblique axis that has cycles at the thesis's V2 and V3 (the Delta Wing's case), where the
//   statistics must report cells in cycles;
// - 1, 2 and 3 threads, forced tilings and a LIFO queue: identical images;
// - a mesh where early termination ends all rays but those through a transparent column: tiles
//   walk those to the end (StragglerTiles) and the image is still Koyamada's;
// - a frame aborted inside a tile, then the next frame: the full image;
// - the four-pixel (AVX2) steps of MidPoint frames against the per-pixel ones: bit-identical
//   images and counters, with and without early termination, optical depths past the series
//   (the library's exp), scalars outside the transfer function's nodes, transfer functions of
//   three nodes (four-lane tables) and of eight with a jump (searched per lane), 1 and 2 threads;
// - caching: a transfer-function change reuses the whole visibility preprocessing, an image-size
//   change rebuilds only the image-dependent part, a view change rebuilds both;
// - the 3.6.2 variant gives the same counters as the ray lists, runs without falling back on
//   convex meshes and on the U shape and the ring, falls back (counted) on the interlocking
//   tets, needs no ray lists, and gives identical images for 1, 2 and 3 threads and every tiling.
#include "TetSpanCoreMeshes.h"
#include "TetSpanRenderer.h"
#include "TetSpanSameImage.h"
#include "TetSpanTestChecks.h"

#include <array>
#include <cstdio>
#include <random>
#include <string>

using namespace tetspan;
using namespace tetspan_test;

namespace
{
using Scene = SameImageScene;

Scene MakeScene(const RawMesh& raw, int field)
{
  Scene s;
  s.Mesh = BuildMesh(raw);
  const size_t n = raw.Points.size() / 3;
  s.Scalars.resize(n);
  for (size_t i = 0; i < n; ++i)
  {
    const double x = raw.Points[3 * i], y = raw.Points[3 * i + 1], z = raw.Points[3 * i + 2];
    s.Scalars[i] = field == 0 ? std::sin(1.7 * x) * std::cos(1.3 * y) + 0.4 * z : 0.3 * x - 0.2 * y;
  }
  return s;
}

TransferFunction ThreeNodeTF(double scale = 1.0)
{
  TransferFunction tf;
  tf.AddNode(-1.5, 0.0, 0.2, 1.0, 0.3 * scale);
  tf.AddNode(0.1, 1.0, 1.0, 0.0, 2.5 * scale);
  tf.AddNode(1.5, 1.0, 0.0, 0.2, 0.8 * scale);
  tf.Finalize();
  return tf;
}

/// The harness's comparison of every variant with Koyamada, with Melting Cells' two main
/// variants at hand: the ray lists (MC) and the 3.6.2 memory variant (Sec).
struct Comparison
{
  double MaxDiff = 0; ///< MC against Koyamada
  int64_t Differing = 0;
  RenderStatistics Koy, MC;
  double SecMaxDiff = 0; ///< the 3.6.2 variant against Koyamada
  int64_t SecDiffering = 0;
  RenderStatistics Sec;
  double Worst = 0; ///< every variant against Koyamada
};

/// Gives the renderer the scene's mesh and scalars.
void Load(Renderer& r, const Scene& scene)
{
  std::string error;
  r.SetMesh(scene.Mesh);
  TETSPAN_CHECK(r.SetScalars(scene.Scalars.data(), static_cast<int64_t>(scene.Scalars.size()),
    scene.CellScalars, &error));
}

/// Every variant against Koyamada, each on a fresh renderer (so that each frame's statistics are
/// its own).
Comparison Compare(const char* what, const Scene& scene, const Camera& cam,
  const TransferFunction& tf, const RenderOptions& opt)
{
  const SameImageResult all = CheckSameImageFresh(what, scene, cam, tf, opt);
  const VariantRun& mc = all.Get("MeltingCells");
  const VariantRun& sec = all.Get("MeltingCells/SortedExternalCells");
  Comparison c;
  c.Koy = all.Reference.Stats;
  c.MC = mc.Stats;
  c.MaxDiff = mc.Diff;
  c.Differing = mc.Differing;
  c.Sec = sec.Stats;
  c.SecMaxDiff = sec.Diff;
  c.SecDiffering = sec.Differing;
  c.Worst = all.Worst;
  TETSPAN_CHECK(c.MC.SecPasses == 0 && c.MC.SecFallbacks == 0);
  return c;
}

/// Melting Cells' counters against Koyamada's (the images are the harness's business): the
/// pixels always, the segments, intersections and samples when nothing terminates early.
void CheckEqual(const char* what, const Comparison& c, bool sameCounters)
{
  TETSPAN_CHECK(c.MC.Pixels == c.Koy.Pixels);
  TETSPAN_CHECK(c.Sec.Pixels == c.Koy.Pixels);
  TETSPAN_CHECK(c.Sec.SecPasses > 0 || c.Sec.SecFallbacks > 0 || c.Koy.Pixels == 0);
  if (c.Sec.SecFallbacks == 0)
  {
    TETSPAN_CHECK(c.Sec.ScreenBytes < c.MC.ScreenBytes); // no ray lists
  }
  if (sameCounters)
  {
    TETSPAN_CHECK(c.MC.RaySegments == c.Koy.RaySegments);
    TETSPAN_CHECK(c.MC.Intersections == c.Koy.Intersections);
    // MC takes a back face's exits from its plane (FaceInterpolator) where Koyamada
    // interpolates from its exit test's triangle (InterpolateExit): they agree to rounding, so a
    // step of zero length (a ray through a shared edge or vertex), which integrates nothing, may
    // count as a sample in one only. These meshes put many pixel centres on edges and vertices.
    auto samplesAgree = [&](int64_t samples) {
      const int64_t d = samples > c.Koy.Samples ? samples - c.Koy.Samples : c.Koy.Samples - samples;
      if (d != 0)
      {
        std::printf("%s: %lld of %lld samples differ from Koyamada's (zero-length steps)\n", what,
          static_cast<long long>(d), static_cast<long long>(c.Koy.Samples));
      }
      return d <= c.Koy.Samples / 200;
    };
    TETSPAN_CHECK(samplesAgree(c.MC.Samples));
    TETSPAN_CHECK(c.Sec.RaySegments == c.Koy.RaySegments);
    TETSPAN_CHECK(c.Sec.Intersections == c.Koy.Intersections);
    TETSPAN_CHECK(samplesAgree(c.Sec.Samples));
    TETSPAN_CHECK(c.Sec.SkippedOverlaps == c.Koy.SkippedOverlaps);
  }
}

const SamplingMode AllModes[3] = { SamplingMode::MidPoint, SamplingMode::Equidistant,
  SamplingMode::Exact };

RenderOptions Options(SamplingMode mode, double ert = 1.0, int threads = 1)
{
  RenderOptions opt;
  opt.Sampling = mode;
  opt.SampleDistance = 0.03;
  opt.EarlyRayTermination = ert;
  opt.NumberOfThreads = threads;
  return opt;
}

void Bounds(const RawMesh& raw, double b[6])
{
  b[0] = b[2] = b[4] = 1e300;
  b[1] = b[3] = b[5] = -1e300;
  for (size_t i = 0; i < raw.Points.size(); ++i)
  {
    const int k = static_cast<int>(i % 3);
    b[2 * k] = std::min(b[2 * k], raw.Points[i]);
    b[2 * k + 1] = std::max(b[2 * k + 1], raw.Points[i]);
  }
}

/// Three thin tets along the sides of a triangle, each rising from z = -1 to z = +1, so that A
/// covers B at their crossing, B covers C and C covers A: a cyclic overlap seen along z.
RawMesh MakeInterlockingTets()
{
  RawMesh m;
  const double pi = 3.14159265358979323846;
  double q[3][2];
  for (int k = 0; k < 3; ++k)
  {
    q[k][0] = std::cos(2 * pi * k / 3 + 0.3);
    q[k][1] = std::sin(2 * pi * k / 3 + 0.3);
  }
  const double w = 0.16, ext = 0.25;
  for (int k = 0; k < 3; ++k)
  {
    const double* a = q[k];
    const double* b = q[(k + 1) % 3];
    const double d[2] = { b[0] - a[0], b[1] - a[1] };
    const double len = std::hypot(d[0], d[1]);
    const double n[2] = { -d[1] / len, d[0] / len };
    auto at = [&](double t, double dn, double dz) {
      m.Points.push_back(a[0] + t * d[0] + dn * n[0]);
      m.Points.push_back(a[1] + t * d[1] + dn * n[1]);
      m.Points.push_back(-1.0 + 2.0 * t + dz);
    };
    const int64_t base = static_cast<int64_t>(m.Points.size() / 3);
    at(-ext, w, 0.0);
    at(-ext, -w, 0.0);
    at(1 + ext, 0.35 * w, w);
    at(1 + ext, -0.35 * w, -w);
    for (int v = 0; v < 4; ++v)
    {
      m.Tets.push_back(base + v);
    }
  }
  return m;
}

/// A curvilinear grid: the z-slices of an n x n x nz slab of height h rotated progressively about
/// z (by twist radians over the height), Kuhn-split into tets. With a strong twist per layer the
/// face dependencies have cycles for many views, as the thesis's Delta Wing had at V2 / V3.
RawMesh MakeTwistedGrid(int n, int nz, double twist, double h)
{
  const double lo[3] = { -1, -1, 0 }, hi[3] = { 1, 1, h };
  RawMesh m = MakeBox(lo, hi, n, n, nz);
  for (size_t i = 0; i < m.Points.size(); i += 3)
  {
    const double x = m.Points[i], y = m.Points[i + 1], z = m.Points[i + 2];
    const double a = twist * z / h;
    m.Points[i] = std::cos(a) * x - std::sin(a) * y;
    m.Points[i + 1] = std::sin(a) * x + std::cos(a) * y;
  }
  return m;
}

/// The Delta Wing's situation: a curvilinear grid swept around an axis that is oblique to the
/// thesis's views V2 and V3. An n x n x nl slab along x (length h) whose x-slices are rotated
/// about x by twist radians over the length, then the whole grid rotated about z by tilt
/// degrees; Kuhn-split into tets (the twist inverts none).
RawMesh MakeTiltedTwistedGrid(int n, int nl, double twist, double h, double tilt)
{
  const double lo[3] = { 0, -1, -1 }, hi[3] = { h, 1, 1 };
  RawMesh m = MakeBox(lo, hi, nl, n, n);
  const double t = tilt * 3.14159265358979323846 / 180.0;
  for (size_t i = 0; i < m.Points.size(); i += 3)
  {
    double* p = &m.Points[i];
    const double a = twist * p[0] / h;
    const double y = std::cos(a) * p[1] - std::sin(a) * p[2];
    const double z = std::sin(a) * p[1] + std::cos(a) * p[2];
    const double x = p[0];
    p[0] = std::cos(t) * x - std::sin(t) * y;
    p[1] = std::sin(t) * x + std::cos(t) * y;
    p[2] = z;
  }
  return m;
}

/// SPX-like: a jittered box grid with holes (non-convex, irregular cells).
RawMesh MakeJitteredHoles(int n, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<uint8_t> keep(n * n * n);
  for (auto& k : keep)
  {
    k = u(rng) > -0.5; // about a quarter of the cubes removed
  }
  const double lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 1 };
  RawMesh m = MakeBoxGrid(lo, hi, n, n, n,
    [&](int i, int j, int k) { return keep[(k * n + j) * n + i] != 0; });
  const double h = 2.0 / n;
  for (size_t i = 0; i < m.Points.size(); ++i)
  {
    m.Points[i] += 0.15 * h * u(rng);
  }
  return m;
}

/// Box meshes under random views, all sampling modes, parallel and perspective; and a grid in
/// axis views: pixel centres on vertices and edges, faces edge-on.
void TestBoxMeshes(std::mt19937& rng)
{
  std::uniform_real_distribution<double> angle(0.0, 360.0);
  const double lo[3] = { -1.0, -0.6, -0.8 }, hi[3] = { 1.1, 0.7, 0.9 };
  const RawMesh raw = MakeBox(lo, hi, 4, 3, 3);
  const Scene scene = MakeScene(raw, 0);
  double b[6];
  Bounds(raw, b);
  const TransferFunction tf = ThreeNodeTF();
  double worst = 0;
  int64_t differing = 0;
  for (int view = 0; view < 6; ++view)
  {
    const double th = angle(rng), ph = angle(rng), om = angle(rng);
    for (int persp = 0; persp < 2; ++persp)
    {
      const Camera cam = Camera::Orbit(b, th, ph, om, 53, 41, persp ? 35.0 : 0.0, 0.05);
      for (SamplingMode mode : AllModes)
      {
        const Comparison c = Compare("box", scene, cam, tf, Options(mode));
        CheckEqual("box", c, true);
        TETSPAN_CHECK(c.MC.CellsInCycles == 0);
        TETSPAN_CHECK(c.Sec.SecFallbacks == 0 && c.Sec.SecRecomputes == 1); // convex: one pass
        worst = std::max(worst, c.Worst);
        differing += c.Differing;
      }
    }
  }
  for (const auto& v : { std::array<double, 3>{ 0, 0, 0 }, std::array<double, 3>{ 0, 90, 0 },
         std::array<double, 3>{ 90, 0, 0 } })
  {
    const double gb[6] = { -2, 2, -2, 2, -2, 2 };
    const double glo[3] = { -2, -2, -2 }, ghi[3] = { 2, 2, 2 };
    const Scene grid = MakeScene(MakeBox(glo, ghi, 4, 4, 4), 1);
    Camera cam = Camera::Orbit(gb, v[0], v[1], v[2], 13, 13, 0.0, 0.0);
    cam.Fx = cam.Fy = 2.0;
    cam.Cx = cam.Cy = 6.5;
    for (SamplingMode mode : AllModes)
    {
      const Comparison c = Compare("axis-aligned grid", grid, cam, tf, Options(mode));
      CheckEqual("axis-aligned grid", c, true);
      TETSPAN_CHECK(c.Sec.SecFallbacks == 0);
      worst = std::max(worst, c.Worst);
      differing += c.Differing;
    }
  }
  std::printf("box meshes: max |variant - Koyamada| = %.3g, %lld values of MC differ\n", worst,
    static_cast<long long>(differing));
}

/// The box mesh of TestBoxMeshes and an oblique view of it.
struct BoxScene
{
  RawMesh Raw;
  Scene S;
  Camera Cam;
};
BoxScene MakeBoxScene()
{
  const double lo[3] = { -1.0, -0.6, -0.8 }, hi[3] = { 1.1, 0.7, 0.9 };
  BoxScene box;
  box.Raw = MakeBox(lo, hi, 4, 3, 3);
  box.S = MakeScene(box.Raw, 0);
  double b[6];
  Bounds(box.Raw, b);
  box.Cam = Camera::Orbit(b, 30, 40, 10, 64, 64);
  return box;
}

/// Early ray termination: MC skips the opaque pixels' samples, the image stays Koyamada's.
void TestEarlyRayTermination()
{
  const BoxScene box = MakeBoxScene();
  const TransferFunction dense = ThreeNodeTF(8.0);
  for (SamplingMode mode : AllModes)
  {
    const Comparison c =
      Compare("early ray termination", box.S, box.Cam, dense, Options(mode, 0.9));
    CheckEqual("early ray termination", c, false);
    TETSPAN_CHECK(c.MC.TerminatedRays == c.Koy.TerminatedRays);
    TETSPAN_CHECK(c.MC.TerminatedRays > 0);
    TETSPAN_CHECK(c.MC.SkippedOpaqueSamples > 0);
    // Cells behind opaque pixels only are not scan-converted at all (ray-list variant).
    TETSPAN_CHECK(c.MC.SkippedOpaqueCells > 0);
    TETSPAN_CHECK(c.Sec.SkippedOpaqueCells == 0);
    if (mode == SamplingMode::Exact)
    {
      std::printf("early termination at 0.9: %lld rays stopped, MC skipped %lld cells and %lld "
                  "of %lld cell-pixel integrations (Koyamada did %lld)\n",
        static_cast<long long>(c.MC.TerminatedRays),
        static_cast<long long>(c.MC.SkippedOpaqueCells),
        static_cast<long long>(c.MC.SkippedOpaqueSamples),
        static_cast<long long>(c.MC.SkippedOpaqueSamples + c.MC.Intersections),
        static_cast<long long>(c.Koy.Intersections));
    }
  }
}

/// Cell scalars, NaN scalars, a per-pixel depth limit.
void TestScalarsAndDepthLimit(std::mt19937& rng)
{
  const BoxScene box = MakeBoxScene();
  const Scene& scene = box.S;
  const Camera& cam = box.Cam;
  const TransferFunction tf = ThreeNodeTF();
  Scene cells = scene;
  cells.CellScalars = true;
  cells.Scalars.resize(scene.Mesh->NumTets);
  for (int64_t t = 0; t < scene.Mesh->NumTets; ++t)
  {
    cells.Scalars[t] = std::sin(0.37 * t);
  }
  Scene nan = scene;
  for (size_t i = 0; i < nan.Scalars.size(); i += 7)
  {
    nan.Scalars[i] = std::numeric_limits<double>::quiet_NaN();
  }
  std::vector<float> depth(static_cast<size_t>(cam.Width) * cam.Height);
  {
    // Depth limits inside the mesh's depth range: some rays clipped in a cell, some before.
    double o[3], d[3];
    cam.PixelRay(cam.Width / 2.0, cam.Height / 2.0, o, d);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    // The depth of the mesh centre is about |o| along the view for Orbit cameras.
    const double centre = std::sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
    for (float& z : depth)
    {
      z = static_cast<float>(centre + 1.6 * (u(rng) - 0.5));
    }
  }
  for (SamplingMode mode : AllModes)
  {
    CheckEqual("cell scalars", Compare("cell scalars", cells, cam, tf, Options(mode)), true);
    CheckEqual("NaN scalars", Compare("NaN scalars", nan, cam, tf, Options(mode)), true);
    RenderOptions clip = Options(mode);
    clip.MaxDepth = depth.data();
    const Comparison c = Compare("depth limit", scene, cam, tf, clip);
    CheckEqual("depth limit", c, true);
    TETSPAN_CHECK(c.MC.DepthClippedRays == c.Koy.DepthClippedRays);
    TETSPAN_CHECK(c.MC.DepthClippedRays > 0);
  }
}

/// Non-convex unions: U shape and ring; SPX-like jittered mesh with holes.
void TestNonConvex(std::mt19937& rng)
{
  std::uniform_real_distribution<double> angle(0.0, 360.0);
  const double glo[3] = { 0, 0, 0 }, ghi[3] = { 5, 5, 5 };
  auto keepU = [](int i, int j, int) { return !(i == 2 && j >= 1); };
  auto keepRing = [](int i, int, int k) { return !(i >= 1 && i <= 3 && k >= 1 && k <= 3); };
  const RawMesh shapes[3] = { MakeBoxGrid(glo, ghi, 5, 5, 5, keepU),
    MakeBoxGrid(glo, ghi, 5, 5, 5, keepRing), MakeJitteredHoles(6, 7) };
  const char* names[3] = { "U shape", "ring", "jittered with holes" };
  const TransferFunction tf = ThreeNodeTF(0.5);
  for (int s = 0; s < 3; ++s)
  {
    const Scene scene = MakeScene(shapes[s], 0);
    double b[6];
    Bounds(shapes[s], b);
    double worst = 0;
    int64_t extra = 0, fallbacks = 0, recomputes = 0;
    for (int view = 0; view < 8; ++view)
    {
      const double th = view < 2 ? 0.0 : angle(rng);
      const double ph = view == 1 ? 90.0 : (view < 2 ? 0.0 : angle(rng));
      const double om = view < 2 ? 0.0 : angle(rng);
      const Camera cam = Camera::Orbit(b, th, ph, om, 47, 43, view % 3 == 2 ? 30.0 : 0.0, 0.03);
      const Comparison c = Compare(names[s], scene, cam, tf, Options(AllModes[view % 3]));
      CheckEqual(names[s], c, true);
      worst = std::max(worst, c.Worst);
      extra += c.MC.RaySegments - c.MC.Pixels;
      fallbacks += c.Sec.SecFallbacks;
      recomputes += c.Sec.SecRecomputes;
    }
    std::printf("%s: max |variant - Koyamada| = %.3g, %lld extra ray segments; "
                "3.6.2: %lld next-entry passes, %lld of 8 frames fell back\n",
      names[s], worst, static_cast<long long>(extra), static_cast<long long>(recomputes),
      static_cast<long long>(fallbacks));
    TETSPAN_CHECK(extra > 0);
    if (s < 2)
    {
      TETSPAN_CHECK(fallbacks == 0); // unions of boxes: re-entries ordered by the recomputations
    }
  }
}

/// Three interlocking tets seen along z: a cyclic overlap of separate components.
void TestInterlockingTets()
{
  const TransferFunction tf = ThreeNodeTF(0.7);
  const RawMesh tets = MakeInterlockingTets();
  const Scene scene = MakeScene(tets, 1);
  double b[6];
  Bounds(tets, b);
  int64_t forced = 0;
  for (SamplingMode mode : AllModes)
  {
    const Camera cam = Camera::Orbit(b, 0, 0, 0, 120, 120, 0.0, 0.05);
    const Comparison c = Compare("interlocking tets", scene, cam, tf, Options(mode));
    forced += c.MC.ForcedCells + c.Sec.ForcedCells;
    CheckEqual("interlocking tets", c, true);
    TETSPAN_CHECK(c.MC.CellsInCycles == 3);
    TETSPAN_CHECK(c.Sec.SecFallbacks == 1); // the three front faces overlap cyclically
    if (mode == SamplingMode::Exact)
    {
      std::printf("interlocking tets: %lld cells in cycles, %lld ray segments over %lld pixels\n",
        static_cast<long long>(c.MC.CellsInCycles), static_cast<long long>(c.MC.RaySegments),
        static_cast<long long>(c.MC.Pixels));
    }
  }
  TETSPAN_CHECK(forced > 0);
}

/// A twisted curvilinear grid (0.75 rad per layer, no inverted tet) seen across its axis and
/// from views where its face dependencies are cyclic.
void TestTwistedGrid()
{
  const TransferFunction tf = ThreeNodeTF(0.7);
  const RawMesh twisted = MakeTwistedGrid(4, 4, 3.0, 0.5);
  const Scene ts = MakeScene(twisted, 0);
  const double tb[6] = { -1.5, 1.5, -1.5, 1.5, 0, 0.5 };
  int64_t cycles = 0;
  for (const auto& v : { std::array<double, 3>{ 0, 90, 0 }, std::array<double, 3>{ 90, 0, 0 },
         std::array<double, 3>{ 359, 335.7, 46.1 }, std::array<double, 3>{ 329, 164.6, 155.1 },
         std::array<double, 3>{ 289, 33.4, 186.5 } })
  {
    for (SamplingMode mode : AllModes)
    {
      const Camera cam = Camera::Orbit(tb, v[0], v[1], v[2], 80, 80, 0.0, 0.03);
      for (int threads : { 1, 2 })
      {
        const Comparison c = Compare("twisted grid", ts, cam, tf, Options(mode, 1.0, threads));
        CheckEqual("twisted grid", c, true);
        if (mode == SamplingMode::Exact && threads == 1)
        {
          std::printf("twisted grid view (%g,%g,%g): %lld cells in cycles, max diff %.3g; "
                      "3.6.2: %lld cells in cycles, %lld fallbacks\n",
            v[0], v[1], v[2], static_cast<long long>(c.MC.CellsInCycles), c.MaxDiff,
            static_cast<long long>(c.Sec.CellsInCycles),
            static_cast<long long>(c.Sec.SecFallbacks));
        }
        cycles += c.MC.CellsInCycles;
      }
    }
  }
  TETSPAN_CHECK(cycles > 0);
}

/// Swept around an oblique axis, the grid has cycles exactly at V2 = (0,90,0) and
/// V3 = (90,0,0), the views at which the thesis could not render the Delta Wing.
void TestSweptGrid()
{
  const TransferFunction tf = ThreeNodeTF(0.7);
  const RawMesh swept = MakeTiltedTwistedGrid(4, 6, 6.0, 1.5, 30.0);
  const Scene ss = MakeScene(swept, 0);
  const Scene unswept = MakeScene(MakeTiltedTwistedGrid(4, 6, 0.0, 1.5, 30.0), 0);
  TETSPAN_CHECK(ss.Mesh->FlippedTets == unswept.Mesh->FlippedTets); // no tet inverted by the twist
  double sb[6];
  Bounds(swept, sb);
  for (const auto& v : { std::array<double, 3>{ 0, 90, 0 }, std::array<double, 3>{ 90, 0, 0 } })
  {
    int64_t viewCycles = 0;
    for (SamplingMode mode : AllModes)
    {
      const Camera cam = Camera::Orbit(sb, v[0], v[1], v[2], 80, 80, 0.0, 0.03);
      for (int threads : { 1, 2 })
      {
        const Comparison c = Compare("swept grid", ss, cam, tf, Options(mode, 1.0, threads));
        CheckEqual("swept grid", c, true);
        viewCycles += c.MC.CellsInCycles;
        if (mode == SamplingMode::Exact && threads == 1)
        {
          std::printf("swept grid view (%g,%g,%g): %lld cells in cycles, max diff %.3g; "
                      "3.6.2: %lld fallbacks\n",
            v[0], v[1], v[2], static_cast<long long>(c.MC.CellsInCycles), c.MaxDiff,
            static_cast<long long>(c.Sec.SecFallbacks));
        }
      }
    }
    TETSPAN_CHECK(viewCycles > 0);
  }
}

/// Threads, tilings and queue disciplines, with and without the 3.6.2 variant: Koyamada's image,
/// and bit-identical images for every setting.
void TestThreadsTilingsQueues()
{
  const RawMesh raw = MakeJitteredHoles(7, 11);
  const Scene scene = MakeScene(raw, 0);
  double b[6];
  Bounds(raw, b);
  const TransferFunction tf = ThreeNodeTF();
  const Camera cam = Camera::Orbit(b, 25, 65, 15, 71, 59, 0.0, 0.03);
  Renderer r;
  Load(r, scene);
  RenderOptions opt = Options(SamplingMode::Exact);
  opt.Method = Algorithm::Koyamada;
  const Image ref = Render(r, cam, tf, opt);
  opt.Method = Algorithm::MeltingCells;
  for (int sec = 0; sec < 2; ++sec)
  {
    Image first; // each pixel composites its own ray in depth order: the same bits every time
    for (int lifo = 0; lifo < 2; ++lifo)
    {
      for (int rows : { 0, 1, 5, 16 })
      {
        for (int threads : { 1, 2, 3 })
        {
          opt.MeltingCells.Lifo = lifo != 0;
          opt.MeltingCells.TileRows = rows;
          opt.NumberOfThreads = threads;
          opt.MeltingCells.SortedExternalCells = sec != 0;
          RenderStatistics st;
          const Image img = Render(r, cam, tf, opt, &st);
          char what[96];
          std::snprintf(what, sizeof(what), "%d threads, tile rows %d, %s%s", threads, rows,
            lifo ? "LIFO" : "FIFO", sec ? ", 3.6.2" : "");
          CheckAgainstKoyamada(what, ref, img);
          if (first.RGBA.empty())
          {
            first = img;
          }
          const double d = MaxDiff(first, img);
          if (d != 0.0)
          {
            std::fprintf(stderr, "%s: differs from the first tiling by %g\n", what, d);
          }
          TETSPAN_CHECK(d == 0.0);
          TETSPAN_CHECK(st.PeakQueue > 0);
        }
      }
    }
  }
}

/// Stragglers: early termination ends every ray but those through a transparent column, and
/// the tiles walk those instead of melting the cells behind the opaque rays.
void TestStragglers()
{
  const double lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 1 };
  const RawMesh raw = MakeBox(lo, hi, 12, 12, 30);
  Scene scene = MakeScene(raw, 0);
  for (size_t q = 0; q < scene.Scalars.size(); ++q)
  {
    const double x = raw.Points[3 * q], y = raw.Points[3 * q + 1];
    scene.Scalars[q] = x * x + y * y < 0.1 ? 0.0 : 1.0 + 0.2 * raw.Points[3 * q + 2];
  }
  TransferFunction tf;
  tf.AddNode(0.0, 0.2, 0.4, 1.0, 0.05);
  tf.AddNode(0.5, 1.0, 0.5, 0.0, 60.0);
  tf.AddNode(1.3, 1.0, 1.0, 1.0, 90.0);
  tf.Finalize();
  double b[6];
  Bounds(raw, b);
  int64_t stragglers = 0;
  for (SamplingMode mode : AllModes)
  {
    for (int threads : { 1, 2 })
    {
      // Looking down the column (along z), slightly tilted.
      const Camera cam = Camera::Orbit(b, 3, 4, 0, 96, 80);
      const Comparison c = Compare("stragglers", scene, cam, tf, Options(mode, 0.99, threads));
      stragglers += c.MC.StragglerTiles + c.Sec.StragglerTiles;
      CheckEqual("stragglers", c, false);
      TETSPAN_CHECK(c.MC.TerminatedRays == c.Koy.TerminatedRays && c.MC.TerminatedRays > 0);
      TETSPAN_CHECK(c.MC.SkippedOpaqueCells > 0);
    }
  }
  std::printf("stragglers: %lld tiles walked their last rays\n",
    static_cast<long long>(stragglers));
  TETSPAN_CHECK(stragglers > 0);
}

/// An aborted frame (inside a tile: its pixel states are left mid-ray) and the frames after
/// it: the next frame of the same renderer is the full image.
void TestAbortedFrame()
{
  const double lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 1 };
  const RawMesh raw = MakeBox(lo, hi, 18, 18, 18); // 29 160 tets: the abort check comes inside
  const Scene scene = MakeScene(raw, 0);
  double b[6];
  Bounds(raw, b);
  const TransferFunction tf = ThreeNodeTF();
  const Camera cam = Camera::Orbit(b, 25, 35, 5, 90, 70);
  for (SamplingMode mode : { SamplingMode::MidPoint, SamplingMode::Exact })
  {
    RenderOptions opt = Options(mode);
    opt.Method = Algorithm::MeltingCells;
    Renderer fresh, r;
    Load(fresh, scene);
    Load(r, scene);
    const Image ref = Render(fresh, cam, tf, opt);
    RenderOptions stop = opt;
    stop.Progress = [](double) { return true; };
    RenderStatistics st;
    Render(r, cam, tf, stop, &st);
    TETSPAN_CHECK(st.Aborted);
    const Image after = Render(r, cam, tf, opt, &st);
    TETSPAN_CHECK(!st.Aborted && MaxDiff(ref, after) == 0.0);
  }
}

/// Eight-pixel (AVX-512) and four-pixel (AVX2) steps against per-pixel steps, MidPoint and
/// Exact: the same operations, so the same bits. The transfer functions give Exact's thin pieces
/// on lanes and every other lane kind: segments outside the nodes, across nodes and a jump, thick
/// pieces, tables of up to five nodes and longer searches.
void TestVectorSteps()
{
  std::printf("vector steps: %s\n",
    MeltingCellsHasWideVectorSteps() ? "AVX-512 and AVX2"
                                     : (MeltingCellsHasVectorSteps() ? "AVX2" : "not available"));
  const RawMesh raw = MakeJitteredHoles(9, 5);
  const Scene scene = MakeScene(raw, 0);
  double b[6];
  Bounds(raw, b);
  Renderer r;
  Load(r, scene);
  // Nodes inside the scalar range (scalars outside them), and depths past the series' range.
  TransferFunction narrow;
  narrow.AddNode(-0.6, 0.1, 0.5, 1.0, 4.0);
  narrow.AddNode(0.2, 1.0, 0.3, 0.0, 40.0);
  narrow.AddNode(0.7, 0.2, 1.0, 0.4, 0.0);
  narrow.Finalize();
  // More nodes than the four-lane tables hold (each lane's piece searched), and a jump.
  TransferFunction many;
  for (int q = 0; q < 7; ++q)
  {
    many.AddNode(-1.2 + 0.35 * q, 0.1 * q, 1.0 - 0.1 * q, 0.5, q == 3 ? 30.0 : 0.4 * q);
  }
  many.AddNode(-1.2 + 0.35 * 3, 0.0, 0.0, 1.0, 0.0);
  many.Finalize();
  int cases = 0;
  int64_t terminated = 0;
  for (const TransferFunction& tf : { ThreeNodeTF(), ThreeNodeTF(25.0), narrow, many })
  {
    for (double ert : { 0.99, 2.0 })
    {
      for (int variant = 0; variant < 4; ++variant)
      {
        const int threads = 1 + variant % 2;
        const SamplingMode mode = variant < 2 ? SamplingMode::MidPoint : SamplingMode::Exact;
        const Camera cam = Camera::Orbit(b, 35, 20 + 40 * (cases % 7), 10, 83, 61);
        RenderOptions opt = Options(mode, ert, threads);
        opt.Method = Algorithm::MeltingCells;
        RenderStatistics sw, sv, ss;
        opt.MeltingCells.Vectorized = true;
        const Image wide = Render(r, cam, tf, opt, &sw);
        opt.MeltingCells.Avx512 = false;
        const Image vec = Render(r, cam, tf, opt, &sv);
        opt.MeltingCells.Vectorized = false;
        const Image one = Render(r, cam, tf, opt, &ss);
        TETSPAN_CHECK(MaxDiff(vec, one) == 0.0 && MaxDiff(wide, one) == 0.0);
        for (const RenderStatistics* s : { &sw, &sv })
        {
          TETSPAN_CHECK(s->Intersections == ss.Intersections && s->Samples == ss.Samples);
          TETSPAN_CHECK(
            s->TerminatedRays == ss.TerminatedRays && s->PeakQueue == ss.PeakQueue);
          TETSPAN_CHECK(s->KoyamadaCells == ss.KoyamadaCells); // no pixel left to the final walk
          TETSPAN_CHECK(s->SkippedOpaqueSamples == ss.SkippedOpaqueSamples &&
            s->SkippedOpaqueCells == ss.SkippedOpaqueCells);
        }
        TETSPAN_CHECK(sv.Intersections > 0);
        // The kernels ran where the processor has them (eight lanes unless told not to); the
        // scalar steps never do.
        TETSPAN_CHECK(ss.VectorIntersections == 0 &&
          (sv.VectorIntersections > 0) == MeltingCellsHasVectorSteps());
        TETSPAN_CHECK(sv.WideVectorIntersections == 0 && ss.WideVectorIntersections == 0 &&
          sw.VectorIntersections == sv.VectorIntersections &&
          (sw.WideVectorIntersections == sw.VectorIntersections) ==
            MeltingCellsHasWideVectorSteps() &&
          (sw.WideVectorIntersections > 0) == MeltingCellsHasWideVectorSteps());
        terminated += sv.TerminatedRays;
        ++cases;
      }
    }
  }
  TETSPAN_CHECK(terminated > 0);
}

/// Lattices whose vertices project onto pixel centres (sheared, seen along z): their edges
/// pass through pixel centres, so the fill rule's ties decide the spans of most faces, in
/// boxes of one to three vectors of four columns (spacing 1 and 3: 4 and 12 pixels): the
/// four-pixel steps against the per-pixel ones, and against Koyamada.
void TestVectorStepsOnLattices()
{
  // boxes of one to three vectors of four columns (spacing 1 and 3: 4 and 12 pixels).
  for (int spacing : { 1, 3 })
  {
    const double lo[3] = { 0, 0, 0 }, hi[3] = { 4.0 * spacing, 4.0 * spacing, 4.0 * spacing };
    RawMesh lattice = MakeBoxGrid(lo, hi, 4, 4, 4, [](int, int, int) { return true; });
    for (size_t p = 0; p < lattice.Points.size(); p += 3)
    {
      lattice.Points[p] += 0.25 * lattice.Points[p + 2];
      lattice.Points[p + 1] += 0.5 * lattice.Points[p + 2];
    }
    Renderer onLattice;
    Load(onLattice, MakeScene(lattice, 0));
    Camera aligned;
    aligned.Width = 20 * spacing + 2;
    aligned.Height = 24 * spacing + 2;
    aligned.Fx = aligned.Fy = 4.0; // pixels per unit: world (x, y) at centre (4x, 4y)
    aligned.Cx = aligned.Cy = 0.5;
    aligned.EyeFromWorld[11] = -10.0 * spacing;
    RenderOptions opt = Options(SamplingMode::MidPoint, 2.0, 1);
    opt.Method = Algorithm::MeltingCells;
    RenderStatistics sv, ss;
    opt.MeltingCells.Vectorized = true;
    const Image vec = Render(onLattice, aligned, ThreeNodeTF(), opt, &sv);
    opt.MeltingCells.Avx512 = false;
    const Image four = Render(onLattice, aligned, ThreeNodeTF(), opt);
    opt.MeltingCells.Vectorized = false;
    const Image one = Render(onLattice, aligned, ThreeNodeTF(), opt, &ss);
    TETSPAN_CHECK(MaxDiff(vec, one) == 0.0 && MaxDiff(four, one) == 0.0);
    TETSPAN_CHECK(sv.Intersections == ss.Intersections && sv.Intersections > 0);
    TETSPAN_CHECK(sv.KoyamadaCells == ss.KoyamadaCells && sv.PeakQueue == ss.PeakQueue);
    opt.Method = Algorithm::Koyamada;
    CheckAgainstKoyamada("lattice", Render(onLattice, aligned, ThreeNodeTF(), opt), vec);
  }
}

/// Caching of the visibility preprocessing: a transfer-function or scalar change rebuilds
/// nothing, an image-size change the image part, a view change both; every frame exact.
void TestPreprocessingCache()
{
  const double lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 1 };
  const RawMesh raw =
    MakeBoxGrid(lo, hi, 6, 6, 6, [](int i, int, int k) { return i != 3 || k < 2; });
  const Scene scene = MakeScene(raw, 0);
  double b[6];
  Bounds(raw, b);
  Renderer r;
  Load(r, scene);
  RenderOptions opt = Options(SamplingMode::Exact);
  opt.Method = Algorithm::MeltingCells;
  opt.CrossingCacheBytes = 0; // MC's own caches: the crossing cache would take the TF change
  const Camera cam = Camera::Orbit(b, 20, 30, 40, 64, 48);
  RenderStatistics s1, s2, s3, s4, s5;
  Render(r, cam, ThreeNodeTF(), opt, &s1);
  TETSPAN_CHECK(s1.ViewBuilds == 1 && s1.ImageBuilds == 1);
  TETSPAN_CHECK(s1.TimePreprocessing > 0);
  // Transfer function only: nothing rebuilt, no preprocessing time.
  const TransferFunction tf2 = ThreeNodeTF(3.0);
  const Image img2 = Render(r, cam, tf2, opt, &s2);
  TETSPAN_CHECK(s2.ViewBuilds == 0 && s2.ImageBuilds == 0);
  TETSPAN_CHECK(s2.TimePreprocessing == 0.0 && s2.TimeRayGeneration == 0.0);
  // The cached frame is still exact.
  RenderOptions k = opt;
  k.Method = Algorithm::Koyamada;
  CheckAgainstKoyamada("cached frame", Render(r, cam, tf2, k), img2);
  // New scalars: still nothing rebuilt (the fragments' entry scalars are refreshed).
  std::vector<double> other(scene.Scalars.size());
  for (size_t i = 0; i < other.size(); ++i)
  {
    other[i] = std::cos(3.0 * raw.Points[3 * i]);
  }
  std::string error;
  TETSPAN_CHECK(r.SetScalars(other.data(), static_cast<int64_t>(other.size()), false, &error));
  const Image img3 = Render(r, cam, tf2, opt, &s5);
  TETSPAN_CHECK(s5.ViewBuilds == 0 && s5.ImageBuilds == 0);
  CheckAgainstKoyamada("new scalars", Render(r, cam, tf2, k), img3);
  // Image size only: the face orientations are kept, the image part is rebuilt.
  const Camera big = Camera::Orbit(b, 20, 30, 40, 97, 71);
  const Image img4 = Render(r, big, tf2, opt, &s3);
  TETSPAN_CHECK(s3.ViewBuilds == 0 && s3.ImageBuilds == 1);
  CheckAgainstKoyamada("new image size", Render(r, big, tf2, k), img4);
  // New view: everything rebuilt.
  const Camera turned = Camera::Orbit(b, 21, 30, 40, 97, 71);
  Render(r, turned, tf2, opt, &s4);
  TETSPAN_CHECK(s4.ViewBuilds == 1 && s4.ImageBuilds == 1);
  std::printf("cache: T_Pre first frame %.3g ms, TF change %.3g ms, resize %.3g ms, new view "
              "%.3g ms\n",
    1e3 * s1.TimePreprocessing, 1e3 * s2.TimePreprocessing, 1e3 * s3.TimePreprocessing,
    1e3 * s4.TimePreprocessing);
}

} // namespace

int main()
{
  std::mt19937 rng(2024); // the random views and depth limits of the first four tests, in order
  TestBoxMeshes(rng);
  TestEarlyRayTermination();
  TestScalarsAndDepthLimit(rng);
  TestNonConvex(rng);
  TestInterlockingTets();
  TestTwistedGrid();
  TestSweptGrid();
  TestThreadsTilingsQueues();
  TestStragglers();
  TestAbortedFrame();
  TestVectorSteps();
  TestVectorStepsOnLattices();
  TestPreprocessingCache();
  return tetspan_test::TestResult("TestCoreMeltingCells");
}
