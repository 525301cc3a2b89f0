// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "hvrRenderOptions.h"

#include "hvrCommandLine.h"
#include "hvrInput.h"
#include "hvrRefine.h"
#include "vtkHybridVolumeRenderer.h"

#include "hvr/Decomposition.h"
#include "hvr/Error.h"
#include "hvr/Render.h"
#include "hvr/SampleLattice.h"
#include "hvr/TransferFunction.h"

#include <vtkDataObject.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#ifndef HVR_DATA_DIR
#define HVR_DATA_DIR ".cache/data"
#endif

namespace hvr
{

RenderOptions ParseRenderOptions(int argc, char* argv[], const ExtraOption& extra)
{
  RenderOptions o;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    auto value = [&] { return commandline::Value(argc, argv, i); };
    if (a == "--help" || a == "-h")
      o.Help = true;
    else if (a == "--input")
      o.Input = value();
    else if (a == "--mri-stride")
      o.Stride = commandline::Integer(value(), a);
    else if (a == "--array")
      o.Array = value();
    else if (a == "--mode")
      o.Mode = value();
    else if (a == "--threshold")
    {
      const std::string v = value();
      o.Threshold = (v == "inf" || v == "infinite") ? HUGE_VAL
        : v == "auto"                                ? 0.0
                                                     : commandline::Numbers(v, a).at(0);
    }
    else if (a == "--samples-per-ray")
      o.SamplesPerRay = commandline::Integer(value(), a);
    else if (a == "--integration")
      o.Integration = value();
    else if (a == "--error")
      o.ErrorTarget = commandline::Fraction(value(), a);
    else if (a == "--early-termination")
    {
      const std::string v = value();
      if (v != "auto" && v != "on" && v != "off")
        throw std::runtime_error(a + " takes auto, on or off, not '" + v + "'");
      o.EarlyRayTermination = v == "auto" ? vtkHybridVolumeRenderer::EARLY_RAY_TERMINATION_AUTO
        : v == "on"                       ? vtkHybridVolumeRenderer::EARLY_RAY_TERMINATION_ON
                                          : vtkHybridVolumeRenderer::EARLY_RAY_TERMINATION_OFF;
    }
    else if (a == "--shading")
      o.Shading = commandline::OnOff(value(), a);
    else if (a == "--lights")
      o.Lights = value();
    else if (a == "--ambient")
      o.Ambient = commandline::Numbers(value(), a).at(0);
    else if (a == "--diffuse")
      o.Diffuse = commandline::Numbers(value(), a).at(0);
    else if (a == "--specular")
      o.Specular = commandline::Numbers(value(), a).at(0);
    else if (a == "--specular-power")
      o.SpecularPower = commandline::Numbers(value(), a).at(0);
    else if (a == "--size")
      commandline::Size(value(), a, o.Width, o.Height);
    else if (a == "--camera")
      o.Camera = value();
    else if (a == "--tf")
      o.TransferFunction = value();
    else if (a == "--unit-distance")
      o.UnitDistance = commandline::Numbers(value(), a).at(0);
    else if (a == "--background")
    {
      const auto v = commandline::Numbers(value(), a);
      if (v.size() != 4)
        throw Error("--background takes r,g,b,a");
      std::copy(v.begin(), v.end(), o.Background);
    }
    else if (a == "--device")
      o.Device = value();
    else if (a == "--threads")
      o.Threads = commandline::Integer(value(), a);
    else if (a == "--decomposition")
      o.Decomposition = value();
    else if (a == "--tiles")
      o.Tiles = value();
    else if (a == "--exchange")
      o.Exchange = value();
    else if (a == "--ranks-per-node")
      o.RanksPerNode = commandline::Integer(value(), a, 1);
    else if (a == "--refine")
      o.Refine = commandline::Integer(value(), a, 0);
    else if (a == "--virtual-ranks")
      o.VirtualRanks = commandline::Integer(value(), a);
    else if (a == "--concurrent-ranks")
      o.ConcurrentRanks = commandline::Integer(value(), a, 1);
    else if (a == "--output")
      o.Output = value();
    else if (a == "--output-raw")
      o.OutputRaw = value();
    else if (a == "--timings")
      o.Timings = value();
    else if (a == "--memory-limit")
      o.MemoryLimit = commandline::Numbers(value(), a).at(0);
    else if (a == "--quiet")
      o.Quiet = true;
    else if (!extra || !extra(a, i))
      throw Error("unknown option '" + a + "' (see --help)");
  }
  return o;
}

