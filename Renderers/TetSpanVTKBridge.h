// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanVTKBridge.h
 * @brief Conversions between VTK objects and the VTK-free TetSpan core. Used by
 * vtkTetSpanVolumeMapper and by the command-line tools, so both render the same scene.
 *
 * Mesh, scalars and transfer function in; camera and depth limits for a renderer; the core's
 * float image out as the RGBA8 texture the mapper draws (TetSpanImageDisplay.h). Not wrapped for
 * Python (plain functions on core types).
 */
#ifndef TetSpanVTKBridge_h
#define TetSpanVTKBridge_h

#include "TetSpanRenderersModule.h"

#include <memory>
#include <string>
#include <vector>

class vtkCamera;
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
struct Image;
struct Mesh;
class TransferFunction;

namespace bridge
{

/**
 * Builds the core mesh from a vtkUnstructuredGrid of tetrahedra. Reuses the cell arrays
 * "TetSpanNeighbors"/"TetSpanNeighborFaces" of vtkTetSpanTetrahedralConnectivity when present,
 * builds adjacency otherwise. Non-tetrahedral cells are an error (split them first, e.g. with
 * vtkTetSpanTetrahedralConnectivity). numThreads <= 0: all cores. With skipGhostCells, the cells
 * the grid's ghost array marks as duplicates (vtkDataSetAttributes::DUPLICATECELL: another
 * rank's cells) are left out (Mesh::HiddenTets).
 */
TETSPANRENDERERS_EXPORT std::shared_ptr<Mesh> BuildMesh(
  vtkUnstructuredGrid* grid, int numThreads, std::string* error, bool skipGhostCells = false);

/// CopyScalars' component for the Euclidean norm of every tuple (vtkScalarsToColors::MAGNITUDE).
constexpr int MagnitudeComponent = -1;

/**
 * Copies one component of every tuple of `array` to `out` as doubles (the values
 * vtkDataArray::GetComponent gives), or with component MagnitudeComponent the Euclidean norm of
 * every tuple, through the typed arrays of vtkArrayDispatch. Returns false for a null array or a
 * component it does not have.
 */
TETSPANRENDERERS_EXPORT bool CopyScalars(
  vtkDataArray* array, int component, std::vector<double>& out);

/**
 * Converts a colour function (or a gray one; neither: white) and an opacity function (values
 * per unitDistance, ScalarOpacityUnitDistance) to the core's piecewise-linear transfer
 * function, modelled to `tolerance`: the largest error of a colour channel as a fraction of 1,
 * of the opacity as a fraction of the opacity function's value range (not finite or <= 0:
 * DefaultTransferFunctionTolerance; at least MinimumTransferFunctionTolerance).
 *
 * A function VTK interpolates linearly (RGB colour space or a gray function, opacity, with
 * midpoint 0.5, sharpness below 0.01, no log scale and no two nodes at one scalar) keeps its
 * nodes exactly; the others are modelled (TetSpanTransferFunctionModel.h) against VTK's own
 * evaluation: vtkColorTransferFunction's continuous colour in every colour space (as its
 * GetTable gives it: a vtkDiscretizableColorTransferFunction's discretization is not applied,
 * as VTK's volume mappers do not apply it), vtkPiecewiseFunction::GetValue. Lab/CIEDE2000
 * colours, which VTK rounds to 8 bits and evaluates slowly, are modelled from one VTK table per
 * node interval, within the tolerance plus 1.5 steps of 1/255. Outside the nodes the values are
 * VTK's (Clamping of each function, UseBelowRangeColor / UseAboveRangeColor), VTK's value at
 * the last node's scalar included. NaN scalars are transparent (tau 0) with the colour
 * function's NanColor: vtkUnstructuredGridLinearRayIntegrator turns a NaN into a NaN colour,
 * which ends the ray and clears its pixel to transparent black, erasing what lies in front.
 * `out` records its model error (TransferFunction::GetModelError: the largest error measured
 * against VTK's evaluation at points the fit did not use, and at the nodes).
 */
TETSPANRENDERERS_EXPORT void BuildTransferFunction(vtkColorTransferFunction* color,
  vtkPiecewiseFunction* gray, vtkPiecewiseFunction* opacity, double unitDistance,
  double tolerance, TransferFunction& out);

/// Same, from component 0 of a vtkVolumeProperty (RGB or gray colour as its ColorChannels say).
TETSPANRENDERERS_EXPORT void BuildTransferFunction(
  vtkVolumeProperty* property, double tolerance, TransferFunction& out);

/// Same, to DefaultTransferFunctionTolerance.
TETSPANRENDERERS_EXPORT void BuildTransferFunction(
  vtkVolumeProperty* property, TransferFunction& out);

/**
 * The core camera for a VTK renderer and volume: an image of width x height rays covering the
 * renderer's viewport (ImageSampleDistance already applied by the caller through the size), with
 * the volume's model matrix folded into the world->eye transform. When vtkPixelCorners is true,
 * ray (i, j) goes through viewport position (i, j) * (viewport / size), as
 * vtkUnstructuredGridVolumeRayCastMapper casts them (the same rays as VTK's); otherwise through
 * pixel centres. Returns false for a camera the core cannot
 * represent (non-rigid model matrix); error says why.
 */
TETSPANRENDERERS_EXPORT bool CameraFromVTK(vtkRenderer* renderer, vtkVolume* volume, int width,
  int height, bool vtkPixelCorners, Camera& out, std::string* error);

/**
 * Depth limits (RenderOptions::MaxDepth) of a width x height ray image from window depths
 * (0..1, bufferWidth x bufferHeight, row-major from the bottom) of the same viewport. Ray (i, j)
 * takes the depth of buffer pixel (i, j) * raySpacing, clamped to the buffer, as
 * vtkUnstructuredGridVolumeRayCastMapper samples it, converted to the distance along the view
 * direction of `camera`; the far plane (depth 1, nothing drawn) becomes +infinity.
 */
TETSPANRENDERERS_EXPORT void DepthLimitsFromWindowDepth(const float* zbuffer, int bufferWidth,
  int bufferHeight, float raySpacing, vtkCamera* camera, int width, int height,
  std::vector<float>& out);

/// Same, from the z-buffer of the renderer's viewport; false if the window gives none.
TETSPANRENDERERS_EXPORT bool DepthLimitsFromRenderer(vtkRenderer* renderer, float raySpacing,
  int width, int height, std::vector<float>& out);

/**
 * Converts the core's premultiplied float image into the RGBA8 texture the mapper draws
 * (TetSpanImageDisplay.h): textureSize is the image's size (OpenGL
 * takes any texture size, so there is no power-of-two padding to clear and upload), rows from
 * the bottom, values clamped to [0, 1] and rounded to the nearest 8-bit value; where
 * image.Behind marks a drawn pixel (one rank's part of a composited image, under another part),
 * rounded half a level up, to cancel the truncation of the compositor's 8-bit blend.
 */
TETSPANRENDERERS_EXPORT void PackTextureRGBA8(
  const Image& image, std::vector<unsigned char>& texture, int textureSize[2]);

} // namespace bridge
} // namespace tetspan

#endif
