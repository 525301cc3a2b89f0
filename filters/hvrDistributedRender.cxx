// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "hvrDistributedRender.h"

#include "hvrExchange.h"

#include "hvr/ImageTiling.h"

#include <vtkMultiProcessController.h>

#include <chrono>
#include <limits>

namespace hvr
{

const char* const DistributedFigures::Names[DistributedFigures::Count] = { "AssessSeconds",
  "ObjectOrderSamplingSeconds", "PartialCompositeSeconds", "ExchangeSeconds",
  "ImageOrderSamplingSeconds", "CompositingSeconds", "GatherSeconds", "TotalSeconds",
  "SmallCells", "LargeCells", "CulledCells", "ReceivedCells", "LargeCellsSent", "Samples",
  "PartialCompositesProduced", "PartialCompositesSent", "PartialCompositesReceived", "BytesSent",
  "BytesReceived" };

namespace
{

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t)
{
  return std::chrono::duration<double>(Clock::now() - t).count();
}

/// A large cell on the wire: its four points and their scalars.
struct LargeCellRecord
{
  double Points[12];
  float Scalars[4];
};

/// Partial composites grouped by the rank owning their pixel (a stable counting sort).
std::vector<PartialComposite> PackPartials(const std::vector<PartialComposite>& partials,
  const SampleLattice& lattice, const ImageTiling& tiling, std::vector<std::uint64_t>& counts)
{
  const int ranks = tiling.Count();
  counts.assign(ranks, 0);
  std::vector<int> owner(partials.size());
  for (std::size_t i = 0; i < partials.size(); ++i)
  {
    const std::size_t pixel = partials[i].Start / std::size_t(lattice.SamplesPerRay);
    owner[i] = tiling.Owner(int(pixel % lattice.Width), int(pixel / lattice.Width));
    ++counts[owner[i]];
  }
  std::vector<std::uint64_t> next(ranks, 0);
  for (int r = 1; r < ranks; ++r)
    next[r] = next[r - 1] + counts[r - 1];
  std::vector<PartialComposite> packed(partials.size());
  for (std::size_t i = 0; i < partials.size(); ++i)
    packed[next[owner[i]]++] = partials[i];
  return packed;
}

/// Every large cell, once for each rank whose tile its footprint overlaps, grouped by rank.
std::vector<LargeCellRecord> PackLargeCells(const TetMesh& mesh, const CellAssessment& assessment,
  const std::vector<std::uint32_t>& large, const ImageTiling& tiling,
  std::vector<std::uint64_t>& counts)
{
  const int ranks = tiling.Count();
  counts.assign(ranks, 0);
  auto forEachOwner = [&](const CellFootprint& f, auto&& visit) {
    const int c0 = tiling.Owner(f.X0, 0) % tiling.Columns;
    const int c1 = tiling.Owner(f.X1, 0) % tiling.Columns;
    const int r0 = tiling.Owner(0, f.Y0) / tiling.Columns;
    const int r1 = tiling.Owner(0, f.Y1) / tiling.Columns;
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c)
        if (!tiling.Tile(r * tiling.Columns + c).Empty())
          visit(r * tiling.Columns + c);
  };
  for (std::uint32_t cell : large)
    forEachOwner(assessment.Footprints[cell], [&](int rank) { ++counts[rank]; });
  std::vector<std::uint64_t> next(ranks, 0);
  for (int r = 1; r < ranks; ++r)
    next[r] = next[r - 1] + counts[r - 1];
  std::vector<LargeCellRecord> packed(next[ranks - 1] + counts[ranks - 1]);
  for (std::uint32_t cell : large)
  {
    LargeCellRecord record;
    const std::int64_t* c = mesh.Connectivity + 4 * std::size_t(cell);
    for (int i = 0; i < 4; ++i)
      for (int a = 0; a < 3; ++a)
        record.Points[3 * i + a] = mesh.Points[3 * c[i] + a];
    mesh.TetScalars(cell, record.Scalars);
    forEachOwner(assessment.Footprints[cell], [&](int rank) { packed[next[rank]++] = record; });
  }
  return packed;
}

