// SPDX-License-Identifier: BSD-3-Clause
// vtkTetSpanVolumeMapper in Exact mode against vtkUnstructuredGridVolumeRayCastMapper with
// vtkUnstructuredGridLinearRayIntegrator (VTK's exact integrator), same property, same camera,
// same window, same rays (VTKPixelConvention: both through pixel corners): TetSpan's float image
// and VTK's own 8-bit image (read before its display helper resamples it) must agree to PSNR
// >= 90 dB over premultiplied RGBA, each value's error being its distance to the interval VTK's
// truncated byte stands for (CompareWithTruncated). A pixel where VTK's ray meets a boundary edge
// exactly and misses the mesh (the Blunt Fin at (45,45,45) has one) is left out and counted; at
// most MaximumDropouts per image. The transfer function's opacity nodes are colour nodes, so
// VTK's integrator (which splits only at colour nodes) is exact as well.
#include "TetSpanRenderTestScenes.h"
#include "TetSpanTestUtilities.h"
#include "vtkTetSpanVolumeMapper.h"

#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridLinearRayIntegrator.h"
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
  const double minimumPSNR = 90.0; // measured: 98.4 dB at the least (SPX at (45,45,45))
  const int size = 300;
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
    tetspan->VTKPixelConventionOn();
    vtkNew<VTKRayCastImageMapper> bunyk;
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
    win->SetSize(size, size);
    win->AddRenderer(ren);
    for (const auto& v : views)
    {
      SetThesisCamera(ren, grid->GetBounds(), v[0], v[1], v[2]);
      volume->SetMapper(tetspan);
      win->Render();
      vtkNew<vtkFloatArray> a;
      tetspan->GetLastImage(a);
      volume->SetMapper(bunyk);
      win->Render();
      const ImageDifference d = CompareWithTruncated(a, bunyk->GetLastImage(), size);
      std::printf("%s view (%g,%g,%g): PSNR %.2f dB, RMSE %.6f, max %.4f, VTK dropouts %d, "
                  "TetSpan %.3f s\n",
        name, v[0], v[1], v[2], d.PSNR, d.RMSE, d.MaxAbs, d.VTKDropouts,
        tetspan->GetLastRenderTime());
      TETSPAN_CHECK(d.PSNR >= minimumPSNR);
      TETSPAN_CHECK(d.VTKDropouts <= MaximumDropouts);
      worst = std::min(worst, d.PSNR);
      TETSPAN_CHECK(tetspan->GetLastNumberOfIntersections() > 0);
    }
  }
  std::printf("lowest PSNR against VTK's exact integrator: %.2f dB (at least %.0f required)\n",
    worst, minimumPSNR);
  return tetspan_test::TestResult("TestTetSpanVolumeMapperVTKAgreement");
}
