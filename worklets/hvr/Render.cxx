// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "Render.h"

#include "AssessCells.h"
#include "Composite.h"
#include "CullOccluded.h"
#include "Error.h"
#include "Exchange.h"
#include "Gather.h"
#include "ImageTiling.h"
#include "IntegrateCells.h"
#include "RankWork.h"
#include "SampleCells.h"
#include "ThresholdModel.h"
#include "TileWork.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>

namespace hvr
{

RenderMode ParseRenderMode(const std::string& name)
{
  if (name == "object")
    return RenderMode::ObjectOrder;
  if (name == "image")
    return RenderMode::ImageOrder;
  if (name == "hybrid")
    return RenderMode::Hybrid;
  throw Error("unknown mode '" + name + "': use object, image or hybrid");
}

double EffectiveThreshold(RenderMode mode, double threshold)
{
  switch (mode)
  {
    case RenderMode::ObjectOrder:
      return std::numeric_limits<double>::infinity();
    case RenderMode::ImageOrder:
      return 1.0;
    case RenderMode::Hybrid:
      return threshold;
  }
  return threshold;
}

namespace
{
using F = RankFigures;

/// Adds to f's EstimatedSamples those of the cells in window (each cell's estimate times the
/// fraction of its footprint inside), and to its SmallCellPixels their pixels there if small.
void CountEstimatedWork(const device::Invoker& invoker, const CellAssessment& a,
  const std::vector<std::uint32_t>& cells, const PixelWindow& window, bool small, RankFigures& f)
{
  using Sums = std::array<double, 2>; // samples, pixels
  Sums sums{};
  invoker.BlockReduce(cells.size(), TileWork::BlockCells, sums, Sums{},
    [&](std::size_t begin, std::size_t end, Sums& block) {
      for (std::size_t k = begin; k < end; ++k)
      {
        const std::uint32_t c = cells[k];
        const CellFootprint& p = a.Footprints[c];
        const double all = double(p.X1 - p.X0 + 1) * double(p.Y1 - p.Y0 + 1);
        const double inside =
          double(std::max(0, std::min(p.X1 + 1, window.X1) - std::max(p.X0, window.X0))) *
          double(std::max(0, std::min(p.Y1 + 1, window.Y1) - std::max(p.Y0, window.Y0)));
        block[0] += double(a.Estimates[c]) * inside / all;
        block[1] += inside;
      }
    },
    [](Sums& into, const Sums& block) {
      into[0] += block[0];
      into[1] += block[1];
    });
  f.Values[F::EstimatedSamples] += sums[0];
  if (small)
    f.Values[F::SmallCellPixels] += sums[1];
}

/// Phase 1 for one rank, once the threshold is known: its small and its large cells.
/// chosen: the threshold was chosen after the assessment, which classified at infinity.
/// frontToBack: list the small cells in FrontToBack's order on that lattice (null: id order).
void ListCells(const device::Invoker& invoker, double threshold, bool chosen,
  const PixelWindow& image, const SampleLattice* frontToBack, RankWork& work, RankFigures& f)
{
  work.Assessment.ListSmallAndLarge(
    invoker, chosen, threshold, work.Small, work.Large, frontToBack);
  f.Values[F::SmallCells] = double(work.Assessment.SmallCells);
  f.Values[F::LargeCells] = double(work.Assessment.LargeCells);
  f.Values[F::CulledCells] = double(work.Assessment.CulledCells);
  f.Values[F::SmallCellThreshold] = threshold;
  CountEstimatedWork(invoker, work.Assessment, work.Small, image, true, f);
}

/// The assessment's nearest depths, for early ray termination; null when it has none.
const float* NearestDepths(const CellAssessment& assessment)
{
  return assessment.NearestDepths.empty() ? nullptr : assessment.NearestDepths.data();
}

/// Phase 4 for one rank: assess the large cells it received (all are large at threshold 1) and
/// sample them over its tile; their partial composites join the tile's. keys: the lattice the
/// partial composites are keyed on (the ExactKeyLattice in exact mode, else lattice). own: the
/// rank's mesh, whose large cells a single rank kept rather than received (RankWork).
void SampleReceivedCells(const device::Invoker& invoker, const SampleLattice& lattice,
  const SampleLattice& keys, const TransferFunctionTable& table, const PixelWindow& tile,
  IntegrationMode integration, const Effects& effects, const TetMesh& own, RankWork& work,
  RankFigures& f)
{
  if (work.KeptLargeCells)
  {
    // The very cells the exchange would have copied, in the same order, with the footprints
    // their copies would get: the same samples (and image).
    CountEstimatedWork(invoker, work.Assessment, work.Large, tile, false, f);
    const std::vector<PartialComposite> partials =
      SampleCellsInWindow(invoker, own, work.Large, work.Assessment.Footprints.data(), keys,
        table, tile, work.ImageOrder, nullptr, integration, effects,
        NearestDepths(work.Assessment));
    work.Partials.insert(work.Partials.end(), partials.begin(), partials.end());
    work.Assessment = CellAssessment();
    std::vector<std::uint32_t>().swap(work.Large);
    return;
  }
  const TetMesh received = work.ReceivedCells.View();
  const CellAssessment assessment = AssessAllCells(invoker, received, lattice, table, 1.0,
    integration == IntegrationMode::Exact, effects.EarlyRayTermination);
  const std::vector<std::uint32_t> large = assessment.Select(invoker, CellClass::Large);
  CountEstimatedWork(invoker, assessment, large, tile, false, f);
  const std::vector<PartialComposite> partials =
    SampleCellsInWindow(invoker, received, large, assessment.Footprints.data(), keys, table,
      tile, work.ImageOrder, nullptr, integration, effects, NearestDepths(assessment));
  work.Partials.insert(work.Partials.end(), partials.begin(), partials.end());
  work.ReceivedCells = TetMeshData();
}

/// What the exchange can move, bounded from the assessment before anything is sampled: a small
/// cell sends at most one partial composite for each pixel of its footprint, to the owners of
/// the tiles it overlaps, and a large cell one record to each of them, which samples it into at
/// most one partial composite for each of its pixels there. Per tile t: Incoming[3 t] partial
/// composites, Incoming[3 t + 1] records and Incoming[3 t + 2] image-order partial composites,
/// summed over every rank's cells. Every figure is a whole number, exact in a double, so the
/// sums are the same in any order: each rank adds its cells in parallel blocks, into the sums of
/// its slot (PhaseTimer.h), and Merge adds the slots up.
struct ExchangeBound
{
  std::vector<double> SentPartials, SentRecords; ///< for each local rank
  std::vector<double> Incoming;
  const ImageTiling& Tiling;

