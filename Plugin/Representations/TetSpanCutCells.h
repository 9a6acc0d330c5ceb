// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanCutCells.h
 * @brief The cells ParaView's duplication of boundary cells leaves out, sent to the ranks whose
 * cut box they cross.
 *
 * With DUPLICATE_BOUNDARY_CELLS, vtkRedistributeDataSetFilter gives a cell to every cut box that
 * vtkKdNode::IntersectsCell says it crosses. That test (VTK 9.2) misses cells that cross a box
 * only near one of its edges, with no vertex inside the box and no face of the box that their
 * planes' test catches: at three ranks and more, the kd-tree's boxes have such edges, and a rank
 * cropped to its box then lacks the cells its rays cross there. CompleteCutCells finds them on
 * the rank that owns them (an exact separating-axis test for tetrahedra, the bounding boxes for
 * other cells), gives them to the ranks that lack them and appends them, marked as duplicates,
 * to each rank's piece.
 */
#ifndef TetSpanCutCells_h
#define TetSpanCutCells_h

#include "vtkBoundingBox.h"
#include "vtkDataObject.h"
#include "vtkSmartPointer.h"

#include <vector>

class vtkMultiProcessController;

namespace tetspan
{
namespace cuts
{
/**
 * Collective over `controller`: every rank calls it with the same `cuts` (rank k's box is
 * cuts[k]). Returns this rank's piece with the missing cells appended (points merged), or
 * `piece` itself when it lacks none. `added` is the number of cells appended here.
 */
vtkSmartPointer<vtkDataObject> CompleteCutCells(vtkDataObject* piece,
  const std::vector<vtkBoundingBox>& cuts, vtkMultiProcessController* controller,
  long long& added);

/// Whether tetrahedron `p` (4 points, xyz) and the box overlap in more than their boundaries.
bool TetrahedronOverlapsBox(const double p[4][3], const vtkBoundingBox& box);
}
}

#endif
