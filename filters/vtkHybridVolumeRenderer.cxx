// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkHybridVolumeRenderer.h"

#include "hvrDataSetToTetrahedra.h"
#include "hvrExchange.h"
#include "hvrTransferFunctionIO.h"

#include "hvr/Decomposition.h"
#include "hvr/Error.h"
#include "hvr/ErrorEstimate.h"
#include "hvr/ProcessMemory.h"
#include "hvr/Render.h"
#include "hvr/NodeExchange.h"
#include "hvr/VirtualRanks.h"

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkCompositeDataIterator.h>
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
#include <vtkSmartPointer.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <thread>

vtkStandardNewMacro(vtkHybridVolumeRenderer);
vtkCxxSetObjectMacro(vtkHybridVolumeRenderer, ColorTransferFunction, vtkColorTransferFunction);
vtkCxxSetObjectMacro(vtkHybridVolumeRenderer, ScalarOpacity, vtkPiecewiseFunction);
vtkCxxSetObjectMacro(vtkHybridVolumeRenderer, Controller, vtkMultiProcessController);
vtkCxxSetObjectMacro(vtkHybridVolumeRenderer, RayEndDepths, vtkFloatArray);

vtkMTimeType vtkHybridVolumeRenderer::GetMTime()
{
  vtkMTimeType time = this->Superclass::GetMTime();
  if (this->ColorTransferFunction)
    time = std::max(time, this->ColorTransferFunction->GetMTime());
  if (this->ScalarOpacity)
    time = std::max(time, this->ScalarOpacity->GetMTime());
  if (this->RayEndDepths)
    time = std::max(time, this->RayEndDepths->GetMTime());
  return time;
}

static_assert(int(hvr::RenderMode::ObjectOrder) == vtkHybridVolumeRenderer::OBJECT_ORDER &&
    int(hvr::RenderMode::ImageOrder) == vtkHybridVolumeRenderer::IMAGE_ORDER &&
    int(hvr::RenderMode::Hybrid) == vtkHybridVolumeRenderer::HYBRID,
  "the filter's modes are numbered as hvr::RenderMode");
static_assert(int(hvr::IntegrationMode::Sampled) == vtkHybridVolumeRenderer::INTEGRATION_SAMPLED &&
    int(hvr::IntegrationMode::Exact) == vtkHybridVolumeRenderer::INTEGRATION_EXACT,
  "the filter's integration modes are numbered as hvr::IntegrationMode");

namespace
{

/// The meshes of the ranks this process runs, over memory it owns.
struct LocalMeshes
{
  hvr::TetMeshData Own;                     ///< this rank's share, or the whole for virtual ranks
  std::unique_ptr<hvr::RankMeshes> Virtual; ///< the virtual ranks' cut of Own
  std::vector<hvr::TetMesh> Views;
  bool Validated = false; ///< Own has been validated (and so has every view of it)
};

/// The latest modification time of data and, for a composite, of each of its leaves.
vtkMTimeType InputTime(vtkDataObject* data)
{
  vtkMTimeType time = data ? data->GetMTime() : 0;
  if (auto* composite = vtkCompositeDataSet::SafeDownCast(data))
  {
    vtkSmartPointer<vtkCompositeDataIterator> leaf;
    leaf.TakeReference(composite->NewIterator());
    for (leaf->InitTraversal(); !leaf->IsDoneWithTraversal(); leaf->GoToNextItem())
      time = std::max(time, leaf->GetCurrentDataObject()->GetMTime());
  }
  return time;
}

} // namespace

/// The tetrahedra of the latest render, validated, with each local rank's bounds and scalar
/// range, kept for the next render of the same input. Converting an input costs as much as many
/// frames (62 M tetrahedra: about 25 s on one thread, against 15 to 30 s for a frame of 3072
/// virtual ranks), and a new camera, transfer function, mode or image size does not change it.
struct vtkHybridVolumeRenderer::ConvertedInput
{
  /// What the conversion depends on: the input and its modification time, the array, the
  /// origin taken from its range, and the cut into ranks.
  struct Key
  {
    vtkDataObject* Input = nullptr;
    vtkMTimeType Time = 0;
    std::string Array;
    bool PreferCells = false;
    double Origin = 0;
    int Decomposition = 0, Rank = 0, Ranks = 0, LocalRanks = 0;

