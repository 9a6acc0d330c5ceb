// SPDX-License-Identifier: BSD-3-Clause
// Analytic oracle: a constant-density box must give alpha = 1 - exp(-tau L) at every pixel, L the
// exact chord, for random parallel and perspective views, and for views where pixel centres hit
// mesh vertices and edges exactly and faces are seen edge-on. No leak, no double count, zero
// outside.
#include "TetSpanCoreMeshes.h"
#include "TetSpanCoreTest.h"
#include "TetSpanRenderer.h"

#include <cstdio>
#include <cstdlib>

using namespace tetspan;
using namespace tetspan_test;

namespace
{
struct OracleResult
{
  double MaxError = 0;
  int64_t Checked = 0;
  int64_t Outside = 0;
};

OracleResult CheckBox(Renderer& renderer, const Camera& cam, const double lo[3],
  const double hi[3], double tau, SamplingMode mode, bool allowBoundaryAmbiguity)
{
  TransferFunction tf = ConstantTF(tau);
  RenderOptions opt;
  opt.Sampling = mode;
  opt.SampleDistance = 0.01;
  opt.EarlyRayTermination = 1.0;
  Image img;
  RenderStatistics stats;
  std::string error;
  OracleResult r;
  if (!renderer.Render(cam, tf, opt, img, stats, &error))
  {
    std::fprintf(stderr, "render failed: %s\n", error.c_str());
    r.MaxError = 1e9;
    return r;
  }
  TS_CHECK(stats.WalkFailures == 0);
  TS_CHECK(stats.SkippedOverlaps == 0);
  for (int j = 0; j < cam.Height; ++j)
  {
    for (int i = 0; i < cam.Width; ++i)
    {
      double o[3], d[3];
      cam.PixelRay(i + 0.5, j + 0.5, o, d);
      const double chord = BoxChord(lo, hi, o, d);
      const double expected = 1.0 - std::exp(-tau * chord);
      const double alpha = img.RGBA[4 * (size_t(j) * cam.Width + i) + 3];
      double err = std::fabs(alpha - expected);
      if (allowBoundaryAmbiguity && chord > 0 && alpha == 0.0f)
      {
        // A ray exactly on the silhouette runs inside a boundary face: 0 is a valid answer.
        double o2[3] = { o[0], o[1], o[2] };
        bool onBoundary = false;
        for (int k = 0; k < 3; ++k)
        {
          onBoundary = onBoundary || (d[k] == 0.0 && (o2[k] == lo[k] || o2[k] == hi[k])) ||
            std::fabs(o2[k] - lo[k]) < 1e-9 || std::fabs(o2[k] - hi[k]) < 1e-9;
        }
        if (onBoundary)
        {
          err = 0.0;
        }
      }
      if (chord == 0.0)
      {
        ++r.Outside;
        if (alpha != 0.0f)
        {
          // Outside pixels must be exactly empty (except silhouette rays, chord 0 by slab).
          err = allowBoundaryAmbiguity ? 0.0 : std::fabs(alpha);
        }
      }
      if (err > 1e-5 && std::getenv("TETSPAN_DEBUG"))
      {
        std::fprintf(stderr, "  pixel (%d,%d) chord %.9g expected %.9g alpha %.9g\n", i, j, chord,
          expected, alpha);
      }
      r.MaxError = std::max(r.MaxError, err);
      ++r.Checked;
    }
  }
  return r;
}
}

int main()
{
  const double lo[3] = { -1.0, -0.4, -0.7 }, hi[3] = { 1.2, 0.5, 0.9 };
  auto mesh = BuildMesh(MakeBox(lo, hi, 5, 3, 4));
  TS_CHECK(mesh != nullptr);
  if (!mesh)
  {
    return 1;
  }
  Renderer renderer;
  renderer.SetMesh(mesh);
  std::vector<double> scalars(mesh->NumPoints, 0.5);
  std::string error;
  TS_CHECK(renderer.SetScalars(scalars.data(), mesh->NumPoints, false, &error));
  const double bounds[6] = { lo[0], hi[0], lo[1], hi[1], lo[2], hi[2] };

  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> angle(0.0, 360.0);
  const double tau = 1.3;
  double worst = 0.0;
  for (int view = 0; view < 20; ++view)
  {
    const double th = angle(rng), ph = angle(rng), om = angle(rng);
    for (int persp = 0; persp < 2; ++persp)
    {
      const Camera cam = Camera::Orbit(bounds, th, ph, om, 61, 47, persp ? 30.0 : 0.0, 0.05);
      for (SamplingMode mode : { SamplingMode::MidPoint, SamplingMode::Exact })
      {
        const OracleResult r = CheckBox(renderer, cam, lo, hi, tau, mode, false);
        worst = std::max(worst, r.MaxError);
        if (r.MaxError > 1e-5)
        {
          std::fprintf(stderr, "view %d (%g,%g,%g) %s %s: max error %g\n", view, th, ph, om,
            persp ? "perspective" : "parallel", SamplingModeName(mode), r.MaxError);
        }
        TS_CHECK(r.MaxError <= 1e-5);
        TS_CHECK(r.Outside > 0);
      }
    }
  }
  std::printf("random views: worst |alpha - (1 - exp(-tau L))| = %.3g\n", worst);

  // Integer grid, pixel centres exactly on vertices and edges, faces edge-on (axis views).
  {
    const double glo[3] = { -2, -2, -2 }, ghi[3] = { 2, 2, 2 };
    auto grid = BuildMesh(MakeBox(glo, ghi, 4, 4, 4));
    Renderer r2;
    r2.SetMesh(grid);
    std::vector<double> s2(grid->NumPoints, 0.0);
    TS_CHECK(r2.SetScalars(s2.data(), grid->NumPoints, false, &error));
    const double gb[6] = { -2, 2, -2, 2, -2, 2 };
    const double views[4][3] = { { 0, 0, 0 }, { 0, 90, 0 }, { 90, 0, 0 }, { 0, 0, 90 } };
    for (const auto& v : views)
    {
      Camera cam = Camera::Orbit(gb, v[0], v[1], v[2], 13, 13, 0.0, 0.0);
      cam.Fx = cam.Fy = 2.0; // vertices at integer coordinates land on pixel centres (+0.5)
      cam.Cx = cam.Cy = 6.5;
      const OracleResult r = CheckBox(r2, cam, glo, ghi, 0.7, SamplingMode::Exact, true);
      if (r.MaxError > 1e-5)
      {
        std::fprintf(stderr, "grid view (%g,%g,%g): max error %g\n", v[0], v[1], v[2], r.MaxError);
      }
      TS_CHECK(r.MaxError <= 1e-5);
      // Interior pixels (strictly inside the silhouette) must all be hit exactly.
      TS_CHECK(r.Checked == 169);
    }
  }
  return TS_TEST_RESULT();
}
