// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanVTKBridge.h
 * @brief Conversions between VTK objects and the VTK-free TetSpan core. Used by
 * vtkTetSpanVolumeMapper and by the command-line tools, so both render the same scene.
 *
 * Mesh, scalars and transfer function in; camera and depth limits for a renderer; the core's
 * float image out as the RGBA8 texture vtkRayCastImageDisplayHelper draws. Not wrapped for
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
 * vtkTetSpanTetrahedralConnectivity). numThreads <= 0: all cores.
 */
TETSPANRENDERERS_EXPORT std::shared_ptr<Mesh> BuildMesh(
  vtkUnstructuredGrid* grid, int numThreads, std::string* error);

/**
 * Copies one component of every tuple of `array` to `out` as doubles (the values
 * vtkDataArray::GetComponent gives), through the typed arrays of vtkArrayDispatch. Returns false
 * for a null array or a component it does not have.
 */
TETSPANRENDERERS_EXPORT bool CopyScalars(
  vtkDataArray* array, int component, std::vector<double>& out);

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
 * Packs the core's premultiplied float image into the RGBA8 texture that
 * vtkRayCastImageDisplayHelper::RenderTexture takes, as vtkUnstructuredGridVolumeRayCastMapper
 * lays it out: the smallest power-of-two size of at least 32 x 32 (textureSize), image rows at
 * the texture's row pitch from the bottom, the rest zero. Values are clamped to [0, 1] and
 * truncated to 8 bits.
 */
TETSPANRENDERERS_EXPORT void PackTextureRGBA8(
  const Image& image, std::vector<unsigned char>& texture, int textureSize[2]);

} // namespace bridge
} // namespace tetspan

#endif
