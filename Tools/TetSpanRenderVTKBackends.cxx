// SPDX-License-Identifier: BSD-3-Clause
// The vtk-* back ends of tetspan-render (TetSpanRenderBackends.h): VTK's unstructured-grid
// volume mappers with the scene's mesh, scalars, transfer function and camera.
#include "TetSpanRenderBackends.h"

#include "TetSpanRenderOptions.h"
#include "TetSpanRenderScene.h"
#include "TetSpanRenderTransferFunction.h"

#include "vtkCamera.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkProjectedTetrahedraMapper.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGridLinearRayIntegrator.h"
#include "vtkUnstructuredGridVolumeRayCastMapper.h"
#include "vtkUnstructuredGridVolumeZSweepMapper.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWindowToImageFilter.h"

#include <cstdlib>

namespace tetspan
{
namespace tools
{
namespace
{

/// VTK camera that reproduces tetspan::Camera::Orbit (parallel or perspective, pixel centres).
void SetVTKCamera(const tetspan::Camera& cam, const double center[3], double perspectiveAngle,
  vtkCamera* vcam)
{
  const double* m = cam.EyeFromWorld;
  // The eye looks down -z_eye: the world direction of +z_eye is row 2, of +y_eye row 1.
  const double zAxis[3] = { m[8], m[9], m[10] };
  const double yAxis[3] = { m[4], m[5], m[6] };
  // t_z = -row2 . center - eyeDistance.
  const double distance =
    -(m[11] + zAxis[0] * center[0] + zAxis[1] * center[1] + zAxis[2] * center[2]);
  vcam->SetFocalPoint(center[0], center[1], center[2]);
  vcam->SetPosition(center[0] + distance * zAxis[0], center[1] + distance * zAxis[1],
    center[2] + distance * zAxis[2]);
  vcam->SetViewUp(yAxis[0], yAxis[1], yAxis[2]);
  vcam->SetWindowCenter(0.0, 0.0);
  if (perspectiveAngle > 0.0)
  {
    vcam->SetParallelProjection(0);
    vcam->SetUseHorizontalViewAngle(0);
    vcam->SetViewAngle(perspectiveAngle);
  }
  else
  {
    vcam->SetParallelProjection(1);
    vcam->SetParallelScale(0.5 * cam.Height / cam.Fy);
  }
}

/// The mapper of --algorithm, sampling every pixel (no automatic image sample distance).
vtkSmartPointer<vtkUnstructuredGridVolumeMapper> CreateMapper(const RenderToolOptions& o)
{
  if (o.Mapper == VTKMapper::Bunyk || o.Mapper == VTKMapper::BunykLinear)
  {
    vtkNew<vtkUnstructuredGridVolumeRayCastMapper> rc;
    rc->AutoAdjustSampleDistancesOff();
    rc->SetImageSampleDistance(1.0);
    rc->SetMinimumImageSampleDistance(1.0);
    rc->SetMaximumImageSampleDistance(1.0);
    if (o.Threads > 0)
    {
      rc->SetNumberOfThreads(o.Threads);
    }
    if (o.Mapper == VTKMapper::BunykLinear)
    {
      vtkNew<vtkUnstructuredGridLinearRayIntegrator> linear;
      rc->SetRayIntegrator(linear);
    }
    return rc.Get();
  }
  if (o.Mapper == VTKMapper::ZSweep)
  {
    vtkNew<vtkUnstructuredGridVolumeZSweepMapper> zs;
    zs->AutoAdjustSampleDistancesOff();
    zs->SetImageSampleDistance(1.0);
    zs->SetMinimumImageSampleDistance(1.0);
    zs->SetMaximumImageSampleDistance(1.0);
    return zs.Get();
  }
  return vtkSmartPointer<vtkProjectedTetrahedraMapper>::New();
}

vtkSmartPointer<vtkVolume> CreateVolume(const RenderToolOptions& o, const RenderScene& scene,
  const RenderTransferFunctions& tf)
{
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(tf.Color);
  property->SetScalarOpacity(tf.Opacity);
  property->SetScalarOpacityUnitDistance(1.0);
  property->SetInterpolationTypeToLinear();
  property->ShadeOff();

  vtkSmartPointer<vtkUnstructuredGridVolumeMapper> mapper = CreateMapper(o);
  mapper->SetInputData(scene.Grid);
  mapper->SelectScalarArray(scene.Scalars.Name.c_str());
  if (scene.Scalars.CellData)
  {
    mapper->SetScalarModeToUseCellFieldData();
  }
  else
  {
    mapper->SetScalarModeToUsePointFieldData();
  }
  auto volume = vtkSmartPointer<vtkVolume>::New();
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  return volume;
}

/// The window's RGBA into result.RGBA and CoveredPixels.
bool ReadBack(const RenderToolOptions& o, vtkRenderWindow* win, RunResult& result,
  std::string* error)
{
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(win);
  grab->SetInputBufferTypeToRGBA();
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOff();
  grab->Update();
  vtkImageData* img = grab->GetOutput();
  int dims[3];
  img->GetDimensions(dims);
  auto* bytes = vtkUnsignedCharArray::SafeDownCast(img->GetPointData()->GetScalars());
  if (!bytes || dims[0] != o.Width || dims[1] != o.Height || bytes->GetNumberOfComponents() != 4)
  {
    *error = "could not read back the RGBA framebuffer";
    return false;
  }
  // The framebuffer holds VTK's premultiplied RGBA8 (blended with ONE, ONE_MINUS_SRC_ALPHA over
  // a transparent black background), bottom row first like the core's image.
  const size_t n = static_cast<size_t>(o.Width) * o.Height;
  result.RGBA.resize(4 * n);
  const unsigned char* src = bytes->GetPointer(0);
  for (size_t k = 0; k < 4 * n; ++k)
  {
    result.RGBA[k] = src[k] / 255.0f;
  }
  for (size_t p = 0; p < n; ++p)
  {
    result.CoveredPixels += src[4 * p + 3] > 0 ? 1 : 0;
  }
  return true;
}
} // namespace

bool RenderWithVTK(const RenderToolOptions& o, const RenderScene& scene,
  const RenderTransferFunctions& tf, const tetspan::Camera& camera, RunResult& result,
  std::string* error)
{
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display)
  {
    *error = "the vtk-* algorithms need an X display (Debian's VTK renders offscreen through "
             "GLX): set DISPLAY or run under xvfb-run -a -s \"-screen 0 1280x1024x24\"";
    return false;
  }
  vtkSmartPointer<vtkVolume> volume = CreateVolume(o, scene, tf);
  vtkNew<vtkRenderer> ren;
  ren->SetBackground(0, 0, 0);
  ren->SetBackgroundAlpha(0.0);
  ren->AddVolume(volume);
  vtkNew<vtkCamera> vcam;
  SetVTKCamera(camera, scene.Center, o.Perspective, vcam);
  ren->SetActiveCamera(vcam);
  ren->ResetCameraClippingRange();