void Configure(vtkHybridVolumeRenderer* filter, const RenderOptions& o)
{
  filter->SetMode(int(ParseRenderMode(o.Mode)));
  if (!(o.Threshold >= 1.0) && o.Threshold != 0.0)
    throw Error(
      "--threshold must be auto or at least 1 (1 = image order, inf = object order)");
  if (o.SamplesPerRay < 1)
    throw Error("--samples-per-ray must be at least 1");
  if (o.Width < 1 || o.Height < 1)
    throw Error("--size must be at least 1x1");
  if (o.Threads < 0)
    throw Error("--threads must be 0 (all cores) or more");
  filter->SetSmallCellThreshold(o.Threshold);
  filter->SetTileSizing(int(ParseTileSizing(o.Tiles.c_str())));
  const ExchangeRouting routing = ParseExchangeRouting(o.Exchange);
  filter->SetExchange(routing == ExchangeRouting::Direct ? vtkHybridVolumeRenderer::EXCHANGE_DIRECT
      : routing == ExchangeRouting::PerNode              ? vtkHybridVolumeRenderer::EXCHANGE_PER_NODE
                                                         : vtkHybridVolumeRenderer::EXCHANGE_AUTO);
  filter->SetRanksPerNode(o.RanksPerNode);
  filter->SetSamplesPerRay(o.SamplesPerRay);
  filter->SetIntegrationMode(int(ParseIntegrationMode(o.Integration)));
  if (!(o.ErrorTarget >= 0 && o.ErrorTarget < 1))
  {
    std::ostringstream text;
    text << "--error takes the RMSE a frame may have in colour units, above 0 and below 1 (for "
            "example 1/255, one 8-bit step), not "
         << o.ErrorTarget;
    throw Error(text.str());
  }
  if (o.ErrorTarget > 0 && ParseIntegrationMode(o.Integration) == IntegrationMode::Exact)
    throw Error("--error chooses the samples per ray of the sampled integration, and "
                "--integration exact has no sampling error; give one of them");
  filter->SetErrorTarget(o.ErrorTarget);
  filter->SetEarlyRayTermination(o.EarlyRayTermination);
  const std::pair<const char*, double> coefficients[4] = { { "--ambient", o.Ambient },
    { "--diffuse", o.Diffuse }, { "--specular", o.Specular },
    { "--specular-power", o.SpecularPower / 100.0 } };
  for (const auto& c : coefficients)
    if (!(c.second >= 0.0 && c.second <= 1.0))
      throw Error(std::string(c.first) + " must lie in [0, 1] ([0, 100] for --specular-power), "
        "as ParaView's Ambient, Diffuse, Specular and SpecularPower");
  filter->SetShade(o.Shading);
  filter->SetAmbient(o.Ambient);
  filter->SetDiffuse(o.Diffuse);
  filter->SetSpecular(o.Specular);
  filter->SetSpecularPower(o.SpecularPower);
  filter->SetUseLightKit(ParseLightingPreset(o.Lights) == LightingPreset::LightKit);
  filter->SetImageSize(o.Width, o.Height);
  if (o.Camera.find(',') != std::string::npos)
  {
    const auto v = commandline::Numbers(o.Camera, "--camera");
    if (v.size() != 9 && v.size() != 10)
      throw Error("--camera takes a preset or px,py,pz,fx,fy,fz,ux,uy,uz[,angle]");
    filter->SetCameraMode(vtkHybridVolumeRenderer::CAMERA_EXPLICIT);
    filter->SetCameraPosition(v[0], v[1], v[2]);
    filter->SetCameraFocalPoint(v[3], v[4], v[5]);
    filter->SetCameraViewUp(v[6], v[7], v[8]);
    if (v.size() == 10)
      filter->SetCameraViewAngle(v[9]);
  }
  else
    filter->SetCameraMode(
      vtkHybridVolumeRenderer::CAMERA_ZOOM_OUT + int(ParseCameraPreset(o.Camera)));
  const std::string& tf = o.TransferFunction;
  if (tf.size() > 5 && tf.compare(tf.size() - 5, 5, ".json") == 0)
    filter->SetColorMapPresetFile(tf.c_str());
  else
    filter->SetOpacityPreset(int(ParseOpacityPreset(tf)));
  if (o.UnitDistance < 0)
    throw Error("--unit-distance must be positive (or 0 for automatic)");
  filter->SetOpacityUnitDistance(o.UnitDistance);
  filter->SetBackground(o.Background);
  filter->SetDevice(device::ParseDeviceAdapter(o.Device) == device::DeviceAdapter::Serial
      ? vtkHybridVolumeRenderer::DEVICE_SERIAL
      : vtkHybridVolumeRenderer::DEVICE_TBB);
  filter->SetNumberOfThreads(o.Threads);
  if (o.VirtualRanks < 0 || o.VirtualRanks > 8192)
    throw Error("--virtual-ranks must be between 1 and 8192");
  filter->SetVirtualRanks(o.VirtualRanks);
  filter->SetConcurrentRanks(std::max(1, o.ConcurrentRanks));
  if (!(o.MemoryLimit >= 0))
    throw Error("--memory-limit takes megabytes, at least 0 (0: the available memory)");
  filter->SetMemoryLimit(o.MemoryLimit);
  if (!o.Array.empty())
    filter->SetInputArrayToProcess(
      0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS_THEN_CELLS, o.Array.c_str());
}


void SetInput(vtkHybridVolumeRenderer* filter, const RenderOptions& o, int rank, int ranks)
{
  const char* dataDir = std::getenv("HVR_DATA_DIR");
  const bool pieces = ranks > 1 && o.Input.size() > 5 &&
    o.Input.compare(o.Input.size() - 5, 5, ".pvtu") == 0;
  filter->SetDecomposition(pieces ? vtkHybridVolumeRenderer::DECOMPOSITION_PIECES
                                  : vtkHybridVolumeRenderer::DECOMPOSITION_CONTIGUOUS +
        int(ParseDecomposition(o.Decomposition)));
  vtkSmartPointer<vtkDataObject> data = ReadInput(
    o.Input, dataDir ? dataDir : HVR_DATA_DIR, o.Stride, pieces ? rank : 0, pieces ? ranks : 1);
  if (o.Refine > 0)
    data = RefinedGrid(data, o.Array, o.Refine);
  filter->SetInputData(data);
}

} // namespace hvr
