// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetSpanStructuredToTetrahedra.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataSetAttributes.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkRectilinearGrid.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"
#include "vtkStructuredGrid.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <thread>
#include <utility>
#include <vector>

vtkStandardNewMacro(vtkTetSpanStructuredToTetrahedra);

namespace
{

// Hex corners are numbered by their offset bits: corner c is at (i + (c&1), j + (c>>1&1),
// k + (c>>2&1)).
// Five-tet split: the central tet joins the four corners of one parity class; the four others cut
// off the remaining corners. Even hexes use the odd corners {1,2,4,7} for the central tet, odd
// hexes the even corners {0,3,5,6}; the shared face diagonals of neighbours then coincide.
const int FiveTets[2][5][4] = {
  { { 1, 2, 4, 7 }, { 0, 1, 2, 4 }, { 3, 2, 1, 7 }, { 5, 4, 7, 1 }, { 6, 7, 4, 2 } },
  { { 0, 3, 5, 6 }, { 1, 0, 3, 5 }, { 2, 3, 0, 6 }, { 4, 5, 6, 0 }, { 7, 6, 5, 3 } }
};
// Kuhn split: for every axis permutation (a,b,c) the path 0 -> e_a -> e_a+e_b -> 7.
const int SixTets[6][4] = { { 0, 1, 3, 7 }, { 0, 1, 5, 7 }, { 0, 2, 3, 7 }, { 0, 2, 6, 7 },
  { 0, 4, 5, 7 }, { 0, 4, 6, 7 } };

struct Block
{
  vtkDataSet* Data = nullptr;
  int Dims[3] = { 0, 0, 0 };
  // The parity of the extent's first corner: the five-tet split alternates by global structured
  // index, so that the pieces of one grid (parallel readers, one piece per rank) are split as
  // the whole grid is, with matching diagonals on the faces between pieces.
  int ExtentParity = 0;
  vtkIdType NumHexes = 0;
  std::vector<double> XYZ;
  // Kept[h] is the rank of hex h among the kept ones, or -1; empty when every hex is kept.
  std::vector<vtkIdType> Kept;
  // PointMap[p] is the output id (block-local) of point p, or -1; empty when all are kept.
  std::vector<vtkIdType> PointMap;
  vtkIdType NumKeptHexes = 0;
  vtkIdType NumOutPoints = 0;
  vtkIdType PointOffset = 0;
  vtkIdType TetOffset = 0;
};

double TetVolume(const double* a, const double* b, const double* c, const double* d)
{
  const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  const double w[3] = { d[0] - a[0], d[1] - a[1], d[2] - a[2] };
  return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
    u[2] * (v[0] * w[1] - v[1] * w[0]);
}

// Writes the tets of the hexes [begin, end) of one block.
struct TetWriter
{
  const Block* B;
  int Mode;
  vtkIdType* Conn;

