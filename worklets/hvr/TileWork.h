// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Image tiles sized by the work of a frame (TileSizing::ByWork), chosen after the assessment
// once the threshold is known. The work of the frame is estimated with the threshold model's
// costs (ThresholdModel.h), in two parts:
//   - a rank's own work, which its tile does not change: object-order sampling of its small
//     cells and their partial composites, packing its large cells, and its part of the gather
//     (the pixels that pass through it on the gather's tree, Ranks.h);
//   - the work of every pixel, which goes to the pixel's tile owner: a large cell's sampling and
//     unpacking spread evenly over its footprint, one partial composite to sort and composite for
//     every pixel of a visible cell's footprint, and a cost for every pixel of the tile
//     (compositing it, and sending it on in the gather).
// The pixels' work is shared out so that every rank's own work plus its tile's comes out the
// same, where it can: a rank whose own work is above that level gets an empty tile (the
// "water level" of the ranks' own work). The tiles are cut in bands: the row edges from the
// work of each row, then each band's column edges from the work of each of its columns
// (ImageTiling::CutByWork). The tiles go to the ranks in the order of ImageTiling::SpreadRanks,
// so that the gather's tree carries its share of the pixels in each branch.
//
// Under early ray termination the estimate counts the samples behind the opaque front too. Where
// the visible cells fill the view, every ray stops at about the same depth and the estimate's
// differences between pixels are mostly occluded samples: there equal tiles win, and
// FillsTheView says so (the caller cuts equal tiles). Where the picture covers the image
// unevenly, tiles by work still win by far (docs/design.md, "Image tiles").
//
// Every rank must get the same tiling. The work is summed over the ranks in fixed-point units
// (QuantumSeconds), as whole numbers a double holds exactly, so the sums are the same in any
// order: for MPI ranks, one rank or N virtual ranks alike, and the cut is deterministic. The
// same holds within a rank, whose cells are added in parallel blocks (Invoker::BlockReduce), and
// for virtual ranks that run at once (PhaseTimer.h), each adding into its slot's sums.

#include "AssessCells.h"
#include "ImageTiling.h"
#include "Ranks.h"
#include "ThresholdModel.h"
#include "device/Device.h"

#include <cstdint>
#include <vector>

namespace hvr
{

class TileWork
{
public:
  /// The fixed-point unit of the work sums, in seconds.
  static constexpr double QuantumSeconds = 1e-10;

  /// The cells a block of the parallel steps 1 and 3 adds.
  static constexpr std::size_t BlockCells = 16384;

  /// slots: how many ranks add their cells at once (PhaseTimer::Slots).
  TileWork(int width, int height, int ranks, const ThresholdCosts& costs = {}, int slots = 1);

  /// Step 1, for every local rank: its cells, classified at the frame's threshold; slot: the
  /// rank's slot, which no other rank uses at the same time.
  void AddRows(int rank, const CellAssessment& assessment,
    const device::Invoker& invoker = device::Invoker(), int slot = 0);
  /// Step 2, all ranks together: sums the rows' and the ranks' own work and cuts the bands.
  void CutBands(Ranks& ranks);
  /// Step 3, for every local rank: the same cells again, into each band's columns.
  void AddColumns(const CellAssessment& assessment,
    const device::Invoker& invoker = device::Invoker(), int slot = 0);
  /// Step 4, all ranks together: sums the columns' work and cuts each band into its tiles.
  ImageTiling CutTiles(Ranks& ranks);

  /// The estimated work in seconds, after step 2: each rank's own, and each one's target for its
  /// tile (the level minus its own work, at least 0).
  const std::vector<double>& OwnWork() const { return this->Own; }
  const std::vector<double>& TileTargets() const { return this->Targets; }

  /// The blocks of the coverage grid (CoverageGrid x CoverageGrid over the image) that some
  /// visible cell's footprint overlaps, as a fraction of them all; after step 2.
  double CoveredFraction() const { return this->Covered; }
  static constexpr int CoverageGrid = 32;
  /// Whether the visible cells fill the view: CoveredFraction at least this.
  static constexpr double FillsTheView = 0.95;

  /// The targets of step 2 for the given own work of every rank and the pixels' work in all:
  /// max(0, level - own[r]), the level where they add up to pixelWork.
  static std::vector<double> LevelTargets(const std::vector<double>& own, double pixelWork);

private:
  /// The work of every pixel of a tile, whatever falls on it.
  double PixelCost() const;
  /// A visible cell's work at its tile owners, per pixel of its footprint, and at its own rank.
  void CellWork(const CellAssessment& a, std::size_t c, double& perPixel, double& own) const;
  /// Calls each(footprint, perPixel, own) with CellWork's figures for every visible cell of
  /// [begin, end).
  template <typename Each>
  void ForEachVisibleCell(
    const CellAssessment& a, std::size_t begin, std::size_t end, Each&& each) const;

  /// What step 1 adds up: a rank's own work, the rows' steps and the coverage grid.
  struct RowSums
  {
    std::int64_t Own = 0;
    std::vector<std::int64_t> RowSteps, Coverage;
  };

  int Width, Height, Size;
  ThresholdCosts Costs;
  std::vector<std::int64_t> RowSteps;    ///< Height + 1: the rows' work, as steps
  std::vector<std::int64_t> OwnUnits;    ///< Size: each rank's own work
  std::vector<std::int64_t> ColumnSteps; ///< bands x (Width + 1): each band's columns, as steps
  std::vector<std::int64_t> Coverage;    ///< the coverage grid: visible cells on each block
  RowSums RowZero;                       ///< all 0, for a block of step 1
  std::vector<RowSums> RowSlots;         ///< step 1's sums of each slot
  std::vector<std::vector<std::int64_t>> ColumnSlots; ///< step 3's column steps of each slot
  double Covered = 0;
  std::vector<double> Own, Targets, RowWork;
  std::vector<int> BandTiles, RowEdges, TileRanks;
};

} // namespace hvr
