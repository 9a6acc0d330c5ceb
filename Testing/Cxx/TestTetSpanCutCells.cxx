// SPDX-License-Identifier: BSD-3-Clause
// The test that decides which cells a rank cropped to its cut box must hold
// (Plugin/Representations/TetSpanCutCells): TetrahedronOverlapsBox against a sampling oracle on
// random tetrahedra around a box's edges, and the cells vtkKdNode::IntersectsCell (ParaView's
// duplication of boundary cells) misses there, which the representation adds.
#include "TetSpanCutCells.h"
#include "TetSpanTestChecks.h"

#include "vtkIdList.h"
#include "vtkKdNode.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkTetra.h"

#include <cstdio>
#include <random>

namespace
{
// Whether x is inside the tetrahedron by more than `margin` of its barycentric coordinates.
bool InsideTetrahedron(const double p[4][3], const double x[3], double margin)
{
  double bary[4];
  vtkTetra::BarycentricCoords(const_cast<double*>(x), const_cast<double*>(p[0]),
    const_cast<double*>(p[1]), const_cast<double*>(p[2]), const_cast<double*>(p[3]), bary);
  for (double b : bary)
  {
    if (!(b > margin))
    {
      return false;
    }
  }
  return true;
}
}

int TestTetSpanCutCells(int, char*[])
{
  const vtkBoundingBox box(0.0, 1.0, 0.0, 1.0, 0.0, 1.0);
  vtkNew<vtkKdNode> node;
  node->SetDim(-1);
  node->SetBounds(0.0, 1.0, 0.0, 1.0, 0.0, 1.0);

  std::mt19937 random(7);
  std::uniform_real_distribution<double> near(-0.35, 0.35), unit(0.0, 1.0);
  int overlapping = 0, separated = 0, proven = 0, kdMisses = 0, wrong = 0;
  for (int trial = 0; trial < 4000; ++trial)
  {
    // Around one of the box's 12 edges, where cells cross a box without a vertex inside it.
    const int axis = trial % 3, corner = (trial / 3) % 4;
    double centre[3];
    centre[axis] = unit(random);
    centre[(axis + 1) % 3] = (corner & 1) ? 1.0 : 0.0;
    centre[(axis + 2) % 3] = (corner & 2) ? 1.0 : 0.0;
    double p[4][3];
    for (auto& q : p)
    {
      for (int k = 0; k < 3; ++k)
      {
        q[k] = centre[k] + near(random);
      }
    }
    const bool overlaps = tetspan::cuts::TetrahedronOverlapsBox(p, box);
    (overlaps ? overlapping : separated)++;
    // Oracle: a sample point well inside both proves an overlap; none may exist when separated.
    bool inBoth = false;
    for (int s = 0; s < 2000 && !inBoth; ++s)
    {
      const double x[3] = { unit(random), unit(random), unit(random) };
      inBoth = InsideTetrahedron(p, x, 1e-9);
    }
    proven += inBoth ? 1 : 0;
    if (inBoth && !overlaps)
    {
      ++wrong;
    }
    if (overlaps && inBoth)
    {
      vtkNew<vtkTetra> tetra;
      for (int k = 0; k < 4; ++k)
      {
        tetra->GetPoints()->SetPoint(k, p[k]);
        tetra->GetPointIds()->SetId(k, k);
      }
      double bounds[6];
      tetra->GetPoints()->Modified();
      tetra->GetPoints()->GetBounds(bounds);
      kdMisses += node->IntersectsCell(tetra, 0, -1, bounds) ? 0 : 1;
    }
  }
  std::printf("%d random tetrahedra overlap the box, %d do not; %d proven by a sample point, "
              "of which %d said not to overlap\n",
    overlapping, separated, proven, wrong);
  // Every tetrahedron with a sample point inside the box is said to overlap it.
  TETSPAN_CHECK(wrong == 0);
  TETSPAN_CHECK(overlapping > 400 && separated > 400 && proven > 400);
  // Reported, not asserted: it is VTK's test, the reason the representation adds cells.
  std::printf("vtkKdNode::IntersectsCell misses %d of them\n", kdMisses);

  // Touching is not overlapping: a face on the box's plane, or a vertex on its edge.
  const double face[4][3] = { { 1.0, 0.2, 0.2 }, { 1.0, 0.8, 0.2 }, { 1.0, 0.5, 0.8 },
    { 1.5, 0.5, 0.5 } };
  TETSPAN_CHECK(!tetspan::cuts::TetrahedronOverlapsBox(face, box));
  const double vertex[4][3] = { { 1.0, 1.0, 0.5 }, { 2.0, 1.0, 0.5 }, { 1.0, 2.0, 0.5 },
    { 1.5, 1.5, 1.0 } };
  TETSPAN_CHECK(!tetspan::cuts::TetrahedronOverlapsBox(vertex, box));
  // Across an edge with no vertex inside: the corner (1, 1, z) is inside the tetrahedron.
  const double across[4][3] = { { 0.6, 1.3, 0.3 }, { 1.3, 0.6, 0.3 }, { 1.3, 1.3, 0.3 },
    { 1.2, 1.2, 0.9 } };
  TETSPAN_CHECK(tetspan::cuts::TetrahedronOverlapsBox(across, box));
  return tetspan_test::TestResult("TestTetSpanCutCells");
}
