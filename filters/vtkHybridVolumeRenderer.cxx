// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkHybridVolumeRenderer.h"

#include "hvrDataSetToTetrahedra.h"
#include "hvrDistributedRender.h"
#include "hvrTransferFunctionIO.h"

#include "hvr/Error.h"

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataObject.h>
#include <vtkDataSet.h>
#include <vtkDoubleArray.h>
#include <vtkDummyController.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkMultiProcessController.h>
#include <vtkObjectFactory.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <limits>
#include <thread>

vtkStandardNewMacro(vtkHybridVolumeRenderer);
vtkCxxSetObjectMacro(vtkHybridVolumeRenderer, ColorTransferFunction, vtkColorTransferFunction);
vtkCxxSetObjectMacro(vtkHybridVolumeRenderer, ScalarOpacity, vtkPiecewiseFunction);
vtkCxxSetObjectMacro(vtkHybridVolumeRenderer, Controller, vtkMultiProcessController);

vtkMTimeType vtkHybridVolumeRenderer::GetMTime()
{
  vtkMTimeType time = this->Superclass::GetMTime();
  if (this->ColorTransferFunction)
    time = std::max(time, this->ColorTransferFunction->GetMTime());
  if (this->ScalarOpacity)
    time = std::max(time, this->ScalarOpacity->GetMTime());
  return time;
}

static_assert(int(hvr::RenderMode::ObjectOrder) == vtkHybridVolumeRenderer::OBJECT_ORDER &&
    int(hvr::RenderMode::ImageOrder) == vtkHybridVolumeRenderer::IMAGE_ORDER &&
    int(hvr::RenderMode::Hybrid) == vtkHybridVolumeRenderer::HYBRID,
  "the filter's modes are numbered as hvr::RenderMode");

namespace
{

/// Every rank learns whether any rank failed, and the message of the lowest failing rank, so all
/// report the same error and none is left waiting in a later collective.
std::string AgreeOnError(vtkMultiProcessController* controller, const std::string& local)
{
  const int size = controller->GetNumberOfProcesses();
  if (size == 1)
    return local;
  int mine = local.empty() ? size : controller->GetLocalProcessId();
  int first = size;
  controller->AllReduce(&mine, &first, 1, vtkCommunicator::MIN_OP);
  if (first == size)
    return std::string();
  std::vector<char> text(local.begin(), local.end());
  vtkIdType length = vtkIdType(text.size());
  controller->Broadcast(&length, 1, first);
  text.resize(length);
  if (length > 0)
    controller->Broadcast(text.data(), length, first);
  return "rank " + std::to_string(first) + ": " + std::string(text.begin(), text.end());
}

void ReduceBounds(vtkMultiProcessController* controller, double bounds[6])
{
  // An empty rank's inverted box (+max, -max) is neutral for min and max.
  double mins[3] = { bounds[0], bounds[2], bounds[4] }, maxs[3] = { bounds[1], bounds[3], bounds[5] };
  double gmins[3], gmaxs[3];
  controller->AllReduce(mins, gmins, 3, vtkCommunicator::MIN_OP);
  controller->AllReduce(maxs, gmaxs, 3, vtkCommunicator::MAX_OP);
  for (int a = 0; a < 3; ++a)
  {
    bounds[2 * a] = gmins[a];
    bounds[2 * a + 1] = gmaxs[a];
  }
}

} // namespace

vtkHybridVolumeRenderer::vtkHybridVolumeRenderer()
{
  this->SetController(vtkMultiProcessController::GetGlobalController());
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

vtkHybridVolumeRenderer::~vtkHybridVolumeRenderer()
{
  this->SetColorTransferFunction(nullptr);
  this->SetScalarOpacity(nullptr);
  this->SetController(nullptr);
}

const char* const* vtkHybridVolumeRenderer::TimingMetricNames(int& count)
{
  count = hvr::DistributedFigures::Count;
  return hvr::DistributedFigures::Names;
}

void vtkHybridVolumeRenderer::SetCamera(vtkCamera* camera)
{
  if (!camera)
    return;
  this->SetCameraPosition(camera->GetPosition());
  this->SetCameraFocalPoint(camera->GetFocalPoint());
  this->SetCameraViewUp(camera->GetViewUp());
  this->SetCameraViewAngle(camera->GetViewAngle());
  this->SetCameraMode(CAMERA_EXPLICIT);
}

int vtkHybridVolumeRenderer::FillInputPortInformation(int, vtkInformation* info)
{
  info->Remove(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE());
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
  return 1;
}

int vtkHybridVolumeRenderer::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* out = outputVector->GetInformationObject(0);
  const int extent[6] = { 0, this->ImageSize[0] - 1, 0, this->ImageSize[1] - 1, 0, 0 };
  out->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  const double spacing[3] = { 1, 1, 1 }, origin[3] = { 0, 0, 0 };
  out->Set(vtkDataObject::SPACING(), spacing, 3);
  out->Set(vtkDataObject::ORIGIN(), origin, 3);
  vtkDataObject::SetPointDataActiveScalarInfo(out, VTK_UNSIGNED_CHAR, 4);
  return 1;
}

