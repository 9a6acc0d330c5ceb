// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanVTKBridge.h
 * @brief Conversions between VTK objects and the VTK-free TetSpan core. Used by
 * vtkTetSpanVolumeMapper and by the command-line tools, so both render the same scene.
 *
 * Not wrapped for Python (plain functions on core types).
 */
#ifndef TetSpanVTKBridge_h
#define TetSpanVTKBridge_h

#include "TetSpanRenderersModule.h"

#include <memory>
#include <string>

class vtkColorTransferFunction;
class vtkDataArray;
class vtkPiecewiseFunction;
class vtkRenderer;
class vtkUnstructuredGrid;
class vtkVolume;
class vtkVolumeProperty;

namespace tetspan
{
struct Camera;
struct Mesh;
class TransferFunction;

namespace bridge
{

/**
 * Builds the core mesh from a vtkUnstructuredGrid of tetrahedra. Reuses the cell arrays
 * "TetSpanNeighbors"/"TetSpanNeighborFaces" of vtkTetSpanTetrahedralConnectivity when present,
 * builds adjacency otherwise. Non-tetrahedral cells are an error (split them first, e.g. with
 * vtkTetSpanTetrahedralConnectivity). numThreads <= 0: all cores.
 */
TETSPANRENDERERS_EXPORT std::shared_ptr<Mesh> BuildMesh(
  vtkUnstructuredGrid* grid, int numThreads, std::string* error);

/**
 * Converts a colour function and an opacity function (values per ScalarOpacityUnitDistance) to
 * the core's piecewise-linear transfer function. Nodes are taken exactly when the colour function
 * interpolates linearly in RGB without midpoint/sharpness shaping; otherwise the functions are
 * resampled at `resampleNodes` points over their range (and at all their nodes).
 */
TETSPANRENDERERS_EXPORT void BuildTransferFunction(vtkColorTransferFunction* color,
  vtkPiecewiseFunction* gray, vtkPiecewiseFunction* opacity, double unitDistance,
  TransferFunction& out, int resampleNodes = 1024);

/// Same, from component 0 of a vtkVolumeProperty (RGB or gray colour as its ColorChannels say).
TETSPANRENDERERS_EXPORT void BuildTransferFunction(
  vtkVolumeProperty* property, TransferFunction& out, int resampleNodes = 1024);

/**
 * The core camera for a VTK renderer and volume: an image of width x height rays covering the
 * renderer's viewport (ImageSampleDistance already applied by the caller through the size), with
 * the volume's model matrix folded into the world->eye transform. When vtkPixelCorners is true,
 * ray (i, j) goes through viewport position (i, j) * (viewport / size), as
 * vtkUnstructuredGridVolumeRayCastMapper casts them, so that vtkRayCastImageDisplayHelper shows
 * the same image; otherwise through pixel centres. Returns false for a camera the core cannot
 * represent (non-rigid model matrix); error says why.
 */
TETSPANRENDERERS_EXPORT bool CameraFromVTK(vtkRenderer* renderer, vtkVolume* volume, int width,
  int height, bool vtkPixelCorners, Camera& out, std::string* error);

} // namespace bridge
} // namespace tetspan

#endif
