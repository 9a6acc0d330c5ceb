// SPDX-License-Identifier: BSD-3-Clause
// SBRC and H-SBRC (EA, BBA) give Koyamada's image (max abs difference <= 1e-6 per float channel)
// for every sampling mode, on convex and non-convex meshes, random parallel and perspective
// views, with early termination on and off and 1 or 3 threads; and the statistics show the
// spans at work (cells activated, spans created, H-SBRC's split between the schemas). The
// per-scanline Screen (thesis 3.6.1) gives bit-identical images with a smaller Screen.
#include "TetSpanCoreMeshes.h"
#include "TetSpanCoreTest.h"
#include "TetSpanRenderer.h"

#include <cstdio>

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
  const Algorithm variants[3] = { Algorithm::SBRC, Algorithm::HSBRC_EA, Algorithm::HSBRC_BBA };
  double worst = 0.0;
  int64_t activated = 0, spans = 0, koyamadaCells = 0, spanCells = 0;
  int64_t scanlineBytes = 0, bandBytes = 0;
  for (int m = 0; m < 2; ++m)
  {
    auto mesh = BuildMesh(meshes[m]);
    std::vector<double> s(mesh->NumPoints);
    for (int64_t i = 0; i < mesh->NumPoints; ++i)
    {
      const double* p = &meshes[m].Points[3 * i];
      s[i] = std::sin(2.0 * p[0]) * p[1] + 0.5 * p[2];
    }
    Renderer renderer, lineRenderer; // the second one only ever builds scanline Screens
    renderer.SetMesh(mesh);
    lineRenderer.SetMesh(mesh);
    std::string error;
    TS_CHECK(renderer.SetScalars(s.data(), mesh->NumPoints, false, &error));
    TS_CHECK(lineRenderer.SetScalars(s.data(), mesh->NumPoints, false, &error));
    for (int view = 0; view < 6; ++view)
    {
      const double th = angle(rng), ph = angle(rng), om = angle(rng);
      const bool persp = view % 2 == 1;
      const Camera cam = Camera::Orbit(bounds, th, ph, om, 83, 71, persp ? 35.0 : 0.0, 0.04);
      for (SamplingMode mode :
        { SamplingMode::MidPoint, SamplingMode::Equidistant, SamplingMode::Exact })
      {
        RenderOptions opt;
        opt.Sampling = mode;
        opt.SampleDistance = 0.05;
        opt.EarlyRayTermination = view < 3 ? 1.0 : 0.9;
        opt.NumberOfThreads = view % 3 == 0 ? 1 : 3;
        Image ref, img;
        RenderStatistics rs, st;
        TS_CHECK(renderer.Render(cam, tf, opt, ref, rs, &error));
        for (Algorithm a : variants)
        {
          opt.Method = a;
          // Force both schemas to appear in the hybrid: cheap activation favours SBRC for big
          // cells, expensive spans favour Koyamada for small ones.
          opt.Cost = HybridCost();
          opt.Cost.Kappa = 120.0;
          TS_CHECK(renderer.Render(cam, tf, opt, img, st, &error));
          TS_CHECK(st.AlgorithmUsed == AlgorithmName(a));
          const double d = MaxDiff(ref, img);
          worst = std::max(worst, d);
          if (d > 1e-6)
          {
            std::fprintf(stderr, "mesh %d view %d %s %s: max diff %g (failures %lld)\n", m, view,
              AlgorithmName(a), SamplingModeName(mode), d,
              static_cast<long long>(st.WalkFailures));
          }
          TS_CHECK(d <= 1e-6);
          TS_CHECK(st.WalkFailures == 0);
          TS_CHECK(st.Intersections == rs.Intersections);
          activated += st.CellsActivated;
          spans += st.SpansCreated;
          koyamadaCells += st.KoyamadaCells;
          spanCells += st.SpanCells;
          // The per-scanline Screen (thesis 3.6.1) hands the walks the same segments.
          opt.ScanlineScreen = true;
          Image line;
          RenderStatistics ls;
          TS_CHECK(lineRenderer.Render(cam, tf, opt, line, ls, &error));
          TS_CHECK(MaxDiff(img, line) == 0.0);
          TS_CHECK(ls.Intersections == st.Intersections);
          scanlineBytes = std::max(scanlineBytes, ls.ScreenBytes);
          bandBytes = std::max(bandBytes, st.ScreenBytes);
          opt.ScanlineScreen = false;
        }
        opt.Method = Algorithm::Koyamada;
        opt.ScanlineScreen = true;
        TS_CHECK(lineRenderer.Render(cam, tf, opt, img, st, &error));
        TS_CHECK(MaxDiff(ref, img) == 0.0);
        opt.ScanlineScreen = false;
      }
    }
  }
  std::printf("worst |SBRC - Koyamada| = %.3g; %lld cells activated, %lld spans; H-SBRC: %lld "
              "Koyamada / %lld span intersections\n",
    worst, static_cast<long long>(activated), static_cast<long long>(spans),
    static_cast<long long>(koyamadaCells), static_cast<long long>(spanCells));
  TS_CHECK(activated > 0 && spans > activated);
  TS_CHECK(koyamadaCells > 0 && spanCells > 0);
  std::printf("peak Screen bytes: %lld per band, %lld per scanline\n",
    static_cast<long long>(bandBytes), static_cast<long long>(scanlineBytes));
  TS_CHECK(scanlineBytes < bandBytes);
  return TS_TEST_RESULT();
}
