// SPDX-License-Identifier: BSD-3-Clause
// vtkTetSpanVolumeMapper (Exact) against vtkUnstructuredGridVolumeRayCastMapper with
// vtkUnstructuredGridLinearRayIntegrator (VTK's exact integrator) on data that is not made of
// tetrahedra, split once by vtkTetSpanTetrahedralConnectivity so that both mappers render the
// same tets:
// - disk_out_ref.ex2 (ParaView's tutorial dataset, Exodus II, a multiblock of hexahedra), read
//   by vtkExodusIIReader, its blocks merged, coloured by the point array Temp and by the cell
//   array GlobalElementId (the file's only stored cell array, ObjectId, is 1 in every cell);
// - MixedCells.vtu (Testing/Data/generate_mixed_cells.py: hexahedra, wedges, pyramids and
//   tetrahedra), coloured by its double point array Wave and its integer point array Index.
// Every case at two views, same rays (VTKPixelConvention): TetSpan's float image and VTK's own
// 8-bit image must agree to PSNR >= 90 dB over premultiplied RGBA (CompareWithTruncated), the
// bound of TestTetSpanVolumeMapperVTKAgreement. Also: the split has no non-manifold or
// degenerate tet, MixedCells' tets have no inner boundary (boundary area = the box's surface),
// the volume covers part of the image, and the two arrays of a dataset give different images
// (the array selection reaches both mappers).
//
// Two limits of VTK's mapper shape the cases. (1) Its Bunyk iterator stores the interpolated
// entry and exit scalars in arrays of the input's type, so an integer array is truncated at
// every face crossing (42-44 dB against its own rendering of the same values as doubles): VTK
// is given a vtkDoubleArray copy of Index, and TetSpan must render Index and that copy to the
// same image. (2) disk_out_ref's axis is an edge of many cells and its planes x = 0 and y = 0
// hold faces; VTK's rays that pass exactly through them stop early (the thesis cameras aim at
// the centre of the bounds, on the axis: a dark cross at view (0,0,0), 35 dB, and a dark pixel
// at the centre of other views), where TetSpan's pixels follow their neighbours. The camera is
// therefore moved off the centre by a fraction of a pixel, so that no ray meets those planes
// exactly; both mappers then agree to 90 dB and more.
#include "TetSpanRenderTestScenes.h"
#include "TetSpanTestUtilities.h"
#include "vtkTetSpanTetrahedralConnectivity.h"
#include "vtkTetSpanVolumeMapper.h"

#include "vtkAppendFilter.h"
#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDataObjectTreeIterator.h"
#include "vtkDoubleArray.h"
#include "vtkExodusIIReader.h"
#include "vtkIdTypeArray.h"
#include "vtkFloatArray.h"
#include "vtkMath.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridLinearRayIntegrator.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkXMLUnstructuredGridReader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

using namespace tetspan_testing;

