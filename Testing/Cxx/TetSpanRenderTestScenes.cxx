// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanRenderTestScenes.h"

#include "TetSpanTestUtilities.h"
#include "vtkTetSpanStructuredToTetrahedra.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkImageData.h"
#include "vtkMath.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkStructuredGrid.h"
#include "vtkTransform.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridReader.h"
#include "vtkVolumeProperty.h"
#include "vtkWindowToImageFilter.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tetspan_testing
{

vtkSmartPointer<vtkUnstructuredGrid> LoadTetDataset(
  int argc, char* argv[], const std::string& name, double range[2])
{
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  if (name == "spx" || name == "post")
  {
    vtkNew<vtkUnstructuredGridReader> reader;
    reader->SetFileName(GetDataPath(argc, argv, name == "spx" ? "spx.vtk" : "post.vtk").c_str());
    reader->ReadAllScalarsOn();
    reader->ReadAllFieldsOn();
    reader->Update();
    grid = reader->GetOutput();
    if (name == "post")
    {
      grid->GetPointData()->SetActiveScalars("Pressure");
    }
  }
  else
  {
    const char* files[3][2] = { { "bluntfinxyz.bin", "bluntfinq.bin" },
      { "combxyz.bin", "combq.bin" }, { "postxyz.bin", "postq.bin" } };
    const int k = name == "bluntfin" ? 0 : (name == "combustor" ? 1 : 2);
    auto sg = ReadPlot3D(
      GetDataPath(argc, argv, files[k][0]), GetDataPath(argc, argv, files[k][1]), false);
    if (!sg)
    {
      return nullptr;
    }
    vtkNew<vtkTetSpanStructuredToTetrahedra> tets;
    tets->SetInputData(sg);
    tets->Update();
    grid = tets->GetOutput();
    grid->GetPointData()->SetActiveScalars("Density");
  }
  if (!grid || !grid->GetPointData()->GetScalars())
  {
    return nullptr;
  }
  grid->GetPointData()->GetScalars()->GetRange(range);
  return grid;
}

vtkSmartPointer<vtkVolumeProperty> MakeTestProperty(
  const double range[2], double meshLength, double depthScale)
{
  const double r0 = range[0], r1 = range[1];
  const double xs[5] = { r0, r0 + 0.25 * (r1 - r0), r0 + 0.5 * (r1 - r0), r0 + 0.75 * (r1 - r0),
    r1 };
  const double rgb[5][3] = { { 0.1, 0.2, 0.9 }, { 0.3, 0.7, 1.0 }, { 1.0, 1.0, 1.0 },
    { 1.0, 0.6, 0.2 }, { 0.9, 0.1, 0.1 } };
  const double a[5] = { 0.0, 0.4, 0.15, 0.7, 1.0 };
  vtkNew<vtkColorTransferFunction> color;
  vtkNew<vtkPiecewiseFunction> opacity;
  for (int i = 0; i < 5; ++i)
  {
    color->AddRGBPoint(xs[i], rgb[i][0], rgb[i][1], rgb[i][2]);
    opacity->AddPoint(xs[i], a[i]);
  }
  auto property = vtkSmartPointer<vtkVolumeProperty>::New();
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  // tau = a / unit: a ray of the mesh's length with a = 1 has optical depth depthScale.
  property->SetScalarOpacityUnitDistance(meshLength / depthScale);
  property->SetInterpolationTypeToLinear();
  property->ShadeOff();
  return property;
}

void SetThesisCamera(vtkRenderer* ren, const double b[6], double theta, double phi, double omega,
  bool perspective)
{
  // The volume rotated by Rz Ry Rx about its centre, seen along -z with up y, is the same as a
  // camera rotated by the inverse: position/up are the rotated-back +z and +y axes.
  vtkNew<vtkTransform> rot;
  rot->PostMultiply();
  rot->RotateX(theta);
  rot->RotateY(phi);
  rot->RotateZ(omega);
  rot->Inverse();
  double dir[3], up[3];
  const double z[3] = { 0, 0, 1 }, y[3] = { 0, 1, 0 };
  rot->TransformVector(z, dir);
  rot->TransformVector(y, up);
  const double c[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  const double radius = 0.5 *
    std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
      (b[5] - b[4]) * (b[5] - b[4]));
  vtkCamera* cam = ren->GetActiveCamera();
  cam->SetFocalPoint(c);
  const double dist = 4.0 * radius;
  cam->SetPosition(c[0] + dist * dir[0], c[1] + dist * dir[1], c[2] + dist * dir[2]);
  cam->SetViewUp(up);
  cam->SetParallelProjection(!perspective);
  cam->SetParallelScale(radius * 1.02);
  cam->SetViewAngle(2.0 * vtkMath::DegreesFromRadians(std::asin(1.0 / 4.0)) * 1.04);
  ren->ResetCameraClippingRange();
}

vtkSmartPointer<vtkImageData> Grab(vtkRenderWindow* win)
{
  win->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(win);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->DeepCopy(grab->GetOutput());
  return img;
}

MapperScene::MapperScene(
  const double bounds[6], vtkVolumeProperty* property, vtkUnstructuredGrid* input)
{
  this->Window->SetSize(160, 120);
  this->Window->SetOffScreenRendering(1);
  this->Window->AddRenderer(this->Renderer);
  if (input)
  {
    this->Mapper->SetInputData(input);
  }
  this->Mapper->SetSamplingModeToExact();
  this->Volume->SetMapper(this->Mapper);
  this->Volume->SetProperty(property);
  this->Renderer->AddVolume(this->Volume);
  SetThesisCamera(this->Renderer, bounds, 0, 0, 0);
}

vtkFloatArray* MapperScene::Render(vtkUnstructuredGrid* grid)
{
  this->Mapper->SetInputData(grid);
  return this->RenderImage();
}

vtkFloatArray* MapperScene::Render(const char* name, bool cells)
{
  this->Mapper->SetScalarMode(
    cells ? VTK_SCALAR_MODE_USE_CELL_FIELD_DATA : VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  this->Mapper->SelectScalarArray(name);
  return this->RenderImage();
}

vtkFloatArray* MapperScene::RenderImage()
{
  // Emptied first, so that a refused frame leaves no image of an earlier one.
  this->Image->Reset();
  this->Window->Render();
  this->Mapper->GetLastImage(this->Image);
  return this->Image;
}

double MaxDifference(vtkFloatArray* a, vtkFloatArray* b)
{
  if (a->GetNumberOfValues() != b->GetNumberOfValues() || a->GetNumberOfValues() == 0)
  {
    return HUGE_VAL;
  }
  double worst = 0.0;
  for (vtkIdType i = 0; i < a->GetNumberOfValues(); ++i)
  {
    const double d = std::fabs(double(a->GetValue(i)) - double(b->GetValue(i)));
    worst = std::isnan(d) ? HUGE_VAL : std::max(worst, d);
  }
  return worst;
}

ImageDifference CompareImages(vtkImageData* a, vtkImageData* b, int components)
{
  ImageDifference d;
  auto* pa = vtkUnsignedCharArray::SafeDownCast(a->GetPointData()->GetScalars());
  auto* pb = vtkUnsignedCharArray::SafeDownCast(b->GetPointData()->GetScalars());
  if (!pa || !pb || pa->GetNumberOfTuples() != pb->GetNumberOfTuples())
  {
    d.RMSE = d.MaxAbs = 1.0;
    return d;
  }
  const int ca = pa->GetNumberOfComponents(), cb = pb->GetNumberOfComponents();
  double sum = 0;
  vtkIdType n = 0;
  for (vtkIdType i = 0; i < pa->GetNumberOfTuples(); ++i)
  {
    for (int c = 0; c < components && c < ca && c < cb; ++c)
    {
      const double e = (double(pa->GetValue(i * ca + c)) - pb->GetValue(i * cb + c)) / 255.0;
      sum += e * e;
      d.MaxAbs = std::max(d.MaxAbs, std::fabs(e));
      ++n;
    }
  }
  d.RMSE = n ? std::sqrt(sum / n) : 0.0;
  d.PSNR = d.RMSE > 0 ? 20.0 * std::log10(1.0 / d.RMSE) : std::numeric_limits<double>::infinity();
  return d;
}

vtkStandardNewMacro(VTKRayCastImageMapper);

vtkSmartPointer<vtkUnsignedCharArray> VTKRayCastImageMapper::GetLastImage()
{
  auto out = vtkSmartPointer<vtkUnsignedCharArray>::New();
  out->SetNumberOfComponents(4);
  const int w = this->ImageInUseSize[0], h = this->ImageInUseSize[1];
  if (!this->Image || w <= 0 || h <= 0)
  {
    return out;
  }
  out->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
  // The image lives in a power-of-two block, ImageMemorySize[0] pixels a row.
  for (int y = 0; y < h; ++y)
  {
    const unsigned char* row = this->Image + 4 * static_cast<size_t>(y) * this->ImageMemorySize[0];
    std::copy(row, row + 4 * w, out->GetPointer(4 * static_cast<vtkIdType>(y) * w));
  }
  return out;
}

ImageDifference CompareWithTruncated(
  vtkFloatArray* tetspan, vtkUnsignedCharArray* vtk, int width)
{
  ImageDifference d;
  const vtkIdType n = tetspan->GetNumberOfValues();
  if (n == 0 || n != vtk->GetNumberOfValues() || width <= 0 || n % (4 * width) != 0)
  {
    d.RMSE = d.MaxAbs = 1.0;
    return d;
  }
  const vtkIdType height = n / (4 * width);
  const unsigned char* b = vtk->GetPointer(0);
  auto dropout = [&](vtkIdType x, vtkIdType y) {
    const unsigned char* p = b + 4 * (y * width + x);
    if (x == 0 || y == 0 || x + 1 == width || y + 1 == height || p[0] || p[1] || p[2] || p[3])
    {
      return false;
    }
    const unsigned char* nb[4] = { p - 4, p + 4, p - 4 * width, p + 4 * width };
    for (int c = 0; c < 4; ++c)
    {
      int lo = 255, hi = 0;
      for (const unsigned char* q : nb)
      {
        if (q[3] == 0)
        {
          return false;
        }
        lo = std::min<int>(lo, q[c]);
        hi = std::max<int>(hi, q[c]);
      }
      const double f = 255.0 * tetspan->GetValue(4 * (y * width + x) + c);
      if (!(f >= lo - 2.0 && f <= hi + 3.0))
      {
        return false;
      }
    }
    return true;
  };
  double sum = 0.0;
  vtkIdType count = 0;
  for (vtkIdType y = 0; y < height; ++y)
  {
    for (vtkIdType x = 0; x < width; ++x)
    {
      if (dropout(x, y))
      {
        ++d.VTKDropouts;
        continue;
      }
      for (int c = 0; c < 4; ++c)
      {
        const vtkIdType i = 4 * (y * width + x) + c;
        const double f = tetspan->GetValue(i);
        const double v = b[i] / 255.0;
        const double e = std::max({ 0.0, v - f, f - (v + 1.0 / 255.0) });
        sum += e * e;
        d.MaxAbs = std::max(d.MaxAbs, std::isnan(e) ? 1.0 : e);
        ++count;
      }
    }
  }
  d.RMSE = std::sqrt(sum / std::max<vtkIdType>(1, count));
  d.PSNR = d.RMSE > 0 ? 20.0 * std::log10(1.0 / d.RMSE) : std::numeric_limits<double>::infinity();
  return d;
}

} // namespace tetspan_testing
