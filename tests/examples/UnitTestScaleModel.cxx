// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
// The scale model's arithmetic on a synthetic case whose every message is known: four ranks, two
// a node, round numbers for the network, and times worked out by hand from the model's formulas
// (hvrScaleModel.h).

#include "hvrScaleModel.h"

#include <gtest/gtest.h>

using namespace hvr;
using F = RankFigures;

namespace
{
/// Round numbers for the network, two ranks a node (node 0: ranks 0 and 1; node 1: 2 and 3).
NetworkModel RoundNumbers()
{
  NetworkModel model;
  model.Latency = 1.0;
  model.LinkBandwidth = 1000.0;
  model.InjectionBandwidth = 500.0;
  model.SharedMemoryBandwidth = 2000.0;
  model.RanksPerNode = 2;
  return model;
}
} // namespace

TEST(ScaleModel, SyntheticMessagesGiveTheHandWorkedTimes)
{
  const NetworkModel model = RoundNumbers();
  std::vector<F> figures(4);
  for (F& f : figures)
  {
    f.Values[F::AssessSeconds] = f.CpuSeconds[F::AssessSeconds] = 1.0;
    f.Values[F::ExchangeSeconds] = f.CpuSeconds[F::ExchangeSeconds] = 0.5;
    f.TransferSeconds[F::ExchangeSeconds] = 0.2; // measured in memory: replaced by the model
  }
  const std::vector<VirtualRanks::Message> messages = {
    { 0, 1, 0, 1000 }, // within node 0
    { 0, 2, 0, 2000 }, // node 0 to node 1
    { 3, 0, 0, 500 },  // node 1 to node 0
    { 1, 3, 1, 4000 }, // second round, node 0 to node 1
  };
  const std::vector<double> tiles = { 100, 200, 300, 400 };
  const std::vector<ModelledRank> m = ModelRanks(figures, messages, tiles, model);
  ASSERT_EQ(m.size(), 4u);

  // The counts' all-to-all, each round: ceil(log2 4) = 2 latencies + 4 * 8 * 2 / 2 bytes.
  const double counts = 2.0 + 32.0 / 1000.0;
  // Round 0. Rank 0 sends 2 messages and receives 1; its node injects 2000 bytes (4 s at 500 B/s),
  // more than its own 2000 bytes out (2 s) or anything coming in; 1000 bytes stay in the node.
  // Round 1: its node injects 4000 bytes: 8 s, with no message of its own.
  const double round0[4] = { counts + 2 + 4 + 0.5, counts + 1 + 4 + 0.5, counts + 1 + 4,
    counts + 1 + 4 };
  const double round1[4] = { counts + 8, counts + 1 + 8, counts + 8, counts + 1 + 8 };
  // The gather's tree. Step 1, within each node: rank 1's 200 bytes to rank 0 (1 + 0.1 s),
  // rank 3's 400 to rank 2 (1 + 0.2 s). Step 2: rank 2, ready at 1.2 s, sends the 700 bytes it
  // holds to rank 0 through both nodes' interfaces: 1 + 700 / 500 = 2.4 s, arriving at 3.6 s.
  const double gather[4] = { 1.2 + 2.4, 1 + 200.0 / 2000, 1.2 + 2.4, 1 + 400.0 / 2000 };
  for (int r = 0; r < 4; ++r)
  {
    SCOPED_TRACE(r);
    EXPECT_NEAR(m[r].ExchangeNetwork, round0[r] + round1[r], 1e-12);
    EXPECT_NEAR(m[r].Phases[F::ExchangeSeconds], 0.3 + round0[r] + round1[r], 1e-12);
    EXPECT_NEAR(m[r].GatherNetwork, gather[r], 1e-12);
    EXPECT_NEAR(m[r].Phases[F::AssessSeconds], 1.0, 1e-12);
    EXPECT_NEAR(m[r].Phases[F::TotalSeconds], 1.0 + 0.3 + round0[r] + round1[r] + gather[r], 1e-12);
  }
}

TEST(ScaleModel, TheGatherTreeTakesLog2NLatenciesAndTheImageOnce)
{
  // 2^13 ranks, one a node, equal tiles of B bytes: rank 0 receives 1, 2, 4, ... 4096 tiles in
  // 13 steps, each sender ready when rank 0 is, so it is done after 13 L + (N - 1) B / bandwidth.
  NetworkModel model;
  model.Latency = 2e-6;
  model.LinkBandwidth = model.InjectionBandwidth = 1e9;
  model.RanksPerNode = 1;
  const int n = 8192;
  const double tile = 512.0 * 512.0 * 16.0 / n;
  const std::vector<ModelledRank> m =
    ModelRanks(std::vector<F>(n), {}, std::vector<double>(n, tile), model);
  EXPECT_NEAR(m[0].GatherNetwork, 13 * 2e-6 + (n - 1) * tile / 1e9, 1e-12);
  // Rank 4096 sends the upper half in the last step, after gathering it in 12.
  EXPECT_NEAR(m[4096].GatherNetwork, m[0].GatherNetwork, 1e-12);
  // Rank 1 sends its own tile in the first step and is done.
  EXPECT_NEAR(m[1].GatherNetwork, 2e-6 + tile / 1e9, 1e-15);
}

