// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "NodeExchange.h"

#include "Error.h"

#include <cstring>
#include <numeric>

namespace hvr
{

ExchangeRouting ParseExchangeRouting(const std::string& name)
{
  if (name == "auto")
    return ExchangeRouting::Auto;
  if (name == "direct")
    return ExchangeRouting::Direct;
  if (name == "per-node")
    return ExchangeRouting::PerNode;
  throw Error("the exchange is auto, direct or per-node, not '" + name + "'");
}

int Log2Steps(int n)
{
  int steps = 0;
  while ((std::int64_t(1) << steps) < std::int64_t(n))
    ++steps;
  return steps;
}

double CountsAllToAllSeconds(int n, double latency, double bandwidth)
{
  if (n <= 1)
    return 0.0;
  const double steps = double(Log2Steps(n));
  return steps * latency + 8.0 * n * steps / 2.0 / bandwidth;
}

int PerNodeMessageBound(const NodeLayout& layout)
{
  const int s = layout.PerNode, nodes = layout.Nodes();
  return 2 * (s - 1) + (nodes + s - 1) / s + 1;
}

bool PerNodeExchangePays(
  const NodeLayout& layout, double messages, double bytes, const RoutingCosts& costs)
{
  if (!layout.Aggregates())
    return false;
  const double saved = costs.Latency * (messages - PerNodeMessageBound(layout));
  const double added = 2.0 * bytes / costs.SharedMemoryBandwidth +
    2.0 * CountsAllToAllSeconds(layout.Ranks, costs.Latency, costs.LinkBandwidth);
  return saved > added;
}

namespace
{

/// The head of one run of items in a bundle: every item from Source for Destination.
struct Segment
{
  std::int32_t Source, Destination;
  std::uint64_t Items;
};
static_assert(sizeof(Segment) == 16, "a segment's head is 16 bytes on the wire");

/// A segment and where its items are (in an outbox, or in a received buffer).
struct Piece
{
  Segment Head;
  const unsigned char* Items;
};

/// One local rank's pieces for one phase, each with the rank it goes to.
struct Outgoing
{
  std::vector<Piece> Pieces;
  std::vector<int> Targets;

