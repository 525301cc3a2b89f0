// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Distributed hybrid volume rendering (Binyahib et al.): each rank assesses its cells, samples the
// small ones into partial composites (object order), sends partial composites and large cells to
// the owners of the image tiles they fall in (direct send), samples the large cells it received
// over its tile (image order), composites its tile, and rank 0 gathers the image.
//
// Output: on rank 0 a vtkImageData of ImageSize with point arrays "RGBA" (unsigned char, the
// scalars) and "RGBAFloat" (float, premultiplied by nothing: colour over the background); on the
// other ranks an empty image with the same whole extent. Field data holds the timing table: for
// each metric of TimingMetricNames() one double per rank, for each phase its CPU time per rank
// and its load imbalance T_slowest / mean(T) (paper 5.4), and each rank's peak resident memory.

#include "hvrFiltersModule.h"

#include "hvr/VirtualRanks.h"

#include <vtkImageAlgorithm.h>

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace hvr
{
struct Camera;
struct Image;
struct RankFigures;
struct SampleLattice;
struct TetMesh;
class TransferFunctionTable;
namespace device
{
class Invoker;
}
}

class vtkImageData;

class vtkCamera;
class vtkColorTransferFunction;
class vtkFloatArray;
class vtkMultiProcessController;
class vtkPiecewiseFunction;

