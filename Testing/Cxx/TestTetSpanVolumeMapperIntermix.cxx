// SPDX-License-Identifier: BSD-3-Clause
// Opaque geometry and the volume: an opaque green sphere inside the Blunt Fin must hide the
// volume behind it (the green that reaches the eye is attenuated only by the volume in front),
// a sphere in front of the volume hides it completely, and pixels away from the sphere are the
// same with and without it. The transfer function has no green, so green measures the sphere.
#include "TetSpanRenderTestScenes.h"
#include "TetSpanTestUtilities.h"
#include "vtkTetSpanVolumeMapper.h"

#include "vtkActor.h"
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSphereSource.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <cmath>
#include <cstdio>

using namespace tetspan_testing;

int TestTetSpanVolumeMapperIntermix(int argc, char* argv[])
{
  double range[2];
  auto grid = LoadTetDataset(argc, argv, "bluntfin", range);
  TETSPAN_CHECK(grid != nullptr);
  if (!grid)
  {
    return tetspan_test::TestResult("TestTetSpanVolumeMapperIntermix");
  }
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(range[0], 0.2, 0.0, 1.0);
  color->AddRGBPoint(range[1], 1.0, 0.0, 0.2);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(range[0], 1.0);
  opacity->AddPoint(range[1], 1.0);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(grid->GetLength()); // optical depth ~1 through it
  vtkNew<vtkTetSpanVolumeMapper> mapper;
  mapper->SetInputData(grid);
  mapper->SetSamplingModeToExact();
  mapper->SetEarlyRayTerminationOpacity(1.0);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);

  const double* b = grid->GetBounds();
  const double c[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(0.08 * grid->GetLength());
  sphere->SetThetaResolution(48);
  sphere->SetPhiResolution(48);
  vtkNew<vtkPolyDataMapper> sphereMapper;
  sphereMapper->SetInputConnection(sphere->GetOutputPort());
  vtkNew<vtkActor> actor;
  actor->SetMapper(sphereMapper);
  actor->GetProperty()->SetColor(0, 1, 0);
  actor->GetProperty()->SetAmbient(1.0);
  actor->GetProperty()->SetDiffuse(0.0);
  actor->GetProperty()->SetSpecular(0.0);

  vtkNew<vtkRenderer> ren;
  ren->AddVolume(volume);
  vtkNew<vtkRenderWindow> win;
  win->SetOffScreenRendering(1);
  win->SetSize(200, 200);
  win->AddRenderer(ren);
  SetThesisCamera(ren, b, 0, 0, 0);
  auto volumeOnly = Grab(win);

  ren->AddActor(actor);
  const double* eye = ren->GetActiveCamera()->GetPosition();
  const double frontOffset[3] = { eye[0] - c[0], eye[1] - c[1], eye[2] - c[2] };
  // Inside the volume, with intermixing on and off.
  actor->SetPosition(c[0], c[1], c[2]);
  ren->ResetCameraClippingRange();
  auto inside = Grab(win);
  // In front of the whole volume (towards the eye).
  const double len = std::sqrt(frontOffset[0] * frontOffset[0] +
    frontOffset[1] * frontOffset[1] + frontOffset[2] * frontOffset[2]);
  const double t = 0.6 * grid->GetLength() / len;
  actor->SetPosition(
    c[0] + t * frontOffset[0], c[1] + t * frontOffset[1], c[2] + t * frontOffset[2]);
  ren->ResetCameraClippingRange();
  auto front = Grab(win);

  const int ci = 100, cj = 100;
  auto channel = [](vtkImageData* img, int i, int j, int k) {
    return img->GetScalarComponentAsDouble(i, j, 0, k) / 255.0;
  };
  const double gInside = channel(inside, ci, cj, 1);
  const double gFront = channel(front, ci, cj, 1);
  const double rFull = channel(volumeOnly, ci, cj, 0) + channel(volumeOnly, ci, cj, 2);
  const double rInside = channel(inside, ci, cj, 0) + channel(inside, ci, cj, 2);
  std::printf("centre pixel: green inside %.3f, in front %.3f; red+blue volume only %.3f, with "
              "the sphere inside %.3f\n",
    gInside, gFront, rFull, rInside);
  // In front: nothing of the volume is added over the sphere.
  TETSPAN_CHECK(gFront >= 254.0 / 255.0);
  TETSPAN_CHECK(channel(front, ci, cj, 0) == 0.0);
  // Inside: the volume in front attenuates the sphere, and the volume behind it is hidden: the
  // rays stopped at the sphere, so less volume colour than without it.
  TETSPAN_CHECK(gInside < 1.0 - 0.01 && gInside > 0.3);
  TETSPAN_CHECK(rInside < rFull - 0.01);
  // Far from the sphere the volume is unchanged.
  for (int i = 5; i < 60; i += 5)
  {
    TETSPAN_CHECK(channel(volumeOnly, i, 100, 0) == channel(inside, i, 100, 0));
  }
  return tetspan_test::TestResult("TestTetSpanVolumeMapperIntermix");
}