TEST(ScaleModel, OneRankSendsNothingAndPaysNoNetwork)
{
  std::vector<F> figures(1);
  figures[0].Values[F::ObjectOrderSamplingSeconds] = 2.5; // wall; the model takes CPU time
  figures[0].CpuSeconds[F::ObjectOrderSamplingSeconds] = 2.0;
  const std::vector<ModelledRank> m =
    ModelRanks(figures, {}, { 64.0 }, NetworkModel::Edison());
  EXPECT_EQ(m[0].ExchangeNetwork, 0.0);
  EXPECT_EQ(m[0].GatherNetwork, 0.0);
  EXPECT_EQ(m[0].Phases[F::TotalSeconds], 2.0);
}

TEST(ScaleModel, ComputeFactorScalesTheComputeAndNotTheNetwork)
{
  NetworkModel model = NetworkModel::Edison();
  std::vector<F> figures(2);
  for (F& f : figures)
    f.Values[F::ImageOrderSamplingSeconds] = f.CpuSeconds[F::ImageOrderSamplingSeconds] = 0.25;
  const std::vector<VirtualRanks::Message> messages = { { 0, 1, 0, 24000 } };
  const std::vector<ModelledRank> plain = ModelRanks(figures, messages, { 16.0, 16.0 }, model);
  model.ComputeFactor = 1.2;
  const std::vector<ModelledRank> scaled = ModelRanks(figures, messages, { 16.0, 16.0 }, model);
  for (int r = 0; r < 2; ++r)
  {
    EXPECT_NEAR(scaled[r].Phases[F::ImageOrderSamplingSeconds], 0.3, 1e-15);
    EXPECT_EQ(scaled[r].ExchangeNetwork, plain[r].ExchangeNetwork);
    EXPECT_NEAR(scaled[r].Phases[F::TotalSeconds] - plain[r].Phases[F::TotalSeconds], 0.05, 1e-15);
  }
}

TEST(ScaleModel, TheThreeRoundsThroughTheNodesPriceEachMessageAtItsOwnBandwidth)
{
  // The messages of NodeExchange.ThreePhasesOfOneSenderWorkedOutByHand: rank 0 has one 16-byte
  // item for each of ranks 1, 2 and 3; two ranks a node. Through the nodes: 104 bytes within
  // node 0, 72 from rank 1 to rank 3 between the nodes, 40 within node 1.
  const NetworkModel model = RoundNumbers();
  const std::vector<F> figures(4);
  const std::vector<double> tiles(4, 0.0);
  const std::vector<VirtualRanks::Message> perNode = {
    { 0, 1, 0, 104 }, { 1, 3, 1, 72 }, { 3, 2, 2, 40 } };
  const std::vector<ModelledRank> m = ModelRanks(figures, perNode, tiles, model);
  // Each of the three rounds' counts: 2 latencies + 4 * 8 * 2 / 2 bytes.
  const double counts = 2.0 + 32.0 / 1000.0;
  // Round 0: 1 + 104 / 2000 at both ends. Round 1: 72 bytes through each node's interface,
  // 72 / 500, on every rank of both nodes, and a latency at each end. Round 2: 1 + 40 / 2000.
  const double expected[4] = { 3 * counts + 1.052 + 0.144, 3 * counts + 1.052 + 1.144,
    3 * counts + 0.144 + 1.02, 3 * counts + 1.144 + 1.02 };
  for (int r = 0; r < 4; ++r)
    EXPECT_NEAR(m[r].ExchangeNetwork, expected[r], 1e-12) << r;
  // Direct, in the model's two rounds: rank 0 pays three latencies, its node's 32 bytes out at
  // 500 B/s and its 16 bytes within the node at 2000 B/s.
  const std::vector<VirtualRanks::Message> direct = {
    { 0, 1, 0, 16 }, { 0, 2, 0, 16 }, { 0, 3, 0, 16 } };
  EXPECT_NEAR(ModelRanks(figures, direct, tiles, model)[0].ExchangeNetwork,
    2 * counts + 3 + 32.0 / 500 + 16.0 / 2000, 1e-12);
}