    bool operator==(const Key& k) const
    {
      return this->Input == k.Input && this->Time == k.Time && this->Array == k.Array &&
        this->PreferCells == k.PreferCells && this->Origin == k.Origin &&
        this->Decomposition == k.Decomposition && this->Rank == k.Rank &&
        this->Ranks == k.Ranks && this->LocalRanks == k.LocalRanks;
    }
    /// Whether the whole input's tetrahedra made for virtual ranks (Meshes.Own) serve k too:
    /// they do not depend on the cut.
    bool SameWhole(const Key& k) const
    {
      return this->LocalRanks > 1 && k.LocalRanks > 1 && this->Input == k.Input &&
        this->Time == k.Time && this->Array == k.Array && this->PreferCells == k.PreferCells &&
        this->Origin == k.Origin;
    }
  };
  Key Of;
  LocalMeshes Meshes;
  /// Each local rank's bounds (3 lows, 3 highs) and scalar range, before any reduction.
  std::vector<double> Lows, Highs, Low, High;
};

vtkHybridVolumeRenderer::vtkHybridVolumeRenderer()
{
  this->SetController(vtkMultiProcessController::GetGlobalController());
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

vtkHybridVolumeRenderer::~vtkHybridVolumeRenderer()
{
  this->ReleaseConvertedInput();
  this->SetColorTransferFunction(nullptr);
  this->SetScalarOpacity(nullptr);
  this->SetRayEndDepths(nullptr);
  this->SetController(nullptr);
}

const char* const* vtkHybridVolumeRenderer::TimingMetricNames(int& count)
{
  count = hvr::RankFigures::Count;
  return hvr::RankFigures::Names;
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
  // Volumes only: the 3D data sets (and composites of them; a block of another type is an error
  // of the conversion).
  info->Remove(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE());
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGridBase");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkRectilinearGrid");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkStructuredGrid");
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
  // Each rank renders the piece of the input its controller rank names, or takes its share of
  // the whole input.
  vtkInformation* in = inputVector[0]->GetInformationObject(0);
  vtkMultiProcessController* c = this->Controller;
  const bool pieces = this->Decomposition == DECOMPOSITION_PIECES && this->VirtualRanks == 0 &&
    !this->InputIsLocalPiece;
  in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(),
    c && pieces ? c->GetLocalProcessId() : 0);
  in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(),
    c && pieces ? c->GetNumberOfProcesses() : 1);
  in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
  // A structured input is asked for its whole extent, which the executive cuts into the piece
  // asked for above (asking for the piece's extent as well would cut it twice). The executive
  // had copied the output image's extent there, which has nothing to do with the input's.
  if (in->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    int whole[6];
    in->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
    in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), whole, 6);
  }
  return 1;
}

