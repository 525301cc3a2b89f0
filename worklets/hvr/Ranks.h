// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The ranks a render runs over, and the few things they do together. The pipeline (Render.h)
// sees only this interface, so one pipeline serves three kinds of ranks:
//   - MPI direct send (filters/hvrExchange.h): one rank per process, on a controller's
//     communicator;
//   - VirtualRanks (VirtualRanks.h): N ranks in one process, run one after another (or a few at
//     once, PhaseTimer.h) on the real kernels, their messages moved in memory and counted
//     exactly; one virtual rank is the one-process render.
// A process runs LocalCount() of the Size() ranks; every per-rank argument below is a vector with
// one entry per local rank, in the order of Rank(local). The ranks sit on nodes in order,
// RanksPerNode() a node; the exchange by owner (ExchangeItems) goes either straight from rank to
// rank (Exchange, a direct send) or through the nodes (NodeExchange.h), as Routing() says.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace hvr
{

/// Figures of one exchange, for one rank.
struct ExchangeCounters
{
  std::uint64_t Sent = 0, Received = 0;           ///< items, including those kept by this rank
  std::uint64_t BytesSent = 0, BytesReceived = 0; ///< bytes that crossed to another rank
  std::uint64_t MessagesSent = 0, MessagesReceived = 0; ///< non-empty messages to other ranks
};

/// One rank's outgoing items, grouped by destination: Counts[r] items for rank r, in rank order.
struct Outbox
{
  const unsigned char* Items = nullptr;
  const std::uint64_t* Counts = nullptr; ///< Size() entries
};

enum class Reduction
{
  Minimum,
  Maximum
};

/// How the exchange by owner is routed (NodeExchange.h).
enum class ExchangeRouting
{
  Auto,   ///< per node where there is more than one node and the latency saved outweighs the copies
  Direct, ///< one message from each rank to each rank it has items for (paper 3.3.2)
  PerNode ///< through the nodes: within the node, between nodes, within the node
};

/// "auto", "direct" or "per-node"; throws hvr::Error on anything else.
ExchangeRouting ParseExchangeRouting(const std::string& name);

class Ranks
{
public:
  virtual ~Ranks() = default;

  /// The number of ranks of the job.
  virtual int Size() const = 0;
  /// How many of them this process runs.
  virtual int LocalCount() const = 0;
  /// The rank id of local rank `local`.
  virtual int Rank(int local) const = 0;
  /// How many consecutive ranks share a node: rank r is on node r / RanksPerNode() (the last node
  /// may hold fewer). 1 where the nodes are unknown.
  virtual int RanksPerNode() const = 0;

  /// How ExchangeItems routes the exchange by owner (default Auto). The image and the items every
  /// rank receives, in their order, are the same for every routing.
  void SetRouting(ExchangeRouting routing) { this->Routing = routing; }
  ExchangeRouting GetRouting() const { return this->Routing; }

  /// Where a local rank's received items go: inbox(local, items) returns room for that many
  /// items, called once for each local rank before anything is written there (from more than
  /// one thread at once for different ranks).
  using Inbox = std::function<unsigned char*(int local, std::uint64_t items)>;

  /// Direct send (paper 3.3.2): every local rank's outbox to the destination ranks. Writes, for
  /// each local rank, the items every rank sent it, in source-rank order, into its inbox, and
  /// adds to counters (one per local rank). itemBytes is sizeof the trivially copyable item type.
  virtual void Exchange(const std::vector<Outbox>& outboxes, std::size_t itemBytes,
    std::vector<ExchangeCounters>& counters, const Inbox& inbox) = 0;

  /// Gathers on rank 0 the tiles of every rank (tiles[local], 4 floats a pixel), concatenated in
  /// rank order; lengths[r] is rank r's tile length in floats. Empty on other processes. The
  /// tiles travel up the binomial tree of GatherTreeSpan.
  virtual std::vector<float> GatherTiles(
    const std::vector<std::vector<float>>& tiles, const std::vector<std::uint64_t>& lengths) = 0;

  /// values holds n numbers for each local rank (local after local); on return its first n hold
  /// their element-wise minimum or maximum over every rank, on every process.
  virtual void AllReduce(std::vector<double>& values, std::size_t n, Reduction reduction) = 0;

  /// values holds numbers already summed over this process's ranks; on return, their sum over
  /// every process (the same on all).
  virtual void SumOverProcesses(std::vector<double>& values) = 0;

  /// values holds n numbers for each local rank; returns on rank 0 the n numbers of every rank,
  /// rank after rank (empty on other processes).
  virtual std::vector<double> Gather(const std::vector<double>& values, std::size_t n) = 0;

  /// errors[local] is empty where that rank succeeded. Every process learns whether any rank
  /// failed: returns "" when none did, else the lowest failing rank's message, prefixed with
  /// "rank R: " when there is more than one rank (FailedRanksPrefix when several failed). No
  /// rank is left waiting in a later collective.
  virtual std::string AgreeOnError(const std::vector<std::string>& errors) = 0;

  /// Waits for every rank, so one rank's waiting is kept out of the next phase's time.
  virtual void Barrier() = 0;

private:
  ExchangeRouting Routing = ExchangeRouting::Auto;
};

/// The exchange by owner, routed as ranks.GetRouting() says (NodeExchange.cxx): the arguments
/// and the result of Ranks::Exchange. Items Sent and Received count end to end, as a direct send
/// counts them; bytes and messages are those the routing transmits.
void ExchangeByOwner(Ranks& ranks, const std::vector<Outbox>& outboxes, std::size_t itemBytes,
  std::vector<ExchangeCounters>& counters, const Ranks::Inbox& inbox);

/// "rank 2: " for one failing rank, "ranks 1, 2 failed; rank 1: " for several (failed[r] != 0
/// where rank r failed; at least one did).
inline std::string FailedRanksPrefix(const std::vector<int>& failed)
{
  std::vector<int> ranks;
  for (std::size_t r = 0; r < failed.size(); ++r)
    if (failed[r])
      ranks.push_back(int(r));
  if (ranks.size() == 1)
    return "rank " + std::to_string(ranks[0]) + ": ";
  std::string list;
  const std::size_t shown = std::min<std::size_t>(ranks.size(), 8);
  for (std::size_t i = 0; i < shown; ++i)
    list += (i ? ", " : "") + std::to_string(ranks[i]);
  if (ranks.size() > shown)
    list += " and " + std::to_string(ranks.size() - shown) + " more";
  return "ranks " + list + " failed; rank " + std::to_string(ranks[0]) + ": ";
}

/// The tile gather's binomial tree. Sending every tile straight to rank 0 (paper 3.4.3) puts
/// N - 1 messages into one rank, whose latencies alone outweigh a small image's bytes at
/// thousands of ranks; the tree takes ceil(log2 N) steps and moves the same bytes into rank 0.
/// In step k = 1, 2, 4, ... each rank r whose lowest set bit is k sends everything it holds to
/// rank r - k and is done, and each rank r with r % 2k == 0 receives from r + k, if that exists.
/// Rank r so collects the tiles of ranks [r, r + GatherTreeSpan(r, size)), contiguous in the
/// rank-order concatenation; a rank in the tree's upper steps holds up to half the image on its
/// way to rank 0, which holds all of it.
inline int GatherTreeSpan(int rank, int size)
{
  return rank == 0 ? size : std::min(rank & -rank, size - rank);
}

/// Exchange of typed items: packed[local] holds counts[local][r] items for rank r, in rank order.
template <typename T>
std::vector<std::vector<T>> ExchangeItems(Ranks& ranks, const std::vector<std::vector<T>>& packed,
  const std::vector<std::vector<std::uint64_t>>& counts, std::vector<ExchangeCounters>& counters)
{
  std::vector<Outbox> outboxes(packed.size());
  for (std::size_t i = 0; i < packed.size(); ++i)
  {
    outboxes[i].Items = reinterpret_cast<const unsigned char*>(packed[i].data());
    outboxes[i].Counts = counts[i].data();
  }
  std::vector<std::vector<T>> received(packed.size());
  ExchangeByOwner(ranks, outboxes, sizeof(T), counters, [&](int local, std::uint64_t items) {
    received[std::size_t(local)].resize(items);
    return reinterpret_cast<unsigned char*>(received[std::size_t(local)].data());
  });
  return received;
}

} // namespace hvr
