// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The exchange phase (paper 3.3.2): direct send. Every rank packs, for every other rank, one
// contiguous buffer; the counts go first with one MPI_Alltoall, so every receiver knows the size
// of every message before any payload moves, and then each non-empty buffer is one MPI_Isend
// matched by one MPI_Irecv. Nothing is sent to a rank that has nothing coming.
//
// It speaks MPI directly rather than through vtkCommunicator because the latter has no
// all-to-all, and the counts exchange is the one collective the direct send needs. A controller
// with one process (vtkDummyController) exchanges nothing: its buffers stay where they are.

#include "hvrFiltersModule.h"

#include <cstdint>
#include <vector>

class vtkMultiProcessController;

namespace hvr
{

struct ExchangeCounters
{
  std::uint64_t Sent = 0, Received = 0;           ///< items, including those kept by this rank
  std::uint64_t BytesSent = 0, BytesReceived = 0; ///< bytes that crossed to another rank
};

class HVRFILTERS_EXPORT DirectSend
{
public:
  explicit DirectSend(vtkMultiProcessController* controller);

  int Rank() const { return this->LocalRank; }
  int Size() const { return this->Ranks; }

  /// items holds counts[r] items for rank r, in rank order. Returns what every rank sent here,
  /// in rank order. itemBytes is sizeof the trivially copyable item type.
  std::vector<unsigned char> Exchange(const unsigned char* items, std::size_t itemBytes,
    const std::vector<std::uint64_t>& counts, std::uint64_t& receivedItems,
    ExchangeCounters& counters) const;

  template <typename T>
  std::vector<T> Exchange(const std::vector<T>& items, const std::vector<std::uint64_t>& counts,
    ExchangeCounters& counters) const
  {
    std::uint64_t received = 0;
    const std::vector<unsigned char> bytes = this->Exchange(
      reinterpret_cast<const unsigned char*>(items.data()), sizeof(T), counts, received, counters);
    std::vector<T> result(received);
    std::copy(bytes.begin(), bytes.end(), reinterpret_cast<unsigned char*>(result.data()));
    return result;
  }

private:
  vtkMultiProcessController* Controller;
  int LocalRank = 0;
  int Ranks = 1;
};

} // namespace hvr