int vtkHybridVolumeRenderer::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkNew<vtkDummyController> single;
  vtkMultiProcessController* controller = this->Controller ? this->Controller : single.Get();
  vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  output->Initialize();
  output->SetExtent(0, -1, 0, -1, 0, -1);
  const std::thread::id mainThread = std::this_thread::get_id();
  const int processes = controller->GetNumberOfProcesses();
  if (this->VirtualRanks > 0 && processes > 1)
  {
    // Every process takes this branch alike: the check needs no agreement.
    vtkErrorMacro(<< "virtual ranks run in one process, and this controller has " << processes
                  << "; set VirtualRanks to 0 under mpiexec, or run one process");
    return 0;
  }

  // The ranks: the controller's processes, or virtual ranks in this one.
  std::unique_ptr<hvr::Ranks> ranks;
  std::string error;
  try
  {
    if (processes > 1)
      ranks = std::make_unique<hvr::DirectSend>(controller, this->RanksPerNode);
    else
      ranks = std::make_unique<hvr::VirtualRanks>(std::max(1, this->VirtualRanks),
        this->RanksPerNode > 0 ? this->RanksPerNode : hvr::Edison::RanksPerNode);
    ranks->SetRouting(this->Exchange == EXCHANGE_DIRECT ? hvr::ExchangeRouting::Direct
        : this->Exchange == EXCHANGE_PER_NODE           ? hvr::ExchangeRouting::PerNode
                                                        : hvr::ExchangeRouting::Auto);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  const bool virtualRanks = ranks->LocalCount() > 1;
  // Every rank reports the same error (or none) and returns together; virtual ranks share one
  // process, whose error is theirs.
  auto failedOnAnyRank = [&](const std::string& local) {
    const std::string agreed = virtualRanks ? local : ranks->AgreeOnError({ local });
    if (!agreed.empty())
      vtkErrorMacro(<< agreed);
    return !agreed.empty();
  };

  // The selected array's range over every rank, in double, for the one origin every rank
  // subtracts before narrowing to float (0 for most data).
  const int firstRank = ranks->Rank(0);
  hvr::ScalarSelection selection;
  double valueRange[2] = { 0, 0 };
  error = hvr::MessageOfFailure("Convert", [&] {
    vtkInformation* array = this->GetInputArrayInformation(0);
    if (array && array->Has(vtkDataObject::FIELD_NAME()))
      selection.Name = array->Get(vtkDataObject::FIELD_NAME());
    if (array && array->Has(vtkDataObject::FIELD_ASSOCIATION()))
      selection.PreferCells =
        array->Get(vtkDataObject::FIELD_ASSOCIATION()) == vtkDataObject::FIELD_ASSOCIATION_CELLS;
    hvr::InjectedFailure("Convert", firstRank);
    hvr::SelectedScalarRange(input, selection, valueRange);
  });
  if (failedOnAnyRank(error))
    return 0;
  {
    std::vector<double> low(ranks->LocalCount(), valueRange[0]);
    std::vector<double> high(ranks->LocalCount(), valueRange[1]);
    ranks->AllReduce(low, 1, hvr::Reduction::Minimum);
    ranks->AllReduce(high, 1, hvr::Reduction::Maximum);
    selection.Origin = hvr::NarrowingOrigin(low[0], high[0]);
  }

  // Conversion: this rank's piece, its share of the whole input, or the whole for virtual ranks;
  // the latest render's where nothing it depends on has changed (ConvertedInput).
  const ConvertedInput::Key key{ input, InputTime(input), selection.Name, selection.PreferCells,
    selection.Origin, this->Decomposition, ranks->Rank(0), ranks->Size(), ranks->LocalCount() };
  const bool convert = !(this->Converted && this->Converted->Of == key);
  const bool keepWhole = convert && this->Converted && this->Converted->Of.SameWhole(key);
  if (keepWhole)
  {
    this->Converted->Meshes.Views.clear();
    this->Converted->Meshes.Virtual.reset();
  }
  else if (convert)
  {
    this->ReleaseConvertedInput(); // before the new meshes are made
    this->Converted = std::make_unique<ConvertedInput>();
  }
  LocalMeshes& meshes = this->Converted->Meshes;
  error = hvr::MessageOfFailure("Convert", [&] {
    if (!convert)
      return hvr::InjectedFailure("Validate", firstRank);
    const hvr::Decomposition decomposition = this->Decomposition == DECOMPOSITION_PIECES
      ? hvr::Decomposition::Contiguous
      : hvr::Decomposition(this->Decomposition - DECOMPOSITION_CONTIGUOUS);
    if (virtualRanks)
    {
      if (!keepWhole)
        hvr::AppendTetrahedra(input, selection, meshes.Own);
      const hvr::TetrahedraShare share =
        hvr::ShareOf(input, decomposition, 0, ranks->LocalCount());
      meshes.Virtual = std::make_unique<hvr::RankMeshes>(meshes.Own, share.Assignment);
      meshes.Views = meshes.Virtual->Views;
    }
    else
    {
      hvr::TetrahedraShare share;
      if (this->Decomposition != DECOMPOSITION_PIECES)
        share = hvr::ShareOf(input, decomposition, ranks->Rank(0), ranks->Size());
      hvr::AppendTetrahedra(input, selection, meshes.Own,
        this->Decomposition != DECOMPOSITION_PIECES ? &share : nullptr);
      meshes.Views = { meshes.Own.View() };
    }
    const hvr::device::ScopedThreadLimit threads(this->NumberOfThreads);
    const hvr::device::Invoker invoker(this->Device == DEVICE_SERIAL
        ? hvr::device::DeviceAdapter::Serial
        : hvr::device::DeviceAdapter::Tbb);
    // The views hold Own's tetrahedra, each once: Own is valid where every view is. Its first
    // error is named as the first failing view names it.
    if (!meshes.Validated)
    {
      try
      {
        meshes.Own.View().Validate(invoker);
      }
      catch (const hvr::Error&)
      {
        for (const hvr::TetMesh& mesh : meshes.Views)
          mesh.Validate(invoker);
      }
      meshes.Validated = true;
    }
    hvr::InjectedFailure("Validate", firstRank);
  });
  if (!error.empty())
    this->ReleaseConvertedInput();
  if (failedOnAnyRank(error))
    return 0;

  // The lattice and the transfer function come from global bounds and range, so every rank,
  // empty or not, has the same ones. An empty rank's inverted box and range are neutral.
  const std::size_t locals = meshes.Views.size();
  ConvertedInput& converted = *this->Converted;
  if (convert)
  {
    converted.Lows.resize(3 * locals);
    converted.Highs.resize(3 * locals);
    converted.Low.resize(locals);
    converted.High.resize(locals);
    for (std::size_t i = 0; i < locals; ++i)
    {
      double b[6];
      meshes.Views[i].Bounds(b);
      float range[2];
      meshes.Views[i].ScalarRange(range);
      for (int a = 0; a < 3; ++a)
      {
        converted.Lows[3 * i + a] = b[2 * a];
        converted.Highs[3 * i + a] = b[2 * a + 1];
      }
      converted.Low[i] = range[0];
      converted.High[i] = range[1];
    }
    converted.Of = key;
  }
  std::vector<double> lows(converted.Lows), highs(converted.Highs), low(converted.Low),
    high(converted.High);
  ranks->AllReduce(lows, 3, hvr::Reduction::Minimum);
  ranks->AllReduce(highs, 3, hvr::Reduction::Maximum);
  ranks->AllReduce(low, 1, hvr::Reduction::Minimum);
  ranks->AllReduce(high, 1, hvr::Reduction::Maximum);
  const double bounds[6] = { lows[0], highs[0], lows[1], highs[1], lows[2], highs[2] };
  const float globalRange[2] = { float(low[0]), float(high[0]) };
  if (!(bounds[0] <= bounds[1]))
  {
    vtkErrorMacro(<< "no rank has any cell to render; check the input and its array");
    return 0;
  }

  if (globalRange[0] == globalRange[1] && firstRank == 0)
    vtkWarningMacro(<< "the scalar field is constant (" << globalRange[0] + selection.Origin
                    << ") over the whole input: every sample takes the transfer function's value"
                    << " there (transparent with the opacity presets); choose another array");
  hvr::SampleLattice lattice;
  hvr::TransferFunctionTable table;
  hvr::Camera camera;
  double cellMemory = 0;
  try
  {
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
    // The image's range of values in data units; the table's, less the origin.
    const double dataLow = double(globalRange[0]) + selection.Origin;
    const double dataHigh = double(globalRange[1]) + selection.Origin;

    vtkColorTransferFunction* colors = this->ColorTransferFunction;
    vtkPiecewiseFunction* opacity = this->ScalarOpacity;
    vtkNew<vtkColorTransferFunction> presetColors;
    vtkNew<vtkPiecewiseFunction> presetOpacity;
    if (!colors && !this->ColorMapPresetFile.empty())
    {
      const bool hasOpacity = hvr::ReadColorMapPreset(
        this->ColorMapPresetFile, "", dataLow, dataHigh, presetColors, presetOpacity);
      colors = presetColors;
      if (!opacity && hasOpacity)
        opacity = presetOpacity;
    }
    hvr::TransferFunction function = hvr::SampleVtkTransferFunction(
      colors, opacity, hvr::OpacityPreset(this->OpacityPreset), dataLow, dataHigh);
    if (selection.Origin != 0)
      function.RescaleTo(dataLow - selection.Origin, dataHigh - selection.Origin);
    const double diagonal = std::sqrt((bounds[1] - bounds[0]) * (bounds[1] - bounds[0]) +
      (bounds[3] - bounds[2]) * (bounds[3] - bounds[2]) +
      (bounds[5] - bounds[4]) * (bounds[5] - bounds[4]));
    const double unit = this->OpacityUnitDistance > 0 ? this->OpacityUnitDistance
                                                      : (diagonal > 0 ? diagonal / 500.0 : 1.0);
    // The sampling takes Step |D| / unit in float (BuildPartialComposites.h); an infinite ratio
    // would make 0 * inf = NaN of transparent samples.
    if (!std::isfinite(unit) || !(lattice.Step / unit < 1e30))
    {
      char text[200];
      std::snprintf(text, sizeof text,
        "the opacity unit distance %g is too small for the sample step %g; give one above "
        "step / 1e30, or 0 for the automatic one",
        unit, lattice.Step);
      throw hvr::Error(text);
    }
    table = hvr::TransferFunctionTable(function, globalRange[0], globalRange[1], unit);
    hvr::InjectedFailure("Budget", firstRank);
    cellMemory = this->CheckMemoryBudget(*ranks, firstRank);
  }
  catch (const std::exception& e)
  {
    error = e.what();
  }
  if (failedOnAnyRank(error))
    return 0;

  // Rays end at the nearest opaque depth of any rank: the depths are reduced once, and each
  // lattice (the frame's, and the pilots' of an error target) takes its last samples from them.
  std::vector<double> endDepths;
  if (this->RayEndDepths)
  {
    const std::size_t pixels = lattice.PixelCount();
    if (std::size_t(this->RayEndDepths->GetNumberOfValues()) != pixels)
    {
      vtkErrorMacro(<< "RayEndDepths has " << this->RayEndDepths->GetNumberOfValues()
                    << " values for " << pixels << " pixels; give one depth per pixel");
      return 0;
    }
    endDepths.resize(locals * pixels);
    for (std::size_t i = 0; i < endDepths.size(); ++i)
      endDepths[i] = this->RayEndDepths->GetValue(vtkIdType(i % pixels));
    ranks->AllReduce(endDepths, pixels, hvr::Reduction::Minimum);
  }
  auto endRays = [&endDepths](hvr::SampleLattice& l, std::vector<int>& lastSamples) {
    if (endDepths.empty())
      return;
    lastSamples.resize(l.PixelCount());
    for (std::size_t p = 0; p < lastSamples.size(); ++p)
      lastSamples[p] = l.LastSampleBefore(endDepths[p]);
    l.LastSamples = lastSamples.data();
  };
  std::vector<int> lastSamples;
  endRays(lattice, lastSamples);

  const hvr::device::ScopedThreadLimit threads(this->NumberOfThreads);
  const hvr::device::Invoker invoker(
    this->Device == DEVICE_SERIAL ? hvr::device::DeviceAdapter::Serial
                                  : hvr::device::DeviceAdapter::Tbb);
  // Modes and hvr::RenderMode number the modes alike.
  const double threshold = hvr::EffectiveThreshold(
    hvr::RenderMode(this->Mode), hvr::RequestedSmallCellThreshold(this->SmallCellThreshold));
  const float background[4] = { float(this->Background[0]), float(this->Background[1]),
    float(this->Background[2]), float(this->Background[3]) };
  hvr::Effects effects;
  // The lattice's depth range and the table are the same on every rank: so is the choice.
  effects.EarlyRayTermination = this->EarlyRayTermination == EARLY_RAY_TERMINATION_ON ||
    (this->EarlyRayTermination == EARLY_RAY_TERMINATION_AUTO &&
      hvr::SomeRayCanTerminate(lattice, table));
  effects.Shading.Enabled = this->Shade;
  effects.Shading.Ambient = this->Ambient;
  effects.Shading.Diffuse = this->Diffuse;
  effects.Shading.Specular = this->Specular;
  effects.Shading.SpecularPower = this->SpecularPower;
  effects.Shading.Lights = hvr::MakeLights(
    this->UseLightKit ? hvr::LightingPreset::LightKit : hvr::LightingPreset::Headlight);
  std::vector<hvr::RankFigures> all;
  hvr::Image image;
  ErrorTargetChoice choice;
  choice.Samples = this->SamplesPerRay;
  choice.Integration = this->IntegrationMode;
  choice.EarlyRayTermination = effects.EarlyRayTermination;
  try
  {
    if (this->ErrorTarget > 0 && this->IntegrationMode == INTEGRATION_SAMPLED)
    {
      // Pilot renders of this frame (hvr/ErrorEstimate.h); every rank takes the same decisions
      // from rank 0's differences and the slowest rank's times.
      choice = this->ChooseForErrorTarget(*ranks, invoker, meshes.Views, camera, bounds, table,
        threshold, cellMemory, endRays);
      if (choice.Samples != lattice.SamplesPerRay)
      {
        lattice = hvr::SampleLattice::Make(
          camera, this->ImageSize[0], this->ImageSize[1], choice.Samples, bounds);
        endRays(lattice, lastSamples);
      }
    }
    image = hvr::Render(*ranks, invoker, meshes.Views, lattice, table, threshold, background, all,
      [this, mainThread](double f) {
        if (std::this_thread::get_id() == mainThread)
          this->UpdateProgress(f);
      },
      cellMemory, hvr::IntegrationMode(choice.Integration), effects,
      hvr::TileSizing(this->TileSizing), this->ConcurrentRanks);
  }
  catch (const std::exception& e)
  {
    // Render agrees on a rank's failure before the next collective: every rank is here alike.
    vtkErrorMacro(<< e.what());
    return 0;
  }
  auto* log = dynamic_cast<hvr::VirtualRanks*>(ranks.get());
  this->VirtualRankMessages = log ? log->Messages() : std::vector<hvr::VirtualRanks::Message>();
  const std::vector<double> peaks =
    ranks->Gather(std::vector<double>(locals, hvr::PeakResidentBytes()), 1);
  if (ranks->Rank(0) != 0)
    return 1;
  // After the last collective: a failure here is rank 0's alone, and leaves no one waiting.
  const std::string failed =
    hvr::MessageOfFailure("Output", [&] { this->FillOutput(image, all, peaks, choice, output); });
  if (!failed.empty())
  {
    output->Initialize();
    vtkErrorMacro(<< "rank 0: " << failed);
    return 0;
  }
  return 1;
}

