// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetSpanVolumeRepresentation.h"

#include "TetSpanCutCells.h"
#include "vtkAlgorithmOutput.h"
#include "vtkBoundingBox.h"
#include "vtkCommunicator.h"
#include "vtkDataObject.h"
#include "vtkInformation.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkPVLODVolume.h"
#include "vtkPVLogger.h"
#include "vtkPVRenderView.h"
#include "vtkPVRenderViewDataDeliveryManager.h"
#include "vtkTetSpanVolumeMapper.h"

#include <algorithm>
#include <chrono>

namespace
{
constexpr const char* MapperName = "TetSpan";
}

vtkStandardNewMacro(vtkTetSpanVolumeRepresentation);

vtkTetSpanVolumeRepresentation::vtkTetSpanVolumeRepresentation()
{
  this->AddVolumeMapper(MapperName, this->TetSpanMapper);
  this->Superclass::SetActiveVolumeMapper(MapperName);
  this->Actor->SetMapper(this->TetSpanMapper);
}

vtkTetSpanVolumeRepresentation::~vtkTetSpanVolumeRepresentation() = default;

vtkTetSpanVolumeMapper* vtkTetSpanVolumeRepresentation::GetTetSpanMapper()
{
  return this->TetSpanMapper;
}

void vtkTetSpanVolumeRepresentation::SetActiveVolumeMapper(const char*)
{
  this->Superclass::SetActiveVolumeMapper(MapperName);
}

// Mapper settings only need a new frame, which ParaView requests after every property change;
// MarkModified() would re-run the preprocessing and the data delivery for nothing.
void vtkTetSpanVolumeRepresentation::SetAlgorithm(int v)
{
  this->TetSpanMapper->SetAlgorithm(v);
}
int vtkTetSpanVolumeRepresentation::GetAlgorithm()
{
  return this->TetSpanMapper->GetAlgorithm();
}
void vtkTetSpanVolumeRepresentation::SetSamplingMode(int v)
{
  this->TetSpanMapper->SetSamplingMode(v);
}
int vtkTetSpanVolumeRepresentation::GetSamplingMode()
{
  return this->TetSpanMapper->GetSamplingMode();
}
void vtkTetSpanVolumeRepresentation::SetSampleDistance(double v)
{
  this->TetSpanMapper->SetSampleDistance(v);
}
double vtkTetSpanVolumeRepresentation::GetSampleDistance()
{
  return this->TetSpanMapper->GetSampleDistance();
}
void vtkTetSpanVolumeRepresentation::SetEarlyRayTerminationOpacity(double v)
{
  this->TetSpanMapper->SetEarlyRayTerminationOpacity(v);
}
double vtkTetSpanVolumeRepresentation::GetEarlyRayTerminationOpacity()
{
  return this->TetSpanMapper->GetEarlyRayTerminationOpacity();
}
void vtkTetSpanVolumeRepresentation::SetNumberOfThreads(int v)
{
  this->TetSpanMapper->SetNumberOfThreads(v);
}
int vtkTetSpanVolumeRepresentation::GetNumberOfThreads()
{
  return this->TetSpanMapper->GetNumberOfThreads();
}
void vtkTetSpanVolumeRepresentation::SetIntermixIntersectingGeometry(int v)
{
  this->TetSpanMapper->SetIntermixIntersectingGeometry(v);
}
int vtkTetSpanVolumeRepresentation::GetIntermixIntersectingGeometry()
{
  return this->TetSpanMapper->GetIntermixIntersectingGeometry();
}
void vtkTetSpanVolumeRepresentation::SetAutoAdjustSampleDistances(int v)
{
  this->AutoAdjustSampleDistances = v != 0;
  this->TetSpanMapper->SetAutoAdjustSampleDistances(v != 0 && !this->CroppedToCut);
}
int vtkTetSpanVolumeRepresentation::GetAutoAdjustSampleDistances()
{
  return this->AutoAdjustSampleDistances ? 1 : 0;
}
void vtkTetSpanVolumeRepresentation::SetMaximumImageSampleDistance(double v)
{
  this->TetSpanMapper->SetMaximumImageSampleDistance(static_cast<float>(v));
}
double vtkTetSpanVolumeRepresentation::GetMaximumImageSampleDistance()
{
  return this->TetSpanMapper->GetMaximumImageSampleDistance();
}
void vtkTetSpanVolumeRepresentation::SetTransferFunctionTolerance(double v)
{
  this->TetSpanMapper->SetTransferFunctionTolerance(v);
}
double vtkTetSpanVolumeRepresentation::GetTransferFunctionTolerance()
{
  return this->TetSpanMapper->GetTransferFunctionTolerance();
}

