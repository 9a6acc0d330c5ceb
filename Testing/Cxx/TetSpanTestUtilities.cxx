// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanTestUtilities.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkMultiBlockPLOT3DReader.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkStructuredGrid.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

#include <array>
#include <cstdlib>
#include <cstring>
#include <map>
#include <vector>

namespace tetspan_testing
{

std::string GetArgument(int argc, char* argv[], const char* flag)
{
  for (int i = 1; i + 1 < argc; ++i)
  {
    if (std::strcmp(argv[i], flag) == 0)
    {
      return argv[i + 1];
    }
  }
  return std::string();
}

std::string GetDataPath(int argc, char* argv[], const char* file)
{
  const std::string dir = GetArgument(argc, argv, "-D");
  return dir.empty() ? std::string(file) : dir + "/" + file;
}

std::string GetTempDir(int argc, char* argv[])
{
  const std::string dir = GetArgument(argc, argv, "-T");
  return dir.empty() ? std::string(".") : dir;
}

std::string GetBaselinePath(int argc, char* argv[])
{
  return GetArgument(argc, argv, "-V");
}

vtkSmartPointer<vtkStructuredGrid> ReadPlot3D(
  const std::string& xyz, const std::string& q, bool iblanking)
{
  vtkNew<vtkMultiBlockPLOT3DReader> reader;
  reader->SetXYZFileName(xyz.c_str());
  if (!q.empty())
  {
    reader->SetQFileName(q.c_str());
  }
  reader->SetBinaryFile(1);
  reader->SetMultiGrid(0);
  reader->SetHasByteCount(0);
  reader->SetByteOrderToBigEndian();
  reader->SetIBlanking(iblanking ? 1 : 0);
  reader->SetTwoDimensionalGeometry(0);
  reader->SetForceRead(1);
  reader->SetScalarFunctionNumber(100);
  reader->Update();
  vtkMultiBlockDataSet* mb = reader->GetOutput();
  if (!mb || mb->GetNumberOfBlocks() < 1)
  {
    std::fprintf(stderr, "ReadPlot3D: cannot read %s\n", xyz.c_str());
    return nullptr;
  }
  return vtkStructuredGrid::SafeDownCast(mb->GetBlock(0));
}

void ErrorCounter::Execute(vtkObject*, unsigned long event, void* callData)
{
  if (event == vtkCommand::ErrorEvent)
  {
    ++this->Errors;
  }
  else if (event == vtkCommand::WarningEvent)
  {
    ++this->Warnings;
  }
  this->LastMessage = callData ? static_cast<const char*>(callData) : "";
}

void ErrorCounter::Watch(vtkObject* obj)
{
  obj->AddObserver(vtkCommand::ErrorEvent, this);
  obj->AddObserver(vtkCommand::WarningEvent, this);
}

void ErrorCounter::Reset()
{
  this->Errors = 0;
  this->Warnings = 0;
  this->LastMessage.clear();
}

namespace
{
double Det(const double* p0, const double* p1, const double* p2, const double* p3)
{
  const double a[3] = { p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2] };
  const double b[3] = { p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2] };
  const double c[3] = { p3[0] - p0[0], p3[1] - p0[1], p3[2] - p0[2] };
  return a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2]) +
    a[2] * (b[0] * c[1] - b[1] * c[0]);
}

// Face i opposite vertex i, as documented in TetSpanTopology.h (restated, not included, so that
// the check does not share the code under test).
const int FaceOf[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };

std::array<vtkIdType, 3> SortedFace(const vtkIdType* tet, int f)
{
  std::array<vtkIdType, 3> k = { tet[FaceOf[f][0]], tet[FaceOf[f][1]], tet[FaceOf[f][2]] };
  std::sort(k.begin(), k.end());
  return k;
}

// Flat copy of the connectivity of an all-tet grid.
bool TetConnectivity(vtkUnstructuredGrid* grid, std::vector<vtkIdType>& conn)
{
  const vtkIdType n = grid->GetNumberOfCells();
  conn.resize(4 * static_cast<size_t>(n));
  vtkIdType npts;
  const vtkIdType* pts;
  for (vtkIdType c = 0; c < n; ++c)
  {
    grid->GetCellPoints(c, npts, pts);
    if (npts != 4)
    {
      return false;
    }
    std::copy(pts, pts + 4, conn.begin() + 4 * c);
  }
  return true;
}
} // namespace