double vtkHybridVolumeRenderer::CheckMemoryBudget(hvr::Ranks& ranks, int rank) const
{
  // What the render allocates for its pixels, estimated from the image size alone: every rank
  // its tile (the composite's float RGBA and the tile's samples in flight), rank 0 besides the
  // gathered image, the image and the output's float and byte RGBA arrays.
  const double pixels = double(this->ImageSize[0]) * double(this->ImageSize[1]);
  const double tile = pixels / double(ranks.Size());
  const double bytes = 2 * 16 * tile + (rank == 0 ? (16 + 16 + 16 + 4) * pixels : 0.0);
  double limit = this->MemoryLimit * 1024.0 * 1024.0;
  std::string source = "the memory limit";
  if (limit <= 0)
  {
    limit = hvr::AvailableMemoryBytes();
    source = "the memory available on this machine";
  }
  if (limit > 0 && bytes > limit)
  {
    char text[256];
    std::snprintf(text, sizeof text,
      "a %dx%d image needs about %.0f MB on rank %d for its image and tiles, more than %s (%.0f "
      "MB); render a smaller image, on more ranks, or raise the limit (--memory-limit, "
      "MemoryLimit)",
      this->ImageSize[0], this->ImageSize[1], bytes / 1048576.0, rank, source.c_str(),
      limit / 1048576.0);
    throw hvr::Error(text);
  }
  return limit > 0 ? limit - bytes : 0.0;
}