void vtkTetSpanVolumeRepresentation::SetCropToRankCuts(int v)
{
  if ((v != 0) != this->CropToRankCuts)
  {
    this->CropToRankCuts = v != 0;
    this->MarkModified(); // the view redistributes the data in the other mode
  }
}

void vtkTetSpanVolumeRepresentation::SetImageSampleDistance(double v)
{
  v = v < 0.1 ? 0.1 : (v > 100.0 ? 100.0 : v);
  if (v != this->ImageSampleDistance)
  {
    this->ImageSampleDistance = v;
    this->TetSpanMapper->SetImageSampleDistance(static_cast<float>(v));
  }
}

void vtkTetSpanVolumeRepresentation::SetInteractiveImageSampleDistance(double v)
{
  v = v <= 0.0 ? 0.0 : (v > 100.0 ? 100.0 : v);
  if (v != this->InteractiveImageSampleDistance)
  {
    this->InteractiveImageSampleDistance = v;
  }
}

const char* vtkTetSpanVolumeRepresentation::GetLastStatisticsAsJSON()
{
  return this->TetSpanMapper->GetLastStatisticsAsJSON();
}
const char* vtkTetSpanVolumeRepresentation::GetLastAlgorithmUsed()
{
  return this->TetSpanMapper->GetLastAlgorithmUsed();
}
double vtkTetSpanVolumeRepresentation::GetLastRenderTime()
{
  return this->TetSpanMapper->GetLastRenderTime();
}

int vtkTetSpanVolumeRepresentation::ProcessViewRequest(
  vtkInformationRequestKey* request_type, vtkInformation* inInfo, vtkInformation* outInfo)
{
  if (!this->Superclass::ProcessViewRequest(request_type, inInfo, outInfo))
  {
    return 0;
  }
  if (request_type == vtkPVView::REQUEST_UPDATE() && this->CropToRankCuts)
  {
    // Cells that straddle a cut go to every rank whose box they touch, and each rank's rays are
    // cropped to its own box (below): the boxes are convex, disjoint and composited in their
    // visibility order, so the pieces add up to the serial image exactly. (The superclass asks
    // for each cell in one rank: jagged pieces a ray can leave and re-enter, which one fragment
    // per rank cannot order.)
    vtkPVRenderView::SetRedistributionModeToDuplicateBoundaryCells(inInfo, this);
  }
  else if (request_type == vtkPVView::REQUEST_RENDER())
  {
    this->CropToRankCut(inInfo);
    // The superclass switched the LOD actor to its geometry when the view asks for LOD. With an
    // interactive image sample distance the volume stays, with coarser rays, instead.
    const bool lod = inInfo->Has(vtkPVRenderView::USE_LOD()) != 0;
    if (lod && this->InteractiveImageSampleDistance > 0.0)
    {
      this->Actor->SetEnableLOD(0);
      this->TetSpanMapper->SetImageSampleDistance(
        static_cast<float>(this->InteractiveImageSampleDistance));
    }
    else
    {
      this->TetSpanMapper->SetImageSampleDistance(static_cast<float>(this->ImageSampleDistance));
    }
  }
  return 1;
}

