// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetSpanVolumeMapper.h"

#include "TetSpanImageDisplay.h"
#include "TetSpanRenderer.h"
#include "TetSpanVTKBridge.h"

#include "vtkCamera.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkTimerLog.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <vector>

// The wrapped header cannot include the core, so its enums repeat the core's values.
#define TETSPAN_COUNT(id, value, key, label, help) +1
static_assert(vtkTetSpanVolumeMapper::KOYAMADA == int(tetspan::Algorithm::Koyamada), "KOYAMADA");
static_assert(vtkTetSpanVolumeMapper::SBRC == int(tetspan::Algorithm::SBRC), "SBRC");
static_assert(vtkTetSpanVolumeMapper::HSBRC_EA == int(tetspan::Algorithm::HSBRC_EA), "HSBRC_EA");
static_assert(
  vtkTetSpanVolumeMapper::HSBRC_BBA == int(tetspan::Algorithm::HSBRC_BBA), "HSBRC_BBA");
static_assert(vtkTetSpanVolumeMapper::MELTING_CELLS == int(tetspan::Algorithm::MeltingCells),
  "MELTING_CELLS");
static_assert(vtkTetSpanVolumeMapper::AUTO == int(tetspan::Algorithm::Auto), "AUTO");
static_assert(vtkTetSpanVolumeMapper::AUTO + 1 ==
    0 TETSPAN_FRAME_ALGORITHMS(TETSPAN_COUNT) TETSPAN_AUTO_ALGORITHM(TETSPAN_COUNT),
  "AlgorithmType must list every algorithm of the core, AUTO last (SetAlgorithm's clamp)");
static_assert(
  vtkTetSpanVolumeMapper::MIDPOINT == int(tetspan::SamplingMode::MidPoint), "MIDPOINT");
static_assert(
  vtkTetSpanVolumeMapper::EQUIDISTANT == int(tetspan::SamplingMode::Equidistant), "EQUIDISTANT");
static_assert(vtkTetSpanVolumeMapper::EXACT == int(tetspan::SamplingMode::Exact), "EXACT");
static_assert(vtkTetSpanVolumeMapper::EXACT + 1 == 0 TETSPAN_SAMPLING_MODES(TETSPAN_COUNT),
  "SamplingModeType must list every sampling mode of the core, EXACT last");
#undef TETSPAN_COUNT

vtkStandardNewMacro(vtkTetSpanVolumeMapper);

struct vtkTetSpanVolumeMapper::Internals
{
  tetspan::Renderer Renderer;

  // Mesh cache: kept while the input's points, connectivity and cell types hold the same values.
  // The arrays of the mesh's input are held so that a new grid (a reader's next time step) can
  // be compared with them value for value; they are the arrays the input holds anyway.
  std::shared_ptr<tetspan::Mesh> Mesh;
  vtkSmartPointer<vtkDataArray> MeshPoints;
  vtkSmartPointer<vtkDataArray> MeshOffsets;
  vtkSmartPointer<vtkDataArray> MeshConnectivity;
  vtkSmartPointer<vtkUnsignedCharArray> MeshTypes;
  vtkSmartPointer<vtkUnsignedCharArray> MeshGhosts; ///< the ghost array left out, or null
  vtkMTimeType MeshTime = 0;
  vtkIdType MeshBuilds = 0;

  // Scalar cache: kept while the array, its MTime, its association and the component (or the
  // magnitude) are unchanged.
  vtkDataArray* ScalarArray = nullptr;
  vtkMTimeType ScalarTime = 0;
  int ScalarComponent = -2;
  int ScalarCellFlag = -1;
  vtkIdType ScalarUpdates = 0;

  // Transfer-function cache: kept while the volume property and the tolerance are unchanged.
  tetspan::TransferFunction TF;
  vtkMTimeType TFTime = 0;
  vtkVolumeProperty* TFProperty = nullptr;
  double TFTolerance = -1.0;

