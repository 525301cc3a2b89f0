// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The render's bookkeeping: each rank's time in each phase of the paper's Table 1 and its counts,
// and the load imbalance T_slowest / mean(T) (paper 5.4). A phase's time is non-idle time: a
// phase that ranks make together (exchange, gather) starts its clock after a barrier, so one
// rank's waiting for a slower one is not counted. Wall time is what the tables report; CPU time
// is kept beside it, because with one thread a rank it is the rank's compute even when more ranks
// than cores share the machine (the scale model's check, hvr-scale).
//
// The ranks of one process (virtual ranks) run one after another, or several at once: with
// concurrentRanks = C > 1, each rank's phase runs on one of C threads, in a one-thread TBB arena
// of its own (so its kernels run on that thread alone), and its CPU time is that thread's own
// CPU clock (CLOCK_THREAD_CPUTIME_ID). One rank after another, it is the process's CPU clock,
// which counts the rank's TBB threads, but where the process computes on one thread (TBB's
// allowed parallelism 1, as with --threads 1): then it is that thread's clock too, so that an MPI
// rank of one thread and a virtual rank are timed alike, without the CPU time of the process's
// other threads (MPI's, and TBB's workers, which do none of the rank's work). The steps the ranks make together run on one thread too
// when C > 1. A phase that writes anything shared between ranks must then write it in a way
// that does not depend on which rank comes first: the slot its phase is given (0 to Slots() - 1,
// no two ranks at once on one slot) indexes accumulators of integers, whose sums are the same in
// any order, and everything else a phase writes is its own rank's.

#include "Error.h"
#include "Progress.h"
#include "Ranks.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <ctime>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

namespace hvr
{

/// One rank's figures, in the order of Names.
struct RankFigures
{
  enum Metric
  {
    AssessSeconds,
    ObjectOrderSamplingSeconds,
    PartialCompositeSeconds,
    EarlyRayTerminationSeconds, ///< ordering cells and following opacity (0 with it off)
    /// culling the cells hidden behind an opaque front before they are classed (CullOccluded.h;
    /// 0 with early ray termination off)
    OcclusionCullingSeconds,
    ShadingSeconds, ///< each cell-pixel pair's Blinn-Phong factors (0 with shading off)
    ExchangeSeconds,
    ImageOrderSamplingSeconds,
    CompositingSeconds,
    GatherSeconds,
    TotalSeconds,
    SmallCells,
    LargeCells,
    CulledCells,
    OccludedCells, ///< of the culled cells, those hidden behind an opaque front (CullOccluded.h)
    ReceivedCells,
    LargeCellsSent,
    Samples,
    PartialCompositesProduced,
    PartialCompositesSent,
    PartialCompositesReceived,
    BytesSent,
    BytesReceived,
    MessagesSent,
    MessagesReceived,
    /// upper bounds, from the assessment, on BytesSent and on BytesReceived (counting what a
    /// rank sends to itself); the memory budget is checked on them before anything is sampled
    EstimatedBytesSent,
    EstimatedBytesReceived,
    SmallCellThreshold, ///< the threshold the frame used (the same on every rank)
    TilePixels,         ///< the pixels of the rank's image tile
    /// the assessment's estimated samples of the cells the rank samples: its small cells', and
    /// its tile's share of the large cells it receives (each cell's estimate times the fraction
    /// of its footprint inside the tile); what the threshold model prices (CostFit.h)
    EstimatedSamples,
    SmallCellPixels, ///< the pixels of the rank's small cells' footprints, summed
    Count
  };
  static constexpr int PhaseCount = TotalSeconds + 1; ///< the metrics that are times
  static const char* const Names[Count];

  /// "Assess" for AssessSeconds: the phase's name in messages and in HVR_TEST_FAIL.
  static std::string PhaseName(int phase);
  /// "AssessLoadImbalance" for AssessSeconds: the name of a phase's load imbalance figure.
  static std::string LoadImbalanceName(int phase);
  /// "AssessCpuSeconds" for AssessSeconds: the name of a phase's CPU time figure.
  static std::string CpuSecondsName(int phase);
  /// "ExchangeTransferSeconds" for ExchangeSeconds: the name of a phase's transfer time figure.
  static std::string TransferSecondsName(int phase);

  std::array<double, Count> Values{};
  std::array<double, PhaseCount> CpuSeconds{};
  /// The part of ExchangeSeconds and GatherSeconds spent moving data between ranks (the rest is
  /// packing and unpacking, this rank's own compute).
  std::array<double, PhaseCount> TransferSeconds{};
};

/// Load imbalance of one metric over the ranks: slowest / mean (1 when all are idle).
double LoadImbalance(const std::vector<RankFigures>& all, RankFigures::Metric metric);

class PhaseTimer
{
public:
  /// concurrentRanks: how many local ranks run at once (at least 1; the file's comment).
  PhaseTimer(Ranks& ranks, const ProgressCallback& progress, int concurrentRanks = 1)
    : Group(ranks)
    , Progress(progress)
    , Local(ranks.LocalCount())
    , Concurrent(std::max(1, std::min(concurrentRanks, ranks.LocalCount())))
    , ThreadClock(this->Concurrent > 1 || ComputesOnOneThread())
  {
  }