  void Add(const Piece& piece, int target)
  {
    this->Pieces.push_back(piece);
    this->Targets.push_back(target);
  }
};

/// One bundle per target rank, in rank order (Counts: Size() entries, bytes), each holding its
/// pieces in the order they were added.
struct Bundles
{
  std::vector<unsigned char> Bytes;
  std::vector<std::uint64_t> Counts;
};

Bundles Pack(const Outgoing& out, int size, std::size_t itemBytes)
{
  std::vector<std::size_t> order(out.Pieces.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(order.begin(), order.end(),
    [&](std::size_t a, std::size_t b) { return out.Targets[a] < out.Targets[b]; });
  Bundles bundles;
  bundles.Counts.assign(std::size_t(size), 0);
  std::uint64_t total = 0;
  for (std::size_t k : order)
  {
    std::uint64_t& bytes = bundles.Counts[std::size_t(out.Targets[k])];
    bytes += (bytes == 0 ? sizeof(std::uint64_t) : 0) + sizeof(Segment) +
      out.Pieces[k].Head.Items * itemBytes;
  }
  for (std::uint64_t bytes : bundles.Counts)
    total += bytes;
  bundles.Bytes.resize(total);
  unsigned char* at = bundles.Bytes.data();
  for (std::size_t first = 0; first < order.size();)
  {
    std::size_t last = first;
    while (last < order.size() && out.Targets[order[last]] == out.Targets[order[first]])
      ++last;
    const std::uint64_t segments = last - first;
    std::memcpy(at, &segments, sizeof segments);
    at += sizeof segments;
    for (std::size_t k = first; k < last; ++k, at += sizeof(Segment))
      std::memcpy(at, &out.Pieces[order[k]].Head, sizeof(Segment));
    for (std::size_t k = first; k < last; ++k)
    {
      const Piece& piece = out.Pieces[order[k]];
      std::memcpy(at, piece.Items, piece.Head.Items * itemBytes);
      at += piece.Head.Items * itemBytes;
    }
    first = last;
  }
  return bundles;
}

/// The pieces of the bundles received in one buffer, in the order they came.
std::vector<Piece> Unpack(const std::vector<unsigned char>& received, std::size_t itemBytes)
{
  std::vector<Piece> pieces;
  std::size_t at = 0;
  while (at < received.size())
  {
    std::uint64_t segments = 0;
    std::memcpy(&segments, &received[at], sizeof segments);
    std::size_t head = at + sizeof segments;
    at = head + segments * sizeof(Segment);
    for (std::uint64_t k = 0; k < segments; ++k, head += sizeof(Segment))
    {
      Piece piece;
      std::memcpy(&piece.Head, &received[head], sizeof(Segment));
      piece.Items = received.data() + at;
      at += piece.Head.Items * itemBytes;
      pieces.push_back(piece);
    }
  }
  if (at != received.size())
    throw Error("a bundle of the exchange through the nodes ends past its message");
  return pieces;
}

/// One phase: every local rank's bundles to their ranks by ranks.Exchange. Returns what each
/// local rank received (its bundles in source-rank order); adds the bytes and messages moved.
std::vector<std::vector<unsigned char>> Round(Ranks& ranks, const std::vector<Outgoing>& outgoing,
  std::size_t itemBytes, std::vector<ExchangeCounters>& counters)
{
  const std::size_t locals = outgoing.size();
  std::vector<Bundles> bundles(locals);
  std::vector<Outbox> outboxes(locals);
  for (std::size_t i = 0; i < locals; ++i)
  {
    bundles[i] = Pack(outgoing[i], ranks.Size(), itemBytes);
    outboxes[i].Items = bundles[i].Bytes.data();
    outboxes[i].Counts = bundles[i].Counts.data();
  }
  std::vector<ExchangeCounters> moved(locals);
  std::vector<std::vector<unsigned char>> received(locals);
  ranks.Exchange(outboxes, 1, moved, [&](int local, std::uint64_t bytes) {
    received[std::size_t(local)].resize(bytes);
    return received[std::size_t(local)].data();
  });
  for (std::size_t i = 0; i < locals; ++i)
  {
    counters[i].BytesSent += moved[i].BytesSent;
    counters[i].BytesReceived += moved[i].BytesReceived;
    counters[i].MessagesSent += moved[i].MessagesSent;
    counters[i].MessagesReceived += moved[i].MessagesReceived;
  }
  return received;
}

} // namespace

void ExchangePerNode(Ranks& ranks, const std::vector<Outbox>& outboxes, std::size_t itemBytes,
  std::vector<ExchangeCounters>& counters, const Ranks::Inbox& inbox)
{
  const NodeLayout layout{ ranks.Size(), std::max(1, ranks.RanksPerNode()) };
  if (!layout.Aggregates())
  {
    ranks.Exchange(outboxes, itemBytes, counters, inbox);
    return;
  }
  const int s = layout.PerNode;
  const std::size_t locals = outboxes.size();
  // 1. Within the node: the own node's items straight to their rank, the others' to the local
  // peer that serves their node.
  std::vector<Outgoing> outgoing(locals);
  for (std::size_t i = 0; i < locals; ++i)
  {
    const int r = ranks.Rank(int(i)), g = layout.NodeOf(r);
    const unsigned char* at = outboxes[i].Items;
    for (int d = 0; d < layout.Ranks; ++d)
    {
      const std::uint64_t items = outboxes[i].Counts[d];
      if (items == 0)
        continue;
      counters[i].Sent += items;
      const int h = layout.NodeOf(d);
      outgoing[i].Add({ { r, d, items }, at }, h == g ? d : g * s + layout.Relay(g, h));
      at += items * itemBytes;
    }
  }
  const std::vector<std::vector<unsigned char>> first =
    Round(ranks, outgoing, itemBytes, counters);

  // 2. Between nodes: what the node has for node h, to the rank of the same local index there.
  // The own node's items have arrived.
  std::vector<std::vector<Piece>> arrived(locals);
  for (std::size_t i = 0; i < locals; ++i)
  {
    const int g = layout.NodeOf(ranks.Rank(int(i)));
    outgoing[i] = Outgoing();
    for (const Piece& piece : Unpack(first[i], itemBytes))
    {
      const int h = layout.NodeOf(piece.Head.Destination);
      if (h == g)
        arrived[i].push_back(piece);
      else
        outgoing[i].Add(piece, h * s + layout.Relay(g, h));
    }
  }
  std::vector<std::vector<unsigned char>> second = Round(ranks, outgoing, itemBytes, counters);

  // 3. Within the destination node: each item to its final rank.
  for (std::size_t i = 0; i < locals; ++i)
  {
    outgoing[i] = Outgoing();
    for (const Piece& piece : Unpack(second[i], itemBytes))
      outgoing[i].Add(piece, piece.Head.Destination);
  }
  const std::vector<std::vector<unsigned char>> third = Round(ranks, outgoing, itemBytes, counters);
  second.clear();
  outgoing.clear();

  // Each source sent this rank one segment at most, by one path: in source-rank order they are
  // the inbox a direct send fills.
  for (std::size_t i = 0; i < locals; ++i)
  {
    std::vector<Piece>& pieces = arrived[i];
    for (const Piece& piece : Unpack(third[i], itemBytes))
      pieces.push_back(piece);
    std::stable_sort(pieces.begin(), pieces.end(),
      [](const Piece& a, const Piece& b) { return a.Head.Source < b.Head.Source; });
    std::uint64_t total = 0;
    for (const Piece& piece : pieces)
      total += piece.Head.Items;
    counters[i].Received += total;
    unsigned char* to = inbox(int(i), total);
    for (const Piece& piece : pieces)
    {
      std::memcpy(to, piece.Items, piece.Head.Items * itemBytes);
      to += piece.Head.Items * itemBytes;
    }
  }
}

void ExchangeByOwner(Ranks& ranks, const std::vector<Outbox>& outboxes, std::size_t itemBytes,
  std::vector<ExchangeCounters>& counters, const Ranks::Inbox& inbox)
{
  const NodeLayout layout{ ranks.Size(), std::max(1, ranks.RanksPerNode()) };
  bool perNode = ranks.GetRouting() == ExchangeRouting::PerNode;
  if (ranks.GetRouting() == ExchangeRouting::Auto && layout.Aggregates())
  {
    // The busiest rank's messages and the heaviest sender's bytes, agreed by every rank.
    std::vector<double> busiest(2 * outboxes.size(), 0.0);
    for (std::size_t i = 0; i < outboxes.size(); ++i)
    {
      const int r = ranks.Rank(int(i));
      for (int d = 0; d < layout.Ranks; ++d)
        if (d != r && outboxes[i].Counts[d] > 0)
        {
          busiest[2 * i] += 1;
          busiest[2 * i + 1] += double(outboxes[i].Counts[d] * itemBytes);
        }
    }
    ranks.AllReduce(busiest, 2, Reduction::Maximum);
    perNode = PerNodeExchangePays(layout, busiest[0], busiest[1]);
  }
  if (perNode)
    ExchangePerNode(ranks, outboxes, itemBytes, counters, inbox);
  else
    ranks.Exchange(outboxes, itemBytes, counters, inbox);
}

} // namespace hvr