  // H-SBRC's cost model, read when the file's name changes.
  tetspan::HybridCost Cost;
  std::string CostFileLoaded;
  std::string DefaultCostFile; ///< TETSPAN_HYBRID_COST at construction

  // The cost model of AutoAdjustSampleDistances, from the last frame: seconds that do not depend
  // on the number of rays (projection, preprocessing) and seconds per ray (the rest of the
  // mapper's Render, display included).
  double FixedSeconds = 0.0;
  double SecondsPerRay = 0.0;
  float SampleDistanceInUse = 1.0f;

  // The last frame.
  tetspan::Image Image;
  std::vector<unsigned char> Texture;
  int TextureSize[2] = { 0, 0 };
  tetspan::bridge::ImageDisplay Display;
  std::vector<float> MaxDepth;
  tetspan::RenderStatistics Stats;
  std::string StatsJSON;
};

struct vtkTetSpanVolumeMapper::Frame
{
  tetspan::Camera Camera;
  tetspan::RenderOptions Options;
};

vtkTetSpanVolumeMapper::vtkTetSpanVolumeMapper()
  : Internal(new Internals)
{
  // Read once: a mapper's default cost model does not change with the environment later.
  if (const char* env = std::getenv("TETSPAN_HYBRID_COST"))
  {
    this->Internal->DefaultCostFile = env;
  }
}

vtkTetSpanVolumeMapper::~vtkTetSpanVolumeMapper()
{
  this->SetHybridCostFile(nullptr);
}

void vtkTetSpanVolumeMapper::SetAlgorithm(const char* algorithm)
{
  const tetspan::Vocabulary& words = tetspan::AlgorithmVocabulary();
  const tetspan::VocabularyEntry* entry = algorithm ? words.Parse(algorithm) : nullptr;
  if (!entry)
  {
    vtkErrorMacro("Unknown algorithm \"" << (algorithm ? algorithm : "(null)")
                                         << "\"; expected a name, a label or a key ("
                                         << words.Keys() << ")");
    return;
  }
  this->SetAlgorithm(entry->Value);
}

void vtkTetSpanVolumeMapper::SetSamplingMode(const char* mode)
{
  const tetspan::Vocabulary& words = tetspan::SamplingModeVocabulary();
  const tetspan::VocabularyEntry* entry = mode ? words.Parse(mode) : nullptr;
  if (!entry)
  {
    vtkErrorMacro("Unknown sampling mode \"" << (mode ? mode : "(null)")
                                             << "\"; expected a name, a label or a key ("
                                             << words.Keys() << ")");
    return;
  }
  this->SetSamplingMode(entry->Value);
}

const char* vtkTetSpanVolumeMapper::GetAlgorithmAsString()
{
  const tetspan::VocabularyEntry* entry = tetspan::AlgorithmVocabulary().Find(this->Algorithm);
  return entry ? entry->Name : "Unknown";
}

const char* vtkTetSpanVolumeMapper::GetSamplingModeAsString()
{
  const tetspan::VocabularyEntry* entry =
    tetspan::SamplingModeVocabulary().Find(this->SamplingMode);
  return entry ? entry->Name : "Unknown";
}

void vtkTetSpanVolumeMapper::ReleaseGraphicsResources(vtkWindow* win)
{
  this->Internal->Display.ReleaseGraphicsResources(win);
}

void vtkTetSpanVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  vtkNew<vtkTimerLog> timer;
  timer->StartTimer();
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
  if (!this->UpdateMesh(grid) || !this->UpdateScalars(grid, vol->GetProperty()))
  {
    return;
  }
  this->UpdateTransferFunction(vol->GetProperty());

  Frame frame;
  if (!this->SetUpCamera(ren, vol, frame))
  {
    return;
  }
  this->SetUpOptions(grid, frame);
  this->ReadDepthLimits(ren, frame);
  if (!this->RenderImage(ren, frame))
  {
    return;
  }
  this->DisplayImage(ren, vol, frame);

  timer->StopTimer();
  this->TimeToDraw = timer->GetElapsedTime();
  this->UpdateCostModel();
  this->UpdateProgress(1.0);
}

