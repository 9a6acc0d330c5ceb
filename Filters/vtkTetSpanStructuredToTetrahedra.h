// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkTetSpanStructuredToTetrahedra
 * @brief Splits the hexahedra of 3-D structured grids into conforming, positively oriented tets.
 *
 * Input: a vtkStructuredGrid, vtkRectilinearGrid or vtkImageData, or a composite dataset
 * (vtkMultiBlockDataSet, as vtkMultiBlockPLOT3DReader produces) whose leaves are such grids; all
 * leaves are appended into one vtkUnstructuredGrid of VTK_TETRA cells.
 *
 * Modes:
 * - FIVE_TETRAHEDRA (default): 5 tets per hex; the split alternates with the parity of i+j+k
 *   (global structured indices, from the extent, so that the pieces of a grid split as the whole
 *   grid does) so that the face diagonals of neighbouring hexes coincide (the mesh is
 *   conforming).
 * - SIX_TETRAHEDRA: the Kuhn/Freudenthal split, 6 tets around the (0,0,0)-(1,1,1) diagonal of
 *   every hex; conforming because every hex uses the same diagonals.
 *
 * Every output tet has det[p1-p0, p2-p0, p3-p0] >= 0, checked with the actual coordinates (a
 * left-handed curvilinear grid gets all its tets reordered). Points are shared, not duplicated.
 *
 * Blanking: a hex whose cell carries vtkDataSetAttributes::HIDDENCELL, or one of whose eight points
 * carries HIDDENPOINT (vtkStructuredGrid::IsCellVisible semantics), is dropped unless
 * KeepBlankedCells is on; points no longer used are dropped too. Note that
 * vtkMultiBlockPLOT3DReader only hides points whose IBlank value is 0.
 *
 * Attributes: point data is passed through (arrays are shared when no point is dropped and there
 * is a single input grid); each tet inherits the cell data of its hex. The HIDDENPOINT/HIDDENCELL
 * bits are cleared in the output ghost arrays, since blanking has been applied; other ghost bits
 * (duplicate cells of a parallel decomposition) are kept.
 *
 * Invalid input (no 3-D grid with points, a grid with a dimension of 1, non-finite coordinates, a
 * leaf of another type) is reported with vtkErrorMacro and gives an empty output; RequestData
 * then returns 1 so that the pipeline goes on with the empty output (the error is the signal).
 *
 * Work is split over threads with vtkSMPTools, using the STDThread backend explicitly (Debian's
 * VTK defaults to Sequential) in a local scope; progress is reported and an abort is honoured
 * between batches.
 */
#ifndef vtkTetSpanStructuredToTetrahedra_h
#define vtkTetSpanStructuredToTetrahedra_h

#include "TetSpanFiltersModule.h" // for export macro
#include "vtkUnstructuredGridAlgorithm.h"

class TETSPANFILTERS_EXPORT vtkTetSpanStructuredToTetrahedra : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkTetSpanStructuredToTetrahedra* New();
  vtkTypeMacro(vtkTetSpanStructuredToTetrahedra, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum SplitModes
  {
    FIVE_TETRAHEDRA = 0,
    SIX_TETRAHEDRA = 1
  };

  ///@{
  /**
   * How a hex is split: FIVE_TETRAHEDRA (default, parity-alternating) or SIX_TETRAHEDRA (Kuhn).
   */
  vtkSetClampMacro(Mode, int, FIVE_TETRAHEDRA, SIX_TETRAHEDRA);
  vtkGetMacro(Mode, int);
  void SetModeToFiveTetrahedra() { this->SetMode(FIVE_TETRAHEDRA); }
  void SetModeToSixTetrahedra() { this->SetMode(SIX_TETRAHEDRA); }
  ///@}

  ///@{
  /**
   * When on, blanked points and cells are ignored and every hex is split. Default off.
   */
  vtkSetMacro(KeepBlankedCells, vtkTypeBool);
  vtkGetMacro(KeepBlankedCells, vtkTypeBool);
  vtkBooleanMacro(KeepBlankedCells, vtkTypeBool);
  ///@}

  ///@{
  /**
   * Number of threads; 0 (default) uses all hardware threads.
   */
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

protected:
  vtkTetSpanStructuredToTetrahedra();
  ~vtkTetSpanStructuredToTetrahedra() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  int Mode = FIVE_TETRAHEDRA;
  vtkTypeBool KeepBlankedCells = false;
  int NumberOfThreads = 0;

private:
  vtkTetSpanStructuredToTetrahedra(const vtkTetSpanStructuredToTetrahedra&) = delete;
  void operator=(const vtkTetSpanStructuredToTetrahedra&) = delete;
};

#endif