namespace
{
const double MinimumPSNR = 90.0; // as TestTetSpanVolumeMapperVTKAgreement (measured: 164.8 dB)

/// Every 3-D unstructured block of an Exodus file, appended with coincident points merged (what
/// ParaView's Merge Blocks does), then split into positive tets with adjacency.
vtkSmartPointer<vtkUnstructuredGrid> ReadExodusAsTets(const std::string& file)
{
  vtkNew<vtkExodusIIReader> reader;
  reader->SetFileName(file.c_str());
  reader->UpdateInformation();
  reader->SetAllArrayStatus(vtkExodusIIReader::NODAL, 1);
  reader->SetAllArrayStatus(vtkExodusIIReader::ELEM_BLOCK, 1);
  reader->SetGenerateGlobalElementIdArray(1);
  reader->Update();
  vtkNew<vtkAppendFilter> append;
  append->MergePointsOn();
  vtkNew<vtkDataObjectTreeIterator> it;
  it->SetDataSet(reader->GetOutput());
  int blocks = 0;
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
  {
    auto* ug = vtkUnstructuredGrid::SafeDownCast(it->GetCurrentDataObject());
    if (ug && ug->GetNumberOfCells() > 0)
    {
      append->AddInputData(ug);
      ++blocks;
    }
  }
  if (blocks == 0)
  {
    std::fprintf(stderr, "no unstructured block in %s\n", file.c_str());
    return nullptr;
  }
  append->Update();
  vtkNew<vtkTetSpanTetrahedralConnectivity> tets;
  tets->SetInputConnection(append->GetOutputPort());
  tets->Update();
  std::printf("%s: %d block(s), %lld cells -> %lld tets\n", file.c_str(), blocks,
    static_cast<long long>(append->GetOutput()->GetNumberOfCells()),
    static_cast<long long>(tets->GetOutput()->GetNumberOfCells()));
  return tets->GetOutput();
}

vtkSmartPointer<vtkUnstructuredGrid> ReadVTUAsTets(const std::string& file)
{
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(file.c_str());
  reader->Update();
  if (reader->GetOutput()->GetNumberOfCells() == 0)
  {
    std::fprintf(stderr, "cannot read %s\n", file.c_str());
    return nullptr;
  }
  vtkNew<vtkTetSpanTetrahedralConnectivity> tets;
  tets->SetInputConnection(reader->GetOutputPort());
  tets->Update();
  std::printf("%s: %lld cells -> %lld tets\n", file.c_str(),
    static_cast<long long>(reader->GetOutput()->GetNumberOfCells()),
    static_cast<long long>(tets->GetOutput()->GetNumberOfCells()));
  return tets->GetOutput();
}

/// Total area of the tet faces without a neighbour (TetSpanNeighbors == -1).
double BoundaryArea(vtkUnstructuredGrid* grid)
{
  auto* nb = vtkIdTypeArray::SafeDownCast(
    grid->GetCellData()->GetArray(vtkTetSpanTetrahedralConnectivity::NeighborsArrayName()));
  if (!nb)
  {
    return -1.0;
  }
  // Face f is opposite vertex f.
  const int faces[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
  double area = 0.0;
  vtkIdType npts;
  const vtkIdType* pts;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    grid->GetCellPoints(c, npts, pts);
    for (int f = 0; f < 4; ++f)
    {
      if (nb->GetValue(4 * c + f) >= 0)
      {
        continue;
      }
      double p[3][3];
      for (int v = 0; v < 3; ++v)
      {
        grid->GetPoint(pts[faces[f][v]], p[v]);
      }
      const double u[3] = { p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2] };
      const double w[3] = { p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2] };
      const double n[3] = { u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
        u[0] * w[1] - u[1] * w[0] };
      area += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    }
  }
  return area;
}

/// Fraction of pixels of a float RGBA image with an alpha of at least half an 8-bit level.
double Coverage(vtkFloatArray* img)
{
  const vtkIdType n = img->GetNumberOfTuples();
  vtkIdType covered = 0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    covered += img->GetValue(4 * i + 3) >= 0.5 / 255.0 ? 1 : 0;
  }
  return static_cast<double>(covered) / std::max<vtkIdType>(1, n);
}

/// PSNR (dB, peak 1) between two float images of the same size.
double FloatPSNR(vtkFloatArray* a, vtkFloatArray* b)
{
  const vtkIdType n = a->GetNumberOfValues();
  if (n == 0 || n != b->GetNumberOfValues())
  {
    return 0.0;
  }
  double sum = 0.0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double d = double(a->GetValue(i)) - double(b->GetValue(i));
    sum += d * d;
  }
  return sum > 0.0 ? -10.0 * std::log10(sum / n) : std::numeric_limits<double>::infinity();
}

struct Case
{
  const char* Dataset;
  vtkUnstructuredGrid* Grid;
  const char* Array;    ///< rendered by TetSpan
  const char* VTKArray; ///< rendered by VTK: Array, or a double copy of an integer Array
  bool Cell;
};

