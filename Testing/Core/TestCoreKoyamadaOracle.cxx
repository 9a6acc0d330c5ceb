// SPDX-License-Identifier: BSD-3-Clause
// Analytic oracle: a constant-density box must give alpha = 1 - exp(-tau L) at every pixel, L the
// exact chord, for random parallel and perspective views, and for views where pixel centres hit
// mesh vertices and edges exactly and faces are seen edge-on (there every pixel strictly inside
// the silhouette is hit exactly, every one on it all or nothing). No leak, no double count,
// exactly zero outside.
#include "TetSpanCoreMeshes.h"
#include "TetSpanRenderer.h"
#include "TetSpanTestChecks.h"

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

Image RenderBox(Renderer& renderer, const Camera& cam, double tau, SamplingMode mode)
{
  RenderOptions opt;
  opt.Sampling = mode;
  opt.SampleDistance = 0.01;
  opt.EarlyRayTermination = 1.0;
  RenderStatistics stats;
  const Image img = Render(renderer, cam, ConstantTF(tau), opt, &stats);
  TETSPAN_CHECK(stats.WalkFailures == 0);
  TETSPAN_CHECK(stats.SkippedOverlaps == 0);
  return img;
}

/// Every pixel against 1 - exp(-tau L), L the exact chord of its ray; a pixel whose ray misses
/// the box must be exactly empty.
OracleResult CheckBox(Renderer& renderer, const Camera& cam, const double lo[3],
  const double hi[3], double tau, SamplingMode mode)
{
  OracleResult r;
  const Image img = RenderBox(renderer, cam, tau, mode);
  if (img.RGBA.size() != static_cast<size_t>(cam.Width) * cam.Height * 4)
  {
    r.MaxError = 1e9;
    return r;
  }
  for (int j = 0; j < cam.Height; ++j)
  {
    for (int i = 0; i < cam.Width; ++i)
    {
      double o[3], d[3];
      cam.PixelRay(i + 0.5, j + 0.5, o, d);
      const double chord = BoxChord(lo, hi, o, d);
      const double alpha = img.RGBA[4 * (size_t(j) * cam.Width + i) + 3];
      const double err = std::fabs(alpha - (1.0 - std::exp(-tau * chord)));
      r.Outside += chord == 0.0;
      if (err > 1e-5 && std::getenv("TETSPAN_DEBUG"))
      {
        std::fprintf(stderr, "  pixel (%d,%d) chord %.9g alpha %.9g\n", i, j, chord, alpha);
      }
      r.MaxError = std::max(r.MaxError, err);
      ++r.Checked;
    }
  }
  return r;
}

/// Pixels of an axis view of a box by where their (axis-parallel) rays lie: strictly inside the
/// silhouette, in a boundary face's plane (on the silhouette), or outside it.
struct SilhouetteResult
{
  int64_t Inside = 0, Boundary = 0, Outside = 0;
  int64_t InsideWrong = 0;   ///< inside, alpha not 1 - exp(-tau L) to 1e-5
  int64_t BoundaryWrong = 0; ///< on the silhouette, alpha neither 0 nor that value
  int64_t OutsideWrong = 0;  ///< outside, alpha not exactly 0
};

SilhouetteResult CheckAxisView(Renderer& renderer, const Camera& cam, const double lo[3],
  const double hi[3], double tau)
{
  SilhouetteResult r;
  const Image img = RenderBox(renderer, cam, tau, SamplingMode::Exact);
  if (img.RGBA.size() != static_cast<size_t>(cam.Width) * cam.Height * 4)
  {
    r.InsideWrong = 1;
    return r;
  }
  for (int j = 0; j < cam.Height; ++j)
  {
    for (int i = 0; i < cam.Width; ++i)
    {
      double o[3], d[3];
      cam.PixelRay(i + 0.5, j + 0.5, o, d);
      bool outside = false, boundary = false;
      for (int k = 0; k < 3; ++k)
      {
        if (std::fabs(d[k]) > 1e-12)
        {
          continue; // the ray runs along this axis
        }
        outside = outside || o[k] < lo[k] - 1e-9 || o[k] > hi[k] + 1e-9;
        boundary = boundary || std::fabs(o[k] - lo[k]) <= 1e-9 || std::fabs(o[k] - hi[k]) <= 1e-9;
      }
      const double alpha = img.RGBA[4 * (size_t(j) * cam.Width + i) + 3];
      // Inside the silhouette the chord is the box's extent along the view.
      double t0, t1;
      const double chord = BoxInterval(lo, hi, o, d, t0, t1) ? t1 - t0 : 0.0;
      const double full = 1.0 - std::exp(-tau * chord);
      if (outside)
      {
        ++r.Outside;
        r.OutsideWrong += alpha != 0.0;
      }
      else if (boundary)
      {
        // The fill rule's tie-break puts such a ray on one side of the face: all or nothing.
        ++r.Boundary;
        r.BoundaryWrong += !(alpha == 0.0 || std::fabs(alpha - full) <= 1e-5);
      }
      else
      {
        ++r.Inside;
        r.InsideWrong += !(std::fabs(alpha - full) <= 1e-5 && chord > 0.0);
      }
    }
  }
  return r;
}
} // namespace

