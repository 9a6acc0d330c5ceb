// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer harness over the VTK-free renderer core. The input bytes are decoded into a
// small tet mesh (a Kuhn-split box grid of 1-3 cells per axis with jittered interior points,
// optionally with cells removed, tets flipped or a point / scalar made non-finite), point or
// cell scalars, a camera (random angles or exact axis views, parallel or perspective, 1..32
// pixels), a transfer function (2-5 nodes) and render options. Invariants, for every algorithm
// and memory variant of the equivalence harness (TetSpanSameImage.h): no crash (ASan/UBSan),
// Render succeeds (or fails with a message for all of them alike), alpha in [0, 1], no NaN/Inf,
// colour >= 0, and the image equals Koyamada's within 1e-6, rendered by the algorithm asked for
// (by Koyamada's walk only where a mesh point is behind the eye: PointAtOrBehindEye).
// A violated invariant calls abort(), which libFuzzer reports with the input that caused it.
//
// Built two ways: with clang -fsanitize=fuzzer as TetSpanFuzzRenderer (scripts/run-sanitizers.sh
// runs it for a bounded time), and with any compiler as TetSpanFuzzReplay (TetSpanFuzzReplay.cxx),
// which replays the corpus and a deterministic batch of random inputs under ctest.
#include "TetSpanCoreMeshes.h"
#include "TetSpanRenderer.h"
#include "TetSpanSameImage.h"
#include "TetSpanScene.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace
{
using namespace tetspan;

class Bytes
{
public:
  Bytes(const uint8_t* data, size_t size)
    : Data(data)
    , Size(size)
  {
  }
  uint8_t U8()
  {
    return this->Pos < this->Size ? this->Data[this->Pos++] : 0;
  }
  uint16_t U16() { return static_cast<uint16_t>(this->U8() | (this->U8() << 8)); }
  /// Uniform in [lo, hi].
  double Real(double lo, double hi) { return lo + (hi - lo) * (this->U16() / 65535.0); }
  int Int(int lo, int hi) { return lo + this->U8() % (hi - lo + 1); }

private:
  const uint8_t* Data;
  size_t Size;
  size_t Pos = 0;
};

/**
 * Whether a perspective camera has a mesh point (world coordinates) at or behind its near plane.
 * A wide view with a negative margin puts the eye inside the mesh's bounding sphere, sometimes
 * inside the mesh: the renderer then starts every ray at the eye with Koyamada's walk, whatever
 * algorithm was asked for (TetSpanRenderer.cxx), so the harness accepts that fallback there.
 * Points of tets the mesh drops count too: the fallback is allowed there, not required.
 */
bool PointAtOrBehindEye(const Camera& cam, const std::vector<double>& points)
{
  if (!cam.Perspective)
  {
    return false;
  }
  const double* row = cam.EyeFromWorld + 8;
  for (size_t p = 0; p + 2 < points.size(); p += 3)
  {
    const double depth =
      -(row[0] * points[p] + row[1] * points[p + 1] + row[2] * points[p + 2] + row[3]);
    if (std::isfinite(depth) && depth <= cam.NearDepth)
    {
      return true;
    }
  }
  return false;
}

[[noreturn]] void Fail(const char* what, Algorithm a, double value)
{
  std::fprintf(stderr, "TetSpanFuzzRenderer: invariant violated: %s (algorithm %s, value %.9g)\n",
    what, AlgorithmName(a), value);
  std::fflush(stderr);
  std::abort();
}
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  Bytes in(data, size);
  // Mesh: (nx, ny, nz) in 1..3, jittered interior points.
  const int nx = in.Int(1, 3), ny = in.Int(1, 3), nz = in.Int(1, 3);
  // Interior points move by at most 0.12 cell per axis, so no Kuhn tet folds over (two vertices
  // approach by at most 0.42 < 0.577, the smallest altitude): a folded mesh has no defined image,
  // and the object-space Melting Cells cannot agree with the ray casters on one.
  const double jitter = in.Real(0.0, 0.12);
  const int px = nx + 1, py = ny + 1, pz = nz + 1;
  // The jitter of every point is read first (the decoding order of the corpus), then the flags.
  std::vector<double> offsets;
  offsets.reserve(3 * px * py * pz);
  for (int k = 0; k < pz; ++k)
    for (int j = 0; j < py; ++j)
      for (int i = 0; i < px; ++i)
      {
        const int idx[3] = { i, j, k }, n[3] = { nx, ny, nz };
        for (int c = 0; c < 3; ++c)
        {
          const bool interior = idx[c] > 0 && idx[c] < n[c];
          offsets.push_back(interior ? in.Real(-jitter, jitter) : 0.0);
        }
      }
  const uint8_t flags = in.U8();
  const uint16_t removeMask = in.U16(); // bit c: remove cell c (of the first 16)
  // The core tests' Kuhn-split grid with integer vertex coordinates, then the jitter.
  const double lo[3] = { 0, 0, 0 }, hi[3] = { double(nx), double(ny), double(nz) };
  tetspan_test::RawMesh grid = tetspan_test::MakeBoxGrid(lo, hi, nx, ny, nz,
    [&](int i, int j, int k) {
      const int cell = i + nx * (j + ny * k);
      return !((flags & 1) && cell < 16 && ((removeMask >> cell) & 1));
    });
  std::vector<double>& points = grid.Points;
  for (size_t q = 0; q < points.size(); ++q)
  {
    points[q] += offsets[q];
  }
  std::vector<int64_t>& tets = grid.Tets;
  if (tets.empty())
  {
    return 0;
  }
  const int64_t numPoints = static_cast<int64_t>(points.size() / 3);
  const int64_t numTets = static_cast<int64_t>(tets.size() / 4);
  if (flags & 2)
  {
    // Flip some tets.
    const int every = in.Int(1, 7);
    for (int64_t t = 0; t < numTets; t += every)
    {
      std::swap(tets[4 * t], tets[4 * t + 1]);
    }
  }
  if (flags & 4)
  {
    // A non-finite point coordinate.
    const int64_t p = in.U8() % numPoints;
    points[3 * p + in.Int(0, 2)] =
      (flags & 8) ? std::numeric_limits<double>::quiet_NaN()
                  : std::numeric_limits<double>::infinity();
  }
  const double scale = (flags & 16) ? std::pow(10.0, in.Real(-4.0, 4.0)) : 1.0;
  const double shift = (flags & 32) ? std::pow(10.0, in.Real(0.0, 7.0)) : 0.0;
  for (double& v : points)
  {
    v = v * scale + shift;
  }
  auto mesh = std::make_shared<Mesh>();
  std::string error;
  if (!mesh->Build(points.data(), numPoints, tets.data(), numTets, nullptr, nullptr, 1, &error))
  {
    if (error.empty())
    {
      Fail("Mesh::Build failed without a message", Algorithm::Koyamada, 0);
    }
    return 0;
  }
  // Scalars.
  const bool cellScalars = (flags & 64) != 0;
  std::vector<double> scalars(cellScalars ? numTets : numPoints);
  for (double& s : scalars)
  {
    s = in.Real(-0.2, 1.2);
  }
  if (flags & 128)
  {
    const uint8_t which = in.U8();
    const bool nan = (which & 1) != 0;
    scalars[which % scalars.size()] = nan ? std::numeric_limits<double>::quiet_NaN()
                                                  : ((which & 2) ? 1 : -1) *
        std::numeric_limits<double>::infinity();
  }
  Renderer renderer;
  renderer.SetMesh(mesh);
  if (!renderer.SetScalars(
        scalars.data(), static_cast<int64_t>(scalars.size()), cellScalars, &error))
  {
    Fail("SetScalars refused matching scalars", Algorithm::Koyamada, 0);
  }
  // Camera around the finite bounding box of the transformed grid.
  double b[6] = { mesh->Bounds[0] + mesh->Origin[0], mesh->Bounds[1] + mesh->Origin[0],
    mesh->Bounds[2] + mesh->Origin[1], mesh->Bounds[3] + mesh->Origin[1],
    mesh->Bounds[4] + mesh->Origin[2], mesh->Bounds[5] + mesh->Origin[2] };
  const uint8_t camFlags = in.U8();
  double angles[3];
  for (double& a : angles)
  {
    a = (camFlags & 1) ? 90.0 * in.Int(0, 3) : in.Real(0.0, 360.0);
  }
  const int width = in.Int(1, 32), height = in.Int(1, 32);
  const double fov = (camFlags & 2) ? in.Real(5.0, 100.0) : 0.0;
  Camera cam = Camera::Orbit(b, angles[0], angles[1], angles[2], width, height, fov,
    in.Real(-0.5, 0.3));
  if (camFlags & 4)
  {
    // Integer scale: vertices (integer grid, no jitter) on pixel centres.
    cam.Fx = cam.Fy = in.Int(1, 4) / scale;
    cam.Cx = std::floor(cam.Cx) + 0.5;
    cam.Cy = std::floor(cam.Cy) + 0.5;
  }
  if (camFlags & 8)
  {
    cam.Cx += in.Real(-40.0, 40.0);
    cam.Cy += in.Real(-40.0, 40.0);
  }
  // Transfer function: 2-5 nodes.
  TransferFunction tf;
  const int nodes = in.Int(2, 5);
  for (int k = 0; k < nodes; ++k)
  {
    const double s = in.Real(-0.3, 1.3);
    const uint8_t kind = in.U8();
    const double tau = kind < 16 ? 0.0 : (kind > 240 ? 1e6 : std::pow(10.0, in.Real(-2.0, 2.0)));
    tf.AddNode(s, in.Real(0, 1), in.Real(0, 1), in.Real(0, 1), tau / scale);
  }
  tf.SetClamping((camFlags & 16) == 0);
  tf.Finalize();
  RenderOptions base;
  base.Sampling = static_cast<SamplingMode>(in.U8() % 3);
  base.SampleDistance = in.Real(0.02, 0.5) * scale;
  base.EarlyRayTermination = (camFlags & 32) ? 0.99 : 1.0;
  base.NumberOfThreads = 1 + (camFlags >> 6) % 2;

  if (std::getenv("TETSPAN_FUZZ_VERBOSE"))
  {
    std::fprintf(stderr,
      "grid %dx%dx%d jitter %.3g flags 0x%02x (remove %d mask 0x%04x, flip %d, non-finite "
      "point %d, scale %.3g, shift %.3g, cell scalars %d, non-finite scalar %d), %lld tets\n",
      nx, ny, nz, jitter, flags, flags & 1, removeMask, (flags >> 1) & 1, (flags >> 2) & 1, scale,
      shift, (flags >> 6) & 1, (flags >> 7) & 1, static_cast<long long>(numTets));
    std::fprintf(stderr,
      "camera %dx%d angles (%.6g, %.6g, %.6g) fov %.3g flags 0x%02x; %s, dt %.3g, ERT %.2f, "
      "%d threads; TF:",
      width, height, angles[0], angles[1], angles[2], fov, camFlags,
      SamplingModeName(base.Sampling), base.SampleDistance, base.EarlyRayTermination,
      base.NumberOfThreads);
    for (const auto& node : tf.GetNodes())
    {
      std::fprintf(stderr, " (%.4g: %.3g %.3g %.3g tau %.4g)", node.S, node.R, node.G, node.B,
        node.Tau);
    }
    std::fprintf(stderr, "\n");
    for (size_t i = 0; i < scalars.size(); ++i)
    {
      if (!std::isfinite(scalars[i]))
      {
        std::fprintf(stderr, "scalar %zu = %g\n", i, scalars[i]);
      }
    }
  }
  // Every algorithm and memory variant against Koyamada (TetSpanSameImage.h); Render succeeds or
  // fails alike for all of them.
  tetspan_test::SameImageSpec spec;
  spec.Expect = tetspan_test::Outcome::Either;
  spec.AllowKoyamadaFallback = PointAtOrBehindEye(cam, points);
  const tetspan_test::SameImageResult result =
    tetspan_test::CheckSameImage("fuzz input", renderer, cam, tf, base, spec);
  std::vector<const tetspan_test::VariantRun*> runs = { &result.Reference };
  for (const tetspan_test::VariantRun& run : result.Runs)
  {
    runs.push_back(&run);
  }
  for (const tetspan_test::VariantRun* run : runs)
  {
    const Algorithm a = run->Which ? run->Which->Method : Algorithm::Koyamada;
    const Image& img = run->Img;
    if (img.RGBA.size() != static_cast<size_t>(width) * height * 4)
    {
      Fail("image has the wrong size", a, static_cast<double>(img.RGBA.size()));
    }
    for (size_t p = 0; p < img.RGBA.size(); p += 4)
    {
      for (int c = 0; c < 4; ++c)
      {
        const float v = img.RGBA[p + c];
        if (!std::isfinite(v) || v < 0.0f)
        {
          Fail("pixel value not finite or negative", a, v);
        }
      }
      if (img.RGBA[p + 3] > 1.0f)
      {
        Fail("alpha above 1", a, img.RGBA[p + 3]);
      }
    }
    if (std::getenv("TETSPAN_FUZZ_VERBOSE"))
    {
      const RenderStatistics& stats = run->Stats;
      std::fprintf(stderr,
        "%s: P %lld R %lld I %lld failures %lld overlaps %lld terminated %lld, diff %.3g\n",
        run->Name.c_str(), (long long)stats.Pixels, (long long)stats.RaySegments,
        (long long)stats.Intersections, (long long)stats.WalkFailures,
        (long long)stats.SkippedOverlaps, (long long)stats.TerminatedRays, run->Diff);
    }
  }
  if (!result.Pass)
  {
    Fail("a variant differs from Koyamada's image or outcome (see above)", Algorithm::Koyamada,
      result.Worst);
  }
  return 0;
}
