// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanRenderTestScenes.h
 * @brief Scenes shared by the renderer tests: the datasets as tetrahedral grids with a scalar,
 * a transfer function whose opacity nodes are colour nodes (so that VTK's linear integrator,
 * which only splits at colour nodes, is exact too), cameras in the thesis's views, a window
 * rendering one vtkTetSpanVolumeMapper into a float image, VTK's ray caster with its image
 * readable, and comparison of two renders.
 */
#ifndef TetSpanRenderTestScenes_h
#define TetSpanRenderTestScenes_h

#include "vtkTetSpanVolumeMapper.h"

#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGridVolumeRayCastMapper.h"
#include "vtkVolume.h"

#include <string>

class vtkImageData;
class vtkUnstructuredGrid;
class vtkVolumeProperty;

namespace tetspan_testing
{

/// "bluntfin", "combustor", "loxpost" (Plot3D, density, 5-tet split) or "spx", "post".
vtkSmartPointer<vtkUnstructuredGrid> LoadTetDataset(
  int argc, char* argv[], const std::string& name, double range[2]);

/// Blue-white-red colour ramp and a piecewise opacity with nodes at the colour nodes; the
/// attenuation is scaled so that a ray through the whole mesh has an optical depth ~ depthScale.
vtkSmartPointer<vtkVolumeProperty> MakeTestProperty(
  const double range[2], double meshLength, double depthScale = 8.0);

/// Parallel camera in the thesis's view (theta, phi, omega) around the grid's bounds.
void SetThesisCamera(vtkRenderer* ren, const double bounds[6], double theta, double phi,
  double omega, bool perspective = false);

/// Grabs the RGBA framebuffer of the window (rendering first).
vtkSmartPointer<vtkImageData> Grab(vtkRenderWindow* win);

/**
 * @brief An off-screen 160x120 window with one volume drawn by a vtkTetSpanVolumeMapper in exact
 * sampling, seen in the thesis's view (0, 0, 0) of `bounds`; each render leaves the mapper's float
 * RGBA image in Image (empty when no frame was rendered).
 */
struct MapperScene
{
  vtkNew<vtkRenderWindow> Window;
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkVolume> Volume;
  vtkNew<vtkTetSpanVolumeMapper> Mapper;
  vtkNew<vtkFloatArray> Image;

  /// `input`, when given, becomes the mapper's input.
  MapperScene(
    const double bounds[6], vtkVolumeProperty* property, vtkUnstructuredGrid* input = nullptr);

  /// Sets `grid` as the mapper's input and renders it; returns Image.
  vtkFloatArray* Render(vtkUnstructuredGrid* grid);

  /// Renders the mapper's input coloured by its point or cell array `name`; returns Image.
  vtkFloatArray* Render(const char* name, bool cells);

private:
  vtkFloatArray* RenderImage();
};

/**
 * @brief The largest absolute difference between the values of two float images; HUGE_VAL when
 * their sizes differ, they are empty or a difference is NaN.
 */
double MaxDifference(vtkFloatArray* a, vtkFloatArray* b);

struct ImageDifference
{
  double RMSE = 0;    ///< over normalized channels
  double PSNR = 0;    ///< dB, peak 1
  double MaxAbs = 0;  ///< normalized
  int VTKDropouts = 0; ///< CompareWithTruncated: VTK's isolated empty pixels, left out
};
ImageDifference CompareImages(vtkImageData* a, vtkImageData* b, int components = 3);

/**
 * @brief vtkUnstructuredGridVolumeRayCastMapper whose own 8-bit image can be read after a render,
 * before vtkRayCastImageDisplayHelper resamples it onto the window (its linear filter blends
 * neighbouring texels, so VTK's framebuffer is not its image).
 */
class VTKRayCastImageMapper : public vtkUnstructuredGridVolumeRayCastMapper
{
public:
  static VTKRayCastImageMapper* New();
  vtkTypeMacro(VTKRayCastImageMapper, vtkUnstructuredGridVolumeRayCastMapper);
  /// The last frame's premultiplied RGBA, each value truncated to 8 bits, ImageInUseSize tuples,
  /// rows from the bottom.
  vtkSmartPointer<vtkUnsignedCharArray> GetLastImage();

protected:
  VTKRayCastImageMapper() = default;
};

/**
 * TetSpan's float image (vtkTetSpanVolumeMapper::GetLastImage) against VTK's ray caster's 8-bit
 * image of the same rays (VTKRayCastImageMapper::GetLastImage), `width` pixels a row, all four
 * channels: each value's error is its distance to the interval [v, v + 1) / 255 that VTK's
 * truncated byte v stands for. RMSE, PSNR and the largest error are over normalized values;
 * images of different sizes give an RMSE of 1. A ray of VTK's Bunyk walk that meets a boundary
 * edge or vertex exactly can miss the mesh: such a pixel (VTK's empty, its four neighbours
 * covered, TetSpan's within two levels of their range in every channel) is counted in
 * VTKDropouts and left out.
 */
ImageDifference CompareWithTruncated(
  vtkFloatArray* tetspan, vtkUnsignedCharArray* vtk, int width);
/// The most VTK dropouts a test accepts per image (measured: at most one).
constexpr int MaximumDropouts = 2;

} // namespace tetspan_testing

#endif