  void operator()(vtkIdType begin, vtkIdType end) const
  {
    const Block& b = *this->B;
    const vtkIdType nx = b.Dims[0], ny = b.Dims[1];
    const vtkIdType cx = nx - 1, cy = ny - 1;
    const int tetsPerHex = this->Mode == vtkTetSpanStructuredToTetrahedra::SIX_TETRAHEDRA ? 6 : 5;
    const double* xyz = b.XYZ.data();
    vtkIdType corner[8];
    for (vtkIdType h = begin; h < end; ++h)
    {
      vtkIdType rank = h;
      if (!b.Kept.empty())
      {
        rank = b.Kept[h];
        if (rank < 0)
        {
          continue;
        }
      }
      const vtkIdType i = h % cx;
      const vtkIdType j = (h / cx) % cy;
      const vtkIdType k = h / (cx * cy);
      const vtkIdType p0 = i + nx * (j + ny * k);
      for (int c = 0; c < 8; ++c)
      {
        corner[c] = p0 + (c & 1) + nx * ((c >> 1) & 1) + nx * ny * ((c >> 2) & 1);
      }
      const int(*tets)[4] = this->Mode == vtkTetSpanStructuredToTetrahedra::SIX_TETRAHEDRA
        ? SixTets
        : FiveTets[(i + j + k + b.ExtentParity) & 1];
      vtkIdType* out = this->Conn + 4 * (b.TetOffset + tetsPerHex * rank);
      for (int t = 0; t < tetsPerHex; ++t, out += 4)
      {
        vtkIdType ids[4] = { corner[tets[t][0]], corner[tets[t][1]], corner[tets[t][2]],
          corner[tets[t][3]] };
        // The sign depends on the grid's handedness, which may change from hex to hex.
        if (TetVolume(xyz + 3 * ids[0], xyz + 3 * ids[1], xyz + 3 * ids[2], xyz + 3 * ids[3]) < 0)
        {
          std::swap(ids[2], ids[3]);
        }
        for (int v = 0; v < 4; ++v)
        {
          out[v] = b.PointOffset + (b.PointMap.empty() ? ids[v] : b.PointMap[ids[v]]);
        }
      }
    }
  }
};

// Clears the blanking bits of a ghost array the output owns; other ghost bits stay.
void ClearBlankingBits(vtkDataSetAttributes* attributes, unsigned char bits)
{
  vtkUnsignedCharArray* ghost = vtkUnsignedCharArray::SafeDownCast(
    attributes->GetArray(vtkDataSetAttributes::GhostArrayName()));
  if (!ghost)
  {
    return;
  }
  const vtkIdType n = ghost->GetNumberOfValues();
  bool any = false;
  for (vtkIdType i = 0; i < n && !any; ++i)
  {
    any = (ghost->GetValue(i) & bits) != 0;
  }
  if (!any)
  {
    return;
  }
  // The array may be shared with the input: never modify it in place.
  vtkNew<vtkUnsignedCharArray> copy;
  copy->DeepCopy(ghost);
  for (vtkIdType i = 0; i < n; ++i)
  {
    copy->SetValue(i, static_cast<unsigned char>(copy->GetValue(i) & ~bits));
  }
  attributes->RemoveArray(vtkDataSetAttributes::GhostArrayName());
  attributes->AddArray(copy);
}

} // namespace

//------------------------------------------------------------------------------
vtkTetSpanStructuredToTetrahedra::vtkTetSpanStructuredToTetrahedra() = default;
vtkTetSpanStructuredToTetrahedra::~vtkTetSpanStructuredToTetrahedra() = default;

//------------------------------------------------------------------------------
int vtkTetSpanStructuredToTetrahedra::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkStructuredGrid");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkRectilinearGrid");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkMultiBlockDataSet");
  return 1;
}

