// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
// The exchange through the nodes (NodeExchange.h) on virtual ranks: every inbox holds what a
// direct send leaves there, in the same order; its messages are those of the three phases, worked
// out by hand on a small case; one node or one rank is the direct send itself.

#include "hvr/NodeExchange.h"
#include "hvr/VirtualRanks.h"

#include <gtest/gtest.h>

#include <random>

namespace hvr
{
bool operator==(const VirtualRanks::Message& a, const VirtualRanks::Message& b)
{
  return a.Source == b.Source && a.Destination == b.Destination && a.Round == b.Round &&
    a.Bytes == b.Bytes;
}
} // namespace hvr

using namespace hvr;

namespace
{

/// An item that says where it comes from and where it goes.
struct Item
{
  std::uint32_t Source, Destination, Index, Padding;
};

/// counts[s][d] items from s for d, each item naming its source, destination and place.
std::vector<std::vector<Item>> Outboxes(const std::vector<std::vector<std::uint64_t>>& counts)
{
  std::vector<std::vector<Item>> items(counts.size());
  for (std::size_t s = 0; s < counts.size(); ++s)
    for (std::size_t d = 0; d < counts[s].size(); ++d)
      for (std::uint64_t k = 0; k < counts[s][d]; ++k)
        items[s].push_back({ std::uint32_t(s), std::uint32_t(d), std::uint32_t(k), 0 });
  return items;
}

struct Exchanged
{
  std::vector<std::vector<Item>> Inboxes;
  std::vector<ExchangeCounters> Counters;
  std::vector<VirtualRanks::Message> Log;
};

Exchanged ExchangeOn(int n, int perNode, ExchangeRouting routing,
  const std::vector<std::vector<std::uint64_t>>& counts)
{
  VirtualRanks ranks(n, perNode);
  ranks.SetRouting(routing);
  Exchanged out;
  out.Counters.resize(std::size_t(n));
  out.Inboxes = ExchangeItems(ranks, Outboxes(counts), counts, out.Counters);
  out.Log = ranks.Messages();
  return out;
}

bool operator==(const Item& a, const Item& b)
{
  return a.Source == b.Source && a.Destination == b.Destination && a.Index == b.Index;
}


void ExpectSameCounters(const std::vector<ExchangeCounters>& a, const std::vector<ExchangeCounters>& b,
  bool transmitted)
{
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t r = 0; r < a.size(); ++r)
  {
    SCOPED_TRACE(r);
    EXPECT_EQ(a[r].Sent, b[r].Sent);
    EXPECT_EQ(a[r].Received, b[r].Received);
    if (!transmitted)
      continue;
    EXPECT_EQ(a[r].BytesSent, b[r].BytesSent);
    EXPECT_EQ(a[r].BytesReceived, b[r].BytesReceived);
    EXPECT_EQ(a[r].MessagesSent, b[r].MessagesSent);
    EXPECT_EQ(a[r].MessagesReceived, b[r].MessagesReceived);
  }
}

/// Random counts, about a third of the pairs empty, some ranks sending to everyone.
std::vector<std::vector<std::uint64_t>> RandomCounts(int n, unsigned seed)
{
  std::mt19937 random(seed);
  std::vector<std::vector<std::uint64_t>> counts(n, std::vector<std::uint64_t>(n, 0));
  for (int s = 0; s < n; ++s)
    for (int d = 0; d < n; ++d)
      counts[s][d] = (s % 5 == 0 || random() % 3 != 0) ? random() % 7 : 0;
  return counts;
}

} // namespace

TEST(NodeExchange, EveryInboxHoldsWhatADirectSendLeavesInSourceRankOrder)
{
  // Full nodes, a last node of fewer ranks, a last node of one rank, and one rank a node.
  for (const auto& [n, perNode] : std::vector<std::pair<int, int>>{
         { 12, 3 }, { 11, 3 }, { 13, 4 }, { 40, 6 }, { 9, 2 }, { 5, 1 } })
  {
    SCOPED_TRACE(std::to_string(n) + " ranks, " + std::to_string(perNode) + " a node");
    const auto counts = RandomCounts(n, unsigned(n * 31 + perNode));
    const Exchanged direct = ExchangeOn(n, perNode, ExchangeRouting::Direct, counts);
    const Exchanged nodes = ExchangeOn(n, perNode, ExchangeRouting::PerNode, counts);
    EXPECT_EQ(nodes.Inboxes, direct.Inboxes);
    ExpectSameCounters(nodes.Counters, direct.Counters, perNode == 1);
    const NodeLayout layout{ n, perNode };
    std::uint64_t sent = 0, received = 0;
    for (const ExchangeCounters& c : nodes.Counters)
    {
      EXPECT_LE(c.MessagesSent, std::uint64_t(PerNodeMessageBound(layout)));
      sent += c.BytesSent;
      received += c.BytesReceived;
    }
    EXPECT_EQ(sent, received);
    // Rounds 0 and 2 stay within a node; round 1 joins ranks of the same local index.
    for (const VirtualRanks::Message& m : nodes.Log)
    {
      if (perNode == 1)
        break;
      EXPECT_GE(m.Round, 0);
      EXPECT_LE(m.Round, 2);
      if (m.Round == 1)
      {
        EXPECT_NE(layout.NodeOf(m.Source), layout.NodeOf(m.Destination));
        EXPECT_EQ(m.Source % perNode, m.Destination % perNode);
      }
      else
        EXPECT_EQ(layout.NodeOf(m.Source), layout.NodeOf(m.Destination));
    }
  }
}