int vtkHybridVolumeRenderer::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  // Each rank renders the piece of the input its controller rank names.
  vtkInformation* in = inputVector[0]->GetInformationObject(0);
  vtkMultiProcessController* c = this->Controller;
  in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), c ? c->GetLocalProcessId() : 0);
  in->Set(
    vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), c ? c->GetNumberOfProcesses() : 1);
  in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
  return 1;
}

int vtkHybridVolumeRenderer::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkNew<vtkDummyController> single;
  vtkMultiProcessController* controller = this->Controller ? this->Controller : single.Get();
  const int rank = controller->GetLocalProcessId();
  vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  output->Initialize();
  const std::thread::id mainThread = std::this_thread::get_id();
  // Every rank reports the same error (or none) and returns together.
  auto failedOnAnyRank = [this, controller](const std::string& local) {
    const std::string agreed = AgreeOnError(controller, local);
    if (!agreed.empty())
      vtkErrorMacro(<< agreed);
    return !agreed.empty();
  };

  // Conversion, on this rank only; then every rank learns whether any failed.
  hvr::TetMeshData mesh;
  std::string error;
  try
  {
    hvr::ScalarSelection selection;
    vtkInformation* array = this->GetInputArrayInformation(0);
    if (array && array->Has(vtkDataObject::FIELD_NAME()))
      selection.Name = array->Get(vtkDataObject::FIELD_NAME());
    if (array && array->Has(vtkDataObject::FIELD_ASSOCIATION()))
      selection.PreferCells =
        array->Get(vtkDataObject::FIELD_ASSOCIATION()) == vtkDataObject::FIELD_ASSOCIATION_CELLS;
    hvr::AppendTetrahedra(input, selection, mesh);
  }
  catch (const std::exception& e)
  {
    error = e.what();
  }
  if (failedOnAnyRank(error))
    return 0;

  // The lattice and the transfer function come from global bounds and range, so every rank,
  // empty or not, has the same ones.
  const hvr::TetMesh view = mesh.View();
  double bounds[6];
  view.Bounds(bounds);
  ReduceBounds(controller, bounds);
  float range[2];
  view.ScalarRange(range);
  float globalRange[2];
  controller->AllReduce(&range[0], &globalRange[0], 1, vtkCommunicator::MIN_OP);
  controller->AllReduce(&range[1], &globalRange[1], 1, vtkCommunicator::MAX_OP);
  if (!(bounds[0] <= bounds[1]))
  {
    vtkErrorMacro(<< "no rank has any cell to render; check the input and its array");
    return 0;
  }

  hvr::SampleLattice lattice;
  hvr::TransferFunctionTable table;
  try
  {
    hvr::Camera camera;
    if (this->CameraMode == CAMERA_EXPLICIT)
    {
      camera.Position = { this->CameraPosition[0], this->CameraPosition[1], this->CameraPosition[2] };
      camera.FocalPoint = { this->CameraFocalPoint[0], this->CameraFocalPoint[1],
        this->CameraFocalPoint[2] };
      camera.ViewUp = { this->CameraViewUp[0], this->CameraViewUp[1], this->CameraViewUp[2] };
      camera.ViewAngle = this->CameraViewAngle;
    }
    else
      camera = hvr::MakePresetCamera(
        hvr::CameraPreset(this->CameraMode - CAMERA_ZOOM_OUT), bounds, this->CameraViewAngle);
    lattice = hvr::SampleLattice::Make(
      camera, this->ImageSize[0], this->ImageSize[1], this->SamplesPerRay, bounds);

    vtkColorTransferFunction* colors = this->ColorTransferFunction;
    vtkPiecewiseFunction* opacity = this->ScalarOpacity;
    vtkNew<vtkColorTransferFunction> presetColors;
    vtkNew<vtkPiecewiseFunction> presetOpacity;
    if (!colors && !this->ColorMapPresetFile.empty())
    {
      const bool hasOpacity = hvr::ReadColorMapPreset(this->ColorMapPresetFile, "",
        globalRange[0], globalRange[1], presetColors, presetOpacity);
      colors = presetColors;
      if (!opacity && hasOpacity)
        opacity = presetOpacity;
    }
    const hvr::TransferFunction function = hvr::SampleVtkTransferFunction(colors, opacity,
      hvr::OpacityPreset(this->OpacityPreset), globalRange[0], globalRange[1]);
    const double diagonal = std::sqrt((bounds[1] - bounds[0]) * (bounds[1] - bounds[0]) +
      (bounds[3] - bounds[2]) * (bounds[3] - bounds[2]) +
      (bounds[5] - bounds[4]) * (bounds[5] - bounds[4]));
    const double unit = this->OpacityUnitDistance > 0 ? this->OpacityUnitDistance
                                                      : (diagonal > 0 ? diagonal / 500.0 : 1.0);
    table = hvr::TransferFunctionTable(function, globalRange[0], globalRange[1], unit);
  }
  catch (const std::exception& e)
  {
    error = e.what();
  }
  if (failedOnAnyRank(error))
    return 0;

  const hvr::device::ScopedThreadLimit threads(this->NumberOfThreads);
  const hvr::device::Invoker invoker(
    this->Device == DEVICE_SERIAL ? hvr::device::DeviceAdapter::Serial
                                  : hvr::device::DeviceAdapter::Tbb);
  // Modes and hvr::RenderMode number the modes alike.
  const double threshold = hvr::EffectiveThreshold(hvr::RenderMode(this->Mode),
    hvr::ChooseSmallCellThreshold(
      this->SmallCellThreshold, this->ImageSize[0], this->ImageSize[1]));
  const float background[4] = { float(this->Background[0]), float(this->Background[1]),
    float(this->Background[2]), float(this->Background[3]) };
  hvr::DistributedFigures figures;
  std::vector<hvr::DistributedFigures> all;
  const hvr::Image image = hvr::RenderDistributed(controller, invoker, view, lattice, table,
    threshold, background, figures, all, [this, mainThread](double f) {
      if (std::this_thread::get_id() == mainThread)
        this->UpdateProgress(f);
    });

  if (rank == 0)
  {
    output->SetExtent(0, image.Width - 1, 0, image.Height - 1, 0, 0);
    const vtkIdType pixels = vtkIdType(image.Width) * image.Height;
    vtkNew<vtkUnsignedCharArray> rgba;
    rgba->SetName("RGBA");
    rgba->SetNumberOfComponents(4);
    rgba->SetNumberOfTuples(pixels);
    vtkNew<vtkFloatArray> rgbaFloat;
    rgbaFloat->SetName("RGBAFloat");
    rgbaFloat->SetNumberOfComponents(4);
    rgbaFloat->SetNumberOfTuples(pixels);
    for (vtkIdType i = 0; i < 4 * pixels; ++i)
    {
      const float value = std::min(1.f, std::max(0.f, image.Rgba[i]));
      rgbaFloat->SetValue(i, image.Rgba[i]);
      rgba->SetValue(i, static_cast<unsigned char>(value * 255.f + 0.5f));
    }
    output->GetPointData()->SetScalars(rgba);
    output->GetPointData()->AddArray(rgbaFloat);
    for (int m = 0; m < hvr::DistributedFigures::Count; ++m)
    {
      vtkNew<vtkDoubleArray> perRank;
      perRank->SetName(hvr::DistributedFigures::Names[m]);
      for (const hvr::DistributedFigures& f : all)
        perRank->InsertNextValue(f.Values[m]);
      output->GetFieldData()->AddArray(perRank);
    }
    for (int m = 0; m < hvr::DistributedFigures::PhaseCount; ++m)
    {
      vtkNew<vtkDoubleArray> imbalance;
      std::string name = hvr::DistributedFigures::Names[m];
      name = name.substr(0, name.size() - std::string("Seconds").size()) + "LoadImbalance";
      imbalance->SetName(name.c_str());
      imbalance->InsertNextValue(hvr::LoadImbalance(all, hvr::DistributedFigures::Metric(m)));
      output->GetFieldData()->AddArray(imbalance);
    }
  }
  else
    output->SetExtent(0, -1, 0, -1, 0, -1);
  return 1;
}

