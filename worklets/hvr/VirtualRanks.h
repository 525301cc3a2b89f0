// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// N ranks in one process (Ranks.h). The pipeline runs each phase for every rank, one rank after
// another or a few at once (PhaseTimer.h), on the real kernels; the collectives below run on one
// thread, between phases; an exchange moves each rank's outbox into its destinations'
// inboxes in memory. Every message between two different ranks is logged with its size, so a
// network model (the scale model of hvr-scale) can price the exchange a real machine would make.
// With N = 1 it is the one-process render: nothing crosses between ranks. The ranks are placed on
// nodes of ranksPerNode in order, for the exchange through the nodes (NodeExchange.h) and for
// the network model that prices its messages.

#include "Ranks.h"

namespace hvr
{

class VirtualRanks : public Ranks
{
public:
  /// One message of an exchange between two different ranks. Round numbers the exchanges
  /// (0 for the first since construction).
  struct Message
  {
    std::int32_t Source, Destination, Round;
    std::uint64_t Bytes;
  };

  /// Throws hvr::Error when count or ranksPerNode is below 1.
  explicit VirtualRanks(int count, int ranksPerNode = 1);

  int Size() const override { return this->Count; }
  int LocalCount() const override { return this->Count; }
  int Rank(int local) const override { return local; }
  int RanksPerNode() const override { return this->PerNode; }

  void Exchange(const std::vector<Outbox>& outboxes, std::size_t itemBytes,
    std::vector<ExchangeCounters>& counters, const Inbox& inbox) override;
  std::vector<float> GatherTiles(const std::vector<std::vector<float>>& tiles,
    const std::vector<std::uint64_t>& lengths) override;
  void AllReduce(std::vector<double>& values, std::size_t n, Reduction reduction) override;
  void SumOverProcesses(std::vector<double>&) override {} // one process: summed already
  std::vector<double> Gather(const std::vector<double>& values, std::size_t n) override;
  std::string AgreeOnError(const std::vector<std::string>& errors) override;
  void Barrier() override {}

  /// Every message of every exchange so far, by round, then source, then destination.
  const std::vector<Message>& Messages() const { return this->Log; }
  /// Log messages (on by default); off saves the memory of the log at large counts.
  void SetLogMessages(bool log) { this->LogMessages = log; }

private:
  int Count;
  int PerNode;
  int Rounds = 0;
  bool LogMessages = true;
  std::vector<Message> Log;
};

} // namespace hvr
