// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanRenderScene.h"

#include "TetSpanRenderOptions.h"
#include "TetSpanVTKBridge.h"

#include "vtkTetSpanStructuredToTetrahedra.h"
#include "vtkTetSpanTetrahedralConnectivity.h"

#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkMultiBlockPLOT3DReader.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkStructuredGrid.h"
#include "vtkUnstructuredGridReader.h"
#include "vtkXMLUnstructuredGridReader.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <map>

namespace tetspan
{
namespace tools
{
namespace
{
using Clock = std::chrono::steady_clock;

bool EndsWith(const std::string& s, const std::string& suffix)
{
  if (s.size() < suffix.size())
  {
    return false;
  }
  return std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(),
    [](unsigned char a, unsigned char b) { return std::tolower(a) == std::tolower(b); });
}

bool AllTetrahedra(vtkUnstructuredGrid* grid)
{
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    if (grid->GetCellType(c) != VTK_TETRA)
    {
      return false;
    }
  }
  return true;
}

/// Plot3D function numbers of vtkMultiBlockPLOT3DReader, by the array name the reader gives.
int Plot3DFunctionNumber(const std::string& name)
{
  static const std::map<std::string, int> functions = { { "Density", 100 }, { "Pressure", 110 },
    { "Temperature", 120 }, { "Enthalpy", 130 }, { "InternalEnergy", 140 },
    { "KineticEnergy", 144 }, { "VelocityMagnitude", 153 }, { "StagnationEnergy", 163 },
    { "Entropy", 170 }, { "Swirl", 184 }, { "VorticityMagnitude", 211 } };
  const auto it = functions.find(name);
  return it == functions.end() ? -1 : it->second;
}

/// --scalar, or Density for Plot3D input.
std::string RequestedScalar(const RenderToolOptions& o)
{
  const bool plot3d = o.Synthetic == 0 && !o.Xyz.empty();
  return o.Scalar.empty() && plot3d ? "Density" : o.Scalar;
}

vtkSmartPointer<vtkDataObject> ReadPlot3D(const RenderToolOptions& o, std::string* error)
{
  // The settings of /work/shared/data/README.md: binary, big-endian, one grid, no records.
  vtkNew<vtkMultiBlockPLOT3DReader> reader;
  reader->SetXYZFileName(o.Xyz.c_str());
  reader->SetQFileName(o.Q.c_str());
  reader->SetBinaryFile(1);
  reader->SetMultiGrid(0);
  reader->SetHasByteCount(0);
  reader->SetByteOrderToBigEndian();
  reader->SetIBlanking(o.IBlanking ? 1 : 0);
  reader->SetTwoDimensionalGeometry(0);
  reader->SetForceRead(1);
  reader->SetScalarFunctionNumber(100);
  reader->SetVectorFunctionNumber(202);
  const int fn = Plot3DFunctionNumber(RequestedScalar(o));
  if (fn > 0 && fn != 100)
  {
    reader->AddFunction(fn);
  }
  reader->Update();
  vtkMultiBlockDataSet* blocks = reader->GetOutput();
  if (!blocks || blocks->GetNumberOfBlocks() == 0 || !blocks->GetBlock(0))
  {
    *error = "cannot read the Plot3D files " + o.Xyz + " and " + o.Q;
    return nullptr;
  }
  return blocks->GetBlock(0);
}

/// The source cell's 8 corners around a refined point and their trilinear weights.
struct TrilinearCorners
{
  vtkIdType Id[8];
  double Weight[8];
};

vtkIdType PointId(const int* dims, int i, int j, int k)
{
  return vtkIdType(i) + dims[0] * (vtkIdType(j) + dims[1] * vtkIdType(k));
}

/// Point (i, j, k) of the grid refined r times per axis, in a source grid of dimensions d.
TrilinearCorners Corners(const int d[3], int r, int i, int j, int k)
{
  const int c[3] = { i, j, k };
  int lo[3];
  double w[3];
  for (int a = 0; a < 3; ++a)
  {
    lo[a] = std::min(c[a] / r, d[a] - 2 < 0 ? 0 : d[a] - 2);
    w[a] = double(c[a] - lo[a] * r) / r;
  }
  TrilinearCorners t;
  for (int corner = 0; corner < 8; ++corner)
  {
    const int o[3] = { corner & 1, (corner >> 1) & 1, (corner >> 2) & 1 };
    t.Weight[corner] =
      (o[0] ? w[0] : 1 - w[0]) * (o[1] ? w[1] : 1 - w[1]) * (o[2] ? w[2] : 1 - w[2]);
    t.Id[corner] = PointId(d, std::min(lo[0] + o[0], d[0] - 1), std::min(lo[1] + o[1], d[1] - 1),
      std::min(lo[2] + o[2], d[2] - 1));
  }
  return t;
}

/// Double arrays in `out` for the point arrays of `in` but its blanking; returns the sources in
/// the order of the new arrays.
std::vector<vtkDataArray*> AddRefinedArrays(vtkPointData* inPD, vtkPointData* outPD,
  vtkIdType count)
{
  std::vector<vtkDataArray*> arrays;
  for (int a = 0; a < inPD->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* src = inPD->GetArray(a);
    if (!src || std::string(src->GetName() ? src->GetName() : "") == "IBlank")
    {
      continue;
    }
    vtkSmartPointer<vtkDataArray> dst;
    dst.TakeReference(vtkDataArray::CreateDataArray(VTK_DOUBLE));
    dst->SetName(src->GetName());
    dst->SetNumberOfComponents(src->GetNumberOfComponents());
    dst->SetNumberOfTuples(count);
    outPD->AddArray(dst);
    arrays.push_back(src);
  }
  if (inPD->GetScalars() && inPD->GetScalars()->GetName())
  {
    outPD->SetActiveScalars(inPD->GetScalars()->GetName());
  }
  return arrays;
}

/// The grid refined r times per axis: points and point data trilinear in index space (a
/// curvilinear grid stays curvilinear), blanking dropped.
vtkSmartPointer<vtkStructuredGrid> RefineStructuredGrid(vtkStructuredGrid* in, int r)
{
  int d[3];
  in->GetDimensions(d);
  const int n[3] = { (d[0] - 1) * r + 1, (d[1] - 1) * r + 1, (d[2] - 1) * r + 1 };
  auto out = vtkSmartPointer<vtkStructuredGrid>::New();
  out->SetDimensions(n);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(vtkIdType(n[0]) * n[1] * n[2]);
  vtkPointData* outPD = out->GetPointData();
  const std::vector<vtkDataArray*> arrays =
    AddRefinedArrays(in->GetPointData(), outPD, points->GetNumberOfPoints());
  int maxComponents = 1;
  for (vtkDataArray* a : arrays)
  {
    maxComponents = std::max(maxComponents, a->GetNumberOfComponents());
  }
  std::vector<double> acc(maxComponents);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
      {
        // One set of corners and weights for the point and every point-data array.
        const TrilinearCorners t = Corners(d, r, i, j, k);
        const vtkIdType target = PointId(n, i, j, k);
        double p[3] = { 0, 0, 0 };
        for (int corner = 0; corner < 8; ++corner)
        {
          double x[3];
          in->GetPoint(t.Id[corner], x);
          for (int a = 0; a < 3; ++a)
          {
            p[a] += t.Weight[corner] * x[a];
          }
        }
        points->SetPoint(target, p);
        for (size_t a = 0; a < arrays.size(); ++a)
        {
          const int nc = arrays[a]->GetNumberOfComponents();
          std::fill(acc.begin(), acc.begin() + nc, 0.0);
          for (int corner = 0; corner < 8; ++corner)
          {
            for (int q = 0; q < nc; ++q)
            {
              acc[q] += t.Weight[corner] * arrays[a]->GetComponent(t.Id[corner], q);
            }
          }
          for (int q = 0; q < nc; ++q)
          {
            outPD->GetArray(static_cast<int>(a))->SetComponent(target, q, acc[q]);
          }
        }
      }
  out->SetPoints(points);
  return out;
}

/// --synthetic: an n x n x n-point curvilinear grid on the unit cube, each coordinate warped by
/// 0.04 sin(2 pi a) sin(2 pi b) of the other two (the Jacobian stays above 0.6, so every hexahedron
/// splits into positive tets), with the point field
///   Synthetic = 0.6 + 0.2 sin(3 pi u) sin(2 pi v) cos(2 pi w) + 0.2 exp(-12 r^2) - 0.2 [r > 0.45]
/// (smooth but for one spherical jump; r = |p - c|, c the centre), in [0.2, 1].
vtkSmartPointer<vtkStructuredGrid> MakeSyntheticGrid(int n)
{
  auto out = vtkSmartPointer<vtkStructuredGrid>::New();
  out->SetDimensions(n, n, n);
  const vtkIdType count = vtkIdType(n) * n * n;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(count);
  vtkNew<vtkDoubleArray> field;
  field->SetName("Synthetic");
  field->SetNumberOfTuples(count);
  auto* xyz = static_cast<double*>(points->GetVoidPointer(0));
  double* f = field->GetPointer(0);
  const double pi = 3.14159265358979323846;
  const double h = 1.0 / (n - 1);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        const double u = i * h, v = j * h, w = k * h;
        const double su = std::sin(2 * pi * u), sv = std::sin(2 * pi * v),
                     sw = std::sin(2 * pi * w);
        const vtkIdType id = i + vtkIdType(n) * (j + vtkIdType(n) * k);
        const double x = u + 0.04 * sv * sw, y = v + 0.04 * sw * su, z = w + 0.04 * su * sv;
        xyz[3 * id] = x;
        xyz[3 * id + 1] = y;
        xyz[3 * id + 2] = z;
        const double r2 = (x - 0.5) * (x - 0.5) + (y - 0.5) * (y - 0.5) + (z - 0.5) * (z - 0.5);
        f[id] = 0.6 + 0.2 * std::sin(3 * pi * u) * std::sin(2 * pi * v) * std::cos(2 * pi * w) +
          0.2 * std::exp(-12.0 * r2) - (r2 > 0.45 * 0.45 ? 0.2 : 0.0);
      }
  out->SetPoints(points);
  out->GetPointData()->AddArray(field);
  out->GetPointData()->SetActiveScalars("Synthetic");
  return out;
}

