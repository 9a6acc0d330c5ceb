// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetSpanVolumeMapper.h"

#include "TetSpanRenderer.h"
#include "TetSpanVTKBridge.h"

#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRayCastImageDisplayHelper.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkTimerLog.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <sstream>
#include <vector>

vtkStandardNewMacro(vtkTetSpanVolumeMapper);

struct vtkTetSpanVolumeMapper::Internals
{
  tetspan::Renderer Renderer;
  std::shared_ptr<tetspan::Mesh> Mesh;
  vtkMTimeType MeshTime = 0;
  vtkDataSet* MeshInput = nullptr;
  vtkDataArray* ScalarArray = nullptr;
  vtkMTimeType ScalarTime = 0;
  int ScalarComponent = -1;
  int ScalarCellFlag = -1;
  tetspan::TransferFunction TF;
  vtkMTimeType TFTime = 0;
  vtkVolumeProperty* TFProperty = nullptr;
  tetspan::Image Image;
  std::vector<unsigned char> Bytes;
  int MemorySize[2] = { 0, 0 };
  std::vector<float> MaxDepth;
  tetspan::RenderStatistics Stats;
  std::string StatsJSON;
  tetspan::HybridCost Cost;
  std::string CostFileLoaded;
  std::string DefaultCostFile; ///< TETSPAN_HYBRID_COST at construction
};

vtkTetSpanVolumeMapper::vtkTetSpanVolumeMapper()
  : Internal(new Internals)
{
  this->ImageDisplayHelper = vtkOpenGLRayCastImageDisplayHelper::New();
  // The environment names the default cost model, read once, at construction.
  if (const char* env = std::getenv("TETSPAN_HYBRID_COST"))
  {
    this->Internal->DefaultCostFile = env;
  }
}

vtkTetSpanVolumeMapper::~vtkTetSpanVolumeMapper()
{
  this->ImageDisplayHelper->Delete();
  this->SetHybridCostFile(nullptr);
}

const char* vtkTetSpanVolumeMapper::GetAlgorithmAsString()
{
  return tetspan::AlgorithmName(static_cast<tetspan::Algorithm>(this->Algorithm));
}

const char* vtkTetSpanVolumeMapper::GetSamplingModeAsString()
{
  return tetspan::SamplingModeName(static_cast<tetspan::SamplingMode>(this->SamplingMode));
}

void vtkTetSpanVolumeMapper::ReleaseGraphicsResources(vtkWindow* win)
{
  this->ImageDisplayHelper->ReleaseGraphicsResources(win);
}

namespace
{
/// Window depth in [0, 1] -> depth along the view direction (world units).
double WindowDepthToViewDepth(double zb, vtkCamera* cam)
{
  const double* range = cam->GetClippingRange();
  const double n = range[0], f = range[1];
  if (zb >= 1.0)
  {
    return VTK_DOUBLE_MAX;
  }
  if (cam->GetParallelProjection())
  {
    return n + zb * (f - n);
  }
  const double ndc = 2.0 * zb - 1.0;
  return 2.0 * f * n / ((f + n) - ndc * (f - n));
}
}

void vtkTetSpanVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  vtkNew<vtkTimerLog> timer;
  timer->StartTimer();
  Internals& in = *this->Internal;
  if (!ren || !vol)
  {
    return;
  }
  if (this->GetInputAlgorithm())
  {
    this->GetInputAlgorithm()->UpdateWholeExtent();
  }
  vtkUnstructuredGrid* grid = vtkUnstructuredGrid::SafeDownCast(this->GetInput());
  if (!grid)
  {
    vtkErrorMacro("vtkTetSpanVolumeMapper needs a vtkUnstructuredGrid input.");
    return;
  }
  if (grid->GetNumberOfCells() == 0)
  {
    return; // nothing to draw is not an error
  }
  std::string error;
  const int threads = this->NumberOfThreads;

  // Topology cache: geometry and connectivity only.
  const vtkMTimeType geomTime =
    std::max(grid->GetPoints() ? grid->GetPoints()->GetMTime() : 0, grid->GetCells()->GetMTime());
  if (!in.Mesh || in.MeshInput != grid || in.MeshTime != geomTime)
  {
    in.Mesh = tetspan::bridge::BuildMesh(grid, threads, &error);
    in.MeshInput = grid;
    in.MeshTime = geomTime;
    in.ScalarArray = nullptr;
    if (!in.Mesh)
    {
      vtkErrorMacro("Cannot render the input: " << error);
      return;
    }
    if (in.Mesh->NonManifoldFaces > 0)
    {
      vtkWarningMacro(<< in.Mesh->NonManifoldFaces
                      << " non-manifold faces (shared by more than two tetrahedra) are treated "
                         "as boundary faces.");
    }
    in.Renderer.SetMesh(in.Mesh);
  }

  // Scalar cache.
  int cellFlag = 0;
  vtkDataArray* scalars = this->GetScalars(
    grid, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (!scalars)
  {
    vtkErrorMacro("No scalars to render.");
    return;
  }
  const bool cellScalars = cellFlag != 0;
  const int component = 0;
  if (in.ScalarArray != scalars || in.ScalarTime != scalars->GetMTime() ||
    in.ScalarCellFlag != cellFlag || in.ScalarComponent != component)
  {
    std::vector<double> values(scalars->GetNumberOfTuples());
    for (vtkIdType i = 0; i < scalars->GetNumberOfTuples(); ++i)
    {
      values[i] = scalars->GetComponent(i, component);
    }
    if (!in.Renderer.SetScalars(
          values.data(), static_cast<int64_t>(values.size()), cellScalars, &error))
    {
      vtkErrorMacro("Scalars do not match the input: " << error);
      in.ScalarArray = nullptr;
      return;
    }
    in.ScalarArray = scalars;
    in.ScalarTime = scalars->GetMTime();
    in.ScalarCellFlag = cellFlag;
    in.ScalarComponent = component;
  }

  // Transfer function cache (only the property's MTime matters).
  vtkVolumeProperty* property = vol->GetProperty();
  if (in.TFProperty != property || in.TFTime != property->GetMTime())
  {
    tetspan::bridge::BuildTransferFunction(property, in.TF);
    in.TFProperty = property;
    in.TFTime = property->GetMTime();
  }

  // Ray image.
  int viewport[2];
  ren->GetTiledSize(&viewport[0], &viewport[1]);
  const int w = std::max(1, static_cast<int>(viewport[0] / this->ImageSampleDistance));
  const int h = std::max(1, static_cast<int>(viewport[1] / this->ImageSampleDistance));
  this->ImageInUseSize[0] = w;
  this->ImageInUseSize[1] = h;
  tetspan::Camera camera;
  if (!tetspan::bridge::CameraFromVTK(ren, vol, w, h, this->VTKPixelConvention != 0, camera,
        &error))
  {
    vtkErrorMacro("Unsupported camera: " << error);
    return;
  }

  tetspan::RenderOptions options;
  options.Method = static_cast<tetspan::Algorithm>(this->Algorithm);
  options.Sampling = static_cast<tetspan::SamplingMode>(this->SamplingMode);
  options.SampleDistance = this->SampleDistance > 0.0
    ? this->SampleDistance
    : tetspan::DefaultSampleDistance(grid->GetLength());
  options.EarlyRayTermination = this->EarlyRayTerminationOpacity;
  options.MeltingCells.SortedExternalCells = this->MeltingCellsSortedExternalCells != 0;
  options.NumberOfThreads = threads;
  options.ScanlineScreen = this->ScanlineScreen != 0;
  options.CrossingCacheBytes = static_cast<int64_t>(this->TransferFunctionCacheSize) << 20;
  {
    // The file is read when its name changes (not every frame).
    const std::string costFile = this->HybridCostFile && *this->HybridCostFile
      ? this->HybridCostFile
      : in.DefaultCostFile;
    if (costFile != in.CostFileLoaded)
    {
      in.Cost = tetspan::HybridCost();
      if (!costFile.empty() && !in.Cost.Load(costFile))
      {
        vtkWarningMacro("Cannot read the H-SBRC cost model " << costFile << "; using defaults.");
      }
      in.CostFileLoaded = costFile;
    }
    options.Cost = in.Cost;
  }

  // Opaque geometry: sample the z-buffer at each ray, as the VTK ray caster does.
  vtkRenderWindow* renWin = ren->GetRenderWindow();
  if (this->IntermixIntersectingGeometry && ren->GetNumberOfPropsRendered() > 0 && renWin)
  {
    const double* vp = ren->GetViewport();
    int* winSize = renWin->GetActualSize();
    const int x0 = static_cast<int>(vp[0] * winSize[0]);
    const int y0 = static_cast<int>(vp[1] * winSize[1]);
    float* zbuffer = renWin->GetZbufferData(x0, y0, x0 + viewport[0] - 1, y0 + viewport[1] - 1);
    if (zbuffer)
    {
      in.MaxDepth.resize(static_cast<size_t>(w) * h);
      vtkCamera* cam = ren->GetActiveCamera();
      for (int j = 0; j < h; ++j)
      {
        const int zy = std::min(viewport[1] - 1, static_cast<int>(j * this->ImageSampleDistance));
        for (int i = 0; i < w; ++i)
        {
          const int zx =
            std::min(viewport[0] - 1, static_cast<int>(i * this->ImageSampleDistance));
          in.MaxDepth[static_cast<size_t>(j) * w + i] =
            static_cast<float>(WindowDepthToViewDepth(zbuffer[zy * viewport[0] + zx], cam));
        }
      }
      delete[] zbuffer;
      options.MaxDepth = in.MaxDepth.data();
    }
  }
  options.Progress = [this, renWin](double fraction) {
    this->UpdateProgress(fraction);
    return renWin && renWin->CheckAbortStatus();
  };

  if (!in.Renderer.Render(camera, in.TF, options, in.Image, in.Stats, &error))
  {
    vtkErrorMacro("Rendering failed: " << error);
    return;
  }
  if (in.Stats.Aborted)
  {
    this->UpdateProgress(1.0);
    return;
  }

  // Premultiplied RGBA8 in a power-of-two texture, as vtkUnstructuredGridVolumeRayCastMapper.
  int memory[2] = { 32, 32 };
  while (memory[0] < w)
  {
    memory[0] *= 2;
  }
  while (memory[1] < h)
  {
    memory[1] *= 2;
  }
  in.MemorySize[0] = memory[0];
  in.MemorySize[1] = memory[1];
  in.Bytes.assign(static_cast<size_t>(memory[0]) * memory[1] * 4, 0);
  for (int j = 0; j < h; ++j)
  {
    const float* src = &in.Image.RGBA[4 * static_cast<size_t>(j) * w];
    unsigned char* dst = &in.Bytes[4 * static_cast<size_t>(j) * memory[0]];
    for (int k = 0; k < 4 * w; ++k)
    {
      const float v = src[k];
      dst[k] = static_cast<unsigned char>(v >= 1.0f ? 255 : (v > 0.0f ? int(v * 255.0f) : 0));
    }
  }
  int origin[2] = { 0, 0 };
  int inUse[2] = { w, h };
  // With opaque geometry, draw the image at the depth of the volume's nearest bounding-box
  // corner (as VTK's ray caster does), so geometry inside the volume does not hide it.
  const float depth = options.MaxDepth ? static_cast<float>(this->MinimumBoundsDepth(ren, vol)) : -1.0f;
  this->ImageDisplayHelper->RenderTexture(
    vol, ren, in.MemorySize, inUse, inUse, origin, depth, in.Bytes.data());
  timer->StopTimer();
  this->TimeToDraw = timer->GetElapsedTime();
  this->UpdateProgress(1.0);
  in.StatsJSON.clear();
}