int main()
{
  const double lo[3] = { -1.0, -0.4, -0.7 }, hi[3] = { 1.2, 0.5, 0.9 };
  auto mesh = BuildMesh(MakeBox(lo, hi, 5, 3, 4));
  TETSPAN_CHECK(mesh != nullptr);
  if (!mesh)
  {
    return 1;
  }
  Renderer renderer;
  renderer.SetMesh(mesh);
  std::vector<double> scalars(mesh->NumPoints, 0.5);
  std::string error;
  TETSPAN_CHECK(renderer.SetScalars(scalars.data(), mesh->NumPoints, false, &error));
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
        const OracleResult r = CheckBox(renderer, cam, lo, hi, tau, mode);
        worst = std::max(worst, r.MaxError);
        if (r.MaxError > 1e-5)
        {
          std::fprintf(stderr, "view %d (%g,%g,%g) %s %s: max error %g\n", view, th, ph, om,
            persp ? "perspective" : "parallel", SamplingModeName(mode), r.MaxError);
        }
        TETSPAN_CHECK(r.MaxError <= 1e-5);
        TETSPAN_CHECK(r.Checked == int64_t(cam.Width) * cam.Height);
        TETSPAN_CHECK(r.Outside > 0 && r.Outside < r.Checked);
      }
    }
  }
  std::printf("random views: worst |alpha - (1 - exp(-tau L))| = %.3g\n", worst);

  // Integer grid, pixel centres exactly on vertices and edges, faces edge-on (axis views): at
  // 2 px per unit the 4-unit grid covers pixel centres 2.5..10.5 of 13, so 7 x 7 centres lie
  // strictly inside the silhouette, 9 x 9 - 7 x 7 on it and the rest outside. Every inside
  // pixel must be hit exactly, every outside pixel be empty, a silhouette pixel be all or nothing.
  {
    const double glo[3] = { -2, -2, -2 }, ghi[3] = { 2, 2, 2 };
    auto grid = BuildMesh(MakeBox(glo, ghi, 4, 4, 4));
    Renderer r2;
    r2.SetMesh(grid);
    std::vector<double> s2(grid->NumPoints, 0.0);
    TETSPAN_CHECK(r2.SetScalars(s2.data(), grid->NumPoints, false, &error));
    const double gb[6] = { -2, 2, -2, 2, -2, 2 };
    const double views[4][3] = { { 0, 0, 0 }, { 0, 90, 0 }, { 90, 0, 0 }, { 0, 0, 90 } };
    for (const auto& v : views)
    {
      Camera cam = Camera::Orbit(gb, v[0], v[1], v[2], 13, 13, 0.0, 0.0);
      cam.Fx = cam.Fy = 2.0; // vertices at integer coordinates land on pixel centres (+0.5)
      cam.Cx = cam.Cy = 6.5;
      const SilhouetteResult r = CheckAxisView(r2, cam, glo, ghi, 0.7);
      std::printf("grid view (%g,%g,%g): %lld inside (%lld wrong), %lld on the silhouette (%lld "
                  "wrong), %lld outside (%lld not empty)\n",
        v[0], v[1], v[2], static_cast<long long>(r.Inside), static_cast<long long>(r.InsideWrong),
        static_cast<long long>(r.Boundary), static_cast<long long>(r.BoundaryWrong),
        static_cast<long long>(r.Outside), static_cast<long long>(r.OutsideWrong));
      TETSPAN_CHECK(r.Inside == 7 * 7 && r.Boundary == 9 * 9 - 7 * 7);
      TETSPAN_CHECK(r.InsideWrong == 0);
      TETSPAN_CHECK(r.BoundaryWrong == 0);
      TETSPAN_CHECK(r.OutsideWrong == 0);
    }
  }
  return tetspan_test::TestResult("TestCoreKoyamadaOracle");
}
