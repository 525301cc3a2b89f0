// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "VirtualRanks.h"

#include "Error.h"

#include <algorithm>
#include <cstring>

namespace hvr
{

VirtualRanks::VirtualRanks(int count)
  : Count(count)
{
  if (count < 1)
    throw Error("the number of virtual ranks must be at least 1");
}

void VirtualRanks::Exchange(const std::vector<Outbox>& outboxes, std::size_t itemBytes,
  std::vector<ExchangeCounters>& counters, const Inbox& inbox)
{
  const int n = this->Count;
  // Sizes first, as the MPI exchange sends its counts first; then each source's runs go to
  // their destinations in source order, so every inbox holds its items in source-rank order.
  std::vector<std::uint64_t> incoming(n, 0);
  for (int s = 0; s < n; ++s)
    for (int d = 0; d < n; ++d)
      incoming[d] += outboxes[s].Counts[d];
  std::vector<unsigned char*> inboxes(n);
  std::vector<std::size_t> filled(n, 0);
  for (int d = 0; d < n; ++d)
    inboxes[d] = inbox(d, incoming[d]);
  for (int s = 0; s < n; ++s)
  {
    const unsigned char* from = outboxes[s].Items;
    for (int d = 0; d < n; ++d)
    {
      const std::uint64_t items = outboxes[s].Counts[d];
      const std::size_t bytes = items * itemBytes;
      counters[s].Sent += items;
      counters[d].Received += items;
      if (items == 0)
        continue;
      std::memcpy(inboxes[d] + filled[d], from, bytes);
      filled[d] += bytes;
      from += bytes;
      if (s == d)
        continue;
      counters[s].BytesSent += bytes;
      counters[d].BytesReceived += bytes;
      ++counters[s].MessagesSent;
      ++counters[d].MessagesReceived;
      if (this->LogMessages)
        this->Log.push_back({ s, d, this->Rounds, bytes });
    }
  }
  ++this->Rounds;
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
