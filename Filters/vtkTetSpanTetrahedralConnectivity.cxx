// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetSpanTetrahedralConnectivity.h"

#include "TetSpanTopology.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellDataToPointData.h"
#include "vtkCellType.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <type_traits>
#include <vector>

vtkStandardNewMacro(vtkTetSpanTetrahedralConnectivity);

// TetSpanTopology is instantiated for int64_t, which has vtkIdType's size and representation.
static_assert(sizeof(vtkIdType) == sizeof(int64_t) || sizeof(vtkIdType) == sizeof(int32_t),
  "vtkIdType must be 32 or 64 bits");
using TopologyIndex = std::conditional<sizeof(vtkIdType) == 8, int64_t, int32_t>::type;

namespace
{

// Arrays other than the ghost array: the ghost flags alone are no data to convert or render.
int CountDataArrays(vtkDataSetAttributes* attributes)
{
  int n = 0;
  for (int a = 0; a < attributes->GetNumberOfArrays(); ++a)
  {
    const char* name = attributes->GetArrayName(a);
    if (!name || std::string(name) != vtkDataSetAttributes::GhostArrayName())
    {
      ++n;
    }
  }
  return n;
}

void AddCount(vtkFieldData* fd, const char* name, vtkIdType value)
{
  vtkNew<vtkIdTypeArray> a;
  a->SetName(name);
  a->SetNumberOfValues(1);
  a->SetValue(0, value);
  fd->RemoveArray(name);
  fd->AddArray(a);
}

// Points with the same coordinates as an earlier point, found by sorting the triples.
vtkIdType CountDuplicatePoints(const std::vector<double>& xyz)
{
  const vtkIdType n = static_cast<vtkIdType>(xyz.size() / 3);
  std::vector<vtkIdType> order;
  order.reserve(n);
  for (vtkIdType p = 0; p < n; ++p)
  {
    // NaN has no order; such points are reported as non-finite instead.
    if (std::isfinite(xyz[3 * p]) && std::isfinite(xyz[3 * p + 1]) && std::isfinite(xyz[3 * p + 2]))
    {
      order.push_back(p);
    }
  }
  auto less = [&xyz](vtkIdType a, vtkIdType b) {
    const double* x = &xyz[3 * a];
    const double* y = &xyz[3 * b];
    return std::lexicographical_compare(x, x + 3, y, y + 3);
  };
  std::sort(order.begin(), order.end(), less);
  vtkIdType duplicates = 0;
  for (size_t i = 1; i < order.size(); ++i)
  {
    const double* x = &xyz[3 * order[i - 1]];
    const double* y = &xyz[3 * order[i]];
    duplicates += (x[0] == y[0] && x[1] == y[1] && x[2] == y[2]) ? 1 : 0;
  }
  return duplicates;
}

} // namespace

//------------------------------------------------------------------------------
vtkTetSpanTetrahedralConnectivity::vtkTetSpanTetrahedralConnectivity() = default;
vtkTetSpanTetrahedralConnectivity::~vtkTetSpanTetrahedralConnectivity() = default;

//------------------------------------------------------------------------------
int vtkTetSpanTetrahedralConnectivity::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  return 1;
}