class HVRFILTERS_EXPORT vtkHybridVolumeRenderer : public vtkImageAlgorithm
{
public:
  static vtkHybridVolumeRenderer* New();
  vtkTypeMacro(vtkHybridVolumeRenderer, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Numbered as hvr::RenderMode.
  enum Modes
  {
    OBJECT_ORDER = 0,
    IMAGE_ORDER = 1,
    HYBRID = 2
  };
  enum CameraModes
  {
    CAMERA_EXPLICIT = 0,
    CAMERA_ZOOM_OUT = 1,
    CAMERA_MID_ZOOM = 2,
    CAMERA_ZOOM_IN = 3,
    CAMERA_INSIDE = 4
  };
  enum Devices
  {
    DEVICE_TBB = 0,
    DEVICE_SERIAL = 1
  };
  /// After PIECES, numbered as hvr::Decomposition plus one.
  enum Decompositions
  {
    DECOMPOSITION_PIECES = 0,
    DECOMPOSITION_CONTIGUOUS = 1,
    DECOMPOSITION_ROUND_ROBIN = 2,
    DECOMPOSITION_SPATIAL = 3,
    DECOMPOSITION_RANDOM = 4
  };

  ///@{
  /// Object order, image order or hybrid (default HYBRID).
  vtkSetClampMacro(Mode, int, OBJECT_ORDER, HYBRID);
  vtkGetMacro(Mode, int);
  ///@}

  ///@{
  /// Cells with fewer estimated samples are small (object order); used in HYBRID mode. Default
  /// 0: chosen for each frame by a cost model fed by the assessment (hvr/ThresholdModel.h), the
  /// same on every rank; the figure SmallCellThreshold gives the choice. Values between 0 and 1
  /// count as 1.
  vtkSetClampMacro(SmallCellThreshold, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(SmallCellThreshold, double);
  ///@}

  ///@{
  /// Depth samples along every ray, over the depth range of the data's bounds, from 1 to
  /// 100000 (a value outside is an error of the render, not clamped). Default 1000.
  vtkSetMacro(SamplesPerRay, int);
  vtkGetMacro(SamplesPerRay, int);
  ///@}

  enum IntegrationModes
  {
    INTEGRATION_SAMPLED = 0,
    INTEGRATION_EXACT = 1
  };

  ///@{
  /// INTEGRATION_SAMPLED (default): the ray is sampled SamplesPerRay times over the data's depth
  /// range. INTEGRATION_EXACT: every ray segment through a tetrahedron is integrated exactly
  /// (hvr/IntegrateCells.h), whatever SamplesPerRay says; docs/accuracy.md compares their error
  /// and time.
  vtkSetClampMacro(IntegrationMode, int, INTEGRATION_SAMPLED, INTEGRATION_EXACT);
  vtkGetMacro(IntegrationMode, int);
  ///@}

  ///@{
  /// An error target instead of a sample count: the RMSE over the R, G and B of the visible
  /// pixels that a frame may have against the exact image, in colour units (1/255 = one 8-bit
  /// step). With a positive target and INTEGRATION_SAMPLED, each frame chooses its samples per
  /// ray from pilot renders of itself (hvr/ErrorEstimate.h), or integrates exactly where that is
  /// estimated faster or the target is beyond sampling's reach, and SamplesPerRay is not used.
  /// The output's field data says what the frame chose: EstimatedError, SamplesPerRayUsed,
  /// IntegrationModeUsed, ErrorEstimateSeconds (the pilots' time, on top of the frame's) and
  /// ErrorEstimatePilots. Default 0: SamplesPerRay decides.
  vtkSetClampMacro(ErrorTarget, double, 0.0, 1.0);
  vtkGetMacro(ErrorTarget, double);
  ///@}

  enum EarlyRayTerminationModes
  {
    EARLY_RAY_TERMINATION_OFF = 0,
    EARLY_RAY_TERMINATION_ON = 1,
    EARLY_RAY_TERMINATION_AUTO = 2
  };

  ///@{
  /// Early ray termination: a ray stops once the opacity along it passes 1 - 1e-4, so opaque
  /// data costs less. The image then differs from the full one by at most 1e-4 in each channel
  /// (hvr/SampleCells.h). Applies to both integration modes. EARLY_RAY_TERMINATION_AUTO
  /// (default): on for a frame where some ray can reach that opacity (the transfer function's
  /// largest extinction over the longest ray through the data's depth range,
  /// hvr::SomeRayCanTerminate), off otherwise, so a transparent scene renders as with it off,
  /// bit for bit. ON and OFF force it; On() and Off() set them, as for the boolean it was. The
  /// output's field data EarlyRayTerminationUsed says what the frame did (0 or 1).
  vtkSetClampMacro(
    EarlyRayTermination, int, EARLY_RAY_TERMINATION_OFF, EARLY_RAY_TERMINATION_AUTO);
  vtkGetMacro(EarlyRayTermination, int);
  vtkBooleanMacro(EarlyRayTermination, int);
  ///@}

  ///@{
  /// Gradient-based Blinn-Phong shading (hvr/Shading.h), as ParaView's volume representation's
  /// Shade, Ambient, Diffuse, Specular and SpecularPower: each sample's colour c becomes
  /// (Ambient + Diffuse sum |N.L|) c + Specular sum max(N.H, 0)^SpecularPower over the lights,
  /// with N the cell's scalar gradient direction (two-sided). UseLightKit on: ParaView's default
  /// light kit (vtkLightKit's defaults); off: one white headlight of intensity 1. Applies to both
  /// integration modes. Defaults: Shade off, Ambient 0, Diffuse 1, Specular 0, SpecularPower
  /// 100, UseLightKit on (ParaView's defaults).
  vtkSetMacro(Shade, bool);
  vtkGetMacro(Shade, bool);
  vtkBooleanMacro(Shade, bool);
  vtkSetClampMacro(Ambient, double, 0.0, 1.0);
  vtkGetMacro(Ambient, double);
  vtkSetClampMacro(Diffuse, double, 0.0, 1.0);
  vtkGetMacro(Diffuse, double);
  vtkSetClampMacro(Specular, double, 0.0, 1.0);
  vtkGetMacro(Specular, double);
  vtkSetClampMacro(SpecularPower, double, 0.0, 128.0);
  vtkGetMacro(SpecularPower, double);
  vtkSetMacro(UseLightKit, bool);
  vtkGetMacro(UseLightKit, bool);
  vtkBooleanMacro(UseLightKit, bool);
  ///@}

  ///@{
  /// Output image size in pixels. Default 512 x 512.
  vtkSetVector2Macro(ImageSize, int);
  vtkGetVector2Macro(ImageSize, int);
  ///@}

  ///@{
  /// CAMERA_EXPLICIT uses the camera values below; the others are the paper's presets computed
  /// from the data bounds. Default CAMERA_MID_ZOOM.
  vtkSetClampMacro(CameraMode, int, CAMERA_EXPLICIT, CAMERA_INSIDE);
  vtkGetMacro(CameraMode, int);
  ///@}

  ///@{
  /// The explicit camera. Defaults: position (0, 0, 1), focal point (0, 0, 0), view up (0, 1, 0),
  /// view angle 30 degrees (vertical, as vtkCamera).
  vtkSetVector3Macro(CameraPosition, double);
  vtkGetVector3Macro(CameraPosition, double);
  vtkSetVector3Macro(CameraFocalPoint, double);
  vtkGetVector3Macro(CameraFocalPoint, double);
  vtkSetVector3Macro(CameraViewUp, double);
  vtkGetVector3Macro(CameraViewUp, double);
  vtkSetMacro(CameraViewAngle, double); // outside [0.01, 179]: an error of the render
  vtkGetMacro(CameraViewAngle, double);
  ///@}

  /// Copies a vtkCamera's position, focal point, view up and view angle and switches to
  /// CAMERA_EXPLICIT.
  void SetCamera(vtkCamera* camera);

  ///@{
  /// The transfer function, as VTK's volume mappers take it. When null (default), the colour map
  /// is ColorMapPresetFile's or ParaView's Cool to Warm, and the opacity is OpacityPreset's.
  virtual void SetColorTransferFunction(vtkColorTransferFunction*);
  vtkGetObjectMacro(ColorTransferFunction, vtkColorTransferFunction);
  virtual void SetScalarOpacity(vtkPiecewiseFunction*);
  vtkGetObjectMacro(ScalarOpacity, vtkPiecewiseFunction);
  ///@}

  ///@{
  /// One of the paper's opacity settings, 0 almost transparent .. 4 nearly opaque. Default 2
  /// (middle).
  vtkSetClampMacro(OpacityPreset, int, 0, 4);
  vtkGetMacro(OpacityPreset, int);
  ///@}

  ///@{
  /// A ParaView colour-map preset JSON file (Export preset), stretched to the data range. Default
  /// empty (none).
  vtkSetStdStringFromCharMacro(ColorMapPresetFile);
  vtkGetCharFromStdStringMacro(ColorMapPresetFile);
  ///@}

  ///@{
  /// Opacities hold for this sample spacing, as vtkVolumeProperty's ScalarOpacityUnitDistance.
  /// Default 0: automatic, the data bounds' diagonal / 500.
  vtkSetClampMacro(OpacityUnitDistance, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(OpacityUnitDistance, double);
  ///@}

  ///@{
  /// Device adapter of the kernels (default DEVICE_TBB) and its thread count (default 0: all).
  vtkSetClampMacro(Device, int, DEVICE_TBB, DEVICE_SERIAL);
  vtkGetMacro(Device, int);
  vtkSetClampMacro(NumberOfThreads, int, 0, 4096);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /// Background colour and opacity behind the volume. Default (0, 0, 0, 0): transparent, so that
  /// the image is the volume alone (hvr-render's command line keeps opaque black).
  vtkSetVector4Macro(Background, double);
  vtkGetVector4Macro(Background, double);
  ///@}

  ///@{
  /// Where rays end, to composite with opaque geometry: one view depth (distance along the view
  /// direction) per pixel of ImageSize, rows from the bottom; +infinity where nothing is opaque.
  /// Every ray ends at the nearest of all ranks' depths (one reduction), its last sample the
  /// last one strictly in front. Default none: every ray runs through the data.
  virtual void SetRayEndDepths(vtkFloatArray*);
  vtkGetObjectMacro(RayEndDepths, vtkFloatArray);
  ///@}

  ///@{
  /// How the ranks share the input. DECOMPOSITION_PIECES (default): each rank's input is its own
  /// piece, as a parallel pipeline gives it. The others: every rank's input is the whole data
  /// set, and each rank converts only its share of the tetrahedra (paper 3.2.1): contiguous
  /// index ranges, round-robin, slabs of the bounds by centroid, or a pseudo-random rank each.
  /// No rank ever holds more than its share of the tetrahedra.
  vtkSetClampMacro(Decomposition, int, DECOMPOSITION_PIECES, DECOMPOSITION_RANDOM);
  vtkGetMacro(Decomposition, int);
  ///@}

  enum TileSizings
  {
    TILES_EQUAL = 0,
    TILES_BY_WORK = 1
  };

  ///@{
  /// How the image is cut into one tile per rank for image order and compositing.
  /// TILES_BY_WORK (default): for each frame, tiles of about equal estimated work, and less of
  /// it for the ranks with more object-order work of their own (hvr/TileWork.h), so the ranks
  /// finish together where the picture covers the image unevenly. TILES_EQUAL: equal
  /// rectangles, as in the paper (section 3.3.1). The image is the same either way.
  vtkSetClampMacro(TileSizing, int, TILES_EQUAL, TILES_BY_WORK);
  vtkGetMacro(TileSizing, int);
  ///@}

  ///@{
  /// With DECOMPOSITION_PIECES: the input already is this rank's piece (as a render view hands a
  /// mapper its data), so the whole of it is asked for rather than piece r of its extent.
  /// Default off.
  vtkSetMacro(InputIsLocalPiece, bool);
  vtkGetMacro(InputIsLocalPiece, bool);
  ///@}

  ///@{
  /// Renders as this many virtual ranks in one process: the phases, the exchange and every count
  /// of an MPI job of that many ranks, run one rank after another (hvr::VirtualRanks). The whole
  /// input is split among them by Decomposition (contiguous when PIECES). Default 0: the
  /// controller's ranks. Needs a single-process controller.
  vtkSetClampMacro(VirtualRanks, int, 0, 65536);
  vtkGetMacro(VirtualRanks, int);
  ///@}

  enum ExchangeRoutings
  {
    EXCHANGE_AUTO = 0,
    EXCHANGE_DIRECT = 1,
    EXCHANGE_PER_NODE = 2
  };

  ///@{
  /// How the exchange goes between the ranks (hvr/NodeExchange.h). EXCHANGE_AUTO (default): through
  /// the nodes where there is more than one node and the message latency it saves outweighs the
  /// copies it adds, else directly. EXCHANGE_DIRECT: one message from each rank to each rank it
  /// has partial composites or cells for (paper 3.3.2). EXCHANGE_PER_NODE: within the node,
  /// between nodes, within the node. The image is the same either way.
  vtkSetClampMacro(Exchange, int, EXCHANGE_AUTO, EXCHANGE_PER_NODE);
  vtkGetMacro(Exchange, int);
  ///@}

  ///@{
  /// How many consecutive ranks share a node, for the exchange through the nodes. Default 0: the
  /// MPI ranks' shared-memory nodes (MPI_Comm_split_type), and for virtual ranks 12, the nodes of
  /// the scale model's machine (Edison). A value lets ranks on one machine act as several nodes.
  vtkSetClampMacro(RanksPerNode, int, 0, 65536);
  vtkGetMacro(RanksPerNode, int);
  ///@}

  ///@{
  /// How many virtual ranks run at once, each on one thread of its own with its kernels on that
  /// thread alone (hvr/PhaseTimer.h); the steps the ranks make together then run on one thread
  /// too, and each rank's CPU times are its thread's CPU time. The image and every count are the
  /// same for any value. Default 1: one rank after another, each on NumberOfThreads threads.
  vtkSetClampMacro(ConcurrentRanks, int, 1, 1024);
  vtkGetMacro(ConcurrentRanks, int);
  ///@}

  ///@{
  /// The memory each rank may use for the render's image, tiles and partial composites, in
  /// megabytes; a render estimated above it fails, on every rank, before allocating. Default 0:
  /// the memory available on the machine (MemAvailable).
  vtkSetClampMacro(MemoryLimit, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(MemoryLimit, double);
  ///@}

  ///@{
  /// The controller whose ranks share the work. Default: the global controller, or a single
  /// process when there is none.
  virtual void SetController(vtkMultiProcessController*);
  vtkGetObjectMacro(Controller, vtkMultiProcessController);
  ///@}

  /// Includes the transfer function's modification times, so editing the colour map or the
  /// opacity function (as ParaView's editor does) re-renders.
  vtkMTimeType GetMTime() override;

  /// After a render in one process: every message between two different ranks of its exchange
  /// (source, destination, exchange round, bytes), for a network model such as hvr-scale's.
  const std::vector<hvr::VirtualRanks::Message>& GetVirtualRankMessages() const
  {
    return this->VirtualRankMessages;
  }

  /// The names of the per-rank metrics in the output's field data, in their order.
  static const char* const* TimingMetricNames(int& count);

  /// Frees the tetrahedra kept from the latest render. A render keeps the tetrahedra it made of
  /// its input (with each rank's bounds and scalar range) and uses them again while the input,
  /// its array, Decomposition and the ranks stay the same; a render of anything else frees them
  /// first. The kept memory is what the render held at its peak for them.
  void ReleaseConvertedInput();

protected:
  vtkHybridVolumeRenderer();
  ~vtkHybridVolumeRenderer() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Mode = HYBRID;
  double SmallCellThreshold = 0.0;
  int SamplesPerRay = 1000;
  int IntegrationMode = INTEGRATION_SAMPLED;
  double ErrorTarget = 0.0;
  int EarlyRayTermination = EARLY_RAY_TERMINATION_AUTO;
  bool Shade = false;
  double Ambient = 0.0;
  double Diffuse = 1.0;
  double Specular = 0.0;
  double SpecularPower = 100.0;
  bool UseLightKit = true;
  int ImageSize[2] = { 512, 512 };
  int CameraMode = CAMERA_MID_ZOOM;
  double CameraPosition[3] = { 0, 0, 1 };
  double CameraFocalPoint[3] = { 0, 0, 0 };
  double CameraViewUp[3] = { 0, 1, 0 };
  double CameraViewAngle = 30.0;
  vtkColorTransferFunction* ColorTransferFunction = nullptr;
  vtkPiecewiseFunction* ScalarOpacity = nullptr;
  int OpacityPreset = 2;
  std::string ColorMapPresetFile;
  double OpacityUnitDistance = 0.0;
  int Device = DEVICE_TBB;
  int NumberOfThreads = 0;
  double Background[4] = { 0, 0, 0, 0 };
  int Decomposition = DECOMPOSITION_PIECES;
  int TileSizing = TILES_BY_WORK;
  int VirtualRanks = 0;
  int ConcurrentRanks = 1;
  int Exchange = EXCHANGE_AUTO;
  int RanksPerNode = 0;
  double MemoryLimit = 0.0;
  vtkFloatArray* RayEndDepths = nullptr;
  bool InputIsLocalPiece = false;
  vtkMultiProcessController* Controller = nullptr;
  std::vector<hvr::VirtualRanks::Message> VirtualRankMessages;

private:
  /// Throws hvr::Error when this rank's image and tiles are estimated above MemoryLimit (or the
  /// available memory); returns what the limit leaves for the cells' memory (0: no limit known).
  double CheckMemoryBudget(hvr::Ranks& ranks, int rank) const;

  /// What a frame renders with, and for an error target what it estimated.
  struct ErrorTargetChoice
  {
    int Samples = 0;
    int Integration = INTEGRATION_SAMPLED;
    double EstimatedError = std::numeric_limits<double>::quiet_NaN(); ///< NaN: no estimate
    double Seconds = 0; ///< the pilots' time
    int Pilots = 0;
    bool EarlyRayTermination = false; ///< what EarlyRayTermination gave for the frame
  };

  /// The pilot renders of hvr/ErrorEstimate.h and what they choose for ErrorTarget; the same on
  /// every rank. endRays gives a lattice its last samples before RayEndDepths.
  ErrorTargetChoice ChooseForErrorTarget(hvr::Ranks& ranks, const hvr::device::Invoker& invoker,
    const std::vector<hvr::TetMesh>& meshes, const hvr::Camera& camera, const double bounds[6],
    const hvr::TransferFunctionTable& table, double threshold, double cellMemory,
    const std::function<void(hvr::SampleLattice&, std::vector<int>&)>& endRays) const;

  /// Rank 0's output: the image, every rank's figures and the frame's accuracy in field data.
  void FillOutput(const hvr::Image& image, const std::vector<hvr::RankFigures>& all,
    const std::vector<double>& peaks, const ErrorTargetChoice& choice, vtkImageData* output);

  struct ConvertedInput;
  std::unique_ptr<ConvertedInput> Converted; ///< the latest render's tetrahedra

  vtkHybridVolumeRenderer(const vtkHybridVolumeRenderer&) = delete;
  void operator=(const vtkHybridVolumeRenderer&) = delete;
};
