// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "ThresholdModel.h"

#include "Exchange.h"
#include "PartialComposite.h"
#include "TileWork.h"

#include <algorithm>
#include <cmath>

namespace hvr
{

double ThresholdCosts::PartialBytesPerPixel(int ranks) const
{
  return this->PerByteMoved(ranks) * double(sizeof(PartialComposite)) *
    this->PartialsPerFootprintPixel;
}

double ThresholdCosts::RecordBytes(int ranks) const
{
  return this->PerByteMoved(ranks) * double(sizeof(LargeCellRecord));
}

double ThresholdForFrame(Ranks& ranks, const ImageTiling& tiling,
  const std::vector<const CellAssessment*>& assessments, const ThresholdCosts& costs,
  TileSizing sizing, const device::Invoker& invoker)
{
  const int J = ThresholdCandidates;
  const std::size_t tiles = std::size_t(tiling.Count());
  // Sent by one rank, received by another: both ends.
  const double partialBytes = 2 * costs.PartialBytesPerPixel(ranks.Size());
  const double recordBytes = 2 * costs.RecordBytes(ranks.Size());
  // small[local][j]: the object-order work of the local rank's cells whose first candidate
  // that makes them small is j; large[j][t]: the image-order work on tile t of the cells whose
  // first such candidate is j (large for every candidate below j); summed over this process.
  struct Sums
  {
    std::vector<double> Small, Large;
  };
  const Sums zero{
    std::vector<double>(J, 0.0), std::vector<double>(std::size_t(J + 1) * tiles, 0.0) };
  Sums process = zero;
  std::vector<double> small(assessments.size() * J, 0.0);
  for (std::size_t i = 0; i < assessments.size(); ++i)
  {
    const CellAssessment& a = *assessments[i];
    std::fill(process.Small.begin(), process.Small.end(), 0.0);
    // Blocks larger than TileWork's: every block but the first holds a copy of the tiles' sums.
    invoker.BlockReduce(a.Classes.size(), 4 * TileWork::BlockCells, process, zero,
      [&](std::size_t begin, std::size_t end, Sums& sums) {
        for (std::size_t c = begin; c < end; ++c)
        {
          if (a.Classes[c] == CellClass::Culled)
            continue;
          const double estimate = a.Estimates[c];
          int first = 0;
          while (first < J && !(estimate < CandidateThreshold(first)))
            ++first;
          const CellFootprint& f = a.Footprints[c];
          const double pixels = double(f.X1 - f.X0 + 1) * double(f.Y1 - f.Y0 + 1);
          if (first < J)
            sums.Small[first] += costs.PerSmallCell + costs.PerEstimatedSample * estimate +
              (costs.PerPartialComposite + partialBytes) * pixels;
          if (first == 0)
            continue; // small at every candidate
          // Large below candidate `first`: its share of the work on every tile it overlaps.
          double* large = &sums.Large[std::size_t(first) * tiles];
          tiling.ForEachOverlap(f.X0, f.X1, f.Y0, f.Y1, [&](int t, double inside) {
            large[t] += costs.PerReceivedCell + costs.PerCellRecord + recordBytes +
              costs.PerEstimatedSample * estimate * inside / pixels;
          });
        }
      },
      [](Sums& sums, const Sums& block) {
        for (std::size_t k = 0; k < sums.Small.size(); ++k)
          sums.Small[k] += block.Small[k];
        for (std::size_t k = 0; k < sums.Large.size(); ++k)
          sums.Large[k] += block.Large[k];
      });
    std::copy(process.Small.begin(), process.Small.end(), small.begin() + std::ptrdiff_t(i * J));
  }
  std::vector<double>& large = process.Large;
  // Object order at candidate j: the cells first small at j or before (a prefix sum), the
  // slowest rank's.
  std::vector<double> objectOrder(assessments.size() * J);
  for (std::size_t i = 0; i < assessments.size(); ++i)
  {
    double sum = 0;
    for (int j = 0; j < J; ++j)
      objectOrder[i * J + j] = (sum += small[i * J + j]);
  }
  // Their sum over the ranks, for tiles sized by work: in whole units of TileWork::QuantumSeconds,
  // which add up exactly in any order, so the choice is the same for MPI and virtual ranks.
  std::vector<double> objectOrderSum(J, 0.0);
  for (std::size_t i = 0; i < assessments.size(); ++i)
    for (int j = 0; j < J; ++j)
      objectOrderSum[j] += double(std::llround(objectOrder[i * J + j] / TileWork::QuantumSeconds));
  if (sizing == TileSizing::ByWork)
    ranks.SumOverProcesses(objectOrderSum);
  ranks.AllReduce(objectOrder, J, Reduction::Maximum);
  // Image order at candidate j: the cells first small after j (a suffix sum), the busiest tile's.
  ranks.SumOverProcesses(large);
  std::vector<double> imageOrder(J, 0.0), tile(tiles, 0.0);
  for (int j = J; j >= 1; --j)
  {
    double busiest = 0;
    for (std::size_t t = 0; t < tiles; ++t)
      busiest = std::max(busiest, tile[t] += large[std::size_t(j) * tiles + t]);
    imageOrder[j - 1] = busiest;
    if (sizing == TileSizing::ByWork)
    {
      double all = 0;
      for (std::size_t t = 0; t < tiles; ++t)
        all += tile[t];
      // The frame as TileWork balances it (ThresholdModel.h): the slowest object-order rank or
      // the mean of everything, whichever is more; expressed as object order plus the rest.
      const double level =
        (objectOrderSum[j - 1] * TileWork::QuantumSeconds + all) / double(tiling.Count());
      imageOrder[j - 1] = std::max(0.0, level - objectOrder[j - 1]);
    }
  }
  int best = J - 1;
  for (int j = J - 1; j >= 0; --j)
    if (objectOrder[j] + imageOrder[j] < objectOrder[best] + imageOrder[best])
      best = j;
  return CandidateThreshold(best);
}

} // namespace hvr