void vtkTetSpanVolumeMapper::UpdateCostModel()
{
  Internals& in = *this->Internal;
  const tetspan::RenderStatistics& stats = in.Stats;
  const double rays = static_cast<double>(this->ImageInUseSize[0]) * this->ImageInUseSize[1];
  in.FixedSeconds = stats.TimeProjection + stats.TimePreprocessing;
  const double raySeconds = this->TimeToDraw - in.FixedSeconds;
  in.SecondsPerRay = rays > 0.0 && raySeconds > 0.0 ? raySeconds / rays : 0.0;
}

namespace
{
/// A time after every modification so far: an array modified later has a larger MTime.
vtkMTimeType Now()
{
  vtkTimeStamp stamp;
  stamp.Modified();
  return stamp.GetMTime();
}

/// Whether two arrays hold the same values: the same array, neither it nor its container (of
/// MTime containerTime) modified since `time`, or arrays of one type and shape whose contiguous
/// values are bitwise equal (others count as different).
bool SameValues(
  vtkDataArray* held, vtkMTimeType time, vtkDataArray* other, vtkMTimeType containerTime)
{
  if (!held || !other)
  {
    return false;
  }
  if (held == other)
  {
    return std::max(other->GetMTime(), containerTime) <= time;
  }
  if (held->GetDataType() != other->GetDataType() ||
    held->GetNumberOfComponents() != other->GetNumberOfComponents() ||
    held->GetNumberOfTuples() != other->GetNumberOfTuples() ||
    !held->HasStandardMemoryLayout() || !other->HasStandardMemoryLayout())
  {
    return false;
  }
  const size_t bytes = static_cast<size_t>(held->GetNumberOfValues()) * held->GetDataTypeSize();
  return bytes == 0 || std::memcmp(held->GetVoidPointer(0), other->GetVoidPointer(0), bytes) == 0;
}
}

bool vtkTetSpanVolumeMapper::UpdateMesh(vtkUnstructuredGrid* grid)
{
  Internals& in = *this->Internal;
  // Geometry and connectivity only: new point or cell data keeps the mesh, and so does a new grid
  // with the same points and cells (a time step of a reader, a re-executed filter), found by
  // comparing the arrays rather than trusting object identity.
  vtkDataArray* points = grid->GetPoints() ? grid->GetPoints()->GetData() : nullptr;
  vtkCellArray* cells = grid->GetCells();
  vtkDataArray* offsets = cells ? cells->GetOffsetsArray() : nullptr;
  vtkDataArray* connectivity = cells ? cells->GetConnectivityArray() : nullptr;
  vtkUnsignedCharArray* types = grid->GetCellTypesArray();
  // Ghost cells (another rank's) are left out, except when cropped to a rank's cut, where the
  // duplicated cells that straddle the cut must be integrated up to it.
  vtkUnsignedCharArray* ghosts = this->Cropping ? nullptr : grid->GetCellGhostArray();
  const vtkMTimeType pointsTime = grid->GetPoints() ? grid->GetPoints()->GetMTime() : 0;
  const vtkMTimeType cellsTime = cells ? cells->GetMTime() : 0;
  const bool sameGhosts = (!ghosts && !in.MeshGhosts) ||
    SameValues(in.MeshGhosts, in.MeshTime, ghosts, grid->GetCellData()->GetMTime());
  if (in.Mesh && SameValues(in.MeshPoints, in.MeshTime, points, pointsTime) &&
    SameValues(in.MeshOffsets, in.MeshTime, offsets, cellsTime) &&
    SameValues(in.MeshConnectivity, in.MeshTime, connectivity, cellsTime) &&
    SameValues(in.MeshTypes, in.MeshTime, types, 0) && sameGhosts)
  {
    // Hold the new grid's arrays (equal to the old ones), so the old grid's can be freed.
    in.MeshPoints = points;
    in.MeshOffsets = offsets;
    in.MeshConnectivity = connectivity;
    in.MeshTypes = types;
    in.MeshGhosts = ghosts;
    in.MeshTime = Now();
    return true;
  }
  std::string error;
  in.Mesh = tetspan::bridge::BuildMesh(grid, this->NumberOfThreads, &error, ghosts != nullptr);
  ++in.MeshBuilds;
  in.MeshPoints = points;
  in.MeshOffsets = offsets;
  in.MeshConnectivity = connectivity;
  in.MeshTypes = types;
  in.MeshGhosts = ghosts;
  in.MeshTime = Now();
  in.ScalarArray = nullptr; // the renderer drops its scalars with the mesh
  if (!in.Mesh)
  {
    in.MeshPoints = nullptr; // try again next frame

    vtkErrorMacro("Cannot render the input: " << error);
    return false;
  }
  if (in.Mesh->NonManifoldFaces > 0)
  {
    vtkWarningMacro(<< in.Mesh->NonManifoldFaces
                    << " non-manifold faces (shared by more than two tetrahedra) are treated as "
                       "boundary faces.");
  }
  in.Renderer.SetMesh(in.Mesh);
  return true;
}