double vtkTetSpanVolumeMapper::MinimumBoundsDepth(vtkRenderer* ren, vtkVolume* vol)
{
  double bounds[6];
  vol->GetBounds(bounds);
  vtkCamera* cam = ren->GetActiveCamera();
  double aspect[2];
  ren->GetAspect(aspect);
  vtkNew<vtkMatrix4x4> worldToWindow;
  vtkMatrix4x4::Multiply4x4(cam->GetProjectionTransformMatrix(aspect[0] / aspect[1], 0.0, 1.0),
    cam->GetViewTransformMatrix(), worldToWindow);
  double minZ = 1.0;
  for (int k = 0; k < 8; ++k)
  {
    const double p[4] = { bounds[k & 1], bounds[2 + ((k >> 1) & 1)], bounds[4 + ((k >> 2) & 1)],
      1.0 };
    double q[4];
    worldToWindow->MultiplyPoint(p, q);
    if (q[3] != 0.0)
    {
      minZ = std::min(minZ, q[2] / q[3]);
    }
  }
  return std::max(0.0, minZ);
}

double vtkTetSpanVolumeMapper::GetLastRenderTime()
{
  return this->Internal->Stats.TimeTotal;
}
double vtkTetSpanVolumeMapper::GetLastRayGenerationTime()
{
  return this->Internal->Stats.TimeRayGeneration;
}
double vtkTetSpanVolumeMapper::GetLastWalkTime()
{
  return this->Internal->Stats.TimeWalk;
}
vtkIdType vtkTetSpanVolumeMapper::GetLastNumberOfPixels()
{
  return this->Internal->Stats.Pixels;
}
vtkIdType vtkTetSpanVolumeMapper::GetLastNumberOfRaySegments()
{
  return this->Internal->Stats.RaySegments;
}
vtkIdType vtkTetSpanVolumeMapper::GetLastNumberOfIntersections()
{
  return this->Internal->Stats.Intersections;
}
vtkIdType vtkTetSpanVolumeMapper::GetLastNumberOfTerminatedRays()
{
  return this->Internal->Stats.TerminatedRays;
}
vtkIdType vtkTetSpanVolumeMapper::GetLastMemoryOverhead()
{
  return this->Internal->Stats.FrameBytes + this->Internal->Stats.ScreenBytes;
}
const char* vtkTetSpanVolumeMapper::GetLastAlgorithmUsed()
{
  return this->Internal->Stats.AlgorithmUsed.c_str();
}

