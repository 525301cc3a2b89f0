// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "TileWork.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace hvr
{

namespace
{
std::int64_t Units(double seconds)
{
  return std::llround(seconds / TileWork::QuantumSeconds);
}

/// Sums integer-valued numbers over the processes: exact, so the same in any order.
void SumUnits(Ranks& ranks, std::vector<std::int64_t>& units)
{
  std::vector<double> values(units.begin(), units.end());
  ranks.SumOverProcesses(values);
  for (std::size_t i = 0; i < units.size(); ++i)
    units[i] = std::llround(values[i]);
}

/// into[k] += from[k]: integers, so the same in any order.
void AddUnits(std::vector<std::int64_t>& into, const std::vector<std::int64_t>& from)
{
  for (std::size_t k = 0; k < into.size(); ++k)
    into[k] += from[k];
}
} // namespace

TileWork::TileWork(int width, int height, int ranks, const ThresholdCosts& costs, int slots)
  : Width(width)
  , Height(height)
  , Size(ranks)
  , Costs(costs)
  , RowSteps(std::size_t(std::max(0, height)) + 1, 0)
  , OwnUnits(std::size_t(ranks), 0)
  , Coverage(std::size_t(CoverageGrid) * CoverageGrid, 0)
  , BandTiles(ImageTiling::BandTilesForWork(width, height, ranks))
  , TileRanks(ImageTiling::SpreadRanks(ranks))
{
  this->RowZero.RowSteps = this->RowSteps;
  this->RowZero.Coverage = this->Coverage;
  this->RowSlots.assign(std::size_t(std::max(1, slots)), this->RowZero);
  this->ColumnSlots.resize(this->RowSlots.size());
}

double TileWork::PixelCost() const
{
  // Every pixel of a tile is composited, whatever falls on it, and sent on in the gather by its
  // owner: a tile of many empty pixels costs its owner little else. What the ranks pass on for
  // others in the gather's tree is in their own work.
  return this->Costs.PerTilePixel + (this->Size > 1 ? this->Costs.PerGatheredPixel : 0.0);
}

void TileWork::CellWork(
  const CellAssessment& a, std::size_t c, double& perPixel, double& own) const
{
  const ThresholdCosts& k = this->Costs;
  const CellFootprint& f = a.Footprints[c];
  const double pixels = double(f.X1 - f.X0 + 1) * double(f.Y1 - f.Y0 + 1);
  const double estimate = a.Estimates[c];
  // Every pixel of the footprint gets at most one partial composite, sorted and composited by
  // the pixel's owner: that part of a partial composite's cost moves to the tile. What is sent
  // costs its bytes at both ends (ThresholdCosts::PerByteMoved).
  perPixel = k.PerCompositedPartial;
  if (a.Classes[c] == CellClass::Small)
  {
    const double bytes = k.PartialBytesPerPixel(this->Size);
    own = k.PerSmallCell + k.PerEstimatedSample * estimate +
      (k.PerPartialComposite - k.PerCompositedPartial + bytes) * pixels;
    perPixel += bytes;
  }
  else
  {
    const double bytes = k.RecordBytes(this->Size);
    own = k.PerCellRecord + bytes;
    perPixel += (k.PerEstimatedSample * estimate + k.PerReceivedCell + bytes) / pixels;
  }
}

template <typename Each>
void TileWork::ForEachVisibleCell(
  const CellAssessment& a, std::size_t begin, std::size_t end, Each&& each) const
{
  for (std::size_t c = begin; c < end; ++c)
  {
    if (a.Classes[c] == CellClass::Culled)
      continue;
    double perPixel, own;
    this->CellWork(a, c, perPixel, own);
    each(a.Footprints[c], perPixel, own);
  }
}

void TileWork::AddRows(
  int rank, const CellAssessment& a, const device::Invoker& invoker, int slot)
{
  RowSums& into = this->RowSlots[std::size_t(slot)];
  into.Own = 0;
  const int g = CoverageGrid;
  invoker.BlockReduce(a.Classes.size(), BlockCells, into, this->RowZero,
    [&](std::size_t begin, std::size_t end, RowSums& sums) {
      this->ForEachVisibleCell(
        a, begin, end, [&](const CellFootprint& f, double perPixel, double cellOwn) {
          sums.Own += Units(cellOwn);
          for (int by = f.Y0 * g / this->Height; by <= f.Y1 * g / this->Height; ++by)
            for (int bx = f.X0 * g / this->Width; bx <= f.X1 * g / this->Width; ++bx)
              ++sums.Coverage[std::size_t(by) * g + std::size_t(bx)];
          const std::int64_t row = Units(perPixel * double(f.X1 - f.X0 + 1));
          sums.RowSteps[f.Y0] += row;
          sums.RowSteps[f.Y1 + 1] -= row;
        });
    },
    [](RowSums& sums, const RowSums& block) {
      sums.Own += block.Own;
      AddUnits(sums.RowSteps, block.RowSteps);
      AddUnits(sums.Coverage, block.Coverage);
    });
  this->OwnUnits[rank] += into.Own;
}

std::vector<double> TileWork::LevelTargets(const std::vector<double>& own, double pixelWork)
{
  // The level L with sum over r of max(0, L - own[r]) = pixelWork: fill the ranks from the least
  // busy up.
  std::vector<double> sorted(own);
  std::sort(sorted.begin(), sorted.end());
  double level = sorted.empty() ? 0.0 : sorted[0], below = 0; // below: sum of sorted[0..i)
  for (std::size_t i = 0; i < sorted.size(); ++i)
  {
    below += sorted[i];
    const double next = i + 1 < sorted.size() ? sorted[i + 1] : HUGE_VAL;
    const double candidate = (pixelWork + below) / double(i + 1);
    if (candidate <= next)
    {
      level = candidate;
      break;
    }
  }
  std::vector<double> targets(own.size());
  for (std::size_t r = 0; r < own.size(); ++r)
    targets[r] = std::max(0.0, level - own[r]);
  return targets;
}

void TileWork::CutBands(Ranks& ranks)
{
  for (RowSums& sums : this->RowSlots)
  {
    AddUnits(this->RowSteps, sums.RowSteps);
    AddUnits(this->Coverage, sums.Coverage);
    sums = RowSums();
  }
  std::vector<std::int64_t> units(this->RowSteps);
  units.insert(units.end(), this->OwnUnits.begin(), this->OwnUnits.end());
  units.insert(units.end(), this->Coverage.begin(), this->Coverage.end());
  SumUnits(ranks, units);
  const std::size_t coverage = units.size() - this->Coverage.size();
  this->Covered = double(std::count_if(units.begin() + std::ptrdiff_t(coverage), units.end(),
                    [](std::int64_t n) { return n > 0; })) /
    double(this->Coverage.size());
  const std::size_t height = std::size_t(std::max(0, this->Height));
  const double q = QuantumSeconds;
  const double pixel = this->PixelCost() * double(this->Width);
  this->RowWork.assign(height, 0.0);
  std::int64_t running = 0;
  double pixelWork = 0;
  for (std::size_t y = 0; y < height; ++y)
  {
    running += units[y];
    this->RowWork[y] = double(running) * q + pixel;
    pixelWork += this->RowWork[y];
  }
  // The gather (Ranks.h): rank r receives the tiles of the other ranks of its branch of the tree,
  // and sends them on with its own (rank 0 only receives), about their share of the image's
  // pixels; its own tile's sending is in the pixels' work.
  this->Own.assign(std::size_t(this->Size), 0.0);
  const double imagePixels = double(this->Width) * double(height);
  for (int r = 0; r < this->Size; ++r)
  {
    const double others = double(GatherTreeSpan(r, this->Size) - 1);
    this->Own[r] = double(units[height + 1 + std::size_t(r)]) * q +
      this->Costs.PerGatheredPixel * imagePixels * (r == 0 ? others : 2 * others) /
        double(this->Size);
  }
  this->Targets = LevelTargets(this->Own, pixelWork);
  std::vector<double> bandTargets(this->BandTiles.size(), 0.0);
  for (std::size_t b = 0, t = 0; b < this->BandTiles.size(); ++b)
    for (int i = 0; i < this->BandTiles[b]; ++i)
      bandTargets[b] += this->Targets[this->TileRanks[t++]];
  this->RowEdges = ImageTiling::CutByWork(this->RowWork, bandTargets);
  this->ColumnSteps.assign(this->BandTiles.size() * (std::size_t(std::max(0, this->Width)) + 1), 0);
  for (std::vector<std::int64_t>& columns : this->ColumnSlots)
    columns = this->ColumnSteps;
}

void TileWork::AddColumns(const CellAssessment& a, const device::Invoker& invoker, int slot)
{
  const std::size_t stride = std::size_t(this->Width) + 1;
  const int bands = int(this->BandTiles.size());
  invoker.BlockReduce(a.Classes.size(), BlockCells, this->ColumnSlots[std::size_t(slot)],
    this->ColumnSteps,
    [&](std::size_t begin, std::size_t end, std::vector<std::int64_t>& columnSteps) {
      this->ForEachVisibleCell(
        a, begin, end, [&](const CellFootprint& f, double perPixel, double) {
          int b = int(std::upper_bound(this->RowEdges.begin() + 1,
                    this->RowEdges.begin() + bands, f.Y0) - this->RowEdges.begin()) - 1;
          for (; b < bands && this->RowEdges[b] <= f.Y1; ++b)
          {
            const int rows =
              std::min(f.Y1 + 1, this->RowEdges[b + 1]) - std::max(f.Y0, this->RowEdges[b]);
            if (rows <= 0)
              continue;
            const std::int64_t column = Units(perPixel * double(rows));
            columnSteps[b * stride + std::size_t(f.X0)] += column;
            columnSteps[b * stride + std::size_t(f.X1) + 1] -= column;
          }
        });
    },
    AddUnits);
}

ImageTiling TileWork::CutTiles(Ranks& ranks)
{
  // ColumnSteps is all 0 until here (the zero of AddColumns' blocks).
  for (std::vector<std::int64_t>& columns : this->ColumnSlots)
  {
    AddUnits(this->ColumnSteps, columns);
    std::vector<std::int64_t>().swap(columns);
  }
  SumUnits(ranks, this->ColumnSteps);
  const std::size_t width = std::size_t(std::max(0, this->Width)), stride = width + 1;
  std::vector<int> columnEdges;
  std::vector<double> work(width), targets;
  for (std::size_t b = 0, first = 0; b < this->BandTiles.size(); ++b)
  {
    const double pixel = this->PixelCost() * double(this->RowEdges[b + 1] - this->RowEdges[b]);
    std::int64_t running = 0;
    for (std::size_t x = 0; x < width; ++x)
    {
      running += this->ColumnSteps[b * stride + x];
      work[x] = double(running) * QuantumSeconds + pixel;
    }
    targets.clear();
    for (int i = 0; i < this->BandTiles[b]; ++i)
      targets.push_back(this->Targets[this->TileRanks[first++]]);
    const std::vector<int> edges = ImageTiling::CutByWork(work, targets);
    columnEdges.insert(columnEdges.end(), edges.begin(), edges.end());
  }
  return ImageTiling(
    this->Width, this->Height, this->BandTiles, this->RowEdges, columnEdges, this->TileRanks);
}

} // namespace hvr