TEST(NodeExchange, ThreePhasesOfOneSenderWorkedOutByHand)
{
  // Four ranks, two a node. Rank 0 has one 16-byte item for each other rank; rank 1 serves node 1
  // for node 0, as rank 3 does there ((0 + 1) mod 2 = 1). A bundle: 8 bytes of count, 16 a
  // segment, then the items.
  std::vector<std::vector<std::uint64_t>> counts(4, std::vector<std::uint64_t>(4, 0));
  counts[0] = { 0, 1, 1, 1 };
  const Exchanged e = ExchangeOn(4, 2, ExchangeRouting::PerNode, counts);
  const std::vector<VirtualRanks::Message> expected = {
    { 0, 1, 0, 8 + 3 * 16 + 3 * 16 }, // rank 1's own item, and node 1's two
    { 1, 3, 1, 8 + 2 * 16 + 2 * 16 }, // node 0's two items for node 1
    { 3, 2, 2, 8 + 16 + 16 },         // rank 2's item; rank 3 keeps its own
  };
  EXPECT_EQ(e.Log, expected);
  const std::uint64_t sent[4] = { 1, 1, 0, 1 }, received[4] = { 0, 1, 1, 1 };
  for (int r = 0; r < 4; ++r)
  {
    SCOPED_TRACE(r);
    EXPECT_EQ(e.Counters[r].MessagesSent, sent[r]);
    EXPECT_EQ(e.Counters[r].MessagesReceived, received[r]);
    EXPECT_EQ(e.Counters[r].Sent, r == 0 ? 3u : 0u); // end to end, as a direct send counts
    EXPECT_EQ(e.Counters[r].Received, r == 0 ? 0u : 1u);
    ASSERT_EQ(e.Inboxes[r].size(), r == 0 ? 0u : 1u);
  }
  EXPECT_EQ(e.Counters[0].BytesSent, 104u);
  EXPECT_EQ(e.Counters[3].BytesReceived, 72u);
  EXPECT_EQ(e.Counters[3].BytesSent, 40u);
  // The same exchange direct: three messages from rank 0.
  const Exchanged direct = ExchangeOn(4, 2, ExchangeRouting::Direct, counts);
  EXPECT_EQ(direct.Counters[0].MessagesSent, 3u);
  EXPECT_EQ(direct.Counters[0].BytesSent, 48u);
}

TEST(NodeExchange, OneNodeOrOneRankIsTheDirectSendExactly)
{
  for (const auto& [n, perNode] : std::vector<std::pair<int, int>>{ { 1, 12 }, { 5, 12 }, { 6, 6 } })
  {
    SCOPED_TRACE(std::to_string(n) + " ranks, " + std::to_string(perNode) + " a node");
    const auto counts = RandomCounts(n, 7u);
    const Exchanged direct = ExchangeOn(n, perNode, ExchangeRouting::Direct, counts);
    for (ExchangeRouting routing : { ExchangeRouting::PerNode, ExchangeRouting::Auto })
    {
      const Exchanged other = ExchangeOn(n, perNode, routing, counts);
      EXPECT_EQ(other.Inboxes, direct.Inboxes);
      EXPECT_EQ(other.Log, direct.Log);
      ExpectSameCounters(other.Counters, direct.Counters, true);
    }
  }
}

TEST(NodeExchange, AutoRoutesThroughTheNodesWhereTheLatencySavedOutweighsTheCopies)
{
  // 8192 ranks, 12 a node (683 nodes): at most 2 * 11 + 57 + 1 = 80 messages a rank.
  const NodeLayout layout{ 8192, 12 };
  EXPECT_EQ(layout.Nodes(), 683);
  EXPECT_EQ(layout.SizeOf(682), 8);
  EXPECT_EQ(PerNodeMessageBound(layout), 80);
  const RoutingCosts costs;
  // The extra rounds' counts: 2 x (13 latencies + 8192 * 8 * 13 / 2 bytes at 10 GB/s).
  const double rounds = 2 * (13 * 1.3e-6 + 8192 * 8 * 13 / 2.0 / 10e9);
  EXPECT_NEAR(2 * CountsAllToAllSeconds(8192, costs.Latency, costs.LinkBandwidth), rounds, 1e-15);
  // 9500 messages: 12.2 ms of latency against 0.1 ms of rounds and 1 MB copied twice (0.4 ms).
  EXPECT_TRUE(PerNodeExchangePays(layout, 9500, 1e6, costs));
  // The break-even: the latency of the messages saved equals the copies and the rounds.
  const double even = 80 + (2 * 1e6 / 5e9 + rounds) / 1.3e-6;
  EXPECT_FALSE(PerNodeExchangePays(layout, even - 1, 1e6, costs));
  EXPECT_TRUE(PerNodeExchangePays(layout, even + 1, 1e6, costs));
  // Gigabytes to move: the copies outweigh any latency.
  EXPECT_FALSE(PerNodeExchangePays(layout, 8191, 4e9, costs));
  // One node: nothing to aggregate.
  EXPECT_FALSE(PerNodeExchangePays(NodeLayout{ 12, 12 }, 11, 0, costs));
  EXPECT_FALSE(PerNodeExchangePays(NodeLayout{ 8192, 1 }, 8191, 0, costs));
}
