// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanRenderScene.h
 * @brief tetspan-render's scene: the grid read (unstructured .vtu/.vtk, Plot3D, or generated),
 * refined and tetrahedralized, the scalar field rendered, and the core's mesh built from it.
 */
#ifndef TetSpanRenderScene_h
#define TetSpanRenderScene_h

#include "TetSpanScene.h"

#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"

#include <memory>
#include <string>
#include <vector>

namespace tetspan
{
namespace tools
{
struct RenderToolOptions;

struct ScalarField
{
  std::string Name; ///< the array rendered (a derived magnitude array for vectors)
  bool CellData = false;
  std::vector<double> Values;
  double Range[2] = { 0, 1 };
};

struct RenderScene
{
  vtkSmartPointer<vtkUnstructuredGrid> Grid; ///< tetrahedra only
  ScalarField Scalars;
  std::shared_ptr<tetspan::Mesh> Mesh;
  double WorldBounds[6] = { 0, 0, 0, 0, 0, 0 };
  double Center[3] = { 0, 0, 0 };
  double Diagonal = 0.0;    ///< of the bounding box
  double LoadSeconds = 0.0; ///< reading and tetrahedralizing, scalars included
  double MeshSeconds = 0.0; ///< building the core's mesh
};

/// Reads, refines and tetrahedralizes the input, selects the scalars and builds the mesh.
bool LoadScene(const RenderToolOptions& o, RenderScene& scene, std::string* error);

} // namespace tools
} // namespace tetspan

#endif