/// The received large cells as a mesh of their own (four points a tetrahedron).
TetMeshData UnpackLargeCells(const std::vector<LargeCellRecord>& cells)
{
  TetMeshData mesh;
  mesh.Points.resize(12 * cells.size());
  mesh.Scalars.resize(4 * cells.size());
  mesh.Connectivity.resize(4 * cells.size());
  for (std::size_t t = 0; t < cells.size(); ++t)
  {
    std::copy(cells[t].Points, cells[t].Points + 12, &mesh.Points[12 * t]);
    std::copy(cells[t].Scalars, cells[t].Scalars + 4, &mesh.Scalars[4 * t]);
    for (int i = 0; i < 4; ++i)
      mesh.Connectivity[4 * t + i] = std::int64_t(4 * t + i);
  }
  return mesh;
}

} // namespace

Image RenderDistributed(vtkMultiProcessController* controller, const device::Invoker& invoker,
  const TetMesh& mesh, const SampleLattice& lattice, const TransferFunctionTable& table,
  double threshold, const float background[4], DistributedFigures& figures,
  std::vector<DistributedFigures>& allFigures, const ProgressCallback& progress)
{
  using F = DistributedFigures;
  const DirectSend exchange(controller);
  const int rank = exchange.Rank(), ranks = exchange.Size();
  auto barrier = [&] {
    if (ranks > 1)
      controller->Barrier();
  };
  auto report = [&](double f) {
    if (progress)
      progress(f);
  };
  double* v = figures.Values.data();
  const ImageTiling tiling(lattice.Width, lattice.Height, ranks);
  const PixelWindow image{ 0, 0, lattice.Width, lattice.Height };
  const PixelWindow tile = tiling.Tile(rank);

  // 1. Assess.
  Clock::time_point t = Clock::now();
  const CellAssessment assessment = AssessAllCells(invoker, mesh, lattice, table, threshold);
  v[F::SmallCells] = double(assessment.SmallCells);
  v[F::LargeCells] = double(assessment.LargeCells);
  v[F::CulledCells] = double(assessment.CulledCells);
  const std::vector<std::uint32_t> large = assessment.Select(invoker, CellClass::Large);
  v[F::AssessSeconds] = Since(t);
  report(0.05);

  // 2. Object-order sampling of the small cells, over the whole image.
  SamplingCounters objectOrder;
  std::vector<PartialComposite> partials =
    SampleCellsInWindow(invoker, mesh, assessment.Select(invoker, CellClass::Small),
      assessment.Footprints.data(), lattice, table, image, objectOrder);
  report(0.45);

  // 3. Exchange: partial composites to their pixel's owner, large cells to every tile they cover.
  barrier();
  t = Clock::now();
  ExchangeCounters partialCounters, cellCounters;
  std::vector<std::uint64_t> counts;
  std::vector<PartialComposite> packed = PackPartials(partials, lattice, tiling, counts);
  std::vector<PartialComposite>().swap(partials);
  std::vector<PartialComposite> tilePartials = exchange.Exchange(packed, counts, partialCounters);
  std::vector<PartialComposite>().swap(packed);
  // With one rank every large cell stays, and is sampled from the mesh itself.
  const bool alone = ranks == 1;
  TetMeshData received;
  if (alone)
    cellCounters.Sent = cellCounters.Received = large.size();
  else
    received = UnpackLargeCells(exchange.Exchange(
      PackLargeCells(mesh, assessment, large, tiling, counts), counts, cellCounters));
  v[F::ExchangeSeconds] = Since(t);
  v[F::PartialCompositesSent] = double(partialCounters.Sent);
  v[F::PartialCompositesReceived] = double(partialCounters.Received);
  v[F::LargeCellsSent] = double(cellCounters.Sent);
  v[F::ReceivedCells] = double(cellCounters.Received);
  v[F::BytesSent] = double(partialCounters.BytesSent + cellCounters.BytesSent);
  v[F::BytesReceived] = double(partialCounters.BytesReceived + cellCounters.BytesReceived);
  report(0.55);

  // 4. Image-order sampling of the received large cells, over this rank's tile only.
  t = Clock::now();
  const TetMesh receivedMesh = alone ? mesh : received.View();
  const CellAssessment receivedAssessment =
    alone ? CellAssessment() : AssessAllCells(invoker, receivedMesh, lattice, table, 1.0);
  const CellAssessment& largeAssessment = alone ? assessment : receivedAssessment;
  SamplingCounters imageOrder;
  std::vector<PartialComposite> largePartials = SampleCellsInWindow(invoker, receivedMesh,
    alone ? large : receivedAssessment.Select(invoker, CellClass::Large),
    largeAssessment.Footprints.data(), lattice, table, tile, imageOrder);
  const double imageOrderWall = Since(t);
  report(0.9);

  // 5. Composite this rank's tile.
  t = Clock::now();
  tilePartials.insert(tilePartials.end(), largePartials.begin(), largePartials.end());
  std::vector<PartialComposite>().swap(largePartials);
  SortPartialComposites(invoker, tilePartials);
  std::vector<float> tileRgba(4 * std::size_t(std::max(0, tile.Width())) *
    std::size_t(std::max(0, tile.Height())));
  if (!tile.Empty())
    CompositeWindow(invoker, tilePartials, lattice, tile, background, tileRgba.data());
  v[F::CompositingSeconds] = Since(t);

  v[F::ObjectOrderSamplingSeconds] = objectOrder.SamplingSeconds;
  v[F::PartialCompositeSeconds] =
    objectOrder.PartialCompositeSeconds + imageOrder.PartialCompositeSeconds;
  // The image-order phase is its sampling pass plus assessing what arrived.
  v[F::ImageOrderSamplingSeconds] = imageOrderWall - imageOrder.PartialCompositeSeconds;
  v[F::Samples] = double(objectOrder.Samples + imageOrder.Samples);
  v[F::PartialCompositesProduced] =
    double(objectOrder.PartialComposites + imageOrder.PartialComposites);

  // 6. Gather the tiles on rank 0.
  barrier();
  t = Clock::now();
  Image result;
  std::vector<float> gathered;
  std::vector<vtkIdType> lengths(ranks), offsets(ranks);
  vtkIdType total = 0;
  for (int r = 0; r < ranks; ++r)
  {
    const PixelWindow w = tiling.Tile(r);
    lengths[r] = w.Empty() ? 0 : 4 * vtkIdType(w.Width()) * w.Height();
    offsets[r] = total;
    total += lengths[r];
  }
  if (ranks > 1)
  {
    if (rank == 0)
      gathered.resize(total);
    controller->GatherV(tileRgba.data(), gathered.data(), vtkIdType(tileRgba.size()),
      lengths.data(), offsets.data(), 0);
  }
  else
    gathered.swap(tileRgba);
  if (rank == 0)
  {
    result.Width = lattice.Width;
    result.Height = lattice.Height;
    result.Rgba.resize(4 * lattice.PixelCount());
    for (int r = 0; r < ranks; ++r)
    {
      const PixelWindow w = tiling.Tile(r);
      for (int y = w.Y0; y < w.Y1; ++y)
        std::copy_n(&gathered[offsets[r] + 4 * std::size_t(y - w.Y0) * w.Width()],
          4 * w.Width(), &result.Rgba[4 * (std::size_t(y) * lattice.Width + w.X0)]);
    }
  }
  v[F::GatherSeconds] = Since(t);
  v[F::TotalSeconds] = 0;
  for (int m = 0; m < F::TotalSeconds; ++m)
    v[F::TotalSeconds] += v[m];

  allFigures.assign(rank == 0 ? ranks : 0, DistributedFigures());
  if (ranks > 1)
  {
    std::vector<double> all(rank == 0 ? std::size_t(ranks) * F::Count : 0);
    controller->Gather(v, all.data(), F::Count, 0);
    for (int r = 0; rank == 0 && r < ranks; ++r)
      std::copy_n(&all[std::size_t(r) * F::Count], F::Count, allFigures[r].Values.data());
  }
  else
    allFigures[0] = figures;
  report(1.0);
  return result;
}

double LoadImbalance(const std::vector<DistributedFigures>& all, DistributedFigures::Metric metric)
{
  double slowest = 0, sum = 0;
  for (const DistributedFigures& f : all)
  {
    slowest = std::max(slowest, f.Values[metric]);
    sum += f.Values[metric];
  }
  return sum > 0 ? slowest / (sum / double(all.size())) : 1.0;
}

} // namespace hvr
