// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The exchange by owner through the nodes: the three-phase, node-aware all-to-all. A direct send
// costs the rank that has items for every tile owner N - 1 messages, and at thousands of ranks
// their latency alone outweighs its bytes (the rank holding the cells nearest the eye sends to
// nearly every tile). Through the nodes, with s ranks a node and M nodes:
//   1. within its node, each rank hands each local peer p the items bound for the nodes p serves
//      (and its own node's items straight to their rank);
//   2. between nodes, each rank sends one message for each node it serves, to the rank of the
//      same local index there, holding what its whole node has for that node;
//   3. within the destination node, that rank hands each item to its final rank.
// The local index that carries node g's items for node h is (g + h) mod the smaller node's size,
// on both nodes, so a rank sends and receives about M / s messages between nodes: at most about
// 2 (s - 1) + M / s messages a rank, instead of N - 1.
//
// Each phase is one call of the ranks' direct exchange (Ranks::Exchange), so MPI ranks and
// virtual ranks run this same code, and the virtual ranks' log holds the three rounds' real
// messages. A message is a bundle: a count K, K segments (source, destination, items), then the
// segments' items in that order. The final rank orders what it receives by source rank, so its
// inbox holds every source's items in source-rank order, exactly as a direct send leaves them.

#include "Edison.h"
#include "Ranks.h"

#include <algorithm>
#include <cstdint>

namespace hvr
{

/// Consecutive ranks on nodes, PerNode a node; the last node may hold fewer.
struct NodeLayout
{
  int Ranks = 1, PerNode = 1;

  int Nodes() const { return (this->Ranks + this->PerNode - 1) / this->PerNode; }
  int NodeOf(int rank) const { return rank / this->PerNode; }
  int SizeOf(int node) const { return std::min(this->PerNode, this->Ranks - node * this->PerNode); }
  /// The local index that carries node g's items for node h (g != h), the same on both nodes.
  int Relay(int g, int h) const { return (g + h) % std::min(this->SizeOf(g), this->SizeOf(h)); }
  /// Whether routing through the nodes can differ from a direct send: more than one node, and
  /// more than one rank on a node.
  bool Aggregates() const { return this->Nodes() > 1 && this->PerNode > 1; }
};

/// ceil(log2 n) for n >= 1: the steps of a Bruck all-to-all or of the gather's tree.
int Log2Steps(int n);

/// Seconds of the counts' all-to-all before each exchange round among n ranks: ceil(log2 n)
/// steps of latency, and the n * 8 * ceil(log2 n) / 2 bytes a Bruck all-to-all of 8 bytes a pair
/// moves, at bandwidth.
double CountsAllToAllSeconds(int n, double latency, double bandwidth);

/// What the choice between direct and per-node prices: the paper's machine's figures (Edison.h).
struct RoutingCosts
{
  double Latency = Edison::Latency;                             ///< seconds a message
  double LinkBandwidth = Edison::LinkBandwidth;                 ///< bytes a second between nodes
  double SharedMemoryBandwidth = Edison::SharedMemoryBandwidth; ///< bytes a second within a node
};

/// The most messages a rank sends through the nodes: s - 1 in each phase within the node, and
/// ceil(M / s) + 1 between nodes (one more for a last node of fewer ranks).
int PerNodeMessageBound(const NodeLayout& layout);

/// Whether the per-node exchange is the faster for an exchange whose busiest rank sends
/// messages direct messages, and whose heaviest sender sends bytes to other ranks: the latency
/// it saves on the busiest rank against the two extra hops within a node of the heaviest
/// sender's bytes and the two extra rounds' counts all-to-all. False where it cannot differ.
bool PerNodeExchangePays(const NodeLayout& layout, double messages, double bytes,
  const RoutingCosts& costs = RoutingCosts());

/// The exchange through the nodes (the three phases above) over ranks.Exchange, with the
/// arguments and results of Ranks::Exchange; layout: ranks.Size() ranks, ranks.RanksPerNode() a
/// node. Where the layout does not aggregate it is ranks.Exchange itself.
void ExchangePerNode(Ranks& ranks, const std::vector<Outbox>& outboxes, std::size_t itemBytes,
  std::vector<ExchangeCounters>& counters, const Ranks::Inbox& inbox);

} // namespace hvr