void vtkHybridVolumeRenderer::FillOutput(const hvr::Image& image,
  const std::vector<hvr::RankFigures>& all, const std::vector<double>& peaks,
  const ErrorTargetChoice& choice, vtkImageData* output)
{
  using F = hvr::RankFigures;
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
  vtkFieldData* fields = output->GetFieldData();
  auto add = [fields](const std::string& name, const std::vector<double>& values) {
    vtkNew<vtkDoubleArray> array;
    array->SetName(name.c_str());
    for (double v : values)
      array->InsertNextValue(v);
    fields->AddArray(array);
  };
  for (int m = 0; m < F::Count; ++m)
  {
    std::vector<double> perRank;
    for (const F& f : all)
      perRank.push_back(f.Values[m]);
    add(F::Names[m], perRank);
  }
  for (int m = 0; m < F::PhaseCount; ++m)
  {
    std::vector<double> cpu;
    for (const F& f : all)
      cpu.push_back(f.CpuSeconds[m]);
    add(F::CpuSecondsName(m), cpu);
    add(F::LoadImbalanceName(m), { hvr::LoadImbalance(all, F::Metric(m)) });
  }
  for (F::Metric m : { F::ExchangeSeconds, F::GatherSeconds })
  {
    std::vector<double> transfer;
    for (const F& f : all)
      transfer.push_back(f.TransferSeconds[m]);
    add(F::TransferSecondsName(m), transfer);
  }
  add("PeakResidentBytes", peaks);
  // The frame's accuracy: what it was asked for (0: a sample count instead), what it chose, and
  // the estimate's error and cost (NaN: not estimated).
  add("ErrorTarget", { this->IntegrationMode == INTEGRATION_SAMPLED ? this->ErrorTarget : 0.0 });
  add("EstimatedError", { choice.EstimatedError });
  add("SamplesPerRayUsed", { double(choice.Samples) });
  add("IntegrationModeUsed", { double(choice.Integration) });
  add("ErrorEstimateSeconds", { choice.Seconds });
  add("ErrorEstimatePilots", { double(choice.Pilots) });
  add("EarlyRayTerminationUsed", { double(choice.EarlyRayTermination) });
}

