// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkHVRVolumeRepresentation.h"

#include "vtkHVRVolumeMapper.h"
#include "vtkHybridVolumeRenderer.h"

#include <vtkCommand.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataSet.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkMath.h>
#include <vtkMatrix4x4.h>
#include <vtkMultiProcessController.h>
#include <vtkObjectFactory.h>
#include <vtkPVLODVolume.h>
#include <vtkPVRenderView.h>
#include <vtkRenderer.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>

vtkStandardNewMacro(vtkHVRVolumeRepresentation);

vtkHVRVolumeRepresentation::vtkHVRVolumeRepresentation()
{
  // ParaView's progress bar listens to the representation.
  this->Mapper->GetHybridRenderer()->AddObserver(
    vtkCommand::ProgressEvent, this, &vtkHVRVolumeRepresentation::ForwardProgress);
}

void vtkHVRVolumeRepresentation::ForwardProgress(vtkObject* caller, unsigned long, void*)
{
  this->UpdateProgress(static_cast<vtkAlgorithm*>(caller)->GetProgress());
}

vtkHVRVolumeRepresentation::~vtkHVRVolumeRepresentation() = default;

void vtkHVRVolumeRepresentation::SetMode(int mode)
{
  this->Mapper->GetHybridRenderer()->SetMode(mode);
}

void vtkHVRVolumeRepresentation::SetSmallCellThreshold(double threshold)
{
  this->Mapper->GetHybridRenderer()->SetSmallCellThreshold(threshold);
}

void vtkHVRVolumeRepresentation::SetSamplesPerRay(int samples)
{
  this->Mapper->SetSamplesPerRay(samples);
}

void vtkHVRVolumeRepresentation::SetErrorTarget(double target)
{
  this->Mapper->SetErrorTarget(target);
}

void vtkHVRVolumeRepresentation::SetDevice(int device)
{
  this->Mapper->GetHybridRenderer()->SetDevice(device);
}

void vtkHVRVolumeRepresentation::SetNumberOfThreads(int threads)
{
  this->Mapper->GetHybridRenderer()->SetNumberOfThreads(threads);
}

void vtkHVRVolumeRepresentation::SetShade(bool shade)
{
  this->Mapper->GetHybridRenderer()->SetShade(shade);
}

void vtkHVRVolumeRepresentation::SetAmbient(double ambient)
{
  this->Mapper->GetHybridRenderer()->SetAmbient(ambient);
}

void vtkHVRVolumeRepresentation::SetDiffuse(double diffuse)
{
  this->Mapper->GetHybridRenderer()->SetDiffuse(diffuse);
}

void vtkHVRVolumeRepresentation::SetSpecular(double specular)
{
  this->Mapper->GetHybridRenderer()->SetSpecular(specular);
}

void vtkHVRVolumeRepresentation::SetSpecularPower(double power)
{
  this->Mapper->GetHybridRenderer()->SetSpecularPower(power);
}

void vtkHVRVolumeRepresentation::SetInteractiveImageReduction(int reduction)
{
  this->Mapper->SetInteractiveImageReduction(reduction);
}

void vtkHVRVolumeRepresentation::SetInteractiveSampleReduction(int reduction)
{
  this->Mapper->SetInteractiveSampleReduction(reduction);
}

int vtkHVRVolumeRepresentation::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