int vtkTetSpanVolumeMapper::ScalarComponentToRender(
  vtkDataArray* scalars, vtkVolumeProperty* property, std::string& error)
{
  const int numComponents = scalars->GetNumberOfComponents();
  if (numComponents == 1)
  {
    return 0;
  }
  if (property && !property->GetIndependentComponents() &&
    (numComponents == 2 || numComponents == 4))
  {
    // vtkVolumeProperty's dependent components: colour from the first one (or three) and opacity
    // from the last; the core integrates one scalar through one transfer function.
    error = "IndependentComponents off with " + std::to_string(numComponents) +
      " components (colour and opacity from different components) is not supported; turn "
      "IndependentComponents on and colour by a magnitude or a component";
    return InvalidComponent;
  }
  // ParaView colours a vector by its magnitude or one component through the colour function's
  // VectorMode; a gray transfer function has none and takes component 0.
  vtkColorTransferFunction* color =
    property && property->GetColorChannels(0) == 3 ? property->GetRGBTransferFunction(0) : nullptr;
  if (color && color->GetVectorMode() == vtkScalarsToColors::MAGNITUDE)
  {
    return tetspan::bridge::MagnitudeComponent;
  }
  const int component = color ? color->GetVectorComponent() : 0;
  if (component < 0 || component >= numComponents)
  {
    error = "the colour function's VectorComponent " + std::to_string(component) +
      " is not a component of the " + std::to_string(numComponents) + "-component array";
    return InvalidComponent;
  }
  return component;
}