  struct Sums
  {
    double Partials = 0, Records = 0;
    std::vector<double> Incoming;
  };
  Sums Zero;
  std::vector<Sums> Slots;

  ExchangeBound(const ImageTiling& tiling, int localRanks, int slots)
    : SentPartials(localRanks, 0.0)
    , SentRecords(localRanks, 0.0)
    , Incoming(3 * std::size_t(tiling.Count()), 0.0)
    , Tiling(tiling)
    , Zero{ 0, 0, Incoming }
    , Slots(std::size_t(slots), Zero)
  {
  }

  /// Adds local rank i's cells (its assessment and cell lists, phase 1), on its slot.
  void Add(int i, const RankWork& w, const device::Invoker& invoker, int slot)
  {
    const CellFootprint* footprints = w.Assessment.Footprints.data();
    auto fold = [](Sums& into, const Sums& block) {
      into.Partials += block.Partials;
      into.Records += block.Records;
      for (std::size_t k = 0; k < into.Incoming.size(); ++k)
        into.Incoming[k] += block.Incoming[k];
    };
    Sums& into = this->Slots[std::size_t(slot)];
    into.Partials = into.Records = 0;
    invoker.BlockReduce(w.Small.size(), TileWork::BlockCells, into, this->Zero,
      [&](std::size_t begin, std::size_t end, Sums& sums) {
        for (std::size_t k = begin; k < end; ++k)
        {
          const CellFootprint& f = footprints[w.Small[k]];
          sums.Partials += double(f.X1 - f.X0 + 1) * double(f.Y1 - f.Y0 + 1);
          this->Tiling.ForEachOverlap(f.X0, f.X1, f.Y0, f.Y1,
            [&](int t, double inside) { sums.Incoming[3 * std::size_t(t)] += inside; });
        }
      },
      fold);
    invoker.BlockReduce(w.Large.size(), TileWork::BlockCells, into, this->Zero,
      [&](std::size_t begin, std::size_t end, Sums& sums) {
        for (std::size_t k = begin; k < end; ++k)
        {
          const CellFootprint& f = footprints[w.Large[k]];
          this->Tiling.ForEachOverlap(f.X0, f.X1, f.Y0, f.Y1, [&](int t, double inside) {
            sums.Records += 1;
            sums.Incoming[3 * std::size_t(t) + 1] += 1;
            sums.Incoming[3 * std::size_t(t) + 2] += inside;
          });
        }
      },
      fold);
    this->SentPartials[i] = into.Partials;
    this->SentRecords[i] = into.Records;
  }

