// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "PhaseTimer.h"

#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>

namespace hvr
{

const char* const RankFigures::Names[RankFigures::Count] = { "AssessSeconds",
  "ObjectOrderSamplingSeconds", "PartialCompositeSeconds", "EarlyRayTerminationSeconds",
  "OcclusionCullingSeconds", "ShadingSeconds", "ExchangeSeconds", "ImageOrderSamplingSeconds",
  "CompositingSeconds", "GatherSeconds", "TotalSeconds", "SmallCells", "LargeCells",
  "CulledCells", "OccludedCells", "ReceivedCells", "LargeCellsSent", "Samples",
  "PartialCompositesProduced", "PartialCompositesSent", "PartialCompositesReceived", "BytesSent",
  "BytesReceived", "MessagesSent", "MessagesReceived", "EstimatedBytesSent",
  "EstimatedBytesReceived", "SmallCellThreshold", "TilePixels", "EstimatedSamples",
  "SmallCellPixels" };

std::string RankFigures::PhaseName(int phase)
{
  const std::string name = RankFigures::Names[phase];
  return name.substr(0, name.size() - std::string("Seconds").size());
}

std::string RankFigures::LoadImbalanceName(int phase)
{
  return PhaseName(phase) + "LoadImbalance";
}

std::string RankFigures::CpuSecondsName(int phase)
{
  return PhaseName(phase) + "CpuSeconds";
}

std::string RankFigures::TransferSecondsName(int phase)
{
  return PhaseName(phase) + "TransferSeconds";
}

double LoadImbalance(const std::vector<RankFigures>& all, RankFigures::Metric metric)
{
  double slowest = 0, sum = 0;
  for (const RankFigures& f : all)
  {
    slowest = std::max(slowest, f.Values[metric]);
    sum += f.Values[metric];
  }
  return sum > 0 ? slowest / (sum / double(all.size())) : 1.0;
}

bool PhaseTimer::ComputesOnOneThread()
{
  using oneapi::tbb::global_control;
  return global_control::active_value(global_control::max_allowed_parallelism) <= 1;
}

PhaseTimer::Stamp PhaseTimer::Now() const
{
  timespec cpu;
  clock_gettime(this->ThreadClock ? CLOCK_THREAD_CPUTIME_ID : CLOCK_PROCESS_CPUTIME_ID, &cpu);
  return { std::chrono::steady_clock::now(), double(cpu.tv_sec) + 1e-9 * double(cpu.tv_nsec) };
}

void PhaseTimer::Run(const std::function<void(int, int)>& rank)
{
  const int count = this->Group.LocalCount();
  if (this->Concurrent <= 1)
  {
    for (int i = 0; i < count; ++i)
      rank(i, 0);
    return;
  }
  // The ranks are taken in order by whichever thread is free; what a rank computes does not
  // depend on which thread or slot runs it.
  std::atomic<int> next{ 0 };
  std::vector<std::exception_ptr> failures(std::size_t(this->Concurrent));
  auto slot = [&](int s) {
    try
    {
      oneapi::tbb::task_arena arena(1);
      arena.execute([&] {
        for (int i = next++; i < count; i = next++)
          rank(i, s);
      });
    }
    catch (...)
    {
      failures[std::size_t(s)] = std::current_exception();
      next = count;
    }
  };
  std::vector<std::thread> threads;
  for (int s = 1; s < this->Concurrent; ++s)
    threads.emplace_back(slot, s);
  slot(0);
  for (std::thread& t : threads)
    t.join();
  for (const std::exception_ptr& failure : failures)
    if (failure)
      std::rethrow_exception(failure);
}

void PhaseTimer::OnOneThread(const std::function<void()>& step)
{
  if (this->Concurrent <= 1)
    return step();
  oneapi::tbb::task_arena arena(1);
  arena.execute(step);
}

void PhaseTimer::Add(
  int local, RankFigures::Metric metric, const Stamp& start, double share, bool transfer)
{
  const Stamp end = Now();
  const double wall = share * std::chrono::duration<double>(end.Wall - start.Wall).count();
  RankFigures& f = this->Local[local];
  f.Values[metric] += wall;
  f.CpuSeconds[metric] += share * (end.Cpu - start.Cpu);
  if (transfer)
    f.TransferSeconds[metric] += wall;
}

void PhaseTimer::Move(int local, RankFigures::Metric from, RankFigures::Metric to, double seconds)
{
  RankFigures& f = this->Local[local];
  seconds = std::min(seconds, f.Values[from]);
  const double cpu = f.Values[from] > 0 ? f.CpuSeconds[from] * seconds / f.Values[from] : 0.0;
  f.Values[from] -= seconds;
  f.Values[to] += seconds;
  f.CpuSeconds[from] -= cpu;
  f.CpuSeconds[to] += cpu;
}

std::vector<RankFigures> PhaseTimer::Collect()
{
  const std::size_t locals = this->Local.size();
  // Values, CPU seconds and transfer seconds of one rank travel as one row of numbers.
  const std::size_t row = RankFigures::Count + 2 * RankFigures::PhaseCount;
  std::vector<double> rows(locals * row);
  for (std::size_t i = 0; i < locals; ++i)
  {
    RankFigures& f = this->Local[i];
    f.Values[RankFigures::TotalSeconds] = 0;
    f.CpuSeconds[RankFigures::TotalSeconds] = 0;
    for (int m = 0; m < RankFigures::TotalSeconds; ++m)
    {
      f.Values[RankFigures::TotalSeconds] += f.Values[m];
      f.CpuSeconds[RankFigures::TotalSeconds] += f.CpuSeconds[m];
    }
    double* out = &rows[i * row];
    std::copy(f.Values.begin(), f.Values.end(), out);
    std::copy(f.CpuSeconds.begin(), f.CpuSeconds.end(), out + RankFigures::Count);
    std::copy(f.TransferSeconds.begin(), f.TransferSeconds.end(),
      out + RankFigures::Count + RankFigures::PhaseCount);
  }
  const std::vector<double> all = this->Group.Gather(rows, row);
  std::vector<RankFigures> figures(all.size() / row);
  for (std::size_t r = 0; r < figures.size(); ++r)
  {
    const double* in = &all[r * row];
    std::copy(in, in + RankFigures::Count, figures[r].Values.begin());
    std::copy(in + RankFigures::Count, in + RankFigures::Count + RankFigures::PhaseCount,
      figures[r].CpuSeconds.begin());
    std::copy(in + RankFigures::Count + RankFigures::PhaseCount, in + row,
      figures[r].TransferSeconds.begin());
  }
  return figures;
}

} // namespace hvr
