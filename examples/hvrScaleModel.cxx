// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "hvrScaleModel.h"

#include "hvr/NodeExchange.h"

#include <algorithm>
#include <cmath>

namespace hvr
{

NetworkModel NetworkModel::Edison()
{
  NetworkModel m;
  m.Latency = Edison::Latency;
  m.LinkBandwidth = Edison::LinkBandwidth;
  m.InjectionBandwidth = Edison::InjectionBandwidth;
  m.SharedMemoryBandwidth = Edison::SharedMemoryBandwidth;
  m.RanksPerNode = Edison::RanksPerNode;
  m.Source = "Cray XC30 Edison, Aries network: about 1.3 us MPI latency and 10 GB/s injection "
             "bandwidth a node (B. Alverson, E. Froese, L. Kaplan, D. Roweth, \"Cray XC Series "
             "Network\", Cray Inc. white paper WP-Aries01-1112, 2012); 12 cores a node (the "
             "paper, section 5.3), one rank a core; one rank can fill its node's interface; "
             "5 GB/s between ranks of one node is this model's own assumption";
  return m;
}

namespace
{
struct Traffic
{
  std::uint64_t MessagesOut = 0, MessagesIn = 0;
  double InterOut = 0, InterIn = 0, IntraOut = 0, IntraIn = 0; // bytes
};

} // namespace

std::vector<ModelledRank> ModelRanks(const std::vector<RankFigures>& figures,
  const std::vector<VirtualRanks::Message>& messages, const std::vector<double>& tileBytes,
  const NetworkModel& model)
{
  using F = RankFigures;
  const int n = int(figures.size());
  const int perNode = std::max(1, model.RanksPerNode);
  const int nodes = (n + perNode - 1) / perNode;
  auto node = [perNode](int rank) { return rank / perNode; };
  int rounds = 0;
  for (const VirtualRanks::Message& m : messages)
    rounds = std::max(rounds, m.Round + 1);
  // The pipeline makes two exchange rounds, whether or not anything crosses between ranks.
  rounds = std::max(rounds, 2);

  std::vector<ModelledRank> out(n);
  for (int r = 0; r < n; ++r)
  {
    out[r].Phases.assign(F::PhaseCount, 0.0);
    for (int p = 0; p < F::TotalSeconds; ++p)
    {
      // CPU time, not wall time: with one thread a rank it is the rank's compute even when
      // other processes share the machine. The transfers' share goes, in proportion.
      const F& f = figures[r];
      const double moving = f.Values[p] > 0 ? f.TransferSeconds[p] / f.Values[p] : 0.0;
      out[r].Phases[p] = model.ComputeFactor * f.CpuSeconds[p] * (1.0 - moving);
    }
  }
  const double countsAllToAll = CountsAllToAllSeconds(n, model.Latency, model.LinkBandwidth);
  for (int round = 0; round < rounds; ++round)
  {
    std::vector<Traffic> ranks(n);
    std::vector<double> nodeOut(nodes, 0), nodeIn(nodes, 0);
    for (const VirtualRanks::Message& m : messages)
    {
      if (m.Round != round)
        continue;
      Traffic& from = ranks[m.Source];
      Traffic& to = ranks[m.Destination];
      ++from.MessagesOut;
      ++to.MessagesIn;
      const double bytes = double(m.Bytes);
      if (node(m.Source) == node(m.Destination))
      {
        from.IntraOut += bytes;
        to.IntraIn += bytes;
      }
      else
      {
        from.InterOut += bytes;
        to.InterIn += bytes;
        nodeOut[node(m.Source)] += bytes;
        nodeIn[node(m.Destination)] += bytes;
      }
    }
    for (int r = 0; r < n; ++r)
    {
      const Traffic& t = ranks[r];
      const double network = std::max({ t.InterOut / model.LinkBandwidth,
        t.InterIn / model.LinkBandwidth, nodeOut[node(r)] / model.InjectionBandwidth,
        nodeIn[node(r)] / model.InjectionBandwidth });
      const double local = std::max(t.IntraOut, t.IntraIn) / model.SharedMemoryBandwidth;
      const double seconds = countsAllToAll +
        model.Latency * double(std::max(t.MessagesOut, t.MessagesIn)) + network + local;
      out[r].ExchangeNetwork += seconds;
      out[r].Phases[F::ExchangeSeconds] += seconds;
    }
  }
  // The gather, up GatherTreeSpan's binomial tree: in step k each rank whose lowest set bit is k
  // sends what it holds to rank r - k once both have everything of the earlier steps; the bytes
  // leaving and entering a node in one step share its interface.
  std::vector<double> ready(n, 0.0), held(tileBytes.begin(), tileBytes.begin() + n);
  for (int k = 1; k < n; k <<= 1)
  {
    std::vector<double> nodeOut(nodes, 0), nodeIn(nodes, 0);
    for (int s = k; s < n; s += 2 * k)
      if (node(s) != node(s - k))
      {
        nodeOut[node(s)] += held[s];
        nodeIn[node(s - k)] += held[s];
      }
    for (int s = k; s < n; s += 2 * k)
    {
      const int d = s - k;
      const double transfer = model.Latency +
        (node(s) == node(d) ? held[s] / model.SharedMemoryBandwidth
                            : std::max({ held[s] / model.LinkBandwidth,
                                nodeOut[node(s)] / model.InjectionBandwidth,
                                nodeIn[node(d)] / model.InjectionBandwidth }));
      ready[d] = std::max(ready[d], ready[s]) + transfer;
      out[s].GatherNetwork = ready[s] + transfer;
      held[d] += held[s];
    }
  }
  if (n > 0)
    out[0].GatherNetwork = ready[0];
  for (int r = 0; r < n; ++r)
  {
    out[r].Phases[F::GatherSeconds] += out[r].GatherNetwork;
    out[r].Phases[F::TotalSeconds] = 0;
    for (int p = 0; p < F::TotalSeconds; ++p)
      out[r].Phases[F::TotalSeconds] += out[r].Phases[p];
  }
  return out;
}

} // namespace hvr
