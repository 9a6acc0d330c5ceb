// SPDX-License-Identifier: BSD-3-Clause
// vtkTetSpanVolumeMapper in Exact mode against vtkUnstructuredGridVolumeRayCastMapper with
// vtkUnstructuredGridLinearRayIntegrator (VTK's exact integrator), same property, same camera,
// same window: the framebuffers must agree to PSNR >= 60 dB, on black (premultiplied colour) and
// on white (which brings in alpha), each channel's error being the distance between the values
// its two bytes stand for (TetSpan's 8-bit image rounds, VTK's truncates:
// CompareRoundedWithTruncated). Measured: 61.4 dB at the least (Blunt Fin at (45,45,45) on
// black), 63.6 dB for it on white, infinite (no channel apart) at (0,0,0), SPX 105 dB to infinite. The transfer function's
// opacity nodes are colour nodes, so VTK's integrator (which splits only at colour nodes) is
// exact as well. Both mappers cast rays through pixel corners (VTKPixelConvention, VTK's
// convention) and draw with the same helper.
#include "TetSpanRenderTestScenes.h"
#include "TetSpanTestUtilities.h"
#include "vtkTetSpanVolumeMapper.h"

#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridLinearRayIntegrator.h"
#include "vtkUnstructuredGridVolumeRayCastMapper.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cstdio>
#include <limits>

using namespace tetspan_testing;

int TestTetSpanVolumeMapperVTKAgreement(int argc, char* argv[])
{
  const char* datasets[] = { "spx", "bluntfin" };
  const double views[2][3] = { { 0, 0, 0 }, { 45, 45, 45 } };
  const double minimumPSNR = 60.0;
  double worst = std::numeric_limits<double>::infinity();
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
    vtkNew<vtkTetSpanVolumeMapper> tetspan;
    tetspan->SetInputData(grid);
    tetspan->SetSamplingModeToExact();
    vtkNew<vtkUnstructuredGridVolumeRayCastMapper> bunyk;
    bunyk->SetInputData(grid);
    bunyk->AutoAdjustSampleDistancesOff();
    bunyk->SetImageSampleDistance(1.0);
    vtkNew<vtkUnstructuredGridLinearRayIntegrator> linear;
    bunyk->SetRayIntegrator(linear);
    vtkNew<vtkVolume> volume;
    volume->SetProperty(property);
    vtkNew<vtkRenderer> ren;
    ren->AddVolume(volume);
    vtkNew<vtkRenderWindow> win;
    win->SetOffScreenRendering(1);
    win->SetSize(300, 300);
    win->AddRenderer(ren);
    for (const auto& v : views)
    {
      SetThesisCamera(ren, grid->GetBounds(), v[0], v[1], v[2]);
      for (int white = 0; white < 2; ++white)
      {
        ren->SetBackground(white, white, white);
        volume->SetMapper(tetspan);
        auto a = Grab(win);
        volume->SetMapper(bunyk);
        auto b = Grab(win);
        const ImageDifference d = CompareRoundedWithTruncated(a, b, white != 0);
        std::printf("%s view (%g,%g,%g) %s background: PSNR %.2f dB, RMSE %.5f, max %.3f, "
                    "TetSpan %.3f s\n",
          name, v[0], v[1], v[2], white ? "white" : "black", d.PSNR, d.RMSE, d.MaxAbs,
          tetspan->GetLastRenderTime());
        TETSPAN_CHECK(d.PSNR >= minimumPSNR);
        worst = std::min(worst, d.PSNR);
        TETSPAN_CHECK(tetspan->GetLastNumberOfIntersections() > 0);
      }
    }
  }
  std::printf("lowest PSNR against VTK's exact integrator: %.2f dB (at least %.0f required)\n",
    worst, minimumPSNR);
  return tetspan_test::TestResult("TestTetSpanVolumeMapperVTKAgreement");
}