void vtkHybridVolumeRenderer::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Mode: " << this->Mode << "\n";
  os << indent << "SmallCellThreshold: " << this->SmallCellThreshold << "\n";
  os << indent << "SamplesPerRay: " << this->SamplesPerRay << "\n";
  os << indent << "ImageSize: " << this->ImageSize[0] << " " << this->ImageSize[1] << "\n";
  os << indent << "CameraMode: " << this->CameraMode << "\n";
  os << indent << "CameraPosition: " << this->CameraPosition[0] << " " << this->CameraPosition[1]
     << " " << this->CameraPosition[2] << "\n";
  os << indent << "CameraFocalPoint: " << this->CameraFocalPoint[0] << " "
     << this->CameraFocalPoint[1] << " " << this->CameraFocalPoint[2] << "\n";
  os << indent << "CameraViewUp: " << this->CameraViewUp[0] << " " << this->CameraViewUp[1] << " "
     << this->CameraViewUp[2] << "\n";
  os << indent << "CameraViewAngle: " << this->CameraViewAngle << "\n";
  os << indent << "ColorTransferFunction: " << this->ColorTransferFunction << "\n";
  os << indent << "ScalarOpacity: " << this->ScalarOpacity << "\n";
  os << indent << "OpacityPreset: " << this->OpacityPreset << "\n";
  os << indent << "ColorMapPresetFile: " << this->ColorMapPresetFile << "\n";
  os << indent << "OpacityUnitDistance: " << this->OpacityUnitDistance << "\n";
  os << indent << "Device: " << this->Device << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "Background: " << this->Background[0] << " " << this->Background[1] << " "
     << this->Background[2] << " " << this->Background[3] << "\n";
  os << indent << "Controller: " << this->Controller << "\n";
}