  /// Adds the slots' sums into Incoming, once every local rank has been added.
  void Merge()
  {
    for (Sums& slot : this->Slots)
    {
      for (std::size_t k = 0; k < this->Incoming.size(); ++k)
        this->Incoming[k] += slot.Incoming[k];
      slot = Sums();
    }
  }

  /// Bytes local rank i sends at most, and receives at most for tile t, in messages.
  double SentBytes(int i) const
  {
    return this->SentPartials[i] * sizeof(PartialComposite) +
      this->SentRecords[i] * sizeof(LargeCellRecord);
  }
  double ReceivedBytes(std::size_t t) const
  {
    return this->Incoming[3 * t] * sizeof(PartialComposite) +
      this->Incoming[3 * t + 1] * sizeof(LargeCellRecord);
  }

  /// What local rank i (of tile t) holds at most for the exchange: its partial composites and
  /// large cells packed and in its lists, what it receives packed and unpacked, the received
  /// cells as a mesh with their assessment, and their partial composites.
  double RankBytes(int i, std::size_t t) const
  {
    constexpr double meshBytesPerCell = 4 * (3 * sizeof(double) + sizeof(std::int64_t) +
      sizeof(float)) + sizeof(CellFootprint) + sizeof(CellClass) + sizeof(float);
    return 2 * this->SentBytes(i) + 2 * this->ReceivedBytes(t) +
      this->Incoming[3 * t + 1] * meshBytesPerCell +
      this->Incoming[3 * t + 2] * sizeof(PartialComposite);
  }
};

/// Throws when rank's share of the exchange (ExchangeBound::RankBytes) is estimated above the
/// budget: before sampling allocates it.
void CheckCellMemory(const ExchangeBound& bound, int i, std::size_t tile, int rank, double budget)
{
  const double bytes = bound.RankBytes(i, tile);
  auto megabytes = [](double b) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f MB", b / 1048576.0);
    return std::string(text);
  };
  if (bytes > budget)
    throw Error("rank " + std::to_string(rank) + "'s partial composites and large cells need "
      "about " + megabytes(bytes) + " (at most " + megabytes(bound.SentBytes(i)) + " to send, " +
      megabytes(bound.ReceivedBytes(tile)) + " to receive for its tile), more than the " +
      megabytes(budget) + " the memory limit leaves after the image; render on more ranks, "
      "with fewer samples per ray or a smaller image, or raise the limit (--memory-limit, "
      "MemoryLimit)");
}

/// What each rank counted, and the split of each sampling step's time between sampling and
/// building partial composites, into its figures.
void RecordFigures(const std::vector<RankWork>& work, PhaseTimer& timer)
{
  for (std::size_t i = 0; i < work.size(); ++i)
  {
    const RankWork& w = work[i];
    RankFigures& f = timer.Figures()[i];
    // Each sampling step also built its partial composites, and followed the rays or shaded
    // them where the render called for it: each of those times is a phase of its own.
    const std::pair<F::Metric, double SamplingCounters::*> parts[] = {
      { F::PartialCompositeSeconds, &SamplingCounters::PartialCompositeSeconds },
      { F::EarlyRayTerminationSeconds, &SamplingCounters::EarlyRayTerminationSeconds },
      { F::ShadingSeconds, &SamplingCounters::ShadingSeconds }
    };
    for (const auto& [metric, seconds] : parts)
    {
      timer.Move(int(i), F::ObjectOrderSamplingSeconds, metric, w.ObjectOrder.*seconds);
      timer.Move(int(i), F::ImageOrderSamplingSeconds, metric, w.ImageOrder.*seconds);
    }
    f.Values[F::Samples] = double(w.ObjectOrder.Samples + w.ImageOrder.Samples);
    f.Values[F::PartialCompositesProduced] =
      double(w.ObjectOrder.PartialComposites + w.ImageOrder.PartialComposites);
    f.Values[F::PartialCompositesSent] = double(w.PartialExchange.Sent);
    f.Values[F::PartialCompositesReceived] = double(w.PartialExchange.Received);
    f.Values[F::LargeCellsSent] = double(w.CellExchange.Sent);
    f.Values[F::ReceivedCells] = double(w.CellExchange.Received);
    f.Values[F::BytesSent] = double(w.PartialExchange.BytesSent + w.CellExchange.BytesSent);
    f.Values[F::BytesReceived] =
      double(w.PartialExchange.BytesReceived + w.CellExchange.BytesReceived);
    f.Values[F::MessagesSent] =
      double(w.PartialExchange.MessagesSent + w.CellExchange.MessagesSent);
    f.Values[F::MessagesReceived] =
      double(w.PartialExchange.MessagesReceived + w.CellExchange.MessagesReceived);
  }
}
} // namespace

