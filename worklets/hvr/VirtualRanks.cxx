// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "VirtualRanks.h"

#include "Error.h"

#include <algorithm>
#include <cstring>
#include <exception>
#include <thread>

namespace hvr
{

VirtualRanks::VirtualRanks(int count, int ranksPerNode)
  : Count(count)
  , PerNode(ranksPerNode)
{
  if (count < 1)
    throw Error("the number of virtual ranks must be at least 1");
  if (ranksPerNode < 1)
    throw Error("the ranks a node holds must be at least 1");
}

void VirtualRanks::Exchange(const std::vector<Outbox>& outboxes, std::size_t itemBytes,
  std::vector<ExchangeCounters>& counters, const Inbox& inbox)
{
  const int n = this->Count;
  // Sizes first, as the MPI exchange sends its counts first, and every message counted and
  // logged; then each source's runs go to their destinations in source order, so every inbox
  // holds its items in source-rank order.
  std::vector<std::uint64_t> incoming(n, 0);
  for (int s = 0; s < n; ++s)
    for (int d = 0; d < n; ++d)
    {
      const std::uint64_t items = outboxes[s].Counts[d];
      incoming[d] += items;
      counters[s].Sent += items;
      counters[d].Received += items;
      if (items == 0 || s == d)
        continue;
      const std::size_t bytes = items * itemBytes;
      counters[s].BytesSent += bytes;
      counters[d].BytesReceived += bytes;
      ++counters[s].MessagesSent;
      ++counters[d].MessagesReceived;
      if (this->LogMessages)
        this->Log.push_back({ s, d, this->Rounds, bytes });
    }
  ++this->Rounds;
  // The copies are memory traffic, not a rank's compute (a network model prices the exchange):
  // the destinations are shared out in contiguous ranges over a few threads, each of which
  // finds every source's run for its first destination and walks on from there.
  auto copy = [&](int first, int last) {
    std::vector<unsigned char*> to(std::size_t(last - first));
    for (int d = first; d < last; ++d)
      to[std::size_t(d - first)] = inbox(d, incoming[d]);
    for (int s = 0; s < n; ++s)
    {
      const std::uint64_t* counts = outboxes[s].Counts;
      std::uint64_t before = 0;
      for (int d = 0; d < first; ++d)
        before += counts[d];
      const unsigned char* from = outboxes[s].Items + before * itemBytes;
      for (int d = first; d < last; ++d)
      {
        const std::size_t bytes = counts[d] * itemBytes;
        if (bytes == 0)
          continue;
        std::memcpy(to[std::size_t(d - first)], from, bytes);
        to[std::size_t(d - first)] += bytes;
        from += bytes;
      }
    }
  };
  const int threads = std::max(1, std::min({ n, 4, int(std::thread::hardware_concurrency()) }));
  std::vector<std::exception_ptr> failures(static_cast<std::size_t>(threads));
  std::vector<std::thread> helpers;
  for (int t = 0; t < threads; ++t)
  {
    auto part = [&, t] {
      try
      {
        copy(int(std::int64_t(n) * t / threads), int(std::int64_t(n) * (t + 1) / threads));
      }
      catch (...)
      {
        failures[std::size_t(t)] = std::current_exception();
      }
    };
    if (t + 1 < threads)
      helpers.emplace_back(part);
    else
      part();
  }
  for (std::thread& helper : helpers)
    helper.join();
  for (const std::exception_ptr& failure : failures)
    if (failure)
      std::rethrow_exception(failure);
}

std::vector<float> VirtualRanks::GatherTiles(
  const std::vector<std::vector<float>>& tiles, const std::vector<std::uint64_t>& lengths)
{
  std::uint64_t total = 0;
  for (std::uint64_t length : lengths)
    total += length;
  std::vector<float> gathered;
  gathered.reserve(total);
  for (int r = 0; r < this->Count; ++r)
  {
    if (tiles[r].size() != lengths[r])
      throw Error("a rank's tile has " + std::to_string(tiles[r].size()) + " values where " +
        std::to_string(lengths[r]) + " were expected");
    gathered.insert(gathered.end(), tiles[r].begin(), tiles[r].end());
  }
  return gathered;
}

void VirtualRanks::AllReduce(std::vector<double>& values, std::size_t n, Reduction reduction)
{
  for (int r = 1; r < this->Count; ++r)
    for (std::size_t i = 0; i < n; ++i)
    {
      const double v = values[r * n + i];
      values[i] = reduction == Reduction::Minimum ? std::min(values[i], v) : std::max(values[i], v);
    }
  values.resize(n);
}

std::vector<double> VirtualRanks::Gather(const std::vector<double>& values, std::size_t)
{
  return values;
}

std::string VirtualRanks::AgreeOnError(const std::vector<std::string>& errors)
{
  std::vector<int> failed(this->Count, 0);
  int first = -1;
  for (int r = 0; r < this->Count; ++r)
    if (!errors[r].empty())
    {
      failed[r] = 1;
      first = first < 0 ? r : first;
    }
  if (first < 0)
    return std::string();
  return this->Count > 1 ? FailedRanksPrefix(failed) + errors[first] : errors[first];
}

} // namespace hvr
