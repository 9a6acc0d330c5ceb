// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanCutCells.h"

#include "vtkAppendFilter.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkDataSetAttributes.h"
#include "vtkExtractCells.h"
#include "vtkGenericCell.h"
#include "vtkIdList.h"
#include "vtkIntArray.h"
#include "vtkKdNode.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace tetspan
{
namespace cuts
{
namespace
{
constexpr const char* DestinationName = "TetSpanCutDestination";

double Dot(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// Whether the intervals [lo0, hi0] and [lo1, hi1] overlap by more than `slack` (touching is not
// overlapping).
bool Overlap(double lo0, double hi0, double lo1, double hi1, double slack)
{
  return hi0 > lo1 + slack && hi1 > lo0 + slack;
}

bool BoxesOverlap(const vtkBoundingBox& a, const vtkBoundingBox& b)
{
  for (int k = 0; k < 3; ++k)
  {
    if (!Overlap(a.GetMinPoint()[k], a.GetMaxPoint()[k], b.GetMinPoint()[k],
          b.GetMaxPoint()[k], 0.0))
    {
      return false;
    }
  }
  return true;
}

vtkSmartPointer<vtkUnstructuredGrid> Extract(vtkDataObject* grid, const std::vector<vtkIdType>& ids)
{
  vtkNew<vtkIdList> list;
  list->SetNumberOfIds(static_cast<vtkIdType>(ids.size()));
  std::copy(ids.begin(), ids.end(), list->begin());
  vtkNew<vtkExtractCells> extract;
  extract->SetInputData(grid);
  extract->SetCellList(list);
  extract->Update();
  return extract->GetOutput();
}

bool StrictlyInside(const double x[3], const vtkBoundingBox& box)
{
  for (int k = 0; k < 3; ++k)
  {
    if (!(x[k] > box.GetMinPoint()[k] && x[k] < box.GetMaxPoint()[k]))
    {
      return false;
    }
  }
  return true;
}

// The owned cells (not marked as another rank's duplicate) that overlap rank r's box where
// vtkKdNode::IntersectsCell, called as vtkRedistributeDataSetFilter calls it, did not give them
// to r. A vertex strictly inside the box is one of IntersectsCell's own first tests, so only the
// few overlapping cells without one are asked.
std::vector<std::vector<vtkIdType>> FindMissing(
  vtkUnstructuredGrid* grid, const std::vector<vtkBoundingBox>& cuts, int rank)
{
  const int ranks = static_cast<int>(cuts.size());
  std::vector<std::vector<vtkIdType>> missing(ranks);
  std::vector<vtkSmartPointer<vtkKdNode>> nodes(ranks);
  for (int r = 0; r < ranks; ++r)
  {
    double bounds[6];
    cuts[r].GetBounds(bounds);
    nodes[r] = vtkSmartPointer<vtkKdNode>::New();
    nodes[r]->SetDim(-1);
    nodes[r]->SetBounds(bounds);
  }
  vtkUnsignedCharArray* ghosts = grid->GetCellGhostArray();
  vtkPoints* points = grid->GetPoints();
  vtkNew<vtkGenericCell> cell;
  vtkNew<vtkIdList> ids;
  std::vector<std::array<double, 3>> p;
  for (vtkIdType id = 0, n = grid->GetNumberOfCells(); id < n; ++id)
  {
    if (ghosts && (ghosts->GetValue(id) & vtkDataSetAttributes::DUPLICATECELL) != 0)
    {
      continue;
    }
    vtkIdType count;
    const vtkIdType* pointIds;
    grid->GetCellPoints(id, count, pointIds, ids);
    p.resize(static_cast<size_t>(count));
    vtkBoundingBox box;
    for (vtkIdType k = 0; k < count; ++k)
    {
      points->GetPoint(pointIds[k], p[k].data());
      box.AddPoint(p[k].data());
    }
    for (int r = 0; r < ranks; ++r)
    {
      if (r == rank || !BoxesOverlap(box, cuts[r]) ||
        std::any_of(p.begin(), p.end(), [&](const std::array<double, 3>& x) {
          return StrictlyInside(x.data(), cuts[r]);
        }))
      {
        continue;
      }
      if (grid->GetCellType(id) == VTK_TETRA)
      {
        const double q[4][3] = { { p[0][0], p[0][1], p[0][2] }, { p[1][0], p[1][1], p[1][2] },
          { p[2][0], p[2][1], p[2][2] }, { p[3][0], p[3][1], p[3][2] } };
        if (!TetrahedronOverlapsBox(q, cuts[r]))
        {
          continue;
        }
      }
      double bounds[6];
      grid->GetCellBounds(id, bounds);
      grid->GetCell(id, cell);
      if (!nodes[r]->IntersectsCell(cell, 0, -1, bounds))
      {
        missing[r].push_back(id);
      }
    }
  }
  return missing;
}
}

bool TetrahedronOverlapsBox(const double p[4][3], const vtkBoundingBox& box)
{
  double centre[3], half[3];
  box.GetCenter(centre);
  for (int k = 0; k < 3; ++k)
  {
    half[k] = 0.5 * box.GetLength(k);
  }
  // A separating axis of a tetrahedron and a box is a box axis, a face normal or an edge crossed
  // with a box axis. Touching along a boundary does not count: a ray inside the box then
  // crosses the tetrahedron over zero length.
  double scale = box.GetMaxLength();
  for (int i = 1; i < 4; ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      scale = std::max(scale, std::abs(p[i][k] - p[0][k]));
    }
  }
  const double slack = 1e-12 * scale;
  // `norm` is the product of the lengths the axis was crossed from: below 1e-9 of it, the
  // vectors are parallel and the axis is one already tried.
  auto separates = [&](const double axis[3], double norm) {
    const double length = std::sqrt(Dot(axis, axis));
    if (!(length > 1e-9 * norm))
    {
      return false;
    }
    double lo = Dot(axis, p[0]), hi = lo;
    for (int i = 1; i < 4; ++i)
    {
      const double d = Dot(axis, p[i]);
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    const double c = Dot(axis, centre);
    const double r =
      half[0] * std::abs(axis[0]) + half[1] * std::abs(axis[1]) + half[2] * std::abs(axis[2]);
    return !Overlap(lo, hi, c - r, c + r, slack * length);
  };
  for (int k = 0; k < 3; ++k)
  {
    const double axis[3] = { k == 0 ? 1.0 : 0.0, k == 1 ? 1.0 : 0.0, k == 2 ? 1.0 : 0.0 };
    if (separates(axis, 1.0))
    {
      return false;
    }
  }
  static constexpr int Faces[4][3] = { { 1, 2, 3 }, { 0, 2, 3 }, { 0, 1, 3 }, { 0, 1, 2 } };
  static constexpr int Edges[6][2] = { { 0, 1 }, { 0, 2 }, { 0, 3 }, { 1, 2 }, { 1, 3 }, { 2, 3 } };
  double edge[6][3];
  for (int e = 0; e < 6; ++e)
  {
    for (int k = 0; k < 3; ++k)
    {
      edge[e][k] = p[Edges[e][1]][k] - p[Edges[e][0]][k];
    }
  }
  for (const auto& f : Faces)
  {
    double u[3], v[3];
    for (int k = 0; k < 3; ++k)
    {
      u[k] = p[f[1]][k] - p[f[0]][k];
      v[k] = p[f[2]][k] - p[f[0]][k];
    }
    const double normal[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
      u[0] * v[1] - u[1] * v[0] };
    if (separates(normal, std::sqrt(Dot(u, u) * Dot(v, v))))
    {
      return false;
    }
  }
  for (const auto& e : edge)
  {
    const double axes[3][3] = { { 0.0, -e[2], e[1] }, { e[2], 0.0, -e[0] },
      { -e[1], e[0], 0.0 } };
    const double norm = std::sqrt(Dot(e, e));
    for (const auto& axis : axes)
    {
      if (separates(axis, norm))
      {
        return false;
      }
    }
  }
  return true;
}

vtkSmartPointer<vtkDataObject> CompleteCutCells(vtkDataObject* piece,
  const std::vector<vtkBoundingBox>& cuts, vtkMultiProcessController* controller,
  long long& added)
{
  added = 0;
  const int rank = controller->GetLocalProcessId();
  auto* grid = vtkUnstructuredGrid::SafeDownCast(piece);

  // What this rank owns and another lacks, one block per destination, tagged with it.
  vtkNew<vtkAppendFilter> outgoing;
  if (grid && grid->GetNumberOfCells() > 0)
  {
    const auto missing = FindMissing(grid, cuts, rank);
    for (int r = 0; r < static_cast<int>(missing.size()); ++r)
    {
      if (missing[r].empty())
      {
        continue;
      }
      auto cells = Extract(grid, missing[r]);
      vtkNew<vtkIntArray> destination;
      destination->SetName(DestinationName);
      destination->SetNumberOfTuples(cells->GetNumberOfCells());
      destination->FillValue(r);
      cells->GetCellData()->AddArray(destination);
      outgoing->AddInputData(cells);
    }
  }
  vtkSmartPointer<vtkUnstructuredGrid> sent = vtkSmartPointer<vtkUnstructuredGrid>::New();
  if (outgoing->GetNumberOfInputConnections(0) > 0)
  {
    outgoing->Update();
    sent = outgoing->GetOutput();
  }

  // The few missing cells go to every rank; each keeps those addressed to it.
  std::vector<vtkSmartPointer<vtkDataObject>> received;
  controller->AllGather(sent, received);
  vtkNew<vtkAppendFilter> complete;
  complete->MergePointsOn(); // the cells join their neighbours through shared points
  if (grid)
  {
    complete->AddInputData(grid);
  }
  for (int k = 0; k < static_cast<int>(received.size()); ++k)
  {
    auto* from = vtkUnstructuredGrid::SafeDownCast(received[k]);
    auto* to = from ? vtkIntArray::SafeDownCast(from->GetCellData()->GetArray(DestinationName))
                    : nullptr;
    if (k == rank || !to)
    {
      continue;
    }
    std::vector<vtkIdType> mine;
    for (vtkIdType id = 0, n = from->GetNumberOfCells(); id < n; ++id)
    {
      if (to->GetValue(id) == rank)
      {
        mine.push_back(id);
      }
    }
    if (mine.empty())
    {
      continue;
    }
    auto cells = Extract(from, mine);
    cells->GetCellData()->RemoveArray(DestinationName);
    // Another rank owns them: duplicates here, as vtkRedistributeDataSetFilter marks its own.
    vtkNew<vtkUnsignedCharArray> ghost;
    ghost->SetName(vtkDataSetAttributes::GhostArrayName());
    ghost->SetNumberOfTuples(cells->GetNumberOfCells());
    ghost->FillValue(vtkDataSetAttributes::DUPLICATECELL);
    cells->GetCellData()->AddArray(ghost);
    added += cells->GetNumberOfCells();
    complete->AddInputData(cells);
  }
  if (added == 0)
  {
    return piece;
  }
  complete->Update();
  return complete->GetOutputDataObject(0);
}
}
}
