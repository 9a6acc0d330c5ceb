// SPDX-License-Identifier: BSD-3-Clause
// Regression images: Blunt Fin, Combustor and LOX Post at the thesis's views V1..V4 = (0,0,0),
// (0,90,0), (90,0,0), (45,45,45), rendered by vtkTetSpanVolumeMapper (Exact) in a VTK window and
// compared with the baselines in Testing/Data/Baseline (vtkTesting's image comparison). Also
// checks that 1 and N threads give bit-identical frames.
#include "TetSpanRenderTestScenes.h"
#include "TetSpanTestUtilities.h"
#include "vtkTetSpanVolumeMapper.h"

#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkTesting.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <cstdio>
#include <string>

using namespace tetspan_testing;

int TestTetSpanVolumeMapperDatasets(int argc, char* argv[])
{
  const char* datasets[] = { "bluntfin", "combustor", "loxpost" };
  const double views[4][3] = { { 0, 0, 0 }, { 0, 90, 0 }, { 90, 0, 0 }, { 45, 45, 45 } };
  const std::string baselineDir = GetDataPath(argc, argv, "Baseline");
  for (const char* name : datasets)
  {
    double range[2];
    auto grid = LoadTetDataset(argc, argv, name, range);
    TETSPAN_CHECK(grid != nullptr);
    if (!grid)
    {
      continue;
    }
    auto property = MakeTestProperty(range, grid->GetLength());
    vtkNew<vtkTetSpanVolumeMapper> mapper;
    mapper->SetInputData(grid);
    mapper->SetSamplingModeToExact();
    vtkNew<vtkVolume> volume;
    volume->SetMapper(mapper);
    volume->SetProperty(property);
    vtkNew<vtkRenderer> ren;
    ren->AddVolume(volume);
    vtkNew<vtkRenderWindow> win;
    win->SetOffScreenRendering(1);
    win->SetSize(200, 200);
    win->AddRenderer(ren);
    for (int v = 0; v < 4; ++v)
    {
      SetThesisCamera(ren, grid->GetBounds(), views[v][0], views[v][1], views[v][2]);
      mapper->SetNumberOfThreads(0);
      auto many = Grab(win);
      const double seconds = mapper->GetLastRenderTime();
      mapper->SetNumberOfThreads(1);
      auto one = Grab(win);
      const ImageDifference threads = CompareImages(many, one, 3);
      TETSPAN_CHECK(threads.MaxAbs == 0.0);
      mapper->SetNumberOfThreads(0);
      const std::string image = std::string(name) + "_V" + std::to_string(v + 1) + ".png";
      vtkNew<vtkTesting> testing;
      const std::string baseline = baselineDir + "/TestTetSpanVolumeMapper_" + image;
      testing->AddArgument("-D");
      testing->AddArgument(GetArgument(argc, argv, "-D").c_str());
      testing->AddArgument("-T");
      testing->AddArgument(GetTempDir(argc, argv).c_str());
      testing->AddArgument("-V");
      testing->AddArgument(baseline.c_str());
      testing->SetRenderWindow(win);
      const int result = testing->RegressionTest(0.05);
      std::printf("%s V%d: %.3f s, %lld intersections, regression %s\n", name, v + 1, seconds,
        static_cast<long long>(mapper->GetLastNumberOfIntersections()),
        result == vtkTesting::PASSED ? "passed" : "FAILED");
      TETSPAN_CHECK(result == vtkTesting::PASSED);
    }
  }
  return tetspan_test::TestResult("TestTetSpanVolumeMapperDatasets");
}