void vtkTetSpanVolumeRepresentation::CropToRankCut(vtkInformation* inInfo)
{
  // The view's cuts exist on the rendering ranks when it composites in order (several ranks);
  // cut k is the box of the data redistributed to rank k.
  auto* view = vtkPVView::SafeDownCast(inInfo->Get(vtkPVView::VIEW()));
  auto* delivery = view
    ? vtkPVRenderViewDataDeliveryManager::SafeDownCast(view->GetDeliveryManager())
    : nullptr;
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  const int ranks = controller ? controller->GetNumberOfProcesses() : 1;
  const int rank = controller ? controller->GetLocalProcessId() : 0;
  const bool cut = this->CropToRankCuts && delivery && ranks > 1 &&
    static_cast<int>(delivery->GetCuts().size()) == ranks;
  if (cut)
  {
    const std::vector<vtkBoundingBox>& cuts = delivery->GetCuts();
    double bounds[6];
    cuts[rank].GetBounds(bounds);
    this->TetSpanMapper->SetCroppingBounds(bounds);
    this->TetSpanMapper->SetCropping(1);
    vtkBoundingBox whole;
    for (const vtkBoundingBox& box : cuts)
    {
      whole.AddBox(box);
    }
    whole.GetBounds(bounds);
    this->TetSpanMapper->SetCompositeBounds(bounds);
    // The redistributed cuts tile the whole box: IceT blends a rank's image under those of the
    // boxes in front of it. The ranks' own partitions may overlap and leave gaps.
    this->TetSpanMapper->SetCompensateTruncatingBlend(!this->GetUseDataPartitions());
    if (!this->GetUseDataPartitions())
    {
      this->CompleteCutCells(inInfo, delivery);
    }
    // With UseDataPartitions the "cuts" are the ranks' own data bounds, which may overlap (a
    // reader's pieces of a curvilinear grid, ghost cells): there the pieces cannot composite
    // into the one-rank image.
    if (this->GetUseDataPartitions() && delivery->GetCutsMTime() > this->CutsChecked)
    {
      this->CutsChecked = delivery->GetCutsMTime();
      for (int k = 0; k < ranks; ++k)
      {
        vtkBoundingBox both(cuts[rank]);
        if (k != rank && both.IntersectBox(cuts[k]) && both.GetLength(0) > 0.0 &&
          both.GetLength(1) > 0.0 && both.GetLength(2) > 0.0)
        {
          vtkWarningMacro("Use Data Partitions: the bounds of rank "
            << rank << "'s partition overlap rank " << k
            << "'s; the image is not exact where they overlap (turn Use Data Partitions off "
               "to let ParaView redistribute the data into disjoint boxes).");
          break;
        }
      }
    }
  }
  else if (this->CroppedToCut)
  {
    this->TetSpanMapper->SetCropping(0);
  }
  if (!cut || this->GetUseDataPartitions())
  {
    this->CutPiece = nullptr;
    this->CutSource = nullptr;
    this->CutCellsAdded = 0;
  }
  this->CroppedToCut = cut;
  // IceT composites images of one size: every rank casts the same rays, so a rank does not size
  // its interactive images from its own time (the interactive sample distance applies to all).
  this->TetSpanMapper->SetAutoAdjustSampleDistances(this->AutoAdjustSampleDistances && !cut);
}

void vtkTetSpanVolumeRepresentation::CompleteCutCells(
  vtkInformation* inInfo, vtkPVRenderViewDataDeliveryManager* delivery)
{
  // The superclass connected the mapper to the view's piece. The cells are looked for again
  // only when the piece or the cuts changed on some rank: all ranks then take part.
  vtkAlgorithmOutput* port = vtkPVRenderView::GetPieceProducer(inInfo, this);
  vtkDataObject* piece =
    port ? port->GetProducer()->GetOutputDataObject(port->GetIndex()) : nullptr;
  const vtkMTimeType time =
    std::max(piece ? piece->GetMTime() : 0, delivery->GetCutsMTime().GetMTime());
  int stale = (piece != this->CutSource || time != this->CutSourceTime) ? 1 : 0;
  int anyStale = 0;
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  controller->AllReduce(&stale, &anyStale, 1, vtkCommunicator::MAX_OP);
  if (anyStale)
  {
    const auto start = std::chrono::steady_clock::now();
    this->CutPiece = tetspan::cuts::CompleteCutCells(
      piece, delivery->GetCuts(), controller, this->CutCellsAdded);
    this->CutSource = piece;
    this->CutSourceTime = time;
    vtkVLogF(PARAVIEW_LOG_DATA_MOVEMENT_VERBOSITY(),
      "TetSpan: %lld cells crossing this rank's cut added to its piece (%.3f s)",
      this->CutCellsAdded,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  if (this->CutPiece && this->CutPiece != piece)
  {
    this->TetSpanMapper->SetInputDataObject(this->CutPiece);
  }
}

void vtkTetSpanVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ImageSampleDistance: " << this->ImageSampleDistance << "\n";
  os << indent << "InteractiveImageSampleDistance: " << this->InteractiveImageSampleDistance
     << "\n";
  os << indent << "CropToRankCuts: " << (this->CropToRankCuts ? "On" : "Off") << "\n";
  os << indent << "CutCellsAdded: " << this->CutCellsAdded << "\n";
  os << indent << "AutoAdjustSampleDistances: " << (this->AutoAdjustSampleDistances ? "On" : "Off")
     << "\n";
  os << indent << "TetSpanMapper:\n";
  this->TetSpanMapper->PrintSelf(os, indent.GetNextIndent());
}
