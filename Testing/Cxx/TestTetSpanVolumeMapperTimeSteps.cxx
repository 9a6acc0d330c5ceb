// SPDX-License-Identifier: BSD-3-Clause
// Time steps as readers deliver them: a new vtkUnstructuredGrid object whose points and cells
// hold the same values as the last one (copies, not shared arrays) keeps the mesh (no mesh build,
// one scalar update) and renders the image a fresh mapper renders for it; a grid with one point
// moved, a grid whose points were modified in place, and a grid with other connectivity are new
// meshes, again with a fresh mapper's image.
#include "TetSpanRenderTestScenes.h"
#include "TetSpanTestUtilities.h"
#include "vtkTetSpanVolumeMapper.h"

#include "vtkCellArray.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <cstdio>

using namespace tetspan_testing;

namespace
{

/// A grid with copies of `source`'s points and cells and the scalar s * scale + shift * x.
vtkSmartPointer<vtkUnstructuredGrid> TimeStep(
  vtkUnstructuredGrid* source, double scale, double shift)
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  points->DeepCopy(source->GetPoints());
  vtkNew<vtkCellArray> cells;
  cells->DeepCopy(source->GetCells());
  vtkNew<vtkUnsignedCharArray> types;
  types->DeepCopy(source->GetCellTypesArray());
  grid->SetPoints(points);
  grid->SetCells(types, cells);
  vtkDataArray* s = source->GetPointData()->GetScalars();
  vtkNew<vtkDoubleArray> values;
  values->SetName("s");
  values->SetNumberOfTuples(s->GetNumberOfTuples());
  for (vtkIdType i = 0; i < s->GetNumberOfTuples(); ++i)
  {
    values->SetValue(i, s->GetComponent(i, 0) * scale + shift * source->GetPoint(i)[0]);
  }
  grid->GetPointData()->SetScalars(values);
  return grid;
}

} // namespace

int TestTetSpanVolumeMapperTimeSteps(int argc, char* argv[])
{
  double range[2];
  auto source = LoadTetDataset(argc, argv, "bluntfin", range);
  TETSPAN_CHECK(source != nullptr);
  if (!source)
  {
    return tetspan_test::TestResult("TestTetSpanVolumeMapperTimeSteps");
  }
  const double* bounds = source->GetBounds();
  const double length = source->GetLength();
  auto property = MakeTestProperty(range, length);
  MapperScene scene(bounds, property);

  // Step 0, then step 1 (same geometry, new objects, other scalars).
  auto step0 = TimeStep(source, 1.0, 0.0);
  auto step1 = TimeStep(source, 0.9, 0.02 * (range[1] - range[0]) / length);
  scene.Render(step0);
  TETSPAN_CHECK(scene.Mapper->GetNumberOfMeshBuilds() == 1);
  vtkNew<vtkFloatArray> image0;
  image0->DeepCopy(scene.Image);
  vtkFloatArray* image1 = scene.Render(step1);
  std::printf("time step: %lld mesh builds, %lld scalar updates\n",
    static_cast<long long>(scene.Mapper->GetNumberOfMeshBuilds()),
    static_cast<long long>(scene.Mapper->GetNumberOfScalarUpdates()));
  TETSPAN_CHECK(scene.Mapper->GetNumberOfMeshBuilds() == 1);
  TETSPAN_CHECK(scene.Mapper->GetNumberOfScalarUpdates() == 2);
  TETSPAN_CHECK(MaxDifference(image0, image1) > 1e-3); // the new scalars are seen
  {
    MapperScene fresh(bounds, property);
    const double diff = MaxDifference(fresh.Render(step1), image1);
    std::printf("time step against a fresh mapper: max difference %.3g\n", diff);
    TETSPAN_CHECK(diff == 0.0);
  }

  // Back to step 0: the same image as the first frame.
  TETSPAN_CHECK(MaxDifference(scene.Render(step0), image0) == 0.0);
  TETSPAN_CHECK(scene.Mapper->GetNumberOfMeshBuilds() == 1);

  // Geometry that differs: one point moved (copied arrays), points modified in place, and a
  // grid with two cells swapped. Each is a new mesh, rendered as a fresh mapper renders it.
  auto moved = TimeStep(source, 1.0, 0.0);
  double p[3];
  const vtkIdType mid = moved->GetNumberOfPoints() / 2;
  moved->GetPoints()->GetPoint(mid, p);
  p[0] += 1e-3 * length;
  moved->GetPoints()->SetPoint(mid, p);
  auto inPlace = TimeStep(source, 1.0, 0.0);
  auto swapped = TimeStep(source, 1.0, 0.0);
  {
    vtkNew<vtkIdList> a, b;
    swapped->GetCellPoints(0, a);
    swapped->GetCellPoints(1, b);
    swapped->GetCells()->ReplaceCellAtId(0, b);
    swapped->GetCells()->ReplaceCellAtId(1, a);
  }
  vtkIdType builds = scene.Mapper->GetNumberOfMeshBuilds();
  for (vtkUnstructuredGrid* grid : { moved.Get(), inPlace.Get(), swapped.Get() })
  {
    vtkNew<vtkFloatArray> image;
    image->DeepCopy(scene.Render(grid));
    TETSPAN_CHECK(scene.Mapper->GetNumberOfMeshBuilds() == builds + 1);
    builds = scene.Mapper->GetNumberOfMeshBuilds();
    if (grid == inPlace.Get())
    {
      // Modified in place after the mapper built its mesh from this very grid.
      inPlace->GetPoints()->GetPoint(mid, p);
      p[1] += 1e-3 * length;
      inPlace->GetPoints()->SetPoint(mid, p);
      inPlace->GetPoints()->Modified();
      image->DeepCopy(scene.Render(grid));
      TETSPAN_CHECK(scene.Mapper->GetNumberOfMeshBuilds() == builds + 1);
      builds = scene.Mapper->GetNumberOfMeshBuilds();
    }
    MapperScene fresh(bounds, property);
    TETSPAN_CHECK(MaxDifference(fresh.Render(grid), image) == 0.0);
  }
  return tetspan_test::TestResult("TestTetSpanVolumeMapperTimeSteps");
}