/// Plot3D or synthetic input: the structured grid, refined, split into tetrahedra.
vtkSmartPointer<vtkUnstructuredGrid> LoadStructured(const RenderToolOptions& o,
  std::string* error)
{
  vtkSmartPointer<vtkDataObject> structured;
  if (o.Synthetic > 0)
  {
    structured = MakeSyntheticGrid(o.Synthetic);
  }
  else if (!(structured = ReadPlot3D(o, error)))
  {
    return nullptr;
  }
  if (o.Refine > 1)
  {
    auto* sg = vtkStructuredGrid::SafeDownCast(structured);
    if (!sg)
    {
      *error = "--refine needs a structured grid";
      return nullptr;
    }
    structured = RefineStructuredGrid(sg, o.Refine);
  }
  vtkNew<vtkTetSpanStructuredToTetrahedra> tetra;
  tetra->SetInputData(structured);
  tetra->SetMode(o.Tetrahedra == 6 ? vtkTetSpanStructuredToTetrahedra::SIX_TETRAHEDRA
                                   : vtkTetSpanStructuredToTetrahedra::FIVE_TETRAHEDRA);
  tetra->SetNumberOfThreads(o.Threads);
  tetra->Update();
  return tetra->GetOutput();
}

/// --input: a .vtu or .vtk unstructured grid, its other cells split into tetrahedra.
vtkSmartPointer<vtkUnstructuredGrid> LoadUnstructured(const RenderToolOptions& o,
  std::string* error)
{
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  if (EndsWith(o.Input, ".vtu"))
  {
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->SetFileName(o.Input.c_str());
    reader->Update();
    grid = reader->GetOutput();
  }
  else if (EndsWith(o.Input, ".vtk"))
  {
    vtkNew<vtkUnstructuredGridReader> reader;
    reader->SetFileName(o.Input.c_str());
    reader->Update();
    grid = reader->GetOutput();
  }
  else
  {
    *error = "--input must be a .vtu or .vtk unstructured grid: " + o.Input;
    return nullptr;
  }
  if (!grid || grid->GetNumberOfCells() == 0)
  {
    *error = "cannot read an unstructured grid from " + o.Input;
    return nullptr;
  }
  if (AllTetrahedra(grid))
  {
    return grid;
  }
  vtkNew<vtkTetSpanTetrahedralConnectivity> split;
  split->SetNumberOfThreads(o.Threads);
  split->SetInputData(grid);
  split->Update();
  return split->GetOutput();
}

