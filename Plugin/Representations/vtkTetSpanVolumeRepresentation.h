// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkTetSpanVolumeRepresentation
 * @brief ParaView representation rendering unstructured grids with vtkTetSpanVolumeMapper.
 *
 * A vtkUnstructuredGridVolumeRepresentation (so ParaView's preprocessing, data delivery, colour
 * and opacity transfer functions, scalar selection and geometric level of detail all behave as
 * in the built-in "Volume" representation) whose only volume mapper is a
 * vtkTetSpanVolumeMapper, registered with AddVolumeMapper("TetSpan", ...) and made active in the
 * constructor. The server-manager proxy (TetSpanRepresentations.xml) adds it to
 * UnstructuredGridRepresentation as the representation type "TetSpan Volume".
 *
 * Level of detail: while ParaView renders interactively with LOD (vtkPVRenderView::USE_LOD), an
 * InteractiveImageSampleDistance > 0 keeps volume rendering on but casts one ray per
 * InteractiveImageSampleDistance^2 pixels; 0 (default) uses ParaView's LOD geometry (the
 * decimated surface or outline) instead, exactly like the built-in volume representation.
 */
#ifndef vtkTetSpanVolumeRepresentation_h
#define vtkTetSpanVolumeRepresentation_h

#include "TetSpanRepresentationsModule.h" // for export macro
#include "vtkNew.h"                       // for vtkNew
#include "vtkDataObject.h"                // for vtkWeakPointer<vtkDataObject>
#include "vtkSmartPointer.h"               // for vtkSmartPointer
#include "vtkWeakPointer.h"                // for vtkWeakPointer
#include "vtkUnstructuredGridVolumeRepresentation.h"

class vtkPVRenderViewDataDeliveryManager;
class vtkTetSpanVolumeMapper;

class TETSPANREPRESENTATIONS_EXPORT vtkTetSpanVolumeRepresentation
  : public vtkUnstructuredGridVolumeRepresentation
{
public:
  static vtkTetSpanVolumeRepresentation* New();
  vtkTypeMacro(vtkTetSpanVolumeRepresentation, vtkUnstructuredGridVolumeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The mapper this representation renders with (never null).
  vtkTetSpanVolumeMapper* GetTetSpanMapper();

  /// The representation has a single mapper: any name selects "TetSpan". (The proxy inherits
  /// the built-in SelectMapper property, whose default would otherwise pick projected tetra.)
  void SetActiveVolumeMapper(const char*) override;

  ///@{
  /// Forwarded to vtkTetSpanVolumeMapper (see there for the meaning and ranges).
  void SetAlgorithm(int);
  int GetAlgorithm();
  void SetSamplingMode(int);
  int GetSamplingMode();
  void SetSampleDistance(double);
  double GetSampleDistance();
  void SetEarlyRayTerminationOpacity(double);
  double GetEarlyRayTerminationOpacity();
  void SetNumberOfThreads(int);
  int GetNumberOfThreads();
  void SetIntermixIntersectingGeometry(int);
  int GetIntermixIntersectingGeometry();
  void SetAutoAdjustSampleDistances(int);
  int GetAutoAdjustSampleDistances();
  void SetMaximumImageSampleDistance(double);
  double GetMaximumImageSampleDistance();
  void SetTransferFunctionTolerance(double);
  double GetTransferFunctionTolerance();
  ///@}

  ///@{
  /// Pixels per ray in still renders (default 1).
  void SetImageSampleDistance(double);
  vtkGetMacro(ImageSampleDistance, double);
  ///@}

  ///@{
  /// Pixels per ray during interactive (LOD) renders; 0 (default) shows ParaView's LOD geometry
  /// instead of the volume while interacting.
  void SetInteractiveImageSampleDistance(double);
  vtkGetMacro(InteractiveImageSampleDistance, double);
  ///@}

  ///@{
  /// Statistics of the mapper's last frame.
  const char* GetLastStatisticsAsJSON();
  const char* GetLastAlgorithmUsed();
  double GetLastRenderTime();
  ///@}

  ///@{
  /**
   * Parallel rendering (several ranks, ordered compositing): on (default), cells that straddle
   * a cut between ranks are held by every rank whose box they touch and each rank's rays are
   * cropped to its own box, so the composited image is the one-rank image; off, each cell goes
   * to one rank (the built-in Volume representation's choice) and rays that cross a jagged cut
   * twice are composited out of order.
   */
  void SetCropToRankCuts(int v);
  int GetCropToRankCuts() { return this->CropToRankCuts ? 1 : 0; }
  ///@}

  int ProcessViewRequest(vtkInformationRequestKey* request_type, vtkInformation* inInfo,
    vtkInformation* outInfo) override;

protected:
  vtkTetSpanVolumeRepresentation();
  ~vtkTetSpanVolumeRepresentation() override;

  vtkNew<vtkTetSpanVolumeMapper> TetSpanMapper;
  double ImageSampleDistance = 1.0;
  double InteractiveImageSampleDistance = 0.0;
  bool CropToRankCuts = true;
  bool AutoAdjustSampleDistances = true; ///< the user's choice; off on the ranks of a cut view
  bool CroppedToCut = false; ///< the mapper's cropping is this rank's cut, not the user's
  vtkMTimeType CutsChecked = 0; ///< the cuts last checked for overlapping data partitions
  vtkWeakPointer<vtkDataObject> CutSource; ///< the view's piece that CutPiece completes
  vtkMTimeType CutSourceTime = 0;          ///< its time, and the cuts', when CutPiece was made
  vtkSmartPointer<vtkDataObject> CutPiece; ///< the piece with the cells the view's cuts missed
  long long CutCellsAdded = 0;             ///< how many cells CutPiece added to the view's piece

  /// Crops the mapper to this rank's cut when the view composites several ranks in order.
  void CropToRankCut(vtkInformation* inInfo);
  /// The view's piece of this rank, with the cells that cross its cut but that ParaView's
  /// duplication left out (collective: every rank calls it in the same frames).
  void CompleteCutCells(vtkInformation* inInfo, vtkPVRenderViewDataDeliveryManager* delivery);

private:
  vtkTetSpanVolumeRepresentation(const vtkTetSpanVolumeRepresentation&) = delete;
  void operator=(const vtkTetSpanVolumeRepresentation&) = delete;
};

#endif
