// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "hvrExchange.h"

#include "hvr/Error.h"

#include <vtkMPI.h>
#include <vtkMPICommunicator.h>
#include <vtkMultiProcessController.h>

#include <algorithm>
#include <climits>
#include <cstring>

namespace hvr
{

DirectSend::DirectSend(vtkMultiProcessController* controller)
  : Controller(controller)
{
  if (controller)
  {
    this->LocalRank = controller->GetLocalProcessId();
    this->Ranks = controller->GetNumberOfProcesses();
  }
  if (this->Ranks > 1 && !vtkMPICommunicator::SafeDownCast(controller->GetCommunicator()))
    throw Error("the exchange needs an MPI controller when there is more than one process");
}

std::vector<unsigned char> DirectSend::Exchange(const unsigned char* items, std::size_t itemBytes,
  const std::vector<std::uint64_t>& counts, std::uint64_t& receivedItems,
  ExchangeCounters& counters) const
{
  const int size = this->Ranks, rank = this->LocalRank;
  std::vector<std::uint64_t> offsets(size + 1, 0);
  for (int r = 0; r < size; ++r)
    offsets[r + 1] = offsets[r] + counts[r];
  for (int r = 0; r < size; ++r)
    counters.Sent += counts[r];

  if (size == 1)
  {
    receivedItems = counts[0];
    counters.Received += counts[0];
    return std::vector<unsigned char>(items, items + counts[0] * itemBytes);
  }

  MPI_Comm comm = *vtkMPICommunicator::SafeDownCast(this->Controller->GetCommunicator())
                     ->GetMPIComm()
                     ->GetHandle();
  // Counts first: every receiver knows every message's size before the payload moves.
  std::vector<std::uint64_t> incoming(size, 0);
  MPI_Alltoall(counts.data(), 1, MPI_UINT64_T, incoming.data(), 1, MPI_UINT64_T, comm);
  std::vector<std::uint64_t> inOffsets(size + 1, 0);
  for (int r = 0; r < size; ++r)
    inOffsets[r + 1] = inOffsets[r] + incoming[r];
  receivedItems = inOffsets[size];
  counters.Received += receivedItems;

  // Items travel as one contiguous type, so a message of up to INT_MAX items needs no split.
  MPI_Datatype item;
  MPI_Type_contiguous(int(itemBytes), MPI_BYTE, &item);
  MPI_Type_commit(&item);
  std::vector<unsigned char> received(receivedItems * itemBytes);
  std::vector<MPI_Request> requests;
  const int tag = 7311;
  for (int r = 0; r < size; ++r)
  {
    if (r == rank || incoming[r] == 0)
      continue;
    requests.emplace_back();
    MPI_Irecv(received.data() + inOffsets[r] * itemBytes, int(incoming[r]), item, r, tag, comm,
      &requests.back());
    counters.BytesReceived += incoming[r] * itemBytes;
  }
  for (int r = 0; r < size; ++r)
  {
    if (r == rank || counts[r] == 0)
      continue;
    requests.emplace_back();
    MPI_Isend(items + offsets[r] * itemBytes, int(counts[r]), item, r, tag, comm,
      &requests.back());
    counters.BytesSent += counts[r] * itemBytes;
  }
  if (counts[rank] > 0)
    std::memcpy(received.data() + inOffsets[rank] * itemBytes, items + offsets[rank] * itemBytes,
      counts[rank] * itemBytes);
  MPI_Waitall(int(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
  MPI_Type_free(&item);
  return received;
}

} // namespace hvr
