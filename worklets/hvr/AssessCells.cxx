// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "AssessCells.h"

#include "Error.h"
#include "SampleCells.h"

#include <array>
#include <atomic>
#include <cmath>
#include <limits>

namespace hvr
{

CellAssessment AssessAllCells(const device::Invoker& invoker, const TetMesh& mesh,
  const SampleLattice& lattice, const TransferFunctionTable& table, double threshold, bool exact,
  bool nearestDepths)
{
  if (mesh.NumberOfTets > std::numeric_limits<std::uint32_t>::max())
    throw Error("more than 2^32 tetrahedra on one process; distribute the mesh over more ranks");
  if (!(threshold >= 1.0))
    throw Error("the small-cell threshold must be at least 1 (1 = image order, inf = object order)");
  if (mesh.NumberOfTets > 0 &&
    (!mesh.Points || !mesh.Connectivity || !mesh.Scalars || mesh.NumberOfPoints == 0))
    mesh.Validate(); // throws: the mesh lacks an array
  CellAssessment result;
  const std::size_t n = mesh.NumberOfTets;
  std::atomic<bool> invalid{ false };
  result.Footprints.resize(n);
  result.Classes.resize(n);
  result.Estimates.resize(n);
  worklet::AssessCells assess(mesh, lattice, table, threshold, result.Footprints.data(),
    result.Classes.data(), result.Estimates.data(), &invalid, exact);
  if (nearestDepths)
  {
    result.NearestDepths.resize(n);
    assess.Nearest = result.NearestDepths.data();
  }
  // Each point projected once where the cells share their points, each used twice or more on
  // average; not where every cell has points of its own (large cells received, four points a
  // cell) or a rank's cells use few of the points it holds.
  device::UninitializedVector<double> projected;
  if (2 * mesh.NumberOfPoints <= 4 * n)
  {
    projected.resize(3 * mesh.NumberOfPoints);
    invoker(mesh.NumberOfPoints, [&](std::size_t i) {
      double* p = &projected[3 * i];
      const Vec3 point = mesh.Point(std::int64_t(i));
      if (!(std::isfinite(point.X) && std::isfinite(point.Y) && std::isfinite(point.Z)))
        invalid.store(true, std::memory_order_relaxed);
      lattice.Project(point, p[0], p[1], p[2]);
    });
    assess.Projected = projected.data();
  }
  invoker(n, assess);
  // The first error in tetrahedron order, as the serial check reports it. A point no cell uses
  // may have raised the flag alone: then the mesh is whole.
  if (invalid.load())
    mesh.Validate();
  using Counts = std::array<std::uint64_t, 3>; // culled, small, large: CellClass's values
  Counts counts{};
  invoker.BlockReduce(n, std::size_t(1) << 16, counts, Counts{},
    [&](std::size_t begin, std::size_t end, Counts& block) {
      for (std::size_t i = begin; i < end; ++i)
        ++block[std::size_t(result.Classes[i])];
    },
    [](Counts& into, const Counts& block) {
      for (std::size_t k = 0; k < into.size(); ++k)
        into[k] += block[k];
    });
  result.CulledCells = counts[std::size_t(CellClass::Culled)];
  result.SmallCells = counts[std::size_t(CellClass::Small)];
  result.LargeCells = counts[std::size_t(CellClass::Large)];
  return result;
}

void CellAssessment::ListSmallAndLarge(const device::Invoker& invoker, bool classify,
  double threshold, std::vector<std::uint32_t>& small, std::vector<std::uint32_t>& large,
  const SampleLattice* frontToBack)
{
  // Bucket 0 the small cells, 1 the large, or with frontToBack one bucket for each front of a
  // small cell (FrontIndex + 1, in [0, SamplesPerRay]) and the large cells after them; a culled
  // cell goes to none. Both passes class a cell alike, so the second writes what the first
  // wrote.
  const std::size_t fronts = frontToBack ? std::size_t(frontToBack->SamplesPerRay) + 1 : 1;
  std::vector<std::uint32_t> listed;
  const std::vector<std::size_t> start = invoker.ScatterByBucket(this->Classes.size(),
    fronts + 1, std::size_t(1) << 14,
    [&](std::size_t i, auto&& to) {
      CellClass& c = this->Classes[i];
      if (c == CellClass::Culled)
        return;
      if (classify)
        c = double(this->Estimates[i]) < threshold ? CellClass::Small : CellClass::Large;
      if (c == CellClass::Large)
        to(fronts);
      else
        to(frontToBack ? std::size_t(FrontIndex(*frontToBack, IntegrationMode::Sampled,
                           this->NearestDepths[i]) + 1)
                       : 0);
    },
    [&](std::size_t total) { listed.resize(total); },
    [&](std::size_t i, std::size_t slot) { listed[slot] = std::uint32_t(i); });
  small.assign(listed.begin(), listed.begin() + std::ptrdiff_t(start[fronts]));
  large.assign(listed.begin() + std::ptrdiff_t(start[fronts]), listed.end());
  this->SmallCells = small.size();
  this->LargeCells = large.size();
}

std::vector<std::uint32_t> CellAssessment::Select(
  const device::Invoker& invoker, CellClass which) const
{
  // Count, then fill, in blocks so the fill can run in parallel and keep id order.
  const std::size_t n = this->Classes.size();
  const std::size_t block = 1 << 14;
  const std::size_t blocks = (n + block - 1) / block;
  std::vector<std::size_t> counts(blocks), offsets;
  invoker(blocks, [&](std::size_t b) {
    std::size_t count = 0;
    for (std::size_t i = b * block; i < std::min(n, (b + 1) * block); ++i)
      count += this->Classes[i] == which;
    counts[b] = count;
  }, 1);
  std::vector<std::uint32_t> ids(invoker.ExclusiveScan(counts, offsets));
  invoker(blocks, [&](std::size_t b) {
    std::size_t out = offsets[b];
    for (std::size_t i = b * block; i < std::min(n, (b + 1) * block); ++i)
      if (this->Classes[i] == which)
        ids[out++] = std::uint32_t(i);
  }, 1);
  return ids;
}

} // namespace hvr
