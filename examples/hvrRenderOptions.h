// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The options hvr-render and hvr-scale share: what to render and how, parsed from the command
// line and set on the filter, and the input read the way both read it.

#include "vtkHybridVolumeRenderer.h"

#include <functional>
#include <string>
#include <vector>

namespace hvr
{

struct RenderOptions
{
  std::string Input, Array, Output = "hvr.png", OutputRaw, Timings, TransferFunction = "middle";
  std::string Camera = "mid-zoom", Mode = "hybrid", Device = "tbb", Decomposition = "contiguous";
  std::string Integration = "sampled";
  std::string Tiles = "work"; ///< --tiles equal|work (hvr::ParseTileSizing)
  std::string Exchange = "auto"; ///< --exchange auto|direct|per-node (hvr::ParseExchangeRouting)
  /// --ranks-per-node R: consecutive ranks sharing a node; 0: the MPI ranks' own nodes, or the
  /// scale model's 12 for virtual ranks
  int RanksPerNode = 0;
  int Stride = 5, SamplesPerRay = 1000, Width = 512, Height = 512, Threads = 0, VirtualRanks = 0;
  int Refine = 0; ///< times the input's tetrahedra are each cut into 8 (hvrRefine.h)
  /// --concurrent-ranks N: virtual ranks run at once, one thread each; 0: the program's default
  /// (1 for hvr-render, the machine's cores for hvr-scale)
  int ConcurrentRanks = 0;
  double Threshold = 0, UnitDistance = 0; ///< Threshold 0: automatic
  double ErrorTarget = 0; ///< RMSE in colour units (1/255: one 8-bit step); 0: SamplesPerRay
  double MemoryLimit = 0;                 ///< megabytes a rank may use; 0: the available memory
  double Background[4] = { 0, 0, 0, 1 };
  /// --early-termination auto|on|off, as vtkHybridVolumeRenderer's EarlyRayTermination
  int EarlyRayTermination = vtkHybridVolumeRenderer::EARLY_RAY_TERMINATION_AUTO;
  bool Shading = false;             ///< --shading on|off
  std::string Lights = "kit";       ///< --lights kit|headlight
  double Ambient = 0, Diffuse = 1, Specular = 0, SpecularPower = 100; ///< ParaView's defaults
  bool Quiet = false, Help = false;
};

/// Takes an option the shared parser does not know: returns false when it does not know it either.
/// i is the option's index; the handler moves it past any value it takes.
using ExtraOption = std::function<bool(const std::string& option, int& i)>;

/// Parses argv; throws hvr::Error naming an unknown option or a bad value.
RenderOptions ParseRenderOptions(int argc, char* argv[], const ExtraOption& extra = nullptr);

/// Sets every option on the filter; throws hvr::Error on a value out of range.
void Configure(vtkHybridVolumeRenderer* filter, const RenderOptions& o);

/// Reads the input the options name into the filter, and sets how the ranks share it: a .pvtu
/// under mpiexec gives each rank its piece; any other input is read whole by every rank, and the
/// filter converts only this rank's share of it, by the options' decomposition.
void SetInput(vtkHybridVolumeRenderer* filter, const RenderOptions& o, int rank, int ranks);

} // namespace hvr