TetStats ComputeTetStats(vtkUnstructuredGrid* grid)
{
  TetStats s;
  const vtkIdType n = grid->GetNumberOfCells();
  vtkIdType npts;
  const vtkIdType* pts;
  for (vtkIdType c = 0; c < n; ++c)
  {
    if (grid->GetCellType(c) != VTK_TETRA)
    {
      ++s.NonTets;
      continue;
    }
    ++s.NumTets;
    grid->GetCellPoints(c, npts, pts);
    double p[4][3];
    for (int v = 0; v < 4; ++v)
    {
      grid->GetPoint(pts[v], p[v]);
    }
    const double vol = Det(p[0], p[1], p[2], p[3]) / 6.0;
    s.Volume += vol;
    s.AbsVolume += std::fabs(vol);
    s.NonPositive += vol <= 0.0 ? 1 : 0;
    s.Negative += vol < 0.0 ? 1 : 0;
  }
  return s;
}

vtkIdType CountNeighborViolations(vtkUnstructuredGrid* grid)
{
  vtkIdTypeArray* nb =
    vtkIdTypeArray::SafeDownCast(grid->GetCellData()->GetArray("TetSpanNeighbors"));
  vtkUnsignedCharArray* nf =
    vtkUnsignedCharArray::SafeDownCast(grid->GetCellData()->GetArray("TetSpanNeighborFaces"));
  std::vector<vtkIdType> conn;
  if (!nb || !nf || nb->GetNumberOfComponents() != 4 || nf->GetNumberOfComponents() != 4 ||
    !TetConnectivity(grid, conn))
  {
    return -1;
  }
  const vtkIdType n = grid->GetNumberOfCells();
  vtkIdType bad = 0;
  for (vtkIdType t = 0; t < n; ++t)
  {
    for (int f = 0; f < 4; ++f)
    {
      const vtkIdType o = nb->GetValue(4 * t + f);
      const int g = nf->GetValue(4 * t + f);
      if (o < 0)
      {
        bad += (o == -1 && g == 255) ? 0 : 1;
        continue;
      }
      if (o >= n || g > 3 || nb->GetValue(4 * o + g) != t || nf->GetValue(4 * o + g) != f ||
        SortedFace(&conn[4 * t], f) != SortedFace(&conn[4 * o], g))
      {
        ++bad;
      }
    }
  }
  return bad;
}

vtkIdType CountMismatchesWithMap(vtkUnstructuredGrid* grid)
{
  vtkIdTypeArray* nb =
    vtkIdTypeArray::SafeDownCast(grid->GetCellData()->GetArray("TetSpanNeighbors"));
  std::vector<vtkIdType> conn;
  if (!nb || !TetConnectivity(grid, conn))
  {
    return -1;
  }
  const vtkIdType n = grid->GetNumberOfCells();
  std::map<std::array<vtkIdType, 3>, std::vector<vtkIdType>> users;
  for (vtkIdType t = 0; t < n; ++t)
  {
    for (int f = 0; f < 4; ++f)
    {
      users[SortedFace(&conn[4 * t], f)].push_back(4 * t + f);
    }
  }
  vtkIdType bad = 0;
  for (const auto& kv : users)
  {
    const std::vector<vtkIdType>& u = kv.second;
    for (size_t i = 0; i < u.size(); ++i)
    {
      const vtkIdType expected = u.size() == 2 ? u[1 - i] / 4 : -1;
      bad += nb->GetValue(u[i]) == expected ? 0 : 1;
    }
  }
  return bad;
}

vtkIdType GetFieldCount(vtkUnstructuredGrid* grid, const char* name)
{
  vtkDataArray* a = grid->GetFieldData()->GetArray(name);
  if (!a || a->GetNumberOfTuples() < 1)
  {
    return -1;
  }
  return static_cast<vtkIdType>(a->GetComponent(0, 0));
}

} // namespace tetspan_testing