vtkHybridVolumeRenderer::ErrorTargetChoice vtkHybridVolumeRenderer::ChooseForErrorTarget(
  hvr::Ranks& ranks, const hvr::device::Invoker& invoker, const std::vector<hvr::TetMesh>& meshes,
  const hvr::Camera& camera, const double bounds[6], const hvr::TransferFunctionTable& table,
  double threshold, double cellMemory,
  const std::function<void(hvr::SampleLattice&, std::vector<int>&)>& endRays) const
{
  namespace estimate = hvr::errorestimate;
  const double target = this->ErrorTarget;
  ErrorTargetChoice choice;
  choice.Samples = this->SamplesPerRay; // what the exact mode's lattice takes: no sampling
  choice.Integration = INTEGRATION_SAMPLED;
  const auto start = std::chrono::steady_clock::now();
  // Rays that end at opaque geometry end per pixel of the full image: those pilots keep its size.
  int width = this->ImageSize[0], height = this->ImageSize[1];
  if (!this->RayEndDepths)
    estimate::PilotImageSize(width, height, width, height);
  const float transparent[4] = { 0, 0, 0, 0 };
  const std::size_t locals = std::size_t(ranks.LocalCount());
  // One pilot: its image's difference from the previous pilot's on rank 0, and the slowest
  // rank's time, the same on every rank.
  hvr::Image previous;
  auto pilot = [&](int samples, hvr::IntegrationMode integration, double& difference) {
    hvr::SampleLattice lattice = hvr::SampleLattice::Make(camera, width, height, samples, bounds);
    std::vector<int> lastSamples;
    endRays(lattice, lastSamples);
    std::vector<hvr::RankFigures> figures;
    const auto begin = std::chrono::steady_clock::now();
    hvr::Image image = hvr::Render(ranks, invoker, meshes, lattice, table, threshold, transparent,
      figures, nullptr, cellMemory, integration, hvr::Effects(), hvr::TileSizing(this->TileSizing),
      this->ConcurrentRanks);
    std::vector<double> shared(2 * locals, 0.0);
    shared[1] = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    if (ranks.Rank(0) == 0 && integration == hvr::IntegrationMode::Sampled)
    {
      shared[0] = previous.Rgba.empty() ? 0.0 : estimate::RmsDifference(previous, image);
      previous = std::move(image);
    }
    ranks.AllReduce(shared, 2, hvr::Reduction::Maximum);
    ++choice.Pilots;
    difference = shared[0];
    return shared[1];
  };
  if (target < estimate::MinimumSampledTarget)
  {
    // Beyond the sampled mode's reach whatever the pilots say. The exact mode's error is the
    // table's alone (docs/accuracy.md), not estimated here.
    choice.Integration = INTEGRATION_EXACT;
    choice.EstimatedError = 0.0;
    return choice;
  }
  estimate::Model model;
  std::vector<double> seconds;
  for (int samples = estimate::FirstPilotSamples; !model.Enough(target); samples *= 2)
  {
    double difference = 0;
    seconds.push_back(pilot(samples, hvr::IntegrationMode::Sampled, difference));
    model.AddPilot(samples, difference);
  }
  const double needed = model.SamplesFor(target);
  bool exact = needed > hvr::SampleLattice::MaximumSamplesPerRay;
  if (!exact)
  {
    // The sampled pilots' time, linear in the samples per ray through the last two, at the
    // samples needed; where that is well above the last pilot's, an exact pilot at the same size
    // says whether exact integration is faster.
    const std::size_t k = seconds.size();
    const double last = model.LastPilotSamples();
    const double slope = std::max(0.0, (seconds[k - 1] - seconds[k - 2]) / (last / 2));
    const double sampled = seconds[k - 1] + slope * (needed - last);
    if (sampled > 2 * seconds[k - 1])
    {
      double unused = 0;
      exact = pilot(1, hvr::IntegrationMode::Exact, unused) < sampled;
    }
  }
  if (exact)
  {
    // The exact mode's error is the table's alone (docs/accuracy.md), not estimated here.
    choice.Integration = INTEGRATION_EXACT;
    choice.EstimatedError = 0.0;
  }
  else
  {
    choice.Samples = int(needed);
    choice.EstimatedError = model.ErrorAt(needed);
  }
  choice.Seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return choice;
}

