// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkTetSpanTetrahedralConnectivity
 * @brief Makes a positively oriented tet mesh with face adjacency and a mesh-quality report.
 *
 * Input: any vtkDataSet. A vtkUnstructuredGrid made only of VTK_TETRA cells is used as it is;
 * otherwise (with SplitNonTetrahedra on, the default) cells are split into tets:
 * - VTK_QUADRATIC_TETRA cells are mapped to the linear tet of their 4 corner points (the mid-edge
 *   nodes stay in the point set, unused); this keeps one tet per cell and the exact geometry of
 *   straight-edged quadratic tets, at the price of ignoring the mid-edge values;
 * - every other cell (and any non-unstructured dataset) goes through VTK's
 *   vtkDataSetTriangleFilter with TetrahedraOnly on, so 0-, 1- and 2-D cells are dropped.
 * With SplitNonTetrahedra off, non-tet cells are an error.
 *
 * When CellDataToPointData is on (default) and the input has cell arrays but no point arrays,
 * vtkCellDataToPointData first moves them to the points (renderers need point scalars); the cell
 * arrays are kept.
 *
 * Output: the tets, reordered where needed so that det[p1-p0, p2-p0, p3-p0] > 0
 * (tetspan::OrientTetsPositive; degenerate tets are left as they are), with cell arrays
 * - "TetSpanNeighbors" (vtkIdTypeArray, 4 components): tet across face i (face i is opposite
 *   vertex i), -1 on the boundary;
 * - "TetSpanNeighborFaces" (vtkUnsignedCharArray, 4 components): local index of that face in the
 *   neighbour, 255 on the boundary;
 * and one-value field arrays (vtkIdTypeArray) "TetSpanBoundaryFaces" (tet faces without a
 * neighbour, non-manifold copies included), "TetSpanNonManifoldFaces" (faces shared by more than
 * two tets, left as boundary), "TetSpanDegenerateTets", "TetSpanFlippedTets",
 * "TetSpanNonFiniteTets" (tets touching a NaN/Inf point) and "TetSpanDuplicatePoints" (points
 * whose coordinates repeat those of another point, counted once per extra copy).
 *
 * Errors: an empty input, non-tets with SplitNonTetrahedra off, or no 3-D cell give vtkErrorMacro
 * and an empty output. Non-manifold faces and non-finite points give vtkErrorMacro with the count,
 * but the output is produced and flagged through the field arrays. RequestData returns 1 in all
 * these cases (the error message is the signal), like vtkTetSpanStructuredToTetrahedra.
 */
#ifndef vtkTetSpanTetrahedralConnectivity_h
#define vtkTetSpanTetrahedralConnectivity_h

#include "TetSpanFiltersModule.h" // for export macro
#include "vtkUnstructuredGridAlgorithm.h"

class TETSPANFILTERS_EXPORT vtkTetSpanTetrahedralConnectivity : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkTetSpanTetrahedralConnectivity* New();
  vtkTypeMacro(vtkTetSpanTetrahedralConnectivity, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Split non-tetrahedral cells into tets (default on). When off, such cells are an error.
   */
  vtkSetMacro(SplitNonTetrahedra, vtkTypeBool);
  vtkGetMacro(SplitNonTetrahedra, vtkTypeBool);
  vtkBooleanMacro(SplitNonTetrahedra, vtkTypeBool);
  ///@}

  ///@{
  /**
   * Convert cell arrays to point arrays when the input has no point arrays (default on).
   */
  vtkSetMacro(CellDataToPointData, vtkTypeBool);
  vtkGetMacro(CellDataToPointData, vtkTypeBool);
  vtkBooleanMacro(CellDataToPointData, vtkTypeBool);
  ///@}

  ///@{
  /**
   * Threads for the adjacency build; 0 (default) uses all hardware threads.
   */
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  /// Names of the arrays this filter adds.
  static const char* NeighborsArrayName() { return "TetSpanNeighbors"; }
  static const char* NeighborFacesArrayName() { return "TetSpanNeighborFaces"; }

protected:
  vtkTetSpanTetrahedralConnectivity();
  ~vtkTetSpanTetrahedralConnectivity() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  vtkTypeBool SplitNonTetrahedra = true;
  vtkTypeBool CellDataToPointData = true;
  int NumberOfThreads = 0;

private:
  vtkTetSpanTetrahedralConnectivity(const vtkTetSpanTetrahedralConnectivity&) = delete;
  void operator=(const vtkTetSpanTetrahedralConnectivity&) = delete;
};

#endif
