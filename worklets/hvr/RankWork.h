// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// What one rank carries from phase to phase of the pipeline (Render.h). Each phase frees what
// the later ones no longer need, so a rank's memory stays that of its share.

#include "AssessCells.h"
#include "PartialComposite.h"
#include "SampleCells.h"
#include "Ranks.h"
#include "TetMesh.h"

#include <cstdint>
#include <vector>

namespace hvr
{

struct RankWork
{
  CellAssessment Assessment;             ///< of the rank's own cells (phase 1)
  std::vector<std::uint32_t> Small, Large; ///< ids of its small and large cells (phase 1)
  /// The partial composites of its small cells (phase 2); after the exchange, those of every
  /// rank for the pixels of its tile, then with those of its large cells (phase 4).
  std::vector<PartialComposite> Partials;
  TetMeshData ReceivedCells;      ///< the large cells that overlap its tile (phase 3)
  /// Phase 3 on a single rank: the rank kept its large cells (Large, with Assessment) instead of
  /// sending them to itself, and ReceivedCells is empty; phase 4 samples them in its own mesh.
  bool KeptLargeCells = false;
  SamplingCounters ObjectOrder;   ///< phase 2
  SamplingCounters ImageOrder;    ///< phase 4
  ExchangeCounters PartialExchange, CellExchange; ///< phase 3
};

} // namespace hvr
