// SPDX-License-Identifier: BSD-3-Clause
// Every algorithm gives Koyamada's image on the real datasets: SBRC, H-SBRC (EA, BBA), Melting
// Cells and Auto against Koyamada, max abs difference <= 1e-6 per float channel, for MidPoint,
// Equidistant and Exact sampling, on Blunt Fin, Combustor, LOX Post and SPX at the thesis's views
// V1..V4, parallel (and one perspective view), through the same core the mapper uses.
#include "TetSpanRenderTestScenes.h"
#include "TetSpanTestUtilities.h"

#include "TetSpanRenderer.h"
#include "TetSpanScene.h"
#include "TetSpanTransferFunction.h"
#include "TetSpanVTKBridge.h"

#include "vtkDataArray.h"
#include "vtkPointData.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <cmath>
#include <cstdio>
#include <vector>

using namespace tetspan_testing;

int TestTetSpanAlgorithmsSameImage(int argc, char* argv[])
{
  const char* datasets[] = { "bluntfin", "combustor", "loxpost", "spx" };
  const double views[5][4] = { { 0, 0, 0, 0 }, { 0, 90, 0, 0 }, { 90, 0, 0, 0 },
    { 45, 45, 45, 0 }, { 30, 60, 10, 35 } }; // the last one in perspective (35 degrees)
  const tetspan::Algorithm others[] = { tetspan::Algorithm::SBRC, tetspan::Algorithm::HSBRC_EA,
    tetspan::Algorithm::HSBRC_BBA, tetspan::Algorithm::MeltingCells, tetspan::Algorithm::Auto };
  double worst = 0.0;
  for (const char* name : datasets)
  {
    double range[2];
    auto grid = LoadTetDataset(argc, argv, name, range);
    TETSPAN_CHECK(grid != nullptr);
    if (!grid)
    {
      continue;
    }
    std::string error;
    auto mesh = tetspan::bridge::BuildMesh(grid, 0, &error);
    TETSPAN_CHECK(mesh != nullptr);
    if (!mesh)
    {
      continue;
    }
    vtkDataArray* s = grid->GetPointData()->GetScalars();
    std::vector<double> scalars(s->GetNumberOfTuples());
    for (vtkIdType i = 0; i < s->GetNumberOfTuples(); ++i)
    {
      scalars[i] = s->GetComponent(i, 0);
    }
    tetspan::Renderer renderer;
    renderer.SetMesh(mesh);
    TETSPAN_CHECK(renderer.SetScalars(scalars.data(), mesh->NumPoints, false, &error));
    tetspan::TransferFunction tf;
    tetspan::bridge::BuildTransferFunction(MakeTestProperty(range, grid->GetLength()), tf);
    const double* b = grid->GetBounds();
    for (const auto& v : views)
    {
      const tetspan::Camera cam = tetspan::Camera::Orbit(b, v[0], v[1], v[2], 160, 140, v[3]);
      for (const tetspan::SamplingMode mode : { tetspan::SamplingMode::MidPoint,
             tetspan::SamplingMode::Equidistant, tetspan::SamplingMode::Exact })
      {
        tetspan::RenderOptions opt;
        opt.Sampling = mode;
        opt.SampleDistance = grid->GetLength() / 150.0;
        tetspan::Image ref;
        tetspan::RenderStatistics st;
        TETSPAN_CHECK(renderer.Render(cam, tf, opt, ref, st, &error));
        TETSPAN_CHECK(st.Intersections > 0);
        for (const tetspan::Algorithm a : others)
        {
          opt.Method = a;
          tetspan::Image img;
          TETSPAN_CHECK(renderer.Render(cam, tf, opt, img, st, &error));
          double d = img.RGBA.size() == ref.RGBA.size() ? 0.0 : 1.0;
          for (size_t k = 0; k < img.RGBA.size() && k < ref.RGBA.size(); ++k)
          {
            d = std::max(d, static_cast<double>(std::fabs(img.RGBA[k] - ref.RGBA[k])));
          }
          worst = std::max(worst, d);
          if (d > 1e-6)
          {
            std::printf("%s view (%g,%g,%g) %s %s: max difference %g\n", name, v[0], v[1], v[2],
              tetspan::AlgorithmName(a), tetspan::SamplingModeName(mode), d);
          }
          TETSPAN_CHECK(d <= 1e-6);
        }
        opt.Method = tetspan::Algorithm::Koyamada;
      }
    }
  }
  std::printf("worst difference to Koyamada over all datasets, views, modes, algorithms: %g\n",
    worst);
  return TestResult("TestTetSpanAlgorithmsSameImage");
}