/// Moves the camera (position and focal point) by (dx, dy) pixels of a parallel projection.
void PanByPixels(vtkRenderer* ren, int height, double dx, double dy)
{
  vtkCamera* cam = ren->GetActiveCamera();
  double fp[3], pos[3], up[3], dir[3], right[3];
  cam->GetFocalPoint(fp);
  cam->GetPosition(pos);
  cam->GetViewUp(up);
  for (int i = 0; i < 3; ++i)
  {
    dir[i] = fp[i] - pos[i];
  }
  vtkMath::Normalize(dir);
  vtkMath::Cross(dir, up, right);
  vtkMath::Normalize(right);
  const double pixel = 2.0 * cam->GetParallelScale() / height;
  for (int i = 0; i < 3; ++i)
  {
    const double shift = (dx * right[i] + dy * up[i]) * pixel;
    fp[i] += shift;
    pos[i] += shift;
  }
  cam->SetFocalPoint(fp);
  cam->SetPosition(pos);
  ren->ResetCameraClippingRange();
}

/// A vtkDoubleArray copy of point array `name`, added to grid as `name`_double.
std::string AddDoubleCopy(vtkUnstructuredGrid* grid, const char* name)
{
  const std::string copyName = std::string(name) + "_double";
  vtkDataArray* source = grid->GetPointData()->GetArray(name);
  if (source)
  {
    vtkNew<vtkDoubleArray> copy;
    copy->DeepCopy(source);
    copy->SetName(copyName.c_str());
    grid->GetPointData()->AddArray(copy);
  }
  return copyName;
}

/// Renders one array with both mappers at two views; returns the lowest PSNR and keeps the first
/// image for the comparison between arrays.
double RenderCase(const Case& c, vtkSmartPointer<vtkFloatArray>& firstImage)
{
  vtkDataArray* array = c.Cell ? c.Grid->GetCellData()->GetArray(c.Array)
                               : c.Grid->GetPointData()->GetArray(c.Array);
  TETSPAN_CHECK(array != nullptr);
  if (!array)
  {
    return 0.0;
  }
  double range[2];
  array->GetRange(range);
  TETSPAN_CHECK(range[1] > range[0]);
  auto property = MakeTestProperty(range, c.Grid->GetLength());
  vtkNew<vtkTetSpanVolumeMapper> tetspan;
  vtkNew<VTKRayCastImageMapper> bunyk;
  tetspan->SetInputData(c.Grid);
  tetspan->SetSamplingModeToExact();
  tetspan->VTKPixelConventionOn();
  bunyk->SetInputData(c.Grid);
  bunyk->AutoAdjustSampleDistancesOff();
  bunyk->SetImageSampleDistance(1.0);
  vtkNew<vtkUnstructuredGridLinearRayIntegrator> linear;
  bunyk->SetRayIntegrator(linear);
  vtkUnstructuredGridVolumeMapper* mappers[2] = { tetspan, bunyk };
  for (vtkUnstructuredGridVolumeMapper* m : mappers)
  {
    if (c.Cell)
    {
      m->SetScalarModeToUseCellFieldData();
    }
    else
    {
      m->SetScalarModeToUsePointFieldData();
    }
  }
  tetspan->SelectScalarArray(c.Array);
  bunyk->SelectScalarArray(c.VTKArray);
  vtkNew<vtkVolume> volume;
  volume->SetProperty(property);
  vtkNew<vtkRenderer> ren;
  ren->AddVolume(volume);
  vtkNew<vtkRenderWindow> win;
  win->SetOffScreenRendering(1);
  win->AddRenderer(ren);
  const int size = 160;
  // Small: VTK's linear integrator takes seconds per frame at 240x240 on the disk.
  win->SetSize(size, size);
  const double views[2][3] = { { 0, 0, 0 }, { 45, 45, 45 } };
  double worst = std::numeric_limits<double>::infinity();
  for (const auto& v : views)
  {
    SetThesisCamera(ren, c.Grid->GetBounds(), v[0], v[1], v[2]);
    PanByPixels(ren, size, 0.37, 0.29);
    volume->SetMapper(tetspan);
    win->Render();
    auto a = vtkSmartPointer<vtkFloatArray>::New();
    tetspan->GetLastImage(a);
    volume->SetMapper(bunyk);
    win->Render();
    const ImageDifference d = CompareWithTruncated(a, bunyk->GetLastImage(), size);
    const double coverage = Coverage(a);
    std::printf("%s %s (%s) view (%g,%g,%g): PSNR %.2f dB, RMSE %.6f, max %.4f, VTK dropouts %d, "
                "coverage %.2f, TetSpan %.3f s\n",
      c.Dataset, c.Array, c.Cell ? "cell" : "point", v[0], v[1], v[2], d.PSNR, d.RMSE, d.MaxAbs,
      d.VTKDropouts, coverage, tetspan->GetLastRenderTime());
    TETSPAN_CHECK(d.PSNR >= MinimumPSNR);
    TETSPAN_CHECK(d.VTKDropouts <= MaximumDropouts);
    TETSPAN_CHECK(coverage > 0.05);
    TETSPAN_CHECK(tetspan->GetLastNumberOfIntersections() > 0);
    worst = std::min(worst, d.PSNR);
    if (!firstImage)
    {
      firstImage = a;
      if (std::string(c.Array) != c.VTKArray)
      {
        // TetSpan reads the integers as the doubles VTK is given: the very same image.
        tetspan->SelectScalarArray(c.VTKArray);
        volume->SetMapper(tetspan);
        win->Render();
        vtkNew<vtkFloatArray> copy;
        tetspan->GetLastImage(copy);
        const double same = MaxDifference(a, copy);
        std::printf("%s: TetSpan on %s and on %s, max difference %g\n", c.Dataset, c.Array,
          c.VTKArray, same);
        TETSPAN_CHECK(same == 0.0);
        tetspan->SelectScalarArray(c.Array);
      }
    }
  }
  return worst;
}
} // namespace