void vtkHybridVolumeRenderer::ReleaseConvertedInput()
{
  this->Converted.reset();
}

void vtkHybridVolumeRenderer::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Mode: " << this->Mode << "\n";
  os << indent << "SmallCellThreshold: " << this->SmallCellThreshold << "\n";
  os << indent << "SamplesPerRay: " << this->SamplesPerRay << "\n";
  os << indent << "IntegrationMode: " << this->IntegrationMode << "\n";
  os << indent << "ErrorTarget: " << this->ErrorTarget << "\n";
  os << indent << "EarlyRayTermination: " << this->EarlyRayTermination << "\n";
  os << indent << "Shade: " << this->Shade << "\n";
  os << indent << "Ambient: " << this->Ambient << "\n";
  os << indent << "Diffuse: " << this->Diffuse << "\n";
  os << indent << "Specular: " << this->Specular << "\n";
  os << indent << "SpecularPower: " << this->SpecularPower << "\n";
  os << indent << "UseLightKit: " << this->UseLightKit << "\n";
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
  os << indent << "Decomposition: " << this->Decomposition << "\n";
  os << indent << "TileSizing: " << this->TileSizing << "\n";
  os << indent << "VirtualRanks: " << this->VirtualRanks << "\n";
  os << indent << "ConcurrentRanks: " << this->ConcurrentRanks << "\n";
  os << indent << "Exchange: " << this->Exchange << "\n";
  os << indent << "RanksPerNode: " << this->RanksPerNode << "\n";
  os << indent << "RayEndDepths: " << this->RayEndDepths << "\n";
  os << indent << "InputIsLocalPiece: " << this->InputIsLocalPiece << "\n";
  os << indent << "Background: " << this->Background[0] << " " << this->Background[1] << " "
     << this->Background[2] << " " << this->Background[3] << "\n";
  os << indent << "MemoryLimit: " << this->MemoryLimit << "\n";
  os << indent << "Controller: " << this->Controller << "\n";
}
