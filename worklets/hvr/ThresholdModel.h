// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The hybrid threshold chosen for each frame (paper 3.2.2), by a cost model fed by the
// assessment. A frame is as slow as its slowest rank in each phase, so for every candidate
// threshold T the model predicts
//   max over ranks r of the object-order work of r's cells with an estimate below T, plus
//   max over tiles t of the image-order work of every cell at or above T that overlaps t,
// and takes the T with the smallest sum. The work of a cell is linear in its estimated samples,
// with a cost a cell: a small cell's partial composites (one a pixel it covers) are built, sent
// and composited; a large cell is packed once for every tile it overlaps, and each tile's owner
// unpacks it and samples its share (the estimate times the fraction of its footprint inside the
// tile). The candidates are the powers of 4 from 1 (image order) to 4^15 (more than any
// estimate: object order). Every rank computes its part from its own cells; one maximum and one
// sum over the ranks make the choice the same on all of them, at any rank count.
//
// With tiles sized by work (TileWork.h) the tiles are cut after the threshold, so that every
// rank's object-order work plus its tile's image-order work comes out about the same. The frame
// then takes about the larger of the slowest rank's object-order work and the mean of all the
// work, max(max over r of O_r(T), (sum over r of O_r(T) + I(T)) / N), with I(T) the image-order
// work of every tile, and the model takes the T with the smallest. This is what lets the hybrid
// move work from the ranks that hold the visible cells to those that hold only air.

#include "AssessCells.h"
#include "ImageTiling.h"
#include "Ranks.h"

#include <vector>

namespace hvr
{

/// The cost coefficients, in seconds; measured on the kernels (docs/performance.md).
struct ThresholdCosts
{
  double PerEstimatedSample = 1.0e-9; ///< sampling and compositing, a sample of the estimate
  double PerSmallCell = 60e-9;        ///< assessing and binning a small cell
  double PerPartialComposite = 20e-9; ///< building, packing, sorting and compositing one
  double PerCellRecord = 50e-9;       ///< packing a large cell for one tile
  double PerReceivedCell = 400e-9;    ///< unpacking, assessing and binning it at the tile owner
  /// The part of PerPartialComposite spent at the pixel's owner: sorting and compositing it.
  double PerCompositedPartial = 10e-9;
  double PerTilePixel = 5e-9;     ///< compositing a pixel of the own tile, with nothing on it
  double PerGatheredPixel = 1.6e-9; ///< passing a pixel (16 bytes) on in the gather, at 10 GB/s
};

/// The number of candidate thresholds: 4^0 to 4^15.
constexpr int ThresholdCandidates = 16;

/// The candidate threshold number j, 4^j.
inline double CandidateThreshold(int j)
{
  return double(1u << (2 * j));
}

/// Chooses the threshold for a frame: every rank passes its own assessment (assessments[local]);
/// returns the same candidate on every rank. tiling: the equal tiles, whose overlaps price the
/// large cells' records; sizing: whether the frame's tiles are those or sized by work.
double ThresholdForFrame(Ranks& ranks, const ImageTiling& tiling,
  const std::vector<const CellAssessment*>& assessments, const ThresholdCosts& costs = {},
  TileSizing sizing = TileSizing::Equal);

} // namespace hvr