int vtkHVRVolumeRepresentation::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // The piece stays where it is: the renderer's exchange moves partial composites and large
  // cells, never the data set.
  vtkMath::UninitializeBounds(this->DataBounds);
  vtkDataObject* input =
    inputVector[0]->GetNumberOfInformationObjects() ? vtkDataObject::GetData(inputVector[0], 0)
                                                    : nullptr;
  if (input)
  {
    this->LocalPiece.TakeReference(input->NewInstance());
    this->LocalPiece->ShallowCopy(input);
  }
  else
    this->LocalPiece = vtkSmartPointer<vtkUnstructuredGrid>::New();
  if (auto* set = vtkDataSet::SafeDownCast(this->LocalPiece))
    set->GetBounds(this->DataBounds);
  else if (auto* composite = vtkCompositeDataSet::SafeDownCast(this->LocalPiece))
    composite->GetBounds(this->DataBounds);
  // Every rank's volume covers the whole data: the view's depth compositing of the ranks'
  // images only looks at a rank's pixels inside its own props' bounds, and rank 0 draws the
  // finished picture over all of the data (vtkHVRVolumeMapper). The pipeline updates every rank.
  double global[6];
  for (int a = 0; a < 3; ++a)
  {
    const bool valid = vtkMath::AreBoundsInitialized(this->DataBounds);
    global[2 * a] = valid ? this->DataBounds[2 * a] : VTK_DOUBLE_MAX;
    global[2 * a + 1] = valid ? -this->DataBounds[2 * a + 1] : VTK_DOUBLE_MAX;
  }
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  if (controller && controller->GetNumberOfProcesses() > 1)
  {
    double local[6];
    std::copy(global, global + 6, local);
    controller->AllReduce(local, global, 6, vtkCommunicator::MIN_OP);
  }
  for (int a = 0; a < 3; ++a)
    global[2 * a + 1] = -global[2 * a + 1];
  this->Mapper->SetVolumeBounds(global);
  return this->Superclass::RequestData(request, inputVector, outputVector);
}

int vtkHVRVolumeRepresentation::ProcessViewRequest(
  vtkInformationRequestKey* request, vtkInformation* inInfo, vtkInformation* outInfo)
{
  if (!this->Superclass::ProcessViewRequest(request, inInfo, outInfo))
    return 0;
  if (request == vtkPVView::REQUEST_UPDATE())
  {
    vtkPVRenderView::SetPiece(inInfo, this, this->LocalPiece);
    // Rendered where the data is, every rank taking part (the render is collective).
    vtkPVRenderView::SetRequiresDistributedRendering(inInfo, this, true);
    vtkNew<vtkMatrix4x4> matrix;
    this->Actor->GetMatrix(matrix);
    vtkPVRenderView::SetGeometryBounds(inInfo, this, this->DataBounds, matrix);
    this->Actor->SetMapper(nullptr);
  }
  else if (request == vtkPVView::REQUEST_RENDER())
  {
    const char* name = nullptr;
    int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
    vtkInformation* array = this->GetInputArrayInformation(0);
    if (array && array->Has(vtkDataObject::FIELD_NAME()))
      name = array->Get(vtkDataObject::FIELD_NAME());
    if (array && array->Has(vtkDataObject::FIELD_ASSOCIATION()))
      association = array->Get(vtkDataObject::FIELD_ASSOCIATION());
    this->Mapper->SelectScalarArray(name);
    this->Mapper->SetScalarMode(association == vtkDataObject::FIELD_ASSOCIATION_CELLS
        ? VTK_SCALAR_MODE_USE_CELL_FIELD_DATA
        : VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
    this->Mapper->SetInputConnection(vtkPVRenderView::GetPieceProducer(inInfo, this));
    this->Actor->SetEnableLOD(0);
    this->Actor->SetMapper(this->Mapper);
  }
  return 1;
}

bool vtkHVRVolumeRepresentation::AddToView(vtkView* view)
{
  auto* renderView = vtkPVRenderView::SafeDownCast(view);
  if (!renderView)
    return false;
  renderView->GetRenderer()->AddActor(this->Actor);
  return this->Superclass::AddToView(view);
}

bool vtkHVRVolumeRepresentation::RemoveFromView(vtkView* view)
{
  auto* renderView = vtkPVRenderView::SafeDownCast(view);
  if (!renderView)
    return false;
  renderView->GetRenderer()->RemoveActor(this->Actor);
  return this->Superclass::RemoveFromView(view);
}

void vtkHVRVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Mapper: " << this->Mapper.Get() << "\n";
  os << indent << "LocalPiece: " << this->LocalPiece.Get() << "\n";
}
