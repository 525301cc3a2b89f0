// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The paper's pipeline (Fig. 3) over any ranks (Ranks.h), one short function over its phases:
//   1. assess every cell: small, large or culled (AssessCells.h; with early ray termination and
//      Effects::OcclusionCulling, also those hidden behind the rank's own opaque front,
//      CullOccluded.h), and cut the image into tiles
//      (ImageTiling.h; sized by the estimated work, TileWork.h, unless equal tiles are asked);
//   2. object-order sampling of the small cells, into partial composites (SampleCells.h);
//   3. exchange: partial composites to their pixel's owner, large cells to every tile they
//      overlap (Exchange.h);
//   4. image-order sampling of the received large cells, over the own tile only (SampleCells.h);
//   5. composite the own tile (Composite.h);
//   6. gather the tiles on rank 0 (Gather.h).
// Only the exchange and the gather involve other ranks. The bookkeeping is the PhaseTimer's.

#include "Image.h"
#include "ImageTiling.h"
#include "PhaseTimer.h"
#include "Ranks.h"
#include "SampleCells.h"
#include "SampleLattice.h"
#include "TetMesh.h"
#include "TransferFunction.h"
#include "device/Device.h"

#include <string>
#include <vector>

namespace hvr
{

/// The three modes are three thresholds (paper Fig. 2).
enum class RenderMode
{
  ObjectOrder,
  ImageOrder,
  Hybrid
};

/// "object", "image" or "hybrid"; throws hvr::Error on anything else.
RenderMode ParseRenderMode(const std::string& name);

/// The threshold for a requested one: requested itself (at least 1) when positive, and 0 (chosen
/// for each frame by the cost model of ThresholdModel.h) when 0.
inline double RequestedSmallCellThreshold(double requested)
{
  return requested > 0 ? (requested > 1.0 ? requested : 1.0) : 0.0;
}

/// Object order: infinity; image order: 1; hybrid: the given threshold (0: chosen per frame).
double EffectiveThreshold(RenderMode mode, double threshold);

/// Renders the local ranks' meshes (meshes[local]) into one image on rank 0; other processes get
/// an empty image. figures receives, on rank 0, every rank's figures, rank after rank. threshold:
/// the small-cell threshold (at least 1), or 0 to choose it for this frame (ThresholdModel.h). A
/// rank's
/// failure in any phase (a bad mesh, an exception, std::bad_alloc) is agreed on before the next
/// collective: every rank then throws the same hvr::Error, naming the failing ranks. With
/// cellMemoryBytes > 0, a rank whose partial composites and large cells are estimated (from the
/// assessed footprints) above it fails before sampling. integration: sampled at the lattice's
/// planes, or exact per cell (IntegrateCells.h; the figures' Samples then count ray segments).
/// effects: the effects the frame calls for (SampleCells.h), all off by default. sizing: the
/// image tiles of image order are equal, or sized by the frame's estimated work (TileWork.h); the
/// image is the same either way. concurrentRanks: how many of the local ranks run at once, each
/// on one thread (PhaseTimer.h; 1: one after another, each on every thread of invoker); the
/// image and every count are the same either way.
Image Render(Ranks& ranks, const device::Invoker& invoker, const std::vector<TetMesh>& meshes,
  const SampleLattice& lattice, const TransferFunctionTable& table, double threshold,
  const float background[4], std::vector<RankFigures>& figures,
  const ProgressCallback& progress = nullptr, double cellMemoryBytes = 0,
  IntegrationMode integration = IntegrationMode::Sampled, const Effects& effects = Effects(),
  TileSizing sizing = TileSizing::ByWork, int concurrentRanks = 1);

} // namespace hvr
