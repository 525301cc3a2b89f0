// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The in situ adaptor: a simulation hands each rank's piece of its mesh to ParaView Catalyst
// (vtkCPProcessor, ParaView 5.11's Catalyst) every step, and HVR renders it. Two kinds of
// pipeline, one or both at once:
//  - the C++ pipeline (vtkHVRCatalystPipeline, no Python needed), configured through
//    CxxRenderer() with the filter's own setters;
//  - Catalyst Python scripts (version 1 or 2) that load HVRPlugin and use its
//    HybridVolumeRenderer proxy (examples/catalyst/hvr_catalyst.py).
// The piece is passed as it is: build it on the simulation's own arrays (vtkDoubleArray's
// SetArray, vtkCellArray's SetData) and nothing is copied on the way to the filter.
//
//   hvr::catalyst::Options options;           // MPI_Init has been called
//   std::string error;
//   if (!hvr::catalyst::Initialize(options, error)) ...
//   hvr::catalyst::CxxRenderer()->SetImageSize(800, 600);
//   for (step ...) hvr::catalyst::Execute(piece, time, step, step == last);
//   hvr::catalyst::Finalize();                // before MPI_Finalize

#include <string>
#include <vector>

class vtkDataObject;
class vtkHVRCatalystPipeline;
class vtkHybridVolumeRenderer;

namespace hvr
{
namespace catalyst
{

struct Options
{
  bool CxxPipeline = true;                   ///< add the C++ pipeline
  int OutputEvery = 1;                       ///< C++ pipeline: render every N steps
  std::string ImagePattern = "hvr_%06d.png"; ///< C++ pipeline: PNG name, printf of the step
  std::string RawPattern;                    ///< C++ pipeline: float RGBA name (empty: none)
  std::vector<std::string> PythonScripts;    ///< Catalyst Python scripts to add
};

/// Starts Catalyst on MPI_COMM_WORLD and adds the pipelines. On failure (a script that does not
/// load, Python pipelines without Python support) returns false with a message in error, on every
/// rank alike.
bool Initialize(const Options& options, std::string& error);

/// The C++ pipeline's renderer, to configure; null without the C++ pipeline.
vtkHybridVolumeRenderer* CxxRenderer();

/// The C++ pipeline, for its figures (GetLastRenderSeconds); null without it.
vtkHVRCatalystPipeline* CxxPipeline();

/// Offers this rank's piece (any vtkDataSet or composite HVR renders; may be empty) at a step.
/// The pipelines say whether they want this step; lastStep forces output. Every rank calls it.
/// Returns whether any pipeline ran.
bool Execute(vtkDataObject* piece, double time, long step, bool lastStep);

/// Finalizes Catalyst. Call before MPI_Finalize.
void Finalize();

} // namespace catalyst
} // namespace hvr
