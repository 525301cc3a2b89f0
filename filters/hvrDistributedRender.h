// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The paper's pipeline over the ranks of a controller, one short function over its phases:
// assess, object-order sampling (small cells), exchange (direct send of partial composites and
// large cells to the tile owners), image-order sampling (large cells, over the own tile),
// compositing (the own tile), gather (tiles to rank 0). Only the exchange and the gather talk to
// other ranks; barriers before them keep one rank's waiting out of another phase's time, so
// every phase time is non-idle time (paper 5.4).

#include "hvrFiltersModule.h"

#include "hvr/RenderPipeline.h"

#include <array>

class vtkMultiProcessController;

namespace hvr
{

/// The per-rank figures, in the order of DistributedFigures::Names.
struct HVRFILTERS_EXPORT DistributedFigures
{
  enum Metric
  {
    AssessSeconds,
    ObjectOrderSamplingSeconds,
    PartialCompositeSeconds,
    ExchangeSeconds,
    ImageOrderSamplingSeconds,
    CompositingSeconds,
    GatherSeconds,
    TotalSeconds,
    SmallCells,
    LargeCells,
    CulledCells,
    ReceivedCells,
    LargeCellsSent,
    Samples,
    PartialCompositesProduced,
    PartialCompositesSent,
    PartialCompositesReceived,
    BytesSent,
    BytesReceived,
    Count
  };
  static constexpr int PhaseCount = TotalSeconds + 1; ///< the metrics that are times
  static const char* const Names[Count];

  std::array<double, Count> Values{};
};

/// Renders the ranks' meshes into one image on rank 0 (other ranks get an empty Image).
/// figures receives this rank's figures; allFigures, on rank 0, every rank's, rank after rank.
HVRFILTERS_EXPORT Image RenderDistributed(vtkMultiProcessController* controller,
  const device::Invoker& invoker, const TetMesh& mesh, const SampleLattice& lattice,
  const TransferFunctionTable& table, double threshold, const float background[4],
  DistributedFigures& figures, std::vector<DistributedFigures>& allFigures,
  const ProgressCallback& progress = nullptr);

/// Load imbalance of one metric over the ranks: slowest / mean (1 when all are idle).
HVRFILTERS_EXPORT double LoadImbalance(
  const std::vector<DistributedFigures>& all, DistributedFigures::Metric metric);

} // namespace hvr
