// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkTetSpanVolumeMapper
 * @brief Fast exact CPU direct volume rendering of tetrahedral unstructured grids.
 *
 * A drop-in replacement for vtkUnstructuredGridVolumeRayCastMapper: same input, same
 * vtkVolumeProperty; its image is drawn as a texture over the viewport (one texel per pixel,
 * unfiltered at full resolution, unlike vtkRayCastImageDisplayHelper, which blends neighbouring
 * texels), so it composites with other props in VTK and ParaView views and honours opaque
 * geometry through the z-buffer.
 * The rendering itself runs in the VTK-free TetSpan core (Renderers/Core) on all cores.
 *
 * Optical model (identical to vtkUnstructuredGridLinearRayIntegrator): the scalar opacity
 * function value a(s) divided by ScalarOpacityUnitDistance is the attenuation tau(s) per unit
 * length, the colour function c(s) the emitted colour per unit of optical depth, and along each ray
 *   C = int c(s(t)) tau(s(t)) exp(-int_0^t tau) dt,   alpha = 1 - exp(-int tau dt),
 * composited front to back on premultiplied colour. SamplingMode chooses how the integral of a
 * ray segment inside one tetrahedron is evaluated:
 * - MidPoint: one sample at the segment midpoint (the thesis's scheme);
 * - Equidistant: samples every SampleDistance world units along the ray;
 * - Exact: analytic integration of the linear scalar through the piecewise-linear transfer
 *   functions, splitting at every transfer-function node.
 *
 * Algorithm chooses the traversal: Koyamada's ray caster, Span-Buffer Ray Casting (SBRC), Hybrid
 * SBRC with the Exact Area or Bounding Box Area heuristic, Melting Cells, or Auto (the first
 * frames of a scene, i.e. mesh, image size and sampling, try Koyamada, H-SBRC BBA and Melting
 * Cells; later frames use the fastest: Testing/Benchmarks/RESULTS.md). All give the same image.
 * The algorithms and sampling modes are the core's vocabulary (TetSpanTypes.h): the enum values
 * below are the core's, and SetAlgorithm(const char*) and SetSamplingMode(const char*) take its
 * names, keys or labels (e.g. "HSBRC_BBA", "hsbrc-bba" or "H-SBRC BBA"). H-SBRC's cost model is
 * read from HybridCostFile (written by `tetspan-render --calibrate FILE`), else from the file
 * named by the environment variable TETSPAN_HYBRID_COST when the mapper was constructed, else
 * built-in defaults are used; the file is read again only when that name changes.
 *
 * Point scalars are interpolated linearly in each tetrahedron; cell scalars are constant per
 * cell. Scalar selection follows vtkAbstractMapper (SetScalarMode, SelectScalarArray). An array
 * of several components is rendered as ParaView colours it: by its magnitude or by one component,
 * as the colour function's VectorMode and VectorComponent say (a gray transfer function takes
 * component 0); vtkVolumeProperty's dependent components (IndependentComponents off with 2 or 4
 * components) are refused with an error. NaN scalars are transparent. Input cells must be linear
 * tetrahedra (see vtkTetSpanTetrahedralConnectivity, whose neighbour arrays are reused when
 * present).
 *
 * Transfer functions are modelled as piecewise-linear functions to TransferFunctionTolerance:
 * linear-RGB colour functions and opacity functions without midpoint or sharpness shaping keep
 * their exact nodes; others (ParaView's Diverging, Lab, HSV, Step maps, shaped opacity) get the
 * fewest nodes within the tolerance of VTK's own evaluation. The statistics report the node count
 * and the measured error.
 *
 * Caches: the mesh and its adjacency are kept while the input's points, connectivity and cell
 * types hold the same values, compared array by array, so a new grid of unchanged geometry (a
 * reader's next time step) only refreshes the scalars; the scalars are kept while the array is
 * unchanged, and nothing view-dependent survives a camera move; a transfer-function change
 * re-renders without any preprocessing.
 *
 * Interaction: with AutoAdjustSampleDistances on (default), a frame whose allocated render time
 * (vtkProp::GetAllocatedRenderTime: the render window's DesiredUpdateRate, 5 frames per second
 * in ParaView's interactive renders) is shorter than the last frame's cost model predicts casts
 * fewer rays, as vtkUnstructuredGridVolumeRayCastMapper does; still renders use
 * ImageSampleDistance.
 *
 * A perspective camera inside the mesh (or with mesh vertices behind the eye) is supported: rays
 * then start at the eye, in the tet found by point location, and walk with 3D edge tests.
 */
#ifndef vtkTetSpanVolumeMapper_h
#define vtkTetSpanVolumeMapper_h

#include "TetSpanRenderersModule.h" // for export macro
#include "vtkUnstructuredGridVolumeMapper.h"

#include <memory> // for std::unique_ptr
#include <string> // for std::string

class vtkDataArray;
class vtkFloatArray;
class vtkUnstructuredGrid;
class vtkVolumeProperty;

class TETSPANRENDERERS_EXPORT vtkTetSpanVolumeMapper : public vtkUnstructuredGridVolumeMapper
{
public:
  static vtkTetSpanVolumeMapper* New();
  vtkTypeMacro(vtkTetSpanVolumeMapper, vtkUnstructuredGridVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The core's tetspan::Algorithm values (checked at compile time).
  enum AlgorithmType
  {
    KOYAMADA = 0,
    SBRC = 1,
    HSBRC_EA = 2,
    HSBRC_BBA = 3,
    MELTING_CELLS = 4,
    AUTO = 5
  };

  /// The core's tetspan::SamplingMode values (checked at compile time).
  enum SamplingModeType
  {
    MIDPOINT = 0,
    EQUIDISTANT = 1,
    EXACT = 2
  };

  ///@{
  /**
   * Traversal algorithm (default KOYAMADA). The string form takes the core's name, key or label
   * of an algorithm, ignoring case; an unknown one is an error and leaves the algorithm as it is.
   * GetAlgorithmAsString gives the name ("HSBRC_BBA").
   */
  vtkSetClampMacro(Algorithm, int, KOYAMADA, AUTO);
  void SetAlgorithm(const char* algorithm);
  vtkGetMacro(Algorithm, int);
  void SetAlgorithmToKoyamada() { this->SetAlgorithm(KOYAMADA); }
  void SetAlgorithmToSBRC() { this->SetAlgorithm(SBRC); }
  void SetAlgorithmToHSBRCExactArea() { this->SetAlgorithm(HSBRC_EA); }
  void SetAlgorithmToHSBRCBoundingBoxArea() { this->SetAlgorithm(HSBRC_BBA); }
  void SetAlgorithmToMeltingCells() { this->SetAlgorithm(MELTING_CELLS); }
  void SetAlgorithmToAuto() { this->SetAlgorithm(AUTO); }
  const char* GetAlgorithmAsString();
  ///@}

  ///@{
  /// How a ray segment is integrated (default EXACT). The string form takes the core's name, key
  /// or label of a sampling mode, ignoring case, as SetAlgorithm(const char*) does.
  vtkSetClampMacro(SamplingMode, int, MIDPOINT, EXACT);
  void SetSamplingMode(const char* mode);
  vtkGetMacro(SamplingMode, int);
  void SetSamplingModeToMidPoint() { this->SetSamplingMode(MIDPOINT); }
  void SetSamplingModeToEquidistant() { this->SetSamplingMode(EQUIDISTANT); }
  void SetSamplingModeToExact() { this->SetSamplingMode(EXACT); }
  const char* GetSamplingModeAsString();
  ///@}

  ///@{
  /// Step of Equidistant sampling in world units. 0 (default) means 1/200 of the input's
  /// bounding-box diagonal.
  vtkSetClampMacro(SampleDistance, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(SampleDistance, double);
  ///@}

  ///@{
  /// A ray stops once its opacity reaches this value (default 0.99); 1 disables early ray
  /// termination.
  vtkSetClampMacro(EarlyRayTerminationOpacity, double, 0.0, 1.0);
  vtkGetMacro(EarlyRayTerminationOpacity, double);
  ///@}

  ///@{
  /// Melting Cells only: use the memory variant of thesis 3.6.2 (default off). It keeps one
  /// (depth, scalar, colour) entry per pixel instead of per-pixel ray-segment lists and feeds the
  /// front external cells in per-pixel depth order; the image is the same, and meshes whose
  /// re-entries it cannot order (visibility cycles among boundary cells) fall back to the lists.
  vtkSetMacro(MeltingCellsSortedExternalCells, vtkTypeBool);
  vtkGetMacro(MeltingCellsSortedExternalCells, vtkTypeBool);
  vtkBooleanMacro(MeltingCellsSortedExternalCells, vtkTypeBool);
  ///@}

  ///@{
  /// H-SBRC cost model file (see class documentation); empty (default): the file named by
  /// TETSPAN_HYBRID_COST at construction, or the built-in coefficients.
  vtkSetStringMacro(HybridCostFile);
  vtkGetStringMacro(HybridCostFile);
  ///@}

  ///@{
  /// Threads used by the renderer; 0 (default) means all hardware threads.
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /// Pixels per ray in each direction (default 1: one ray per pixel). The image is magnified
  /// to the viewport by the display helper, as in vtkUnstructuredGridVolumeRayCastMapper.
  vtkSetClampMacro(ImageSampleDistance, float, 0.1f, 100.0f);
  vtkGetMacro(ImageSampleDistance, float);
  ///@}

  ///@{
  /**
   * Adapt the image sample distance to the volume's allocated render time (default on): from the
   * last frame's time per ray and its ray-independent time (projection, preprocessing), the
   * smallest distance of the form ImageSampleDistance * sqrt(2)^k, up to
   * MaximumImageSampleDistance (default 8), that fits the allocated time. Still renders (long
   * allocated times) keep ImageSampleDistance. GetLastImageSampleDistance gives the one used.
   */
  vtkSetMacro(AutoAdjustSampleDistances, vtkTypeBool);
  vtkGetMacro(AutoAdjustSampleDistances, vtkTypeBool);
  vtkBooleanMacro(AutoAdjustSampleDistances, vtkTypeBool);
  vtkSetClampMacro(MaximumImageSampleDistance, float, 0.1f, 100.0f);
  vtkGetMacro(MaximumImageSampleDistance, float);
  float GetLastImageSampleDistance();
  ///@}

  ///@{
  /**
   * Largest error allowed in the piecewise-linear model of the colour and opacity functions,
   * as a fraction of full scale per colour channel and of the opacity function's range (default
   * 1/1024). Exactly linear functions are taken node for node whatever the tolerance.
   */
  vtkSetClampMacro(TransferFunctionTolerance, double, 1e-6, 0.5);
  vtkGetMacro(TransferFunctionTolerance, double);
  ///@}

  ///@{
  /**
   * Build the Screen of ray segments one scanline at a time from an active list of front
   * boundary faces (thesis section 3.6.1) instead of a band of rows at a time: the same image
   * with a one-row Screen, for meshes whose boundary is strongly non-convex at high
   * resolutions. Used by Koyamada, SBRC and H-SBRC. Default off.
   */
  vtkSetClampMacro(ScanlineScreen, vtkTypeBool, 0, 1);
  vtkGetMacro(ScanlineScreen, vtkTypeBool);
  vtkBooleanMacro(ScanlineScreen, vtkTypeBool);
  ///@}

  ///@{
  /**
   * Memory in MB the crossing cache may take (0 disables it; default 512). After a
   * transfer-function change on an unchanged view, every ray's crossings of the cells are
   * recorded once; later frames of that view (dragging a transfer-function node) only integrate
   * them, whatever the Algorithm, with the same image. About 16 bytes per ray-cell
   * intersection; a view that needs more is rendered as usual.
   */
  vtkSetClampMacro(TransferFunctionCacheSize, int, 0, 1 << 20);
  vtkGetMacro(TransferFunctionCacheSize, int);
  ///@}

  ///@{
  /// Stop rays at opaque geometry already rendered (z-buffer), default on.
  vtkSetClampMacro(IntermixIntersectingGeometry, vtkTypeBool, 0, 1);
  vtkGetMacro(IntermixIntersectingGeometry, vtkTypeBool);
  vtkBooleanMacro(IntermixIntersectingGeometry, vtkTypeBool);
  ///@}

  ///@{
  /**
   * Keep only the part of the volume inside CroppingBounds (xmin, xmax, ymin, ymax, zmin, zmax,
   * data coordinates): each ray is integrated from where it enters the box to where it leaves
   * it (default off; like vtkVolumeMapper's cropping with its central region only). Images of
   * boxes that tile the data composite front to back into the image of the whole data set, so
   * under ParaView's parallel rendering vtkTetSpanVolumeRepresentation sets each rank's cut
   * here. Bounds with a minimum above its maximum are an error at render time.
   */
  vtkSetMacro(Cropping, vtkTypeBool);
  vtkGetMacro(Cropping, vtkTypeBool);
  vtkBooleanMacro(Cropping, vtkTypeBool);
  vtkSetVector6Macro(CroppingBounds, double);
  vtkGetVector6Macro(CroppingBounds, double);
  ///@}

  ///@{
  /**
   * With Cropping, compensate the truncation of the 8-bit blend that composites the parts
   * (default off). IceT blends the ranks' 8-bit images as back * (255 - front alpha) / 255 +
   * front, truncating: less than a level per blend, half a level on average, so a composited
   * image comes out darker than the one-rank image. With this on, the pixels whose ray enters
   * CroppingBounds behind another part of CompositeBounds (the whole data set's box, of which
   * CroppingBounds is one part: under ParaView the union of the ranks' cuts) are rounded half a
   * level up. vtkTetSpanVolumeRepresentation turns it on with its cuts.
   */
  vtkSetMacro(CompensateTruncatingBlend, vtkTypeBool);
  vtkGetMacro(CompensateTruncatingBlend, vtkTypeBool);
  vtkBooleanMacro(CompensateTruncatingBlend, vtkTypeBool);
  vtkSetVector6Macro(CompositeBounds, double);
  vtkGetVector6Macro(CompositeBounds, double);
  ///@}

  ///@{
  /// Cast rays through pixel corners like vtkUnstructuredGridVolumeRayCastMapper (so that both
  /// mappers cast the same rays), or through pixel centres (default: each pixel then shows the
  /// ray through its centre, the image tetspan-render computes for the same view).
  vtkSetMacro(VTKPixelConvention, vtkTypeBool);
  vtkGetMacro(VTKPixelConvention, vtkTypeBool);
  vtkBooleanMacro(VTKPixelConvention, vtkTypeBool);
  ///@}

  void Render(vtkRenderer* ren, vtkVolume* vol) override;
  void ReleaseGraphicsResources(vtkWindow*) override;

  ///@{
  /// Statistics of the last frame (the thesis's figures): times in seconds.
  double GetLastRenderTime();
  double GetLastRayGenerationTime();
  double GetLastWalkTime();
  vtkIdType GetLastNumberOfPixels();
  vtkIdType GetLastNumberOfRaySegments();
  vtkIdType GetLastNumberOfIntersections();
  vtkIdType GetLastNumberOfTerminatedRays();
  vtkIdType GetLastMemoryOverhead();
  const char* GetLastAlgorithmUsed();
  /// The last frame's image: premultiplied RGBA floats, ImageInUseSize[0] x ImageInUseSize[1]
  /// tuples, rows from the bottom (what is drawn, before the 8-bit conversion).
  void GetLastImage(vtkFloatArray* rgba);
  /// Meshes built (with adjacency) and scalar arrays copied since construction: a time step of
  /// unchanged geometry adds a scalar update and no mesh build.
  vtkIdType GetNumberOfMeshBuilds();
  vtkIdType GetNumberOfScalarUpdates();
  /// The last frame's statistics as a JSON object: times, counts, memory, and the span and
  /// Melting Cells figures (tetspan-render --stats writes every field).
  const char* GetLastStatisticsAsJSON();
  ///@}

  ///@{
  /// Size of the ray image of the last frame.
  vtkGetVector2Macro(ImageInUseSize, int);
  ///@}

protected:
  vtkTetSpanVolumeMapper();
  ~vtkTetSpanVolumeMapper() override;

  int Algorithm = KOYAMADA;
  int SamplingMode = EXACT;
  double SampleDistance = 0.0;
  double EarlyRayTerminationOpacity = 0.99;
  vtkTypeBool MeltingCellsSortedExternalCells = 0;
  int NumberOfThreads = 0;
  float ImageSampleDistance = 1.0f;
  vtkTypeBool AutoAdjustSampleDistances = 1;
  float MaximumImageSampleDistance = 8.0f;
  double TransferFunctionTolerance = 1.0 / 1024.0;
  vtkTypeBool ScanlineScreen = 0;
  int TransferFunctionCacheSize = 512;
  vtkTypeBool IntermixIntersectingGeometry = 1;
  vtkTypeBool VTKPixelConvention = 0;
  vtkTypeBool Cropping = 0;
  double CroppingBounds[6] = { 0, 1, 0, 1, 0, 1 };
  vtkTypeBool CompensateTruncatingBlend = 0;
  double CompositeBounds[6] = { 0, 1, 0, 1, 0, 1 };
  int ImageInUseSize[2] = { 0, 0 };
  char* HybridCostFile = nullptr;

  /// Window depth (0..1) of the nearest corner of the volume's bounds.
  double MinimumBoundsDepth(vtkRenderer* ren, vtkVolume* vol);

private:
  vtkTetSpanVolumeMapper(const vtkTetSpanVolumeMapper&) = delete;
  void operator=(const vtkTetSpanVolumeMapper&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;

  // The steps of Render. Those returning bool stop the frame on false (an error or an abort).
  struct Frame; // one frame's camera, options and depth limits
  bool UpdateMesh(vtkUnstructuredGrid* grid);
  static constexpr int InvalidComponent = -2;
  /// The component of `scalars` to render (tetspan::bridge::MagnitudeComponent for the norm), or
  /// InvalidComponent with the reason in error.
  int ScalarComponentToRender(
    vtkDataArray* scalars, vtkVolumeProperty* property, std::string& error);
  bool UpdateScalars(vtkUnstructuredGrid* grid, vtkVolumeProperty* property);
  void UpdateTransferFunction(vtkVolumeProperty* property);
  void UpdateHybridCost();
  float ChooseImageSampleDistance(vtkVolume* vol, const int viewport[2]);
  void UpdateCostModel();
  bool SetUpCamera(vtkRenderer* ren, vtkVolume* vol, Frame& frame);
  void SetUpOptions(vtkUnstructuredGrid* grid, Frame& frame);
  void ReadDepthLimits(vtkRenderer* ren, Frame& frame);
  bool RenderImage(vtkRenderer* ren, Frame& frame);
  void DisplayImage(vtkRenderer* ren, vtkVolume* vol, const Frame& frame);
};

#endif