  /// Whether the process's kernels run on the calling thread alone: TBB's allowed parallelism
  /// is 1.
  static bool ComputesOnOneThread();

  /// How many slots the phases of ForEachRank see: the ranks that run at once.
  int Slots() const { return this->Concurrent; }

  /// Runs phase(local) for every local rank, or phase(local, slot) where phase takes two ints,
  /// adding each one's time to its metric; then reports progress. A rank's failure (an
  /// exception, std::bad_alloc included) is agreed on: every rank then throws the same
  /// hvr::Error, naming the failing ranks, before any of them enters the next collective.
  template <typename Phase>
  void ForEachRank(RankFigures::Metric metric, double progress, Phase&& phase)
  {
    const std::string name = RankFigures::PhaseName(metric);
    std::vector<std::string> errors(this->Group.LocalCount());
    this->Run([&](int i, int slot) {
      const Stamp start = this->Now();
      errors[i] = MessageOfFailure(name, [&] {
        InjectedFailure(name, this->Group.Rank(i));
        if constexpr (std::is_invocable_v<Phase&, int, int>)
          phase(i, slot);
        else
          phase(i);
      });
      this->Add(i, metric, start, 1.0, false);
    });
    this->Agree(errors);
    this->Report(progress);
  }

  /// Runs phase() once, a step all ranks make together; its time, after a barrier, goes to every
  /// local rank's metric (split evenly when this process runs several ranks). transfer: the step
  /// moves data between ranks (a network model prices it instead), rather than computing. A
  /// failure before the step (injected) is agreed on before any rank enters it, a failure in it
  /// after.
  template <typename Phase>
  void Together(RankFigures::Metric metric, double progress, Phase&& phase, bool transfer = true)
  {
    const std::string name = RankFigures::PhaseName(metric);
    std::vector<std::string> errors(this->Group.LocalCount());
    for (int i = 0; i < this->Group.LocalCount(); ++i)
      errors[i] = MessageOfFailure(name, [&] { InjectedFailure(name, this->Group.Rank(i)); });
    this->Agree(errors);
    this->Group.Barrier();
    const Stamp start = this->Now();
    std::string error;
    this->OnOneThread([&] { error = MessageOfFailure(name, phase); });
    this->Agree(std::vector<std::string>(this->Group.LocalCount(), error));
    for (int i = 0; i < this->Group.LocalCount(); ++i)
      this->Add(i, metric, start, 1.0 / double(this->Group.LocalCount()), transfer);
    this->Report(progress);
  }

  std::vector<RankFigures>& Figures() { return this->Local; }

  /// Moves seconds of a local rank's time from one metric to another (CPU time in proportion),
  /// where one timed step holds two phases of the paper's table.
  void Move(int local, RankFigures::Metric from, RankFigures::Metric to, double seconds);

  /// Sums each rank's phases into TotalSeconds; returns on rank 0 every rank's figures, rank
  /// after rank (empty on other processes).
  std::vector<RankFigures> Collect();

private:
  struct Stamp
  {
    std::chrono::steady_clock::time_point Wall;
    double Cpu;
  };
  /// The wall clock, and the CPU clock of the file's comment.
  Stamp Now() const;
  /// Calls rank(local, slot) for every local rank: one after another on this thread (slot 0),
  /// or on Slots() threads at once, each rank on one thread in a one-thread arena.
  void Run(const std::function<void(int, int)>& rank);
  /// Runs step on this thread alone when ranks run at once, else as it comes.
  void OnOneThread(const std::function<void()>& step);
  /// Adds share of the time since start to the local rank's metric (and to its transfer time).
  void Add(int local, RankFigures::Metric metric, const Stamp& start, double share, bool transfer);
  /// Throws the agreed error when any rank failed.
  void Agree(const std::vector<std::string>& errors)
  {
    const std::string agreed = this->Group.AgreeOnError(errors);
    if (!agreed.empty())
      throw AgreedError(agreed);
  }
  void Report(double progress)
  {
    if (this->Progress)
      this->Progress(progress);
  }

  Ranks& Group;
  ProgressCallback Progress;
  std::vector<RankFigures> Local;
  int Concurrent;
  bool ThreadClock; ///< the CPU clock is this thread's (the file's comment)
};

} // namespace hvr
