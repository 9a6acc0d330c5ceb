// SPDX-License-Identifier: BSD-3-Clause
// SBRC and H-SBRC (EA, BBA) against Koyamada, through the equivalence harness (every variant on
// fresh renderers, TetSpanSameImage.h): the same image for every sampling mode, on convex and
// non-convex meshes, random parallel and perspective views, with early termination on and off
// and 1 or 3 threads. SBRC's own checks: the same intersections as Koyamada, no walk failure,
// the statistics show the spans at work (cells activated, spans created, H-SBRC's split between
// the schemas), and the per-scanline Screen (thesis 3.6.1) gives bit-identical images with a
// smaller Screen.
#include "TetSpanCoreMeshes.h"
#include "TetSpanRenderer.h"
#include "TetSpanSameImage.h"
#include "TetSpanTestChecks.h"

#include <cstdio>
#include <string>

using namespace tetspan;
using namespace tetspan_test;

int main()
{
  const double lo[3] = { -1, -0.7, -0.9 }, hi[3] = { 1.3, 0.8, 0.6 };
  const double bounds[6] = { lo[0], hi[0], lo[1], hi[1], lo[2], hi[2] };
  auto keepU = [](int i, int j, int) { return !(i >= 3 && i <= 4 && j >= 2); };
  const RawMesh meshes[2] = { MakeBox(lo, hi, 7, 6, 5), MakeBoxGrid(lo, hi, 8, 6, 5, keepU) };
  TransferFunction tf;
  tf.AddNode(-1.0, 0.1, 0.2, 0.9, 0.5);
  tf.AddNode(0.1, 1.0, 1.0, 1.0, 2.0);
  tf.AddNode(0.4, 1.0, 0.5, 0.1, 0.2);
  tf.AddNode(1.5, 0.9, 0.1, 0.1, 3.0);
  tf.Finalize();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(0.0, 360.0);
  const Algorithm casters[3] = { Algorithm::SBRC, Algorithm::HSBRC_EA, Algorithm::HSBRC_BBA };
  double worst = 0.0;
  int64_t activated = 0, spans = 0, koyamadaCells = 0, spanCells = 0;
  int64_t scanlineBytes = 0, bandBytes = 0;
  for (int m = 0; m < 2; ++m)
  {
    SameImageScene scene;
    scene.Mesh = BuildMesh(meshes[m]);
    scene.Scalars.resize(scene.Mesh->NumPoints);
    for (int64_t i = 0; i < scene.Mesh->NumPoints; ++i)
    {
      const double* p = &meshes[m].Points[3 * i];
      scene.Scalars[i] = std::sin(2.0 * p[0]) * p[1] + 0.5 * p[2];
    }
    for (int view = 0; view < 6; ++view)
    {
      const double th = angle(rng), ph = angle(rng), om = angle(rng);
      const bool persp = view % 2 == 1;
      SameImageSweep sweep;
      sweep.Views = { Camera::Orbit(bounds, th, ph, om, 83, 71, persp ? 35.0 : 0.0, 0.04) };
      sweep.Threads = { view % 3 == 0 ? 1 : 3 };
      RenderOptions opt;
      opt.SampleDistance = 0.05;
      opt.EarlyRayTermination = view < 3 ? 1.0 : 0.9;
      // Force both schemas to appear in the hybrid: cheap activation favours SBRC for big
      // cells, expensive spans favour Koyamada for small ones.
      opt.Cost.Kappa = 120.0;
      const std::string what = "mesh " + std::to_string(m) + " view " + std::to_string(view);
      const double d = CheckSameImageSweep(what, scene, sweep, tf, opt,
        [&](const SameImageResult& r, int, SamplingMode, int) {
          const RenderStatistics& ks = r.Reference.Stats;
          for (Algorithm a : casters)
          {
            const VariantRun& band = r.Get(AlgorithmName(a));
            const VariantRun& line = r.Get(std::string(AlgorithmName(a)) + "/ScanlineScreen");
            const RenderStatistics& st = band.Stats;
            TETSPAN_CHECK(st.WalkFailures == 0);
            TETSPAN_CHECK(st.Intersections == ks.Intersections);
            activated += st.CellsActivated;
            spans += st.SpansCreated;
            koyamadaCells += st.KoyamadaCells;
            spanCells += st.SpanCells;
            // The per-scanline Screen hands the walks the same segments.
            TETSPAN_CHECK(MaxDiff(band.Img, line.Img) == 0.0);
            TETSPAN_CHECK(line.Stats.Intersections == st.Intersections);
            scanlineBytes = std::max(scanlineBytes, line.Stats.ScreenBytes);
            bandBytes = std::max(bandBytes, st.ScreenBytes);
          }
          TETSPAN_CHECK(MaxDiff(r.Reference.Img, r.Get("Koyamada/ScanlineScreen").Img) == 0.0);
        });
      worst = std::max(worst, d);
    }
  }
  std::printf("worst |variant - Koyamada| = %.3g; %lld cells activated, %lld spans; H-SBRC: %lld "
              "Koyamada / %lld span intersections\n",
    worst, static_cast<long long>(activated), static_cast<long long>(spans),
    static_cast<long long>(koyamadaCells), static_cast<long long>(spanCells));
  TETSPAN_CHECK(activated > 0 && spans > activated);
  TETSPAN_CHECK(koyamadaCells > 0 && spanCells > 0);
  std::printf("peak Screen bytes: %lld per band, %lld per scanline\n",
    static_cast<long long>(bandBytes), static_cast<long long>(scanlineBytes));
  TETSPAN_CHECK(scanlineBytes < bandBytes);
  return tetspan_test::TestResult("TestCoreSBRC");
}
