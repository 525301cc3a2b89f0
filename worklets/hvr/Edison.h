// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The figures of the paper's machine, the Cray XC30 "Edison" of its section 5.3 with its Aries
// network, said once for the three that price its network: the exchange's choice of routing
// (NodeExchange.h), the threshold's price of bytes (ThresholdModel.h) and hvr-scale's network
// model (examples/hvrScaleModel.h, whose NetworkModel::Edison cites their source).

namespace hvr
{

struct Edison
{
  static constexpr double Latency = 1.3e-6;             ///< seconds an MPI message
  static constexpr double LinkBandwidth = 10.0e9;       ///< bytes a second, a rank between nodes
  static constexpr double InjectionBandwidth = 10.0e9;  ///< bytes a second, a node's interface
  static constexpr double SharedMemoryBandwidth = 5.0e9; ///< bytes a second within a node (assumed)
  static constexpr int RanksPerNode = 12;               ///< cores a node, one rank each
};

} // namespace hvr