const char* vtkTetSpanVolumeMapper::GetLastStatisticsAsJSON()
{
  std::ostringstream o;
  o << "{\n";
  tetspan::WriteStatisticsJSON(o, this->Internal->Stats, "  ");
  o << "}";
  this->Internal->StatsJSON = o.str();
  return this->Internal->StatsJSON.c_str();
}

void vtkTetSpanVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Algorithm: " << this->GetAlgorithmAsString() << "\n";
  os << indent << "SamplingMode: " << this->GetSamplingModeAsString() << "\n";
  os << indent << "SampleDistance: " << this->SampleDistance << "\n";
  os << indent << "EarlyRayTerminationOpacity: " << this->EarlyRayTerminationOpacity << "\n";
  os << indent << "MeltingCellsSortedExternalCells: " << this->MeltingCellsSortedExternalCells
     << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "ImageSampleDistance: " << this->ImageSampleDistance << "\n";
  os << indent << "ScanlineScreen: " << (this->ScanlineScreen ? "On" : "Off") << "\n";
  os << indent << "TransferFunctionCacheSize: " << this->TransferFunctionCacheSize << " MB\n";
  os << indent << "IntermixIntersectingGeometry: " << this->IntermixIntersectingGeometry << "\n";
  os << indent << "VTKPixelConvention: " << this->VTKPixelConvention << "\n";
  os << indent << "HybridCostFile: " << (this->HybridCostFile ? this->HybridCostFile : "(none)")
     << "\n";
  os << indent << "ImageInUseSize: " << this->ImageInUseSize[0] << " " << this->ImageInUseSize[1]
     << "\n";
  os << indent << "ImageDisplayHelper: " << this->ImageDisplayHelper << "\n";
}
