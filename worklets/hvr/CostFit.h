// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The threshold model's costs (ThresholdCosts), fitted to what ranks measured. Every rank of
// every render is one observation: its CPU time in three groups of phases (one thread a rank,
// as the model prices a rank: one core), against the counts of its work, by non-negative least
// squares with a constant for each group (what a rank spends in it whatever its work):
//   sampling   = ObjectOrderSampling + ImageOrderSampling + PartialComposite +
//                EarlyRayTermination + Shading
//              ~ EstimatedSamples, SmallCells, SmallCellPixels, ReceivedCells;
//   exchange   = the exchange's own compute (packing and unpacking, its transfers left out)
//              ~ PartialCompositesSent, LargeCellsSent, ReceivedCells, PartialCompositesReceived;
//   compositing ~ the partial composites the rank composites, TilePixels.
// The model prices partial composites by the pixels of the small cells' footprints (one at most
// a pixel), so the per-item costs of the exchange and the compositing are scaled by the share of
// those pixels that gave a partial composite, summed over all the observations. The gather's
// pixel cost (PerGatheredPixel) is a transfer, priced by the network model, and kept as it is.

#include "PhaseTimer.h"
#include "ThresholdModel.h"

#include <string>
#include <vector>

namespace hvr
{

/// The c >= 0 minimising |X c - y|^2, X row-major with `columns` columns (at most 12), by the
/// best of the solutions of the normal equations on every subset of the columns whose solution
/// has no negative part: exact, and cheap for the few columns a cost fit has.
std::vector<double> NonNegativeLeastSquares(
  const std::vector<double>& x, const std::vector<double>& y, int columns);

/// One group's fit: the coefficient of each count (seconds a unit), the constant first.
struct PhaseGroupFit
{
  std::string Group;
  std::vector<std::string> Counts; ///< "constant" first
  std::vector<double> Coefficients;
  double Rows = 0, RelativeResidual = 0; ///< |X c - y| / |y|
};

struct CostFit
{
  ThresholdCosts Costs;
  std::vector<PhaseGroupFit> Groups; ///< sampling, exchange, compositing
  /// The partial composites made for every pixel of the small cells' footprints.
  double PartialsPerFootprintPixel = 0;
};

/// The three groups' counts for one rank's figures, in the order of PhaseGroupFit::Counts, and
/// its time in each group (y).
void CostFitRow(const RankFigures& f, int group, std::vector<double>& counts, double& seconds);

/// Fits the costs to the given ranks' figures (every rank of every render, pooled). Costs the
/// figures cannot tell are those of `base`.
CostFit FitThresholdCosts(const std::vector<RankFigures>& ranks, const ThresholdCosts& base = {});

} // namespace hvr