int TestTetSpanVolumeMapperRealData(int argc, char* argv[])
{
  auto disk = ReadExodusAsTets(GetDataPath(argc, argv, "disk_out_ref.ex2"));
  auto mixed = ReadVTUAsTets(GetDataPath(argc, argv, "MixedCells.vtu"));
  TETSPAN_CHECK(disk != nullptr && mixed != nullptr);
  if (!disk || !mixed)
  {
    return tetspan_test::TestResult("TestTetSpanVolumeMapperRealData");
  }
  for (vtkUnstructuredGrid* g : { disk.Get(), mixed.Get() })
  {
    TETSPAN_CHECK(GetFieldCount(g, "TetSpanNonManifoldFaces") == 0);
    TETSPAN_CHECK(GetFieldCount(g, "TetSpanDegenerateTets") == 0);
    TETSPAN_CHECK(ComputeTetStats(g).NonTets == 0);
  }
  // MixedCells is a box: a conforming split has no boundary inside it.
  const double* b = mixed->GetBounds();
  const double lx = b[1] - b[0], ly = b[3] - b[2], lz = b[5] - b[4];
  const double boxArea = 2.0 * (lx * ly + ly * lz + lz * lx);
  const double area = BoundaryArea(mixed);
  std::printf("MixedCells boundary area %.9g, box surface %.9g\n", area, boxArea);
  TETSPAN_CHECK(std::fabs(area - boxArea) <= 1e-9 * boxArea);

  const std::string indexCopy = AddDoubleCopy(mixed, "Index");
  const Case cases[2][2] = {
    { { "disk_out_ref", disk, "Temp", "Temp", false },
      { "disk_out_ref", disk, "GlobalElementId", "GlobalElementId", true } },
    { { "MixedCells", mixed, "Wave", "Wave", false },
      { "MixedCells", mixed, "Index", indexCopy.c_str(), false } }
  };
  double worst = std::numeric_limits<double>::infinity();
  for (const auto& pair : cases)
  {
    vtkSmartPointer<vtkFloatArray> first[2];
    for (int i = 0; i < 2; ++i)
    {
      worst = std::min(worst, RenderCase(pair[i], first[i]));
    }
    if (first[0] && first[1])
    {
      const double psnr = FloatPSNR(first[0], first[1]);
      std::printf("%s: %s against %s, PSNR %.2f dB (different arrays, different images)\n",
        pair[0].Dataset, pair[0].Array, pair[1].Array, psnr);
      TETSPAN_CHECK(psnr < 40.0);
    }
  }
  std::printf("lowest PSNR against VTK's exact integrator: %.2f dB (at least %.0f required)\n",
    worst, MinimumPSNR);
  return tetspan_test::TestResult("TestTetSpanVolumeMapperRealData");
}
