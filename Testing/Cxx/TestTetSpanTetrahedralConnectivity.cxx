// SPDX-License-Identifier: BSD-3-Clause
// vtkTetSpanTetrahedralConnectivity: all-tet meshes (post, SPX), mixed and hex meshes through
// vtkDataSetTriangleFilter (volume preserved), quadratic tets, cell-to-point data, and bad input
// (empty, non-manifold, non-tets with splitting off, NaN points).
#include "TetSpanTestUtilities.h"
#include "vtkTetSpanTetrahedralConnectivity.h"

#include "vtkCell.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkGenericCell.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridReader.h"

#include <limits>
#include <vector>

using namespace tetspan_testing;

namespace
{

vtkSmartPointer<vtkUnstructuredGrid> ReadLegacy(const std::string& path)
{
  vtkNew<vtkUnstructuredGridReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  return reader->GetOutput();
}

vtkSmartPointer<vtkUnstructuredGrid> Connect(vtkDataSet* input, ErrorCounter* errors = nullptr,
  bool split = true)
{
  vtkNew<vtkTetSpanTetrahedralConnectivity> c;
  c->SetInputData(input);
  c->SetSplitNonTetrahedra(split);
  if (errors)
  {
    errors->Watch(c);
  }
  c->Update();
  return c->GetOutput();
}

// Volume of every cell by the divergence theorem over its faces as VTK lists them; polygon faces
// are fanned from their first and from their second vertex and the two averaged (exact for planar
// faces, whatever diagonal a tetrahedralizer picks).
double CellVolumeSum(vtkDataSet* ds)
{
  vtkNew<vtkGenericCell> cell;
  double total = 0.0;
  for (vtkIdType c = 0; c < ds->GetNumberOfCells(); ++c)
  {
    ds->GetCell(c, cell);
    double centre[3] = { 0, 0, 0 };
    const vtkIdType n = cell->GetNumberOfPoints();
    for (vtkIdType i = 0; i < n; ++i)
    {
      double p[3];
      cell->GetPoints()->GetPoint(i, p);
      for (int d = 0; d < 3; ++d)
        centre[d] += p[d] / n;
    }
    double v = 0.0;
    for (int f = 0; f < cell->GetNumberOfFaces(); ++f)
    {
      vtkCell* face = cell->GetFace(f);
      const vtkIdType m = face->GetNumberOfPoints();
      std::vector<double> q(3 * m);
      for (vtkIdType i = 0; i < m; ++i)
      {
        face->GetPoints()->GetPoint(i, &q[3 * i]);
        for (int d = 0; d < 3; ++d)
          q[3 * i + d] -= centre[d];
      }
      for (int start = 0; start < 2; ++start)
      {
        for (vtkIdType i = 1; i + 1 < m; ++i)
        {
          const double* a = &q[3 * ((start) % m)];
          const double* b = &q[3 * ((start + i) % m)];
          const double* e = &q[3 * ((start + i + 1) % m)];
          v += 0.5 *
            (a[0] * (b[1] * e[2] - b[2] * e[1]) + a[1] * (b[2] * e[0] - b[0] * e[2]) +
              a[2] * (b[0] * e[1] - b[1] * e[0]));
        }
      }
    }
    total += std::fabs(v / 6.0);
  }
  return total;
}

void CheckReport(vtkUnstructuredGrid* out)
{
  for (const char* name : { "TetSpanBoundaryFaces", "TetSpanNonManifoldFaces",
         "TetSpanDegenerateTets", "TetSpanFlippedTets", "TetSpanDuplicatePoints" })
  {
    TETSPAN_CHECK(GetFieldCount(out, name) >= 0);
  }
}

void TestAllTetMeshes(int argc, char* argv[])
{
  std::printf("post.vtk\n");
  vtkSmartPointer<vtkUnstructuredGrid> post = ReadLegacy(GetDataPath(argc, argv, "post.vtk"));
  TETSPAN_CHECK_EQUAL(post->GetNumberOfCells(), 8750);
  const TetStats in = ComputeTetStats(post);
  vtkSmartPointer<vtkUnstructuredGrid> out = Connect(post);
  CheckReport(out);
  TETSPAN_CHECK_EQUAL(out->GetNumberOfCells(), 8750);
  TETSPAN_CHECK_EQUAL(out->GetNumberOfPoints(), 2288);
  TETSPAN_CHECK(out->GetPoints() == post->GetPoints());
  TETSPAN_CHECK(out->GetPointData()->GetArray("Pressure") != nullptr);
  TETSPAN_CHECK(out->GetFieldData()->GetArray("Properties") != nullptr);
  TETSPAN_CHECK_EQUAL(GetFieldCount(out, "TetSpanFlippedTets"), in.Negative);
  TETSPAN_CHECK_EQUAL(GetFieldCount(out, "TetSpanNonManifoldFaces"), 0);
  const TetStats s = ComputeTetStats(out);
  TETSPAN_CHECK_EQUAL(s.Negative, 0);
  TETSPAN_CHECK_REL(s.Volume, in.AbsVolume, 1e-12);
  TETSPAN_CHECK_EQUAL(CountNeighborViolations(out), 0);
  TETSPAN_CHECK_EQUAL(CountMismatchesWithMap(out), 0);
  // The input's connectivity is not modified by the orientation fix.
  TETSPAN_CHECK_EQUAL(ComputeTetStats(post).Negative, in.Negative);
  std::printf("  flipped %lld, boundary faces %lld, degenerate %lld, duplicate points %lld\n",
    static_cast<long long>(GetFieldCount(out, "TetSpanFlippedTets")),
    static_cast<long long>(GetFieldCount(out, "TetSpanBoundaryFaces")),
    static_cast<long long>(GetFieldCount(out, "TetSpanDegenerateTets")),
    static_cast<long long>(GetFieldCount(out, "TetSpanDuplicatePoints")));

  std::printf("spx.vtk\n");
  vtkSmartPointer<vtkUnstructuredGrid> spx = ReadLegacy(GetDataPath(argc, argv, "spx.vtk"));
  TETSPAN_CHECK_EQUAL(spx->GetNumberOfCells(), 12936);
  TETSPAN_CHECK_EQUAL(spx->GetNumberOfPoints(), 2896);
  const TetStats spxIn = ComputeTetStats(spx);
  // The data README: with vol = ((b-a)x(c-a)).(d-a)/6, which equals TetSpan's
  // det[p1-p0, p2-p0, p3-p0]/6, 12,924 tets are negative and 12 positive.
  TETSPAN_CHECK_EQUAL(spxIn.Negative, 12924);
  out = Connect(spx);
  CheckReport(out);
  TETSPAN_CHECK_EQUAL(GetFieldCount(out, "TetSpanFlippedTets"), 12924);
  TETSPAN_CHECK_EQUAL(GetFieldCount(out, "TetSpanNonManifoldFaces"), 0);
  TETSPAN_CHECK_EQUAL(ComputeTetStats(out).Negative, 0);
  TETSPAN_CHECK_REL(ComputeTetStats(out).Volume, spxIn.AbsVolume, 1e-12);
  TETSPAN_CHECK_EQUAL(CountNeighborViolations(out), 0);
  TETSPAN_CHECK_EQUAL(CountMismatchesWithMap(out), 0);
  TETSPAN_CHECK(out->GetPointData()->GetArray("scalar") != nullptr);
  std::printf("  flipped %lld, boundary faces %lld, degenerate %lld, duplicate points %lld\n",
    static_cast<long long>(GetFieldCount(out, "TetSpanFlippedTets")),
    static_cast<long long>(GetFieldCount(out, "TetSpanBoundaryFaces")),
    static_cast<long long>(GetFieldCount(out, "TetSpanDegenerateTets")),
    static_cast<long long>(GetFieldCount(out, "TetSpanDuplicatePoints")));
}

void TestSplitMeshes(int argc, char* argv[])
{
  for (const char* file : { "hexa.vtk", "AngularSector.vtk" })
  {
    std::printf("%s\n", file);
    vtkSmartPointer<vtkUnstructuredGrid> mesh = ReadLegacy(GetDataPath(argc, argv, file));
    TETSPAN_CHECK(mesh->GetNumberOfCells() > 0);
    vtkSmartPointer<vtkUnstructuredGrid> out = Connect(mesh);
    CheckReport(out);
    const TetStats s = ComputeTetStats(out);
    TETSPAN_CHECK(s.NumTets > mesh->GetNumberOfCells());
    TETSPAN_CHECK_EQUAL(s.NonTets, 0);
    TETSPAN_CHECK_EQUAL(s.Negative, 0);
    // hexa.vtk is a regular lattice (planar faces: exact); AngularSector's float32 points make
    // its quad faces planar only to rounding, so the split's diagonal choice shows at ~1e-9.
    const bool exact = std::string(file) == "hexa.vtk";
    TETSPAN_CHECK_REL(s.Volume, CellVolumeSum(mesh), exact ? 1e-12 : 1e-7);
    TETSPAN_CHECK_EQUAL(GetFieldCount(out, "TetSpanNonManifoldFaces"), 0);
    TETSPAN_CHECK_EQUAL(CountNeighborViolations(out), 0);
    TETSPAN_CHECK(
      out->GetPointData()->GetNumberOfArrays() == mesh->GetPointData()->GetNumberOfArrays());
    std::printf("  %lld tets, volume %.12g, boundary faces %lld, flipped %lld\n",
      static_cast<long long>(s.NumTets), s.Volume,
      static_cast<long long>(GetFieldCount(out, "TetSpanBoundaryFaces")),
      static_cast<long long>(GetFieldCount(out, "TetSpanFlippedTets")));
    if (std::string(file) == "hexa.vtk")
    {
      // 22^3 hexes on a regular lattice: a conforming split leaves 2 triangles per boundary quad.
      TETSPAN_CHECK_EQUAL(mesh->GetNumberOfCells(), 10648);
      TETSPAN_CHECK_EQUAL(GetFieldCount(out, "TetSpanBoundaryFaces"), 6 * 22 * 22 * 2);
    }
    else
    {
      TETSPAN_CHECK(out->GetCellData()->GetArray("CellId") != nullptr);
    }
  }

  // Non-unstructured input goes through vtkDataSetTriangleFilter as well.
  std::printf("image data\n");
  vtkNew<vtkImageData> image;
  image->SetDimensions(3, 4, 5);
  vtkSmartPointer<vtkUnstructuredGrid> out = Connect(image);
  TETSPAN_CHECK_EQUAL(out->GetNumberOfCells(), 5 * 2 * 3 * 4);
  TETSPAN_CHECK_REL(ComputeTetStats(out).Volume, 24.0, 1e-12);
  TETSPAN_CHECK_EQUAL(GetFieldCount(out, "TetSpanBoundaryFaces"), 2 * 2 * (6 + 12 + 8));
  TETSPAN_CHECK_EQUAL(CountNeighborViolations(out), 0);
}

// One quadratic tet (type 24) plus one linear tet sharing its corner face; only a cell array.
void TestQuadraticAndCellData()
{
  std::printf("quadratic tets and cell data\n");
  vtkNew<vtkUnstructuredGrid> grid;
  vtkNew<vtkPoints> pts;
  const double corner[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
  for (const auto& c : corner)
    pts->InsertNextPoint(c);
  // Mid-edge nodes in VTK order: (0,1) (1,2) (2,0) (0,3) (1,3) (2,3).
  const int edges[6][2] = { { 0, 1 }, { 1, 2 }, { 2, 0 }, { 0, 3 }, { 1, 3 }, { 2, 3 } };
  for (const auto& e : edges)
    pts->InsertNextPoint(0.5 * (corner[e[0]][0] + corner[e[1]][0]),
      0.5 * (corner[e[0]][1] + corner[e[1]][1]), 0.5 * (corner[e[0]][2] + corner[e[1]][2]));
  pts->InsertNextPoint(1, 1, 1); // point 10
  grid->SetPoints(pts);
  const vtkIdType quad[10] = { 0, 1, 2, 3, 4, 5, 6, 7, 8, 9 };
  grid->InsertNextCell(VTK_QUADRATIC_TETRA, 10, quad);
  const vtkIdType lin[4] = { 1, 3, 2, 10 }; // negative: must be flipped
  grid->InsertNextCell(VTK_TETRA, 4, lin);
  vtkNew<vtkDoubleArray> stress;
  stress->SetName("Stress");
  stress->InsertNextValue(2.0);
  stress->InsertNextValue(4.0);
  grid->GetCellData()->AddArray(stress);

  vtkSmartPointer<vtkUnstructuredGrid> out = Connect(grid);
  TETSPAN_CHECK_EQUAL(out->GetNumberOfCells(), 2);
  TETSPAN_CHECK_EQUAL(ComputeTetStats(out).NonTets, 0);
  TETSPAN_CHECK_EQUAL(ComputeTetStats(out).Negative, 0);
  TETSPAN_CHECK_EQUAL(GetFieldCount(out, "TetSpanFlippedTets"), 1);
  TETSPAN_CHECK_REL(ComputeTetStats(out).Volume, 1.0 / 6.0 + 2.0 / 6.0, 1e-12);
  // The two tets meet on {1,2,3}.
  TETSPAN_CHECK_EQUAL(GetFieldCount(out, "TetSpanBoundaryFaces"), 6);
  TETSPAN_CHECK_EQUAL(CountNeighborViolations(out), 0);
  // Cell data carried to the points (point 0 only touches the quadratic cell), and kept.
  vtkDataArray* pointStress = out->GetPointData()->GetArray("Stress");
  TETSPAN_CHECK(pointStress != nullptr);
  if (pointStress)
  {
    TETSPAN_CHECK(pointStress->GetTuple1(0) == 2.0);
    TETSPAN_CHECK(pointStress->GetTuple1(1) == 3.0);
    TETSPAN_CHECK(pointStress->GetTuple1(10) == 4.0);
  }
  TETSPAN_CHECK(out->GetCellData()->GetArray("Stress") != nullptr);
}

void TestBadInput(int argc, char* argv[])
{
  std::printf("bad input\n");
  vtkNew<ErrorCounter> errors;

  vtkNew<vtkUnstructuredGrid> empty;
  vtkSmartPointer<vtkUnstructuredGrid> out = Connect(empty, errors);
  TETSPAN_CHECK(errors->Errors == 1);
  TETSPAN_CHECK_EQUAL(out->GetNumberOfCells(), 0);

  // Three tets sharing the face {0,1,2}: flagged, produced, with that face as boundary.
  errors->Reset();
  vtkNew<vtkUnstructuredGrid> fan;
  vtkNew<vtkPoints> pts;
  const double p[6][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 0, 0, -1 },
    { 0.2, 0.2, 2 } };
  for (const auto& x : p)
    pts->InsertNextPoint(x);
  fan->SetPoints(pts);
  const vtkIdType t0[4] = { 0, 1, 2, 3 }, t1[4] = { 0, 2, 1, 4 }, t2[4] = { 0, 1, 2, 5 };
  fan->InsertNextCell(VTK_TETRA, 4, t0);
  fan->InsertNextCell(VTK_TETRA, 4, t1);
  fan->InsertNextCell(VTK_TETRA, 4, t2);
  out = Connect(fan, errors);
  TETSPAN_CHECK(errors->Errors == 1);
  TETSPAN_CHECK(errors->LastMessage.find("non-manifold") != std::string::npos);
  TETSPAN_CHECK(errors->LastMessage.find(": 1 faces") != std::string::npos);
  TETSPAN_CHECK_EQUAL(out->GetNumberOfCells(), 3);
  TETSPAN_CHECK_EQUAL(GetFieldCount(out, "TetSpanNonManifoldFaces"), 1);
  TETSPAN_CHECK_EQUAL(GetFieldCount(out, "TetSpanBoundaryFaces"), 12);
  TETSPAN_CHECK_EQUAL(CountNeighborViolations(out), 0);
  vtkIdTypeArray* nb =
    vtkIdTypeArray::SafeDownCast(out->GetCellData()->GetArray("TetSpanNeighbors"));
  TETSPAN_CHECK(nb && nb->GetValueRange(0)[1] == -1);

  // Non-tets with splitting off.
  errors->Reset();
  vtkSmartPointer<vtkUnstructuredGrid> hexa = ReadLegacy(GetDataPath(argc, argv, "hexa.vtk"));
  out = Connect(hexa, errors, false);
  TETSPAN_CHECK(errors->Errors == 1);
  TETSPAN_CHECK(errors->LastMessage.find("10648 non-tetrahedral") != std::string::npos);
  TETSPAN_CHECK_EQUAL(out->GetNumberOfCells(), 0);
  TETSPAN_CHECK_EQUAL(out->GetNumberOfPoints(), 0);

  // Only 2-D cells: nothing 3-D to connect.
  errors->Reset();
  vtkNew<vtkUnstructuredGrid> triangles;
  triangles->SetPoints(pts);
  triangles->InsertNextCell(VTK_TRIANGLE, 3, t0);
  out = Connect(triangles, errors);
  TETSPAN_CHECK(errors->Errors == 1);
  TETSPAN_CHECK_EQUAL(out->GetNumberOfCells(), 0);

  // A NaN point: the tets touching it are reported, the others are still processed.
  errors->Reset();
  vtkNew<vtkUnstructuredGrid> nanMesh;
  vtkNew<vtkPoints> nanPts;
  nanPts->DeepCopy(pts);
  nanPts->SetPoint(5, std::numeric_limits<double>::quiet_NaN(), 0, 0);
  nanMesh->SetPoints(nanPts);
  const vtkIdType n0[4] = { 0, 1, 3, 2 }, n1[4] = { 3, 1, 2, 5 };
  nanMesh->InsertNextCell(VTK_TETRA, 4, n0);
  nanMesh->InsertNextCell(VTK_TETRA, 4, n1);
  out = Connect(nanMesh, errors);
  TETSPAN_CHECK(errors->Errors == 1);
  TETSPAN_CHECK(errors->LastMessage.find("non-finite") != std::string::npos);
  TETSPAN_CHECK_EQUAL(GetFieldCount(out, "TetSpanNonFiniteTets"), 1);
  TETSPAN_CHECK_EQUAL(GetFieldCount(out, "TetSpanFlippedTets"), 1);

  // Duplicate points: points 6 and 7 repeat point 0.
  errors->Reset();
  vtkNew<vtkUnstructuredGrid> dup;
  vtkNew<vtkPoints> dupPts;
  dupPts->DeepCopy(pts);
  dupPts->InsertNextPoint(p[0]);
  dupPts->InsertNextPoint(p[0]);
  dup->SetPoints(dupPts);
  const vtkIdType d0[4] = { 0, 1, 2, 3 }, d1[4] = { 6, 2, 1, 4 };
  dup->InsertNextCell(VTK_TETRA, 4, d0);
  dup->InsertNextCell(VTK_TETRA, 4, d1);
  out = Connect(dup, errors);
  TETSPAN_CHECK(errors->Errors == 0);
  TETSPAN_CHECK_EQUAL(GetFieldCount(out, "TetSpanDuplicatePoints"), 2);
  // The copies make the two tets topologically separate.
  TETSPAN_CHECK_EQUAL(GetFieldCount(out, "TetSpanBoundaryFaces"), 8);
}

} // namespace

int TestTetSpanTetrahedralConnectivity(int argc, char* argv[])
{
  TestAllTetMeshes(argc, argv);
  TestSplitMeshes(argc, argv);
  TestQuadraticAndCellData();
  TestBadInput(argc, argv);
  return tetspan_test::TestResult("TestTetSpanTetrahedralConnectivity");
}