bool vtkTetSpanVolumeMapper::UpdateScalars(vtkUnstructuredGrid* grid, vtkVolumeProperty* property)
{
  Internals& in = *this->Internal;
  int cellFlag = 0;
  vtkDataArray* scalars = this->GetScalars(
    grid, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (!scalars)
  {
    vtkErrorMacro("No scalars to render.");
    return false;
  }
  std::string error;
  const int component = this->ScalarComponentToRender(scalars, property, error);
  if (component == InvalidComponent)
  {
    vtkErrorMacro("Cannot render the array " << (scalars->GetName() ? scalars->GetName() : "")
                                             << ": " << error);
    in.ScalarArray = nullptr;
    return false;
  }
  if (in.ScalarArray == scalars && in.ScalarTime == scalars->GetMTime() &&
    in.ScalarCellFlag == cellFlag && in.ScalarComponent == component)
  {
    return true;
  }
  // The renderer keeps its own copy of the values (a magnitude is computed here, once per
  // array change).
  std::vector<double> values;
  if (!tetspan::bridge::CopyScalars(scalars, component, values))
  {
    error = "the array has no component " + std::to_string(component);
  }
  else if (in.Renderer.SetScalars(
             values.data(), static_cast<int64_t>(values.size()), cellFlag != 0, &error))
  {
    in.ScalarArray = scalars;
    in.ScalarTime = scalars->GetMTime();
    in.ScalarCellFlag = cellFlag;
    in.ScalarComponent = component;
    ++in.ScalarUpdates;
    return true;
  }
  vtkErrorMacro("Scalars do not match the input: " << error);
  in.ScalarArray = nullptr;
  return false;
}

void vtkTetSpanVolumeMapper::UpdateTransferFunction(vtkVolumeProperty* property)
{
  Internals& in = *this->Internal;
  // The property's MTime covers its colour and opacity functions.
  if (in.TFProperty != property || in.TFTime != property->GetMTime() ||
    in.TFTolerance != this->TransferFunctionTolerance)
  {
    tetspan::bridge::BuildTransferFunction(property, this->TransferFunctionTolerance, in.TF);
    in.TFProperty = property;
    in.TFTime = property->GetMTime();
    in.TFTolerance = this->TransferFunctionTolerance;
  }
}

void vtkTetSpanVolumeMapper::UpdateHybridCost()
{
  Internals& in = *this->Internal;
  const std::string costFile =
    this->HybridCostFile && *this->HybridCostFile ? this->HybridCostFile : in.DefaultCostFile;
  // Not every frame: only a new name reads the file (an unreadable one is not retried).
  if (costFile != in.CostFileLoaded)
  {
    in.Cost = tetspan::HybridCost();
    if (!costFile.empty() && !in.Cost.Load(costFile))
    {
      vtkWarningMacro("Cannot read the H-SBRC cost model " << costFile << "; using defaults.");
    }
    in.CostFileLoaded = costFile;
  }
}

float vtkTetSpanVolumeMapper::ChooseImageSampleDistance(vtkVolume* vol, const int viewport[2])
{
  const Internals& in = *this->Internal;
  const float still = this->ImageSampleDistance;
  const double budget = vol->GetAllocatedRenderTime();
  if (!this->AutoAdjustSampleDistances || !(in.SecondsPerRay > 0.0) || !(budget > 0.0))
  {
    return still;
  }
  const double maximum = std::max(still, this->MaximumImageSampleDistance);
  const double raySeconds = budget - in.FixedSeconds;
  if (!(raySeconds > 0.0))
  {
    return static_cast<float>(maximum);
  }
  // Rays that fit the budget, then the distance that casts no more of them, rounded up to a
  // power of sqrt(2) times the still distance: few distinct image sizes, so Auto and the caches
  // keyed by the image size are not restarted on every interactive frame.
  const double rays = raySeconds / in.SecondsPerRay;
  const double needed = std::sqrt(double(viewport[0]) * double(viewport[1]) / rays);
  double distance = still;
  while (distance < needed && distance < maximum)
  {
    distance *= std::sqrt(2.0);
  }
  return static_cast<float>(std::min(distance, maximum));
}

bool vtkTetSpanVolumeMapper::SetUpCamera(vtkRenderer* ren, vtkVolume* vol, Frame& frame)
{
  int viewport[2];
  ren->GetTiledSize(&viewport[0], &viewport[1]);
  const float distance = this->ChooseImageSampleDistance(vol, viewport);
  this->Internal->SampleDistanceInUse = distance;
  this->ImageInUseSize[0] = std::max(1, static_cast<int>(viewport[0] / distance));
  this->ImageInUseSize[1] = std::max(1, static_cast<int>(viewport[1] / distance));
  std::string error;
  if (!tetspan::bridge::CameraFromVTK(ren, vol, this->ImageInUseSize[0], this->ImageInUseSize[1],
        this->VTKPixelConvention != 0, frame.Camera, &error))
  {
    vtkErrorMacro("Unsupported camera: " << error);
    return false;
  }
  return true;
}

void vtkTetSpanVolumeMapper::SetUpOptions(vtkUnstructuredGrid* grid, Frame& frame)
{
  tetspan::RenderOptions& options = frame.Options;
  options.Method = static_cast<tetspan::Algorithm>(this->Algorithm);
  options.Sampling = static_cast<tetspan::SamplingMode>(this->SamplingMode);
  options.SampleDistance = this->SampleDistance > 0.0
    ? this->SampleDistance
    : tetspan::DefaultSampleDistance(grid->GetLength());
  options.EarlyRayTermination = this->EarlyRayTerminationOpacity;
  options.MeltingCells.SortedExternalCells = this->MeltingCellsSortedExternalCells != 0;
  options.NumberOfThreads = this->NumberOfThreads;
  options.ScanlineScreen = this->ScanlineScreen != 0;
  options.CrossingCacheBytes = static_cast<int64_t>(this->TransferFunctionCacheSize) << 20;
  options.ClipBounds = this->Cropping ? this->CroppingBounds : nullptr;
  options.WholeBounds =
    this->Cropping && this->CompensateTruncatingBlend ? this->CompositeBounds : nullptr;
  this->UpdateHybridCost();
  options.Cost = this->Internal->Cost;
}

void vtkTetSpanVolumeMapper::ReadDepthLimits(vtkRenderer* ren, Frame& frame)
{
  // Only opaque geometry drawn before the volume can hide it.
  if (this->IntermixIntersectingGeometry && ren->GetNumberOfPropsRendered() > 0 &&
    tetspan::bridge::DepthLimitsFromRenderer(ren, this->Internal->SampleDistanceInUse,
      this->ImageInUseSize[0], this->ImageInUseSize[1], this->Internal->MaxDepth))
  {
    frame.Options.MaxDepth = this->Internal->MaxDepth.data();
  }
}

bool vtkTetSpanVolumeMapper::RenderImage(vtkRenderer* ren, Frame& frame)
{
  Internals& in = *this->Internal;
  vtkRenderWindow* renWin = ren->GetRenderWindow();
  // Progress events, and the window's abort check (a new interaction) between work items.
  frame.Options.Progress = [this, renWin](double fraction) {
    this->UpdateProgress(fraction);
    return renWin && renWin->CheckAbortStatus();
  };
  std::string error;
  if (!in.Renderer.Render(frame.Camera, in.TF, frame.Options, in.Image, in.Stats, &error))
  {
    vtkErrorMacro("Rendering failed: " << error);
    return false;
  }
  if (in.Stats.Aborted)
  {
    this->UpdateProgress(1.0);
    return false;
  }
  return true;
}

void vtkTetSpanVolumeMapper::DisplayImage(vtkRenderer* ren, vtkVolume* vol, const Frame& frame)
{
  Internals& in = *this->Internal;
  tetspan::bridge::PackTextureRGBA8(in.Image, in.Texture, in.TextureSize);
  // With opaque geometry, the image goes at the depth of the volume's nearest bounding-box
  // corner, so geometry inside the volume does not hide it; otherwise at its centre's (where
  // VTK's ray caster puts it: the window depth taken as the normalized device depth).
  const double nearest = frame.Options.MaxDepth ? this->MinimumBoundsDepth(ren, vol) : 0.0;
  float ndcDepth;
  if (nearest > 0.0 && nearest <= 1.0)
  {
    ndcDepth = static_cast<float>(2.0 * nearest - 1.0);
  }
  else
  {
    const double* center = vol->GetCenter();
    ren->SetWorldPoint(center[0], center[1], center[2], 1.0);
    ren->WorldToDisplay();
    ndcDepth = static_cast<float>(ren->GetDisplayPoint()[2]);
  }
  in.Display.Draw(ren, in.TextureSize[0], in.TextureSize[1], in.Texture.data(), ndcDepth);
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
vtkIdType vtkTetSpanVolumeMapper::GetNumberOfMeshBuilds()
{
  return this->Internal->MeshBuilds;
}
vtkIdType vtkTetSpanVolumeMapper::GetNumberOfScalarUpdates()
{
  return this->Internal->ScalarUpdates;
}
float vtkTetSpanVolumeMapper::GetLastImageSampleDistance()
{
  return this->Internal->SampleDistanceInUse;
}

void vtkTetSpanVolumeMapper::GetLastImage(vtkFloatArray* rgba)
{
  if (!rgba)
  {
    return;
  }
  const tetspan::Image& image = this->Internal->Image;
  rgba->SetNumberOfComponents(4);
  rgba->SetNumberOfTuples(static_cast<vtkIdType>(image.Width) * image.Height);
  std::copy(image.RGBA.begin(), image.RGBA.end(), rgba->GetPointer(0));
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
  const auto onOff = [](vtkTypeBool v) { return v ? "On" : "Off"; };
  os << indent << "Algorithm: " << this->Algorithm << " (" << this->GetAlgorithmAsString()
     << ")\n";
  os << indent << "SamplingMode: " << this->SamplingMode << " ("
     << this->GetSamplingModeAsString() << ")\n";
  os << indent << "SampleDistance: " << this->SampleDistance
     << (this->SampleDistance > 0.0 ? "\n" : " (1/200 of the bounding-box diagonal)\n");
  os << indent << "EarlyRayTerminationOpacity: " << this->EarlyRayTerminationOpacity << "\n";
  os << indent << "MeltingCellsSortedExternalCells: "
     << onOff(this->MeltingCellsSortedExternalCells) << "\n";
  os << indent << "HybridCostFile: " << (this->HybridCostFile ? this->HybridCostFile : "(none)")
     << "\n";
  os << indent << "HybridCostFile default (TETSPAN_HYBRID_COST): "
     << (this->Internal->DefaultCostFile.empty() ? "(none)" : this->Internal->DefaultCostFile)
     << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "ImageSampleDistance: " << this->ImageSampleDistance << "\n";
  os << indent << "AutoAdjustSampleDistances: " << onOff(this->AutoAdjustSampleDistances) << "\n";
  os << indent << "MaximumImageSampleDistance: " << this->MaximumImageSampleDistance << "\n";
  os << indent << "TransferFunctionTolerance: " << this->TransferFunctionTolerance << "\n";
  os << indent << "ScanlineScreen: " << onOff(this->ScanlineScreen) << "\n";
  os << indent << "TransferFunctionCacheSize: " << this->TransferFunctionCacheSize << " MB\n";
  os << indent << "IntermixIntersectingGeometry: " << onOff(this->IntermixIntersectingGeometry)
     << "\n";
  os << indent << "VTKPixelConvention: " << onOff(this->VTKPixelConvention) << "\n";
  os << indent << "Cropping: " << onOff(this->Cropping) << "\n";
  os << indent << "CroppingBounds: (" << this->CroppingBounds[0] << ", " << this->CroppingBounds[1]
     << ", " << this->CroppingBounds[2] << ", " << this->CroppingBounds[3] << ", "
     << this->CroppingBounds[4] << ", " << this->CroppingBounds[5] << ")\n";
  os << indent << "CompensateTruncatingBlend: " << onOff(this->CompensateTruncatingBlend) << "\n";
  os << indent << "CompositeBounds: (" << this->CompositeBounds[0] << ", "
     << this->CompositeBounds[1] << ", " << this->CompositeBounds[2] << ", "
     << this->CompositeBounds[3] << ", " << this->CompositeBounds[4] << ", "
     << this->CompositeBounds[5] << ")\n";
  os << indent << "ImageInUseSize: " << this->ImageInUseSize[0] << " " << this->ImageInUseSize[1]
     << "\n";
}
