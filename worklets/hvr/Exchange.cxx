// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "Exchange.h"

#include "device/Device.h"

#include <algorithm>

namespace hvr
{

namespace
{

/// Partial composites grouped by the rank owning their pixel (a stable counting sort).
std::vector<PartialComposite> PackPartials(const std::vector<PartialComposite>& partials,
  const SampleLattice& lattice, const ImageTiling& tiling, std::vector<std::uint64_t>& counts)
{
  const device::Invoker serial(device::DeviceAdapter::Serial);
  counts.assign(tiling.Count(), 0);
  std::vector<int> owner(partials.size());
  for (std::size_t i = 0; i < partials.size(); ++i)
  {
    const std::size_t pixel = lattice.PixelOf(partials[i].Start);
    owner[i] = tiling.Owner(int(pixel % lattice.Width), int(pixel / lattice.Width));
    ++counts[owner[i]];
  }
  std::vector<std::uint64_t> next;
  serial.ExclusiveScan(counts, next);
  std::vector<PartialComposite> packed(partials.size());
  for (std::size_t i = 0; i < partials.size(); ++i)
    packed[next[owner[i]]++] = partials[i];
  return packed;
}

/// Calls visit(rank) for every rank whose (non-empty) tile the footprint overlaps.
template <typename Visit>
void ForEachOwner(const ImageTiling& tiling, const CellFootprint& f, Visit&& visit)
{
  tiling.ForEachOverlap(f.X0, f.X1, f.Y0, f.Y1, [&](int tile, double) { visit(tile); });
}

/// Every large cell, once for each rank whose tile its footprint overlaps, grouped by rank, in
/// cell order within each rank. Count then fill, by blocks of cells: block b's records for rank r
/// follow those of the blocks before it.
std::vector<LargeCellRecord> PackLargeCells(const device::Invoker& invoker, const TetMesh& mesh,
  const CellAssessment& assessment, const std::vector<std::uint32_t>& large,
  const ImageTiling& tiling, std::vector<std::uint64_t>& counts)
{
  const std::size_t ranks = std::size_t(tiling.Count());
  // At least 2^14 cells a block, and at most 2^22 block-rank counts.
  const std::size_t blocks = std::max<std::size_t>(1,
    std::min((large.size() + 16383) / 16384, (std::size_t(1) << 22) / ranks));
  const std::size_t block = (large.size() + blocks - 1) / blocks;
  std::vector<std::uint64_t> next(blocks * ranks, 0);
  invoker(blocks, [&](std::size_t b) {
    std::uint64_t* count = &next[b * ranks];
    for (std::size_t i = b * block; i < std::min(large.size(), (b + 1) * block); ++i)
      ForEachOwner(tiling, assessment.Footprints[large[i]], [&](int rank) { ++count[rank]; });
  }, 1);
  counts.assign(ranks, 0);
  std::uint64_t total = 0;
  for (std::size_t r = 0; r < ranks; ++r)
    for (std::size_t b = 0; b < blocks; ++b)
    {
      const std::uint64_t n = next[b * ranks + r];
      next[b * ranks + r] = total;
      total += n;
      counts[r] += n;
    }
  std::vector<LargeCellRecord> packed(total);
  invoker(blocks, [&](std::size_t b) {
    std::uint64_t* slot = &next[b * ranks];
    for (std::size_t i = b * block; i < std::min(large.size(), (b + 1) * block); ++i)
    {
      const std::uint32_t cell = large[i];
      LargeCellRecord record;
      const std::int64_t* c = mesh.Connectivity + 4 * std::size_t(cell);
      for (int v = 0; v < 4; ++v)
        for (int a = 0; a < 3; ++a)
          record.Points[3 * v + a] = mesh.Points[3 * c[v] + a];
      mesh.TetScalars(cell, record.Scalars);
      ForEachOwner(
        tiling, assessment.Footprints[cell], [&](int rank) { packed[slot[rank]++] = record; });
    }
  }, 1);
  return packed;
}

/// The received large cells as a mesh of their own (four points a tetrahedron).
TetMeshData UnpackLargeCells(
  const device::Invoker& invoker, const std::vector<LargeCellRecord>& cells)
{
  TetMeshData mesh;
  mesh.Points.resize(12 * cells.size());
  mesh.Scalars.resize(4 * cells.size());
  mesh.Connectivity.resize(4 * cells.size());
  invoker(cells.size(), [&](std::size_t t) {
    std::copy(cells[t].Points, cells[t].Points + 12, &mesh.Points[12 * t]);
    std::copy(cells[t].Scalars, cells[t].Scalars + 4, &mesh.Scalars[4 * t]);
    for (int i = 0; i < 4; ++i)
      mesh.Connectivity[4 * t + i] = std::int64_t(4 * t + i);
  }, 4096);
  return mesh;
}

} // namespace

void ExchangePartialsAndLargeCells(const device::Invoker& invoker, Ranks& ranks, PhaseTimer& timer,
  const ImageTiling& tiling, const SampleLattice& lattice, const std::vector<TetMesh>& meshes,
  std::vector<RankWork>& work)
{
  using F = RankFigures;
  const std::size_t locals = work.size();
  std::vector<std::vector<PartialComposite>> partials(locals);
  std::vector<std::vector<LargeCellRecord>> cells(locals);
  std::vector<std::vector<std::uint64_t>> partialCounts(locals), cellCounts(locals);
  // A single rank would only send its large cells to itself, through three copies: it keeps
  // them where they are instead, and phase 4 samples them in its own mesh (RankWork).
  const bool keep = ranks.Size() == 1;
  timer.ForEachRank(F::ExchangeSeconds, 0.5, [&](int i) {
    partials[i] = PackPartials(work[i].Partials, lattice, tiling, partialCounts[i]);
    std::vector<PartialComposite>().swap(work[i].Partials);
    if (keep)
    {
      work[i].KeptLargeCells = true;
      return;
    }
    cells[i] = PackLargeCells(
      invoker, meshes[i], work[i].Assessment, work[i].Large, tiling, cellCounts[i]);
    work[i].Assessment = CellAssessment();
    std::vector<std::uint32_t>().swap(work[i].Large);
  });
  std::vector<std::vector<LargeCellRecord>> receivedCells;
  std::vector<ExchangeCounters> partialCounters(locals), cellCounters(locals);
  timer.Together(F::ExchangeSeconds, 0.55, [&] {
    std::vector<std::vector<PartialComposite>> received =
      ExchangeItems(ranks, partials, partialCounts, partialCounters);
    partials.clear();
    for (std::size_t i = 0; i < locals; ++i)
      work[i].Partials.swap(received[i]);
    if (!keep)
      receivedCells = ExchangeItems(ranks, cells, cellCounts, cellCounters);
    cells.clear();
  });
  timer.ForEachRank(F::ExchangeSeconds, 0.55, [&](int i) {
    work[i].PartialExchange = partialCounters[i];
    if (keep)
    {
      // Counted as the exchange would have counted them: each kept by its rank, no bytes.
      work[i].CellExchange.Sent = work[i].CellExchange.Received = work[i].Large.size();
      return;
    }
    work[i].ReceivedCells = UnpackLargeCells(invoker, receivedCells[i]);
    std::vector<LargeCellRecord>().swap(receivedCells[i]);
    work[i].CellExchange = cellCounters[i];
  });
}

} // namespace hvr