  vtkNew<vtkRenderWindow> win;
  win->SetOffScreenRendering(1);
  win->SetAlphaBitPlanes(1);
  win->SetMultiSamples(0);
  win->SetSize(o.Width, o.Height);
  win->AddRenderer(ren);

  StartMemory(result);
  for (int r = 0; r < o.Repeat; ++r)
  {
    if (o.Orbit != 0.0)
    {
      SetVTKCamera(camera.TurnedAboutViewUp(scene.Center, (r + 1) * o.Orbit), scene.Center,
        o.Perspective, vcam);
      ren->ResetCameraClippingRange();
    }
    const auto t0 = Clock::now();
    win->Render();
    win->WaitForCompletion();
    result.Times.push_back(Seconds(t0, Clock::now()));
    auto* pt = vtkProjectedTetrahedraMapper::SafeDownCast(volume->GetMapper());
    if (r == 0 && pt && !pt->IsSupported(win))
    {
      *error = "vtkProjectedTetrahedraMapper is not supported by this OpenGL context";
      return false;
    }
  }
  result.AfterRender = ReadMemory();
  if (!ReadBack(o, win, result, error))
  {
    return false;
  }
  result.AlgorithmUsed = o.Algorithm;
  return true;
}

} // namespace tools
} // namespace tetspan
