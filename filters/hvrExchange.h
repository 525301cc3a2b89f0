// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The ranks of an MPI job (hvr/Ranks.h), one a process, on a controller's communicator. The
// exchange is a direct send (paper 3.3.2): the counts go first with one MPI_Alltoall, so every
// receiver knows the size of every message before any payload moves, then each non-empty buffer
// is one MPI_Isend matched by one MPI_Irecv (split in pieces of at most INT_MAX items, MPI's
// count type). Nothing is sent to a rank that has nothing coming.
//
// The nodes are the shared-memory groups of MPI_Comm_split_type(MPI_COMM_TYPE_SHARED) where
// they hold consecutive ranks, the same number each (the last may hold fewer); else 1 a node,
// which routes every exchange directly.
//
// It speaks MPI directly rather than through vtkCommunicator because the latter has no
// all-to-all, and the counts exchange is the one collective the direct send needs.

#include "hvrFiltersModule.h"

#include "hvr/Ranks.h"

class vtkMultiProcessController;

namespace hvr
{

class HVRFILTERS_EXPORT DirectSend : public Ranks
{
public:
  /// Throws hvr::Error when the controller is not an MPI controller. (One process without MPI
  /// is VirtualRanks(1).) ranksPerNode > 0 sets the nodes (so that ranks on one machine can act
  /// as several nodes); 0 finds them.
  explicit DirectSend(vtkMultiProcessController* controller, int ranksPerNode = 0);

  int Size() const override { return this->Ranks; }
  int LocalCount() const override { return 1; }
  int Rank(int) const override { return this->LocalRank; }
  int RanksPerNode() const override { return this->PerNode; }

  void Exchange(const std::vector<Outbox>& outboxes, std::size_t itemBytes,
    std::vector<ExchangeCounters>& counters, const Inbox& inbox) override;
  std::vector<float> GatherTiles(const std::vector<std::vector<float>>& tiles,
    const std::vector<std::uint64_t>& lengths) override;
  void AllReduce(std::vector<double>& values, std::size_t n, Reduction reduction) override;
  void SumOverProcesses(std::vector<double>& values) override;
  std::vector<double> Gather(const std::vector<double>& values, std::size_t n) override;
  std::string AgreeOnError(const std::vector<std::string>& errors) override;
  void Barrier() override;

private:
  void* Communicator = nullptr; ///< the MPI_Comm, kept opaque so this header needs no MPI
  int LocalRank = 0;
  int Ranks = 1;
  int PerNode = 1;
};

} // namespace hvr
