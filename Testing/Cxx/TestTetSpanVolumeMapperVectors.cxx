// SPDX-License-Identifier: BSD-3-Clause
// Arrays of several components are rendered as ParaView colours them: colouring a 3-component
// point or cell array by its magnitude (the colour function's VectorMode) gives the same image
// (max difference 1e-6 per float channel) as colouring a precomputed scalar array holding that
// magnitude, and colouring by one component (VectorComponent) the same image as a scalar array
// holding that component. Dependent components (IndependentComponents off, 2 components) and a
// VectorComponent the array does not have are refused with an error and leave no image. Switching
// the coloured array keeps the mesh.
#include "TetSpanRenderTestScenes.h"
#include "TetSpanTestUtilities.h"
#include "vtkTetSpanVolumeMapper.h"

#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

using namespace tetspan_testing;

namespace
{

/// A 3-component array whose components are smooth functions of the scalar and the position
/// (signed, so the magnitude is not a component).
vtkSmartPointer<vtkDoubleArray> MakeVectors(vtkDataArray* scalar, vtkDataSet* grid, bool cells)
{
  auto v = vtkSmartPointer<vtkDoubleArray>::New();
  v->SetName("V");
  v->SetNumberOfComponents(3);
  v->SetNumberOfTuples(scalar->GetNumberOfTuples());
  const double* b = grid->GetBounds();
  for (vtkIdType i = 0; i < scalar->GetNumberOfTuples(); ++i)
  {
    double p[3] = { 0, 0, 0 };
    if (cells)
    {
      double pc[3], w[8];
      int sub = grid->GetCell(i)->GetParametricCenter(pc);
      grid->GetCell(i)->EvaluateLocation(sub, pc, p, w);
    }
    else
    {
      grid->GetPoint(i, p);
    }
    const double s = scalar->GetComponent(i, 0);
    const double u = (p[0] - b[0]) / std::max(1e-300, b[1] - b[0]);
    v->SetTuple3(i, s * (u - 0.4), 0.5 * s, s * std::sin(3.0 * u) - 0.2 * s);
  }
  return v;
}

/// One component or the Euclidean norm of every tuple, as a scalar array.
vtkSmartPointer<vtkDoubleArray> Extract(vtkDoubleArray* v, int component, const char* name)
{
  auto out = vtkSmartPointer<vtkDoubleArray>::New();
  out->SetName(name);
  out->SetNumberOfTuples(v->GetNumberOfTuples());
  for (vtkIdType i = 0; i < v->GetNumberOfTuples(); ++i)
  {
    const double* t = v->GetTuple3(i);
    out->SetValue(i,
      component >= 0 ? t[component] : std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]));
  }
  return out;
}

/// A ramp over [lo, hi] that does not clamp at zero opacity, so differences show.
vtkSmartPointer<vtkVolumeProperty> MakeProperty(double lo, double hi, double length)
{
  const double range[2] = { lo, hi };
  return MakeTestProperty(range, length);
}

double MaxAlpha(vtkFloatArray* image)
{
  double alpha = 0.0;
  for (vtkIdType i = 0; i < image->GetNumberOfTuples(); ++i)
  {
    alpha = std::max(alpha, double(image->GetComponent(i, 3)));
  }
  return alpha;
}

} // namespace

int TestTetSpanVolumeMapperVectors(int argc, char* argv[])
{
  double range[2];
  auto grid = LoadTetDataset(argc, argv, "bluntfin", range);
  TETSPAN_CHECK(grid != nullptr);
  if (!grid)
  {
    return tetspan_test::TestResult("TestTetSpanVolumeMapperVectors");
  }
  vtkDataArray* density = grid->GetPointData()->GetScalars();
  for (const bool cells : { false, true })
  {
    vtkSmartPointer<vtkDataArray> scalar = density;
    if (cells)
    {
      // Cell values: the mean of the cell's point scalars.
      auto cellScalar = vtkSmartPointer<vtkDoubleArray>::New();
      cellScalar->SetNumberOfTuples(grid->GetNumberOfCells());
      for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
      {
        vtkIdType npts;
        const vtkIdType* pts;
        grid->GetCellPoints(c, npts, pts);
        double sum = 0.0;
        for (vtkIdType k = 0; k < npts; ++k)
        {
          sum += density->GetComponent(pts[k], 0);
        }
        cellScalar->SetValue(c, sum / npts);
      }
      scalar = cellScalar;
    }
    auto v = MakeVectors(scalar, grid, cells);
    vtkDataSetAttributes* data =
      cells ? static_cast<vtkDataSetAttributes*>(grid->GetCellData()) : grid->GetPointData();
    data->AddArray(v);
    const char* names[4] = { "VMagnitude", "VX", "VY", "VZ" };
    for (int c = -1; c < 3; ++c)
    {
      auto extracted = Extract(v, c, names[c + 1]);
      data->AddArray(extracted);
      double r[2];
      extracted->GetRange(r);
      auto property = MakeProperty(r[0], r[1], grid->GetLength());
      vtkColorTransferFunction* color = property->GetRGBTransferFunction(0);
      if (c < 0)
      {
        color->SetVectorModeToMagnitude();
      }
      else
      {
        color->SetVectorModeToComponent();
        color->SetVectorComponent(c);
      }
      MapperScene scene(grid->GetBounds(), property, grid);
      vtkNew<vtkFloatArray> byVector;
      byVector->DeepCopy(scene.Render("V", cells));
      vtkFloatArray* byScalar = scene.Render(names[c + 1], cells);
      const double diff = MaxDifference(byVector, byScalar);
      std::printf("%s V %s: max difference %.3g (max alpha %.3f)\n", cells ? "cell" : "point",
        names[c + 1], diff, MaxAlpha(byScalar));
      TETSPAN_CHECK(diff <= 1e-6);
      // Switching the coloured array refreshes the scalars only.
      TETSPAN_CHECK(scene.Mapper->GetNumberOfMeshBuilds() == 1);
      TETSPAN_CHECK(scene.Mapper->GetNumberOfScalarUpdates() == 2);
      TETSPAN_CHECK(MaxAlpha(byScalar) > 0.05); // something was drawn
    }
  }

  // Refused: dependent components, and a component the array does not have.
  auto two = vtkSmartPointer<vtkDoubleArray>::New();
  two->SetName("Two");
  two->SetNumberOfComponents(2);
  two->SetNumberOfTuples(grid->GetNumberOfPoints());
  two->Fill(1.0);
  grid->GetPointData()->AddArray(two);
  auto property = MakeProperty(range[0], range[1], grid->GetLength());
  for (const bool dependent : { true, false })
  {
    property->SetIndependentComponents(dependent ? 0 : 1);
    property->GetRGBTransferFunction(0)->SetVectorModeToComponent();
    property->GetRGBTransferFunction(0)->SetVectorComponent(dependent ? 0 : 5);
    MapperScene scene(grid->GetBounds(), property, grid);
    vtkNew<ErrorCounter> errors;
    errors->Watch(scene.Mapper);
    vtkFloatArray* image = scene.Render("Two", false);
    std::printf("%s: %d error(s): %s\n",
      dependent ? "IndependentComponents off" : "VectorComponent 5", errors->Errors,
      errors->LastMessage.c_str());
    TETSPAN_CHECK(errors->Errors >= 1);
    TETSPAN_CHECK(image->GetNumberOfTuples() == 0); // no frame was rendered
  }
  return tetspan_test::TestResult("TestTetSpanVolumeMapperVectors");
}
