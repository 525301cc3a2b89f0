// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Shared by the filter tests: the real data sets, the filter run, image comparison.

#include "hvrDataSetToTetrahedra.h"
#include "hvrInput.h"
#include "vtkHybridVolumeRenderer.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkMultiProcessController.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>

#include <cmath>
#include <string>
#include <vector>

namespace hvr
{
namespace test
{

inline std::string DataDirectory()
{
  return HVR_DATA_DIR;
}

/// The MRI head, subsampled by stride, as image data.
inline vtkSmartPointer<vtkDataObject> MriHead(int stride)
{
  return ReadInput("", DataDirectory(), stride, 0, 1);
}

inline vtkSmartPointer<vtkDataObject> FireRoom()
{
  return ReadInput(DataDirectory() + "/fire_ug.vtu", DataDirectory(), 1, 0, 1);
}

struct Rendered
{
  bool Ok = false;
  std::string Error;
  std::vector<float> Rgba;
  vtkSmartPointer<vtkFieldData> Figures;
  double Figure(const char* name, int rank = 0) const
  {
    return vtkDoubleArray::SafeDownCast(this->Figures->GetArray(name))->GetValue(rank);
  }
  std::vector<double> PerRank(const char* name) const
  {
    auto* a = vtkDoubleArray::SafeDownCast(this->Figures->GetArray(name));
    std::vector<double> values;
    for (vtkIdType i = 0; a && i < a->GetNumberOfValues(); ++i)
      values.push_back(a->GetValue(i));
    return values;
  }
  double Sum(const char* name) const
  {
    auto* a = vtkDoubleArray::SafeDownCast(this->Figures->GetArray(name));
    double s = 0;
    for (vtkIdType i = 0; i < a->GetNumberOfValues(); ++i)
      s += a->GetValue(i);
    return s;
  }
};

struct Settings
{
  int Mode = vtkHybridVolumeRenderer::HYBRID;
  double Threshold = 64;
  int Width = 96, Height = 80, SamplesPerRay = 200;
  int Camera = vtkHybridVolumeRenderer::CAMERA_MID_ZOOM;
  int Device = vtkHybridVolumeRenderer::DEVICE_TBB;
  int Opacity = 3;
  double ConstantOpacity = 0; ///< > 0: this opacity everywhere instead of the preset ramp
  std::string Array;
  int Decomposition = vtkHybridVolumeRenderer::DECOMPOSITION_PIECES;
  int VirtualRanks = 0;
  int ConcurrentRanks = 1; ///< virtual ranks that run at once
  /// Off: these tests compare full renders of independent paths (modes, ranks, devices,
  /// refinements) sample for sample, which early ray termination, each rank stopping on its own
  /// cells, would blur by up to 1e-4. The filter's default, Auto, has tests of its own
  /// (EarlyRayTermination.Filter*).
  int EarlyRayTermination = vtkHybridVolumeRenderer::EARLY_RAY_TERMINATION_OFF;
  int TileSizing = vtkHybridVolumeRenderer::TILES_BY_WORK;
  int Exchange = vtkHybridVolumeRenderer::EXCHANGE_AUTO;
  int RanksPerNode = 0; ///< 0: the machine's nodes (MPI), 12 (virtual ranks)
};

inline void ErrorToString(vtkObject*, unsigned long, void* self, void* data)
{
  if (data)
    *static_cast<std::string*>(self) = static_cast<const char*>(data);
}

/// Runs the given filter on data with the settings (every rank of its controller must call it).
inline Rendered RunFilter(vtkHybridVolumeRenderer* filter, vtkDataObject* data, const Settings& s)
{
  filter->SetInputData(data);
  filter->SetMode(s.Mode);
  filter->SetSmallCellThreshold(s.Threshold);
  filter->SetImageSize(s.Width, s.Height);
  filter->SetSamplesPerRay(s.SamplesPerRay);
  filter->SetCameraMode(s.Camera);
  filter->SetDevice(s.Device);
  filter->SetOpacityPreset(s.Opacity);
  filter->SetDecomposition(s.Decomposition);
  filter->SetVirtualRanks(s.VirtualRanks);
  filter->SetConcurrentRanks(s.ConcurrentRanks);
  filter->SetEarlyRayTermination(s.EarlyRayTermination);
  filter->SetTileSizing(s.TileSizing);
  filter->SetExchange(s.Exchange);
  filter->SetRanksPerNode(s.RanksPerNode);
  vtkNew<vtkPiecewiseFunction> constant;
  if (s.ConstantOpacity > 0)
  {
    constant->AddPoint(-1e30, s.ConstantOpacity);
    constant->AddPoint(1e30, s.ConstantOpacity);
    filter->SetScalarOpacity(constant);
  }
  if (!s.Array.empty())
    filter->SetInputArrayToProcess(
      0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS_THEN_CELLS, s.Array.c_str());
  Rendered r;
  vtkNew<vtkCallbackCommand> onError;
  onError->SetCallback(&ErrorToString);
  onError->SetClientData(&r.Error);
  const unsigned long observer = filter->AddObserver(vtkCommand::ErrorEvent, onError);
  r.Ok = filter->GetExecutive()->Update() != 0;
  filter->RemoveObserver(observer);
  vtkImageData* image = filter->GetOutput();
  if (r.Ok && image->GetNumberOfPoints() > 0)
  {
    vtkDataArray* rgba = image->GetPointData()->GetArray("RGBAFloat");
    r.Rgba.resize(rgba->GetNumberOfValues());
    for (vtkIdType i = 0; i < rgba->GetNumberOfValues(); ++i)
      r.Rgba[i] = float(rgba->GetComponent(i / 4, int(i % 4)));
    // A copy: a filter that renders again may refill its output's.
    r.Figures = vtkSmartPointer<vtkFieldData>::New();
    r.Figures->DeepCopy(image->GetFieldData());
  }
  return r;
}

/// Runs a new filter on data with the global controller (every rank must call it).
inline Rendered RunFilter(
  vtkDataObject* data, const Settings& s, vtkMultiProcessController* controller = nullptr)
{
  vtkNew<vtkHybridVolumeRenderer> filter;
  if (controller)
    filter->SetController(controller);
  return RunFilter(filter, data, s);
}

inline double MaxDifference(const std::vector<float>& a, const std::vector<float>& b)
{
  if (a.size() != b.size() || a.empty())
    return HUGE_VAL;
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, double(std::fabs(a[i] - b[i])));
  return worst;
}

inline double Total(const std::vector<float>& a)
{
  double s = 0;
  for (float v : a)
    s += v;
  return s;
}

} // namespace test
} // namespace hvr