Image Render(Ranks& ranks, const device::Invoker& invoker, const std::vector<TetMesh>& meshes,
  const SampleLattice& lattice, const TransferFunctionTable& table, double threshold,
  const float background[4], std::vector<RankFigures>& figures, const ProgressCallback& progress,
  double cellMemoryBytes, IntegrationMode integration, const Effects& effects, TileSizing sizing,
  int concurrentRanks)
{
  // The exact mode keys its partial composites on a finer lattice (IntegrateCells.h) and
  // assesses cells on the requested one, so the hybrid threshold keeps its meaning.
  const bool exact = integration == IntegrationMode::Exact;
  const SampleLattice keys = exact ? ExactKeyLattice(lattice) : lattice;
  const ImageTiling equal(lattice.Width, lattice.Height, ranks.Size());
  const PixelWindow image{ 0, 0, lattice.Width, lattice.Height };
  std::vector<RankWork> work(ranks.LocalCount());
  PhaseTimer timer(ranks, progress, concurrentRanks);
  std::vector<RankFigures>& local = timer.Figures();

  // 1. Assess (which validates each mesh as it reads it); a threshold of 0 is chosen for this
  // frame by the cost model (ThresholdModel.h), and the cells are classed again once it is known.
  const bool choose = !(threshold >= 1.0);
  timer.ForEachRank(F::AssessSeconds, 0.04, [&](int i) {
    work[i].Assessment =
      AssessAllCells(invoker, meshes[i], lattice, table, choose ? HUGE_VAL : threshold, exact,
        effects.EarlyRayTermination);
  });
  // Early ray termination in the sampled mode: each rank culls its cells hidden behind an opaque
  // front of its own cells before they are classed, listed, binned and sampled (CullOccluded.h).
  if (effects.EarlyRayTermination && effects.OcclusionCulling && !exact)
    timer.ForEachRank(F::OcclusionCullingSeconds, 0.045, [&](int i) {
      local[i].Values[F::OccludedCells] =
        double(CullOccludedCells(invoker, meshes[i], lattice, table, work[i].Assessment));
    });
  std::vector<const CellAssessment*> assessments;
  for (const RankWork& w : work)
    assessments.push_back(&w.Assessment);
  if (choose)
    timer.Together(F::AssessSeconds, 0.05, [&] {
      threshold = ThresholdForFrame(ranks, equal, assessments, ThresholdCosts(), sizing, invoker);
    }, false);
  // The tiles, from the cells of every rank once each cell's side is known.
  TileWork tileWork(lattice.Width, lattice.Height, ranks.Size(), ThresholdCosts(), timer.Slots());
  // One rank's one tile is the whole image, whatever the work: nothing to cut.
  const bool byWork = sizing == TileSizing::ByWork && ranks.Size() > 1;
  // Early ray termination in the sampled mode lists the small cells front to back as it lists
  // them, so that the object-order pass need not sort them (at most SmallKeys front indices).
  const bool listFrontToBack = effects.EarlyRayTermination && !exact &&
    std::size_t(lattice.SamplesPerRay) + 1 <= device::Invoker::SmallKeys;
  timer.ForEachRank(F::AssessSeconds, 0.05, [&](int i, int slot) {
    ListCells(invoker, threshold, choose, image,
      listFrontToBack && !work[i].Assessment.NearestDepths.empty() ? &lattice : nullptr, work[i],
      local[i]);
    if (byWork)
      tileWork.AddRows(ranks.Rank(i), work[i].Assessment, invoker, slot);
  });
  ImageTiling tiling = equal;
  if (byWork)
  {
    timer.Together(F::AssessSeconds, 0.05, [&] { tileWork.CutBands(ranks); }, false);
    // Under early ray termination, where the cells fill the view, equal tiles (TileWork.h).
    if (!effects.EarlyRayTermination || tileWork.CoveredFraction() < TileWork::FillsTheView)
    {
      timer.ForEachRank(F::AssessSeconds, 0.05,
        [&](int i, int slot) { tileWork.AddColumns(work[i].Assessment, invoker, slot); });
      timer.Together(F::AssessSeconds, 0.05, [&] { tiling = tileWork.CutTiles(ranks); }, false);
    }
  }
  // What the exchange will move, bounded from every rank's cells, and checked against the
  // memory budget by the ranks that send it and by the one that receives it.
  ExchangeBound bound(tiling, ranks.LocalCount(), timer.Slots());
  timer.ForEachRank(F::AssessSeconds, 0.05, [&](int i, int slot) {
    bound.Add(i, work[i], invoker, slot);
    const PixelWindow tile = tiling.Tile(ranks.Rank(i));
    local[i].Values[F::TilePixels] = tile.Empty() ? 0.0 : double(tile.Width()) * tile.Height();
  });
  timer.Together(F::AssessSeconds, 0.05, [&] {
    bound.Merge();
    ranks.SumOverProcesses(bound.Incoming);
  }, false);
  timer.ForEachRank(F::AssessSeconds, 0.05, [&](int i) {
    const std::size_t tile = std::size_t(ranks.Rank(i));
    local[i].Values[F::EstimatedBytesSent] = bound.SentBytes(i);
    local[i].Values[F::EstimatedBytesReceived] = bound.ReceivedBytes(tile);
    if (cellMemoryBytes > 0)
      CheckCellMemory(bound, i, tile, ranks.Rank(i), cellMemoryBytes);
  });
  timer.ForEachRank(F::ObjectOrderSamplingSeconds, 0.45, [&](int i) {
    work[i].Partials = SampleCellsInWindow(invoker, meshes[i], work[i].Small,
      work[i].Assessment.Footprints.data(), keys, table, image, work[i].ObjectOrder, nullptr,
      integration, effects, NearestDepths(work[i].Assessment),
      listFrontToBack && !work[i].Assessment.NearestDepths.empty());
    std::vector<std::uint32_t>().swap(work[i].Small);
  });
  ExchangePartialsAndLargeCells(invoker, ranks, timer, tiling, keys, meshes, work);
  timer.ForEachRank(F::ImageOrderSamplingSeconds, 0.9, [&](int i) {
    SampleReceivedCells(invoker, lattice, keys, table, tiling.Tile(ranks.Rank(i)), integration,
      effects, meshes[i], work[i], local[i]);
  });
  std::vector<std::vector<float>> tiles(work.size());
  timer.ForEachRank(F::CompositingSeconds, 0.95, [&](int i) {
    tiles[i] =
      CompositeTile(invoker, work[i].Partials, keys, tiling.Tile(ranks.Rank(i)), background, exact);
  });
  Image result;
  timer.Together(F::GatherSeconds, 1.0, [&] { result = GatherImage(ranks, tiling, tiles); });

  RecordFigures(work, timer);
  figures = timer.Collect();
  return result;
}

} // namespace hvr
