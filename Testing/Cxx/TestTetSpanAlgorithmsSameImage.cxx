// SPDX-License-Identifier: BSD-3-Clause
// Every algorithm and memory variant gives Koyamada's image on the real datasets (the
// equivalence harness, TetSpanSameImage.h: max abs difference <= 1e-6 per float channel), for
// MidPoint, Equidistant and Exact sampling, on Blunt Fin, Combustor, LOX Post and SPX at the
// thesis's views V1..V4, parallel, and one perspective view, on two threads (V4 on one thread
// too), through the same core and bridge the mapper uses.
#include "TetSpanRenderTestScenes.h"
#include "TetSpanSameImage.h"
#include "TetSpanTestUtilities.h"

#include "TetSpanRenderer.h"
#include "TetSpanScene.h"
#include "TetSpanTransferFunction.h"
#include "TetSpanVTKBridge.h"

#include "vtkDataArray.h"
#include "vtkPointData.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cstdio>
#include <vector>

using namespace tetspan_testing;

int TestTetSpanAlgorithmsSameImage(int argc, char* argv[])
{
  const char* datasets[] = { "bluntfin", "combustor", "loxpost", "spx" };
  const double views[5][4] = { { 0, 0, 0, 0 }, { 0, 90, 0, 0 }, { 90, 0, 0, 0 },
    { 45, 45, 45, 0 }, { 30, 60, 10, 35 } }; // the last one in perspective (35 degrees)
  double worst = 0.0;
  int frames = 0;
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
    // Every view on two threads (bands shared out), the oblique one on one thread too.
    tetspan_test::SameImageSweep sweep, oneThread;
    for (const auto& v : views)
    {
      sweep.Views.push_back(tetspan::Camera::Orbit(b, v[0], v[1], v[2], 160, 140, v[3]));
    }
    sweep.Threads = { 2 };
    oneThread.Views = { sweep.Views[3] };
    oneThread.Threads = { 1 };
    tetspan::RenderOptions opt;
    opt.SampleDistance = grid->GetLength() / 150.0;
    auto onFrame = [&](const tetspan_test::SameImageResult& r, int, tetspan::SamplingMode, int) {
      TETSPAN_CHECK(r.Reference.Stats.Intersections > 0);
      ++frames;
    };
    const double datasetWorst =
      std::max(tetspan_test::CheckSameImageSweep(name, renderer, sweep, tf, opt, onFrame),
        tetspan_test::CheckSameImageSweep(name, renderer, oneThread, tf, opt, onFrame));
    std::printf("%s: max |variant - Koyamada| = %.3g\n", name, datasetWorst);
    worst = std::max(worst, datasetWorst);
  }
  std::printf("%d frames x %zu variants: worst difference to Koyamada %.3g\n", frames,
    tetspan_test::Variants().size(), worst);
  return tetspan_test::TestResult("TestTetSpanAlgorithmsSameImage");
}
