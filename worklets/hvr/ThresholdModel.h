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
// tile). What crosses between ranks also costs its bytes at each end (PerByteMoved): a large
// cell's 112-byte record for each tile against a small cell's 24-byte partial composites, so a
// cell whose partial composites cost less to send than itself stays small. The candidates are the powers of 4 from 1 (image order) to 4^15 (more than any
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
#include "Edison.h"
#include "ImageTiling.h"
#include "Ranks.h"
#include "device/Device.h"

#include <vector>

namespace hvr
{

/// The cost coefficients, in seconds of one core (a rank runs one thread). Fitted to the kernels
/// (CostFit.h) by `hvr-scale --mri-stride 6 --size 512x512 --cameras
/// zoom-out,mid-zoom,zoom-in,inside --early-termination off --ranks 16,64,256 --repeats 2
/// --fit-costs costs.json`: 4032 ranks' CPU times, rounded to two digits; in brackets the range
/// of each camera's own fit (docs/design.md).
struct ThresholdCosts
{
  /// sampling and compositing a sample of the estimate (1.7 to 3.6 ns)
  double PerEstimatedSample = 1.8e-9;
  /// assessing, binning and sampling a small cell, beyond its samples (25 to 1760 ns)
  double PerSmallCell = 540e-9;
  /// building, packing, sorting and compositing the partial composites of one pixel of a small
  /// cell's footprint; 0.048 of those pixels give one (1.7 to 5.7 ns)
  double PerPartialComposite = 4.6e-9;
  /// packing a large cell for one tile (36 to 98 ns)
  double PerCellRecord = 69e-9;
  /// unpacking, assessing and binning a large cell at the tile owner (99 to 1710 ns)
  double PerReceivedCell = 860e-9;
  /// the part of PerPartialComposite spent at the pixel's owner: sorting and compositing it
  /// (1.1 to 1.8 ns)
  double PerCompositedPartial = 1.4e-9;
  /// compositing a pixel of the own tile, with nothing on it (24 to 69 ns)
  double PerTilePixel = 34e-9;
  /// passing a pixel (16 bytes) on in the gather, at 10 GB/s: a transfer, not fitted
  double PerGatheredPixel = 1.6e-9;
  /// the partial composites a small cell sends for each pixel of its footprint (CostFit's
  /// PartialsPerFootprintPixel, in the fit above)
  double PartialsPerFootprintPixel = 0.048;
  /// Moving bytes between ranks, at each end: the paper's machine's node interface of 10 GB/s
  /// (hvr-scale's network model, hvrScaleModel.h) shared by a node's 12 ranks, between nodes;
  /// 5 GB/s a rank within one node. Transfers, not fitted.
  double InterfaceBandwidth = Edison::InjectionBandwidth;
  int RanksPerInterface = Edison::RanksPerNode;
  double LocalBandwidth = Edison::SharedMemoryBandwidth;

  /// The seconds a byte sent between two of `ranks` ranks costs each end: 0 for one rank, which
  /// sends nothing; within one node's ranks at LocalBandwidth; beyond, a node's interface shared
  /// by its ranks.
  double PerByteMoved(int ranks) const
  {
    if (ranks <= 1)
      return 0.0;
    return ranks <= this->RanksPerInterface ? 1.0 / this->LocalBandwidth
                                            : this->RanksPerInterface / this->InterfaceBandwidth;
  }
  /// Moving the partial composites of one pixel of a small cell's footprint, at each end.
  double PartialBytesPerPixel(int ranks) const;
  /// Moving one large cell's record to one tile, at each end.
  double RecordBytes(int ranks) const;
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
/// large cells' records; sizing: whether the frame's tiles are those or sized by work. Each
/// rank's cells are priced in parallel blocks on invoker (Invoker::BlockReduce): the same choice
/// on every device.
double ThresholdForFrame(Ranks& ranks, const ImageTiling& tiling,
  const std::vector<const CellAssessment*>& assessments, const ThresholdCosts& costs = {},
  TileSizing sizing = TileSizing::Equal, const device::Invoker& invoker = device::Invoker());

} // namespace hvr
