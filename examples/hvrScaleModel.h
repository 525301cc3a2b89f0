// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The scale model of hvr-scale: the time N ranks of a real machine would take, from N virtual
// ranks run in one process. Each rank's compute is what its virtual rank measured on the real
// kernels with one thread (one core of a node); what the ranks send each other is priced by a
// network model instead, since in one process it only moved in memory.
//
// The network model, for one exchange round (the partial composites, then the large cells; each
// is three rounds through the nodes, hvr/NodeExchange.h, whose messages the log holds as they
// went, within a node or between nodes):
//   - the counts go first, an all-to-all of 8 bytes a pair: ceil(log2 N) steps of Latency plus
//     the N * 8 * ceil(log2 N) / 2 bytes a Bruck all-to-all moves, at LinkBandwidth;
//   - then rank r spends Latency for each message it sends or receives, whichever is more, plus
//     the longest of its own bytes sent and received between nodes at LinkBandwidth, and its
//     node's bytes injected or ejected (every rank of the node shares one network interface) at
//     InjectionBandwidth; and its bytes to and from ranks of its own node at SharedMemoryBandwidth.
// The gather follows the binomial tree of the real one (Ranks.h, GatherTreeSpan): in each step a
// sender passes everything it holds to its parent, Latency plus its bytes at LinkBandwidth (at
// SharedMemoryBandwidth within a node), and no faster than the step's bytes through the two
// nodes' interfaces at InjectionBandwidth; a message leaves when both ends are done with the
// earlier steps. A sender's gather time is when its message arrives; rank 0's, its last arrival.
// Ranks are placed on nodes in order, RanksPerNode a node.
//
// What it leaves out: the topology (every pair of nodes is one hop, no link is shared but the
// node's interface: Dragonfly's global links are assumed not to saturate), that a rank's receives
// wait for its senders (each rank's exchange is priced on its own traffic), overlap of compute
// and communication, memory-bandwidth contention between the ranks of one node, and the
// machine's cores being slower or faster than this one's.

#include "hvr/Edison.h"
#include "hvr/PhaseTimer.h"
#include "hvr/VirtualRanks.h"

#include <string>
#include <vector>

namespace hvr
{

struct NetworkModel
{
  /// seconds a message; bytes a second of one rank's messages between nodes, through one node's
  /// interface, and between ranks of one node (the defaults: Edison.h)
  double Latency = Edison::Latency;
  double LinkBandwidth = Edison::LinkBandwidth;
  double InjectionBandwidth = Edison::InjectionBandwidth;
  double SharedMemoryBandwidth = Edison::SharedMemoryBandwidth;
  int RanksPerNode = Edison::RanksPerNode;
  /// Multiplies each rank's measured compute: ranks of one node that run at once share its
  /// memory system, where a virtual rank ran alone (calibrated against real MPI ranks).
  double ComputeFactor = 1.0;
  std::string Source; ///< where the figures come from, printed with every result

  /// The Cray XC30 "Edison" of the paper's section 5.3, with its Aries network.
  static NetworkModel Edison();
};

/// One rank's modelled times, the phases of RankFigures.
struct ModelledRank
{
  std::vector<double> Phases; ///< RankFigures::PhaseCount entries; TotalSeconds is their sum
  double ExchangeNetwork = 0; ///< the part of ExchangeSeconds the network model gives
  double GatherNetwork = 0;   ///< the part of GatherSeconds the network model gives
};

/// Every rank's modelled times. figures: the virtual ranks' measured figures (compute from
/// their CPU seconds: everything but the transfers, which the model replaces); messages: their
/// log.
std::vector<ModelledRank> ModelRanks(const std::vector<RankFigures>& figures,
  const std::vector<VirtualRanks::Message>& messages, const std::vector<double>& tileBytes,
  const NetworkModel& model);

} // namespace hvr