//------------------------------------------------------------------------------
int vtkTetSpanStructuredToTetrahedra::RequestData(vtkInformation* vtkNotUsed(request),
  vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  if (!output)
  {
    vtkErrorMacro("No output unstructured grid.");
    return 1;
  }
  output->Initialize();

  // Gather the grids; empty leaves of a composite are skipped (common in parallel readers).
  std::vector<Block> blocks;
  auto addGrid = [&](vtkDataObject* obj) -> bool {
    vtkDataSet* ds = vtkDataSet::SafeDownCast(obj);
    Block b;
    b.Data = ds;
    int extent[6] = { 0, 0, 0, 0, 0, 0 };
    if (auto sg = vtkStructuredGrid::SafeDownCast(obj))
    {
      sg->GetDimensions(b.Dims);
      sg->GetExtent(extent);
    }
    else if (auto rg = vtkRectilinearGrid::SafeDownCast(obj))
    {
      rg->GetDimensions(b.Dims);
      rg->GetExtent(extent);
    }
    else if (auto id = vtkImageData::SafeDownCast(obj))
    {
      id->GetDimensions(b.Dims);
      id->GetExtent(extent);
    }
    else
    {
      vtkErrorMacro("Unsupported input " << (obj ? obj->GetClassName() : "(null)")
                                         << ": expected vtkStructuredGrid, vtkRectilinearGrid or "
                                            "vtkImageData (or a multiblock of them).");
      return false;
    }
    b.ExtentParity = (extent[0] + extent[2] + extent[4]) & 1;
    blocks.push_back(std::move(b));
    return true;
  };

  if (auto composite = vtkCompositeDataSet::SafeDownCast(input))
  {
    vtkSmartPointer<vtkCompositeDataIterator> it;
    it.TakeReference(composite->NewIterator());
    it->SkipEmptyNodesOn();
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      vtkDataSet* leaf = vtkDataSet::SafeDownCast(it->GetCurrentDataObject());
      if (leaf && leaf->GetNumberOfPoints() == 0)
      {
        continue;
      }
      if (!addGrid(it->GetCurrentDataObject()))
      {
        return 1;
      }
    }
  }
  else if (input)
  {
    if (!addGrid(input))
    {
      return 1;
    }
  }
  if (blocks.empty() || (blocks.size() == 1 && blocks[0].Data->GetNumberOfPoints() == 0))
  {
    vtkErrorMacro("Input has no points: nothing to tetrahedralize.");
    return 1;
  }

  const int tetsPerHex = this->Mode == SIX_TETRAHEDRA ? 6 : 5;
  vtkIdType totalHexes = 0, totalPoints = 0, totalTets = 0;
  bool allStructured = true;
  int pointType = -1;
  for (size_t bi = 0; bi < blocks.size(); ++bi)
  {
    Block& b = blocks[bi];
    const int* d = b.Dims;
    if (d[0] < 2 || d[1] < 2 || d[2] < 2)
    {
      vtkErrorMacro("Grid " << bi << " has dimensions " << d[0] << " x " << d[1] << " x " << d[2]
                            << ": every dimension must be at least 2 to form hexahedra (2-D or "
                               "empty grids cannot be tetrahedralized).");
      output->Initialize();
      return 1;
    }
    const vtkIdType numPts = static_cast<vtkIdType>(d[0]) * d[1] * d[2];
    if (b.Data->GetNumberOfPoints() != numPts)
    {
      vtkErrorMacro("Grid " << bi << " has " << b.Data->GetNumberOfPoints()
                            << " points but dimensions " << d[0] << " x " << d[1] << " x "
                            << d[2] << ".");
      return 1;
    }
    b.NumHexes = static_cast<vtkIdType>(d[0] - 1) * (d[1] - 1) * (d[2] - 1);

    // One flat copy of the coordinates: cheap next to the tets, and thread-safe to read.
    b.XYZ.resize(3 * static_cast<size_t>(numPts));
    for (vtkIdType p = 0; p < numPts; ++p)
    {
      b.Data->GetPoint(p, &b.XYZ[3 * p]);
    }
    for (vtkIdType p = 0; p < numPts; ++p)
    {
      const double* x = &b.XYZ[3 * p];
      if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
      {
        vtkErrorMacro("Grid " << bi << " has a non-finite coordinate at point " << p
                              << ": tets cannot be oriented; no output produced.");
        return 1;
      }
    }

    auto sg = vtkStructuredGrid::SafeDownCast(b.Data);
    if (!sg)
    {
      allStructured = false;
    }
    else if (pointType == -1)
    {
      pointType = sg->GetPoints()->GetDataType();
    }
    else if (pointType != sg->GetPoints()->GetDataType())
    {
      allStructured = false;
    }

    // Blanking, read from the ghost arrays as vtkStructuredGrid::IsCellVisible does.
    vtkUnsignedCharArray* pointGhost = b.Data->GetPointGhostArray();
    vtkUnsignedCharArray* cellGhost = b.Data->GetCellGhostArray();
    bool anyDropped = false;
    if (!this->KeepBlankedCells && (pointGhost || cellGhost))
    {
      b.Kept.assign(b.NumHexes, 0);
      const vtkIdType nx = d[0], ny = d[1], cx = d[0] - 1, cy = d[1] - 1;
      vtkIdType rank = 0;
      for (vtkIdType h = 0; h < b.NumHexes; ++h)
      {
        bool hidden = cellGhost && (cellGhost->GetValue(h) & vtkDataSetAttributes::HIDDENCELL);
        if (!hidden && pointGhost)
        {
          const vtkIdType p0 = h % cx + nx * ((h / cx) % cy + ny * (h / (cx * cy)));
          for (int c = 0; c < 8 && !hidden; ++c)
          {
            const vtkIdType p = p0 + (c & 1) + nx * ((c >> 1) & 1) + nx * ny * ((c >> 2) & 1);
            hidden = (pointGhost->GetValue(p) & vtkDataSetAttributes::HIDDENPOINT) != 0;
          }
        }
        b.Kept[h] = hidden ? -1 : rank++;
        anyDropped = anyDropped || hidden;
      }
      b.NumKeptHexes = rank;
    }
    if (!anyDropped)
    {
      b.Kept.clear();
      b.NumKeptHexes = b.NumHexes;
      b.NumOutPoints = numPts;
    }
    else
    {
      // Drop the points that no kept hex uses.
      std::vector<char> used(numPts, 0);
      const vtkIdType nx = d[0], ny = d[1], cx = d[0] - 1, cy = d[1] - 1;
      for (vtkIdType h = 0; h < b.NumHexes; ++h)
      {
        if (b.Kept[h] < 0)
        {
          continue;
        }
        const vtkIdType p0 = h % cx + nx * ((h / cx) % cy + ny * (h / (cx * cy)));
        for (int c = 0; c < 8; ++c)
        {
          used[p0 + (c & 1) + nx * ((c >> 1) & 1) + nx * ny * ((c >> 2) & 1)] = 1;
        }
      }
      b.PointMap.assign(numPts, -1);
      vtkIdType next = 0;
      for (vtkIdType p = 0; p < numPts; ++p)
      {
        if (used[p])
        {
          b.PointMap[p] = next++;
        }
      }
      b.NumOutPoints = next;
    }
    b.PointOffset = totalPoints;
    b.TetOffset = totalTets;
    totalPoints += b.NumOutPoints;
    totalTets += tetsPerHex * b.NumKeptHexes;
    totalHexes += b.NumHexes;
  }
  this->UpdateProgress(0.05);

  vtkNew<vtkIdTypeArray> conn;
  conn->SetNumberOfValues(4 * totalTets);
  vtkNew<vtkIdTypeArray> offsets;
  offsets->SetNumberOfValues(totalTets + 1);
  vtkNew<vtkUnsignedCharArray> types;
  types->SetNumberOfValues(totalTets);

  // Batches keep progress and abort responsive; the threads work inside each batch.
  const vtkIdType batch = std::max<vtkIdType>(4096, totalHexes / 20);
  const int threads = this->NumberOfThreads > 0
    ? this->NumberOfThreads
    : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  bool aborted = false;
  vtkIdType done = 0;
  vtkSMPTools::LocalScope(vtkSMPTools::Config{ threads, "STDThread", false }, [&]() {
    for (size_t bi = 0; bi < blocks.size() && !aborted; ++bi)
    {
      TetWriter writer{ &blocks[bi], this->Mode, conn->GetPointer(0) };
      for (vtkIdType begin = 0; begin < blocks[bi].NumHexes; begin += batch)
      {
        const vtkIdType end = std::min(blocks[bi].NumHexes, begin + batch);
        vtkSMPTools::For(begin, end, 1024, writer);
        done += end - begin;
        this->UpdateProgress(0.05 + 0.8 * static_cast<double>(done) / totalHexes);
        if (this->CheckAbort())
        {
          aborted = true;
          break;
        }
      }
    }
    if (aborted)
    {
      return;
    }
    vtkIdType* off = offsets->GetPointer(0);
    vtkSMPTools::For(0, totalTets + 1, [off](vtkIdType b, vtkIdType e) {
      for (vtkIdType t = b; t < e; ++t)
      {
        off[t] = 4 * t;
      }
    });
  });
  if (aborted)
  {
    output->Initialize();
    return 1;
  }
  std::fill_n(types->GetPointer(0), totalTets, static_cast<unsigned char>(VTK_TETRA));
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, conn);

  // Points: share the input's when a single structured grid keeps them all.
  const bool single = blocks.size() == 1;
  const bool sharePoints =
    single && blocks[0].PointMap.empty() && vtkStructuredGrid::SafeDownCast(blocks[0].Data);
  if (sharePoints)
  {
    output->SetPoints(vtkStructuredGrid::SafeDownCast(blocks[0].Data)->GetPoints());
  }
  else
  {
    vtkNew<vtkPoints> points;
    points->SetDataType(allStructured && pointType != -1 ? pointType : VTK_DOUBLE);
    points->SetNumberOfPoints(totalPoints);
    for (const Block& b : blocks)
    {
      const vtkIdType numPts = static_cast<vtkIdType>(b.XYZ.size() / 3);
      for (vtkIdType p = 0; p < numPts; ++p)
      {
        const vtkIdType q = b.PointMap.empty() ? p : b.PointMap[p];
        if (q >= 0)
        {
          points->SetPoint(b.PointOffset + q, &b.XYZ[3 * p]);
        }
      }
    }
    output->SetPoints(points);
  }
  output->SetCells(types, cells);
  this->UpdateProgress(0.9);

  // Point data: pass the arrays themselves when nothing moved, else copy the arrays common to
  // all grids.
  vtkPointData* outPD = output->GetPointData();
  if (single && blocks[0].PointMap.empty())
  {
    outPD->PassData(blocks[0].Data->GetPointData());
  }
  else
  {
    vtkDataSetAttributes::FieldList list(static_cast<int>(blocks.size()));
    for (const Block& b : blocks)
    {
      list.IntersectFieldList(b.Data->GetPointData());
    }
    outPD->CopyAllocate(list, totalPoints);
    for (size_t bi = 0; bi < blocks.size(); ++bi)
    {
      const Block& b = blocks[bi];
      vtkPointData* inPD = b.Data->GetPointData();
      const vtkIdType numPts = static_cast<vtkIdType>(b.XYZ.size() / 3);
      if (b.PointMap.empty())
      {
        outPD->CopyData(list, inPD, static_cast<int>(bi), b.PointOffset, numPts, 0);
        continue;
      }
      for (vtkIdType p = 0; p < numPts; ++p)
      {
        if (b.PointMap[p] >= 0)
        {
          outPD->CopyData(list, inPD, static_cast<int>(bi), p, b.PointOffset + b.PointMap[p]);
        }
      }
    }
  }
  ClearBlankingBits(outPD, vtkDataSetAttributes::HIDDENPOINT);

  // Cell data: each tet inherits its hex's tuple.
  bool anyCellData = true;
  for (const Block& b : blocks)
  {
    anyCellData = anyCellData && b.Data->GetCellData()->GetNumberOfArrays() > 0;
  }
  if (anyCellData)
  {
    vtkDataSetAttributes::FieldList list(static_cast<int>(blocks.size()));
    for (const Block& b : blocks)
    {
      list.IntersectFieldList(b.Data->GetCellData());
    }
    vtkCellData* outCD = output->GetCellData();
    outCD->CopyAllocate(list, totalTets);
    for (size_t bi = 0; bi < blocks.size(); ++bi)
    {
      const Block& b = blocks[bi];
      vtkCellData* inCD = b.Data->GetCellData();
      for (vtkIdType h = 0; h < b.NumHexes; ++h)
      {
        const vtkIdType rank = b.Kept.empty() ? h : b.Kept[h];
        if (rank < 0)
        {
          continue;
        }
        const vtkIdType first = b.TetOffset + tetsPerHex * rank;
        for (int t = 0; t < tetsPerHex; ++t)
        {
          outCD->CopyData(list, inCD, static_cast<int>(bi), h, first + t);
        }
      }
    }
    ClearBlankingBits(outCD, vtkDataSetAttributes::HIDDENCELL);
  }
  output->GetFieldData()->PassData(
    single ? blocks[0].Data->GetFieldData() : input->GetFieldData());
  this->UpdateProgress(1.0);
  return 1;
}

//------------------------------------------------------------------------------
void vtkTetSpanStructuredToTetrahedra::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Mode: "
     << (this->Mode == SIX_TETRAHEDRA ? "SixTetrahedra" : "FiveTetrahedra") << "\n";
  os << indent << "KeepBlankedCells: " << (this->KeepBlankedCells ? "On" : "Off") << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
}