//------------------------------------------------------------------------------
int vtkTetSpanTetrahedralConnectivity::RequestData(vtkInformation* vtkNotUsed(request),
  vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0], 0);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  if (!output)
  {
    vtkErrorMacro("No output unstructured grid.");
    return 1;
  }
  output->Initialize();
  if (!input || input->GetNumberOfPoints() == 0 || input->GetNumberOfCells() == 0)
  {
    vtkErrorMacro("Input has no points or no cells: nothing to connect.");
    return 1;
  }

  // Renderers need point scalars; a mesh that only has cell arrays gets point arrays first, on
  // the original cells so that the averages are not biased by the tet split.
  vtkSmartPointer<vtkDataSet> source = input;
  if (this->CellDataToPointData && CountDataArrays(input->GetPointData()) == 0 &&
    CountDataArrays(input->GetCellData()) > 0)
  {
    vtkNew<vtkCellDataToPointData> c2p;
    c2p->SetContainerAlgorithm(this);
    c2p->PassCellDataOn();
    c2p->SetInputData(input);
    c2p->Update();
    source = vtkDataSet::SafeDownCast(c2p->GetOutputDataObject(0));
  }
  this->UpdateProgress(0.1);
  if (this->CheckAbort())
  {
    return 1;
  }

  // Classify the cells.
  vtkSmartPointer<vtkUnstructuredGrid> tetGrid;
  vtkUnstructuredGrid* ug = vtkUnstructuredGrid::SafeDownCast(source);
  vtkIdType nonTets = 0, quadraticTets = 0;
  int firstOther = VTK_TETRA;
  const vtkIdType numCells = source->GetNumberOfCells();
  if (ug)
  {
    for (vtkIdType c = 0; c < numCells; ++c)
    {
      const int type = ug->GetCellType(c);
      if (type != VTK_TETRA)
      {
        ++nonTets;
        quadraticTets += type == VTK_QUADRATIC_TETRA ? 1 : 0;
        firstOther = firstOther == VTK_TETRA ? type : firstOther;
      }
    }
  }
  else
  {
    nonTets = numCells;
    firstOther = source->GetCellType(0);
  }

  if (nonTets == 0)
  {
    tetGrid = ug;
  }
  else if (!this->SplitNonTetrahedra)
  {
    vtkErrorMacro("Input has " << nonTets << " non-tetrahedral cells (the first is of VTK type "
                               << firstOther
                               << ") and SplitNonTetrahedra is off: no output produced.");
    return 1;
  }
  else
  {
    vtkSmartPointer<vtkDataSet> toSplit = source;
    if (quadraticTets > 0)
    {
      // Quadratic tets become the linear tet of their corners (first 4 nodes in VTK order).
      vtkNew<vtkUnstructuredGrid> linear;
      linear->SetPoints(ug->GetPoints());
      linear->GetPointData()->PassData(ug->GetPointData());
      linear->GetCellData()->PassData(ug->GetCellData());
      linear->GetFieldData()->PassData(ug->GetFieldData());
      linear->Allocate(numCells);
      vtkNew<vtkIdList> ids;
      for (vtkIdType c = 0; c < numCells; ++c)
      {
        ug->GetCellPoints(c, ids);
        const int type = ug->GetCellType(c);
        if (type == VTK_QUADRATIC_TETRA)
        {
          linear->InsertNextCell(VTK_TETRA, 4, ids->GetPointer(0));
        }
        else
        {
          linear->InsertNextCell(type, ids);
        }
      }
      toSplit = linear;
    }
    if (quadraticTets == nonTets)
    {
      tetGrid = vtkUnstructuredGrid::SafeDownCast(toSplit);
    }
    else
    {
      vtkNew<vtkDataSetTriangleFilter> split;
      split->SetContainerAlgorithm(this);
      split->TetrahedraOnlyOn();
      split->SetInputData(toSplit);
      split->Update();
      tetGrid = split->GetOutput();
    }
  }
  this->UpdateProgress(0.3);
  if (this->CheckAbort())
  {
    return 1;
  }

  const vtkIdType numTets = tetGrid ? tetGrid->GetNumberOfCells() : 0;
  if (numTets == 0)
  {
    vtkErrorMacro("Input has no 3-D cells: no tetrahedra to connect.");
    return 1;
  }

  // A private copy of the connectivity: orientation fixes must not touch the input's cells.
  vtkCellArray* inCells = tetGrid->GetCells();
  vtkNew<vtkIdTypeArray> conn;
  conn->DeepCopy(inCells->GetConnectivityArray());
  vtkNew<vtkIdTypeArray> offsets;
  offsets->DeepCopy(inCells->GetOffsetsArray());
  if (conn->GetNumberOfValues() != 4 * numTets)
  {
    vtkErrorMacro("Internal error: the split mesh is not made of tetrahedra only.");
    return 1;
  }
  const vtkIdType numPoints = tetGrid->GetNumberOfPoints();
  std::vector<double> xyz(3 * static_cast<size_t>(numPoints));
  for (vtkIdType p = 0; p < numPoints; ++p)
  {
    tetGrid->GetPoint(p, &xyz[3 * p]);
  }
  TopologyIndex* tets = reinterpret_cast<TopologyIndex*>(conn->GetPointer(0));

  const tetspan::OrientationReport orientation =
    tetspan::OrientTetsPositive<TopologyIndex>(xyz.data(), numPoints, tets, numTets);
  this->UpdateProgress(0.45);
  if (this->CheckAbort())
  {
    return 1;
  }

  vtkNew<vtkIdTypeArray> neighbors;
  neighbors->SetName(NeighborsArrayName());
  neighbors->SetNumberOfComponents(4);
  neighbors->SetNumberOfTuples(numTets);
  vtkNew<vtkUnsignedCharArray> neighborFaces;
  neighborFaces->SetName(NeighborFacesArrayName());
  neighborFaces->SetNumberOfComponents(4);
  neighborFaces->SetNumberOfTuples(numTets);
  const tetspan::AdjacencyReport adjacency = tetspan::BuildTetAdjacency<TopologyIndex>(tets,
    numTets, numPoints, reinterpret_cast<TopologyIndex*>(neighbors->GetPointer(0)),
    neighborFaces->GetPointer(0), this->NumberOfThreads);
  this->UpdateProgress(0.8);
  if (this->CheckAbort())
  {
    return 1;
  }

  const vtkIdType duplicates = CountDuplicatePoints(xyz);

  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, conn);
  output->SetPoints(tetGrid->GetPoints());
  output->SetCells(VTK_TETRA, cells);
  output->GetPointData()->PassData(tetGrid->GetPointData());
  output->GetCellData()->PassData(tetGrid->GetCellData());
  output->GetCellData()->RemoveArray(NeighborsArrayName());
  output->GetCellData()->RemoveArray(NeighborFacesArrayName());
  output->GetCellData()->AddArray(neighbors);
  output->GetCellData()->AddArray(neighborFaces);
  vtkFieldData* fd = output->GetFieldData();
  fd->PassData(input->GetFieldData());
  AddCount(fd, "TetSpanBoundaryFaces", adjacency.BoundaryFaces);
  AddCount(fd, "TetSpanNonManifoldFaces", adjacency.NonManifoldFaces);
  AddCount(fd, "TetSpanDegenerateTets", orientation.Degenerate);
  AddCount(fd, "TetSpanFlippedTets", orientation.Flipped);
  AddCount(fd, "TetSpanNonFiniteTets", orientation.NonFinite);
  AddCount(fd, "TetSpanDuplicatePoints", duplicates);

  if (adjacency.NonManifoldFaces > 0)
  {
    vtkErrorMacro("The mesh is non-manifold: " << adjacency.NonManifoldFaces
                                               << " faces are shared by more than two tets; they "
                                                  "are marked as boundary (-1) in "
                                               << NeighborsArrayName() << ".");
  }
  if (orientation.NonFinite > 0)
  {
    vtkErrorMacro(<< orientation.NonFinite
                  << " tets touch points with non-finite coordinates; they were not oriented.");
  }
  this->UpdateProgress(1.0);
  return 1;
}

//------------------------------------------------------------------------------
void vtkTetSpanTetrahedralConnectivity::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SplitNonTetrahedra: " << (this->SplitNonTetrahedra ? "On" : "Off") << "\n";
  os << indent << "CellDataToPointData: " << (this->CellDataToPointData ? "On" : "Off") << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
}
