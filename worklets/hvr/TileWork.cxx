// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "TileWork.h"

#include "BuildPartialComposites.h"
#include "SampleCells.h"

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

/// The first pixel of block b of a grid of the given blocks over side pixels: pixel p is in
/// block p * blocks / side.
int BlockStart(int b, int blocks, int side)
{
  return int((std::int64_t(b) * side + blocks - 1) / blocks);
}

/// The least log2 transmittance of cell c summed over the rays of its footprint: the lattice
/// samples inside it, about the volume of the tetrahedron of its projected vertices in lattice
/// units (pixels x pixels x depth steps), times the least opacity of a sample in its scalar range
/// and the distance ratio of the footprint's centre (BuildPartialComposites.h). 0 for a cell
/// that reaches in front of the lattice's first plane. An estimate, not a bound: TileWork.h.
double OpticalDepth(const SampleLattice& l, const TetMesh& mesh,
  const TransferFunctionTable& table, const LeastOpacityOverRange& least, std::size_t c,
  const CellFootprint& f)
{
  const std::int64_t* ids = mesh.Connectivity + 4 * c;
  double p[4][3];
  for (int i = 0; i < 4; ++i)
  {
    l.Project(mesh.Point(ids[i]), p[i][0], p[i][1], p[i][2]);
    if (!(p[i][2] >= l.Near))
      return 0.0;
  }
  double e[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      e[i][j] = p[i + 1][j] - p[0][j];
  const double det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
    e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
    e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
  float s[4];
  mesh.TetScalars(c, s);
  const double opacity = least(std::min(std::min(s[0], s[1]), std::min(s[2], s[3])),
    std::max(std::max(s[0], s[1]), std::max(s[2], s[3])));
  const double depth = std::fabs(det) / 6.0 * l.InverseStep *
    worklet::DistanceRatio(l, table, (f.X0 + f.X1) / 2, (f.Y0 + f.Y1) / 2) * opacity;
  return std::isfinite(depth) ? depth : 0.0;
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
  this->FrontSlots.resize(this->RowSlots.size());
  for (int b = 0; b <= CoverageGrid; ++b)
  {
    this->BlockX.push_back(BlockStart(b, CoverageGrid, width));
    this->BlockY.push_back(BlockStart(b, CoverageGrid, height));
  }
}

template <typename Each>
void TileWork::ForEachBlock(const CellFootprint& f, Each&& each) const
{
  const int g = CoverageGrid;
  for (int by = f.Y0 * g / this->Height; by <= f.Y1 * g / this->Height; ++by)
  {
    const int rows = std::min(f.Y1 + 1, this->BlockY[by + 1]) - std::max(f.Y0, this->BlockY[by]);
    for (int bx = f.X0 * g / this->Width; bx <= f.X1 * g / this->Width; ++bx)
    {
      const int columns =
        std::min(f.X1 + 1, this->BlockX[bx + 1]) - std::max(f.X0, this->BlockX[bx]);
      each(std::size_t(by) * std::size_t(g) + std::size_t(bx), double(columns) * double(rows));
    }
  }
}

void TileWork::DepthRange(const CellAssessment& a, std::size_t c, int& first, int& last) const
{
  const CellFootprint& f = a.Footprints[c];
  const double pixels = double(f.X1 - f.X0 + 1) * double(f.Y1 - f.Y0 + 1);
  first = this->Lattice.LastSampleBefore(a.NearestDepths[c]) + 1;
  last = first + std::max(0, int(std::lround(double(a.Estimates[c]) / pixels)) - 1);
}

void TileWork::AddFront(const SampleLattice& lattice, const TetMesh& mesh,
  const TransferFunctionTable& table, const LeastOpacityOverRange& least, const CellAssessment& a,
  const device::Invoker& invoker, int slot)
{
  this->Lattice = lattice;
  const std::size_t entries = std::size_t(FrontGrid) * FrontGrid * FrontBins;
  std::vector<std::int64_t>& into = this->FrontSlots[std::size_t(slot)];
  if (into.empty())
    into.assign(entries, 0);
  if (a.NearestDepths.empty())
    return;
  const std::vector<std::int64_t> zero(a.Classes.size() > BlockCells ? entries : 0, 0);
  const int spr = lattice.SamplesPerRay;
  invoker.BlockReduce(a.Classes.size(), BlockCells, into, zero,
    [&](std::size_t begin, std::size_t end, std::vector<std::int64_t>& sums) {
      for (std::size_t c = begin; c < end; ++c)
      {
        if (a.Classes[c] != CellClass::Large)
          continue;
        const double depth = OpticalDepth(lattice, mesh, table, least, c, a.Footprints[c]);
        if (!(depth < 0.0))
          continue;
        const CellFootprint& f = a.Footprints[c];
        int first, last;
        this->DepthRange(a, c, first, last);
        const std::size_t bin = std::size_t(std::min(std::max(last, 0), spr - 1)) * FrontBins /
          std::size_t(spr);
        // Each pixel of the footprint gets an even share of the cell's optical depth.
        const double perPixel = depth / (double(f.X1 - f.X0 + 1) * double(f.Y1 - f.Y0 + 1));
        this->ForEachBlock(f, [&](std::size_t block, double inside) {
          sums[block * FrontBins + bin] += std::llround(perPixel * inside / QuantumExponent);
        });
      }
    },
    AddUnits);
}

void TileWork::CutFront(Ranks& ranks)
{
  std::vector<std::int64_t> units(std::size_t(FrontGrid) * FrontGrid * FrontBins, 0);
  for (std::vector<std::int64_t>& sums : this->FrontSlots)
  {
    if (!sums.empty())
      AddUnits(units, sums);
    std::vector<std::int64_t>().swap(sums);
  }
  SumUnits(ranks, units);
  const int spr = this->Lattice.SamplesPerRay;
  const double limit = std::log2(TerminationTransmittance);
  this->Front.assign(std::size_t(FrontGrid) * FrontGrid, spr);
  for (int by = 0; by < FrontGrid; ++by)
    for (int bx = 0; bx < FrontGrid; ++bx)
    {
      const std::size_t block = std::size_t(by) * FrontGrid + std::size_t(bx);
      const double pixels = double(this->BlockX[bx + 1] - this->BlockX[bx]) *
        double(this->BlockY[by + 1] - this->BlockY[by]);
      std::int64_t sum = 0;
      for (int b = 0; b < FrontBins && pixels > 0; ++b)
      {
        sum += units[block * FrontBins + std::size_t(b)];
        if (double(sum) * QuantumExponent < limit * pixels)
        {
          this->Front[block] = std::min(spr, BlockStart(b + 1, FrontBins, spr));
          break;
        }
      }
    }
}

double TileWork::VisibleFraction(const CellAssessment& a, std::size_t c) const
{
  if (this->Front.empty() || a.NearestDepths.empty())
    return 1.0;
  int front = 0;
  this->ForEachBlock(a.Footprints[c],
    [&](std::size_t block, double) { front = std::max(front, this->Front[block]); });
  int first, last;
  this->DepthRange(a, c, first, last);
  return std::min(1.0, std::max(0.0, double(front - first) / double(last - first + 1)));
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
    // Behind the opaque front a large cell costs its owner no samples and no partial
    // composites: only its unpacking.
    const double bytes = k.RecordBytes(this->Size);
    const double visible = this->VisibleFraction(a, c);
    own = k.PerCellRecord + bytes;
    perPixel = (visible > 0 ? k.PerCompositedPartial : 0.0) +
      (k.PerEstimatedSample * estimate * visible + k.PerReceivedCell + bytes) / pixels;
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
          this->ForEachBlock(f, [&](std::size_t block, double) { ++sums.Coverage[block]; });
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
