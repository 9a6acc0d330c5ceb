// SPDX-License-Identifier: BSD-3-Clause
// Ghost cells (vtkGhostType DUPLICATECELL: cells another rank renders) are left out. The Blunt
// Fin's tets with centroid x < 0.24 are marked as ghosts:
// - the image is the image of the grid without them (vtkExtractCells), within 1e-6 per channel,
//   and far from the whole grid's image (the ghosts really are left out);
// - cropped to a box around the whole grid (as on a rank of a cut view, where the duplicated
//   cells that straddle the cut must be integrated up to it) they are rendered: the whole
//   grid's image, bit for bit;
// - clearing the marks brings the whole image back (the mesh follows the ghost array).
#include "TetSpanRenderTestScenes.h"
#include "TetSpanTestUtilities.h"
#include "vtkTetSpanVolumeMapper.h"

#include "vtkCell.h"
#include "vtkCellData.h"
#include "vtkDataSetAttributes.h"
#include "vtkExtractCells.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <cstdio>

using namespace tetspan_testing;

int TestTetSpanVolumeMapperGhostCells(int argc, char* argv[])
{
  double range[2];
  auto grid = LoadTetDataset(argc, argv, "bluntfin", range);
  TETSPAN_CHECK(grid != nullptr);
  if (!grid)
  {
    return tetspan_test::TestResult("TestTetSpanVolumeMapperGhostCells");
  }
  auto property = MakeTestProperty(range, grid->GetLength());
  MapperScene scene(grid->GetBounds(), property);
  vtkNew<vtkFloatArray> whole;
  whole->DeepCopy(scene.Render(grid));

  // Ghosts: the tets whose centroid lies at x < 0.24; the others, for the reference grid.
  vtkUnsignedCharArray* ghosts = grid->AllocateCellGhostArray();
  vtkNew<vtkIdList> kept;
  vtkIdType marked = 0;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    double x = 0.0;
    vtkCell* cell = grid->GetCell(c);
    for (int k = 0; k < 4; ++k)
    {
      x += 0.25 * grid->GetPoint(cell->GetPointId(k))[0];
    }
    const bool ghost = x < 0.24;
    ghosts->SetValue(c, ghost ? vtkDataSetAttributes::DUPLICATECELL : 0);
    marked += ghost ? 1 : 0;
    if (!ghost)
    {
      kept->InsertNextId(c);
    }
  }
  ghosts->Modified();
  std::printf("%lld of %lld tets marked as ghosts\n", static_cast<long long>(marked),
    static_cast<long long>(grid->GetNumberOfCells()));
  TETSPAN_CHECK(marked > 1000 && kept->GetNumberOfIds() > 1000);
  vtkNew<vtkExtractCells> extract;
  extract->SetInputData(grid);
  extract->SetCellList(kept);
  extract->Update();
  vtkNew<vtkUnstructuredGrid> owned;
  owned->ShallowCopy(extract->GetOutput());
  owned->GetCellData()->RemoveArray(vtkDataSetAttributes::GhostArrayName());

  vtkNew<vtkFloatArray> withGhosts;
  withGhosts->DeepCopy(scene.Render(grid));
  MapperScene reference(grid->GetBounds(), property);
  const double fromOwned = MaxDifference(withGhosts, reference.Render(owned));
  const double fromWhole = MaxDifference(withGhosts, whole);
  std::printf("ghosts left out: %.3g from the grid without them, %.3g from the whole grid\n",
    fromOwned, fromWhole);
  TETSPAN_CHECK(fromOwned <= 1e-6);
  TETSPAN_CHECK(fromWhole > 0.01);

  // Cropped (a rank of a cut view): the ghosts are rendered.
  double around[6];
  grid->GetBounds(around);
  for (int k = 0; k < 3; ++k)
  {
    around[2 * k] -= 1.0;
    around[2 * k + 1] += 1.0;
  }
  scene.Mapper->SetCroppingBounds(around);
  scene.Mapper->CroppingOn();
  const double cropped = MaxDifference(scene.Render(grid), whole);
  std::printf("cropped around the grid: %.3g from the whole grid\n", cropped);
  TETSPAN_CHECK(cropped == 0.0);
  scene.Mapper->CroppingOff();

  // The marks cleared: the whole grid again.
  ghosts->FillValue(0);
  ghosts->Modified();
  const double cleared = MaxDifference(scene.Render(grid), whole);
  std::printf("marks cleared: %.3g from the whole grid\n", cleared);
  TETSPAN_CHECK(cleared == 0.0);
  return tetspan_test::TestResult("TestTetSpanVolumeMapperGhostCells");
}