/// The requested point (else cell) array, or the active point scalars, the first point array,
/// the first cell array.
vtkDataArray* FindArray(vtkUnstructuredGrid* grid, const std::string& requested, bool& cell,
  std::string* error)
{
  cell = false;
  vtkDataArray* array = nullptr;
  if (!requested.empty())
  {
    array = grid->GetPointData()->GetArray(requested.c_str());
    if (!array)
    {
      array = grid->GetCellData()->GetArray(requested.c_str());
      cell = array != nullptr;
    }
    if (!array)
    {
      *error = "no point or cell array named '" + requested + "'";
    }
    return array;
  }
  array = grid->GetPointData()->GetScalars();
  for (int i = 0; !array && i < grid->GetPointData()->GetNumberOfArrays(); ++i)
  {
    array = grid->GetPointData()->GetArray(i);
  }
  for (int i = 0; !array && i < grid->GetCellData()->GetNumberOfArrays(); ++i)
  {
    array = grid->GetCellData()->GetArray(i);
    cell = array != nullptr;
  }
  if (!array || !array->GetName())
  {
    *error = "the input has no named point or cell array to render";
    return nullptr;
  }
  return array;
}

/// The array's values, vectors by magnitude.
std::vector<double> ScalarValues(vtkDataArray* array)
{
  const vtkIdType n = array->GetNumberOfTuples();
  const int nc = array->GetNumberOfComponents();
  std::vector<double> values(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    if (nc == 1)
    {
      values[i] = array->GetComponent(i, 0);
      continue;
    }
    double s = 0.0;
    for (int c = 0; c < nc; ++c)
    {
      const double v = array->GetComponent(i, c);
      s += v * v;
    }
    values[i] = std::sqrt(s);
  }
  return values;
}

