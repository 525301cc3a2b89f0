// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The exchange phase (paper 3.3): each rank packs, for every rank, the partial composites of the
// pixels that rank's tile holds and the large cells whose footprint overlaps that tile; a direct
// send moves them (Ranks::Exchange); each rank unpacks what it received: the partial composites
// as they are, the large cells as a mesh of their own, four points a tetrahedron.

#include "ImageTiling.h"
#include "PhaseTimer.h"
#include "RankWork.h"
#include "SampleLattice.h"
#include "device/Device.h"

#include <vector>

namespace hvr
{

/// A large cell on the wire: its four points and their scalars.
struct LargeCellRecord
{
  double Points[12];
  float Scalars[4];
};

/// Phase 3 for every local rank: work[i].Partials becomes the partial composites every rank
/// sent for rank i's tile, in source-rank order, and work[i].ReceivedCells the large cells
/// that overlap it. Frees the ranks' cell assessments and cell lists.
void ExchangePartialsAndLargeCells(const device::Invoker& invoker, Ranks& ranks, PhaseTimer& timer,
  const ImageTiling& tiling, const SampleLattice& lattice, const std::vector<TetMesh>& meshes,
  std::vector<RankWork>& work);

} // namespace hvr