bool SelectScalars(vtkUnstructuredGrid* grid, const std::string& requested, ScalarField& out,
  std::string* error)
{
  bool cell = false;
  vtkDataArray* array = FindArray(grid, requested, cell, error);
  if (!array)
  {
    return false;
  }
  out.CellData = cell;
  out.Values = ScalarValues(array);
  out.Name = array->GetName();
  if (array->GetNumberOfComponents() != 1)
  {
    // VTK's mappers get the same magnitude the core renders.
    vtkNew<vtkDoubleArray> magnitude;
    out.Name += "_Magnitude";
    magnitude->SetName(out.Name.c_str());
    magnitude->SetNumberOfTuples(static_cast<vtkIdType>(out.Values.size()));
    std::copy(out.Values.begin(), out.Values.end(), magnitude->GetPointer(0));
    auto* data = cell ? static_cast<vtkDataSetAttributes*>(grid->GetCellData())
                      : static_cast<vtkDataSetAttributes*>(grid->GetPointData());
    data->AddArray(magnitude);
  }
  double lo = INFINITY, hi = -INFINITY;
  for (const double v : out.Values)
  {
    if (std::isfinite(v))
    {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (!(lo <= hi))
  {
    *error = "array '" + out.Name + "' has no finite value";
    return false;
  }
  out.Range[0] = lo;
  out.Range[1] = hi;
  return true;
}

void SetGeometry(RenderScene& scene)
{
  const tetspan::Mesh& mesh = *scene.Mesh;
  double* b = scene.WorldBounds;
  for (int k = 0; k < 3; ++k)
  {
    b[2 * k] = mesh.Bounds[2 * k] + mesh.Origin[k];
    b[2 * k + 1] = mesh.Bounds[2 * k + 1] + mesh.Origin[k];
    scene.Center[k] = 0.5 * (b[2 * k] + b[2 * k + 1]);
  }
  scene.Diagonal = std::sqrt(
    std::pow(b[1] - b[0], 2) + std::pow(b[3] - b[2], 2) + std::pow(b[5] - b[4], 2));
}
} // namespace

bool LoadScene(const RenderToolOptions& o, RenderScene& scene, std::string* error)
{
  const auto tLoad = Clock::now();
  std::string why;
  scene.Grid = o.Input.empty() ? LoadStructured(o, &why) : LoadUnstructured(o, &why);
  if (!scene.Grid || scene.Grid->GetNumberOfCells() == 0 || scene.Grid->GetNumberOfPoints() == 0)
  {
    *error = why.empty() ? "the tetrahedralized input is empty" : why;
    return false;
  }
  if (!SelectScalars(scene.Grid, RequestedScalar(o), scene.Scalars, error))
  {
    return false;
  }
  const auto tMesh = Clock::now();
  scene.Mesh = tetspan::bridge::BuildMesh(scene.Grid, o.Threads, error);
  if (!scene.Mesh)
  {
    return false;
  }
  const auto tReady = Clock::now();
  scene.LoadSeconds = std::chrono::duration<double>(tMesh - tLoad).count();
  scene.MeshSeconds = std::chrono::duration<double>(tReady - tMesh).count();
  SetGeometry(scene);
  return true;
}

} // namespace tools
} // namespace tetspan
