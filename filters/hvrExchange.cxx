// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "hvrExchange.h"

#include "hvr/Error.h"
#include "hvr/device/Device.h"

#include <vtkMPI.h>
#include <vtkMPICommunicator.h>
#include <vtkMultiProcessController.h>

#include <algorithm>
#include <climits>
#include <cstring>

namespace hvr
{

namespace
{
MPI_Comm Comm(void* communicator)
{
  return *static_cast<MPI_Comm*>(communicator);
}

void Check(int code, const char* what)
{
  if (code != MPI_SUCCESS)
  {
    char text[MPI_MAX_ERROR_STRING];
    int length = 0;
    MPI_Error_string(code, text, &length);
    throw Error(std::string(what) + " failed: " + std::string(text, length));
  }
}

/// Posts the receives or sends of count items at data to or from peer, in pieces of at most
/// INT_MAX items (both sides cut a count the same way, so the pieces match).
void Post(bool send, unsigned char* data, std::uint64_t count, MPI_Datatype item,
  std::size_t itemBytes, int peer, MPI_Comm comm, std::vector<MPI_Request>& requests)
{
  const int tag = 7311;
  for (std::uint64_t done = 0; done < count;)
  {
    const int piece = int(std::min<std::uint64_t>(count - done, INT_MAX));
    requests.emplace_back();
    unsigned char* at = data + done * itemBytes;
    Check(send ? MPI_Isend(at, piece, item, peer, tag, comm, &requests.back())
               : MPI_Irecv(at, piece, item, peer, tag, comm, &requests.back()),
      send ? "MPI_Isend" : "MPI_Irecv");
    done += std::uint64_t(piece);
  }
}
/// Runs allocate on this rank and agrees on its failure with the others.
template <typename Allocate>
void AgreeOnAllocation(Ranks& ranks, Allocate&& allocate)
{
  const std::string agreed = ranks.AgreeOnError({ MessageOfFailure("Allocate", allocate) });
  if (!agreed.empty())
    throw AgreedError(agreed);
}
} // namespace

DirectSend::DirectSend(vtkMultiProcessController* controller, int ranksPerNode)
{
  auto* mpi = controller ? vtkMPICommunicator::SafeDownCast(controller->GetCommunicator()) : nullptr;
  if (!mpi)
    throw Error("the exchange between processes needs an MPI controller");
  this->LocalRank = controller->GetLocalProcessId();
  this->Ranks = controller->GetNumberOfProcesses();
  this->Communicator = mpi->GetMPIComm()->GetHandle();
  if (ranksPerNode > 0)
  {
    this->PerNode = std::min(ranksPerNode, this->Ranks);
    return;
  }
  // The shared-memory group of this rank: its first rank and its size. They are nodes of
  // consecutive ranks when every group starts at a multiple of the largest size and holds that
  // many ranks, or runs to the last rank.
  MPI_Comm comm = Comm(this->Communicator), node;
  Check(MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, this->LocalRank, MPI_INFO_NULL, &node),
    "MPI_Comm_split_type");
  int size = 1, index = 0, first = this->LocalRank, largest = 1;
  MPI_Comm_size(node, &size);
  MPI_Comm_rank(node, &index);
  const int status = MPI_Allreduce(MPI_IN_PLACE, &first, 1, MPI_INT, MPI_MIN, node);
  MPI_Comm_free(&node);
  Check(status, "MPI_Allreduce");
  Check(MPI_Allreduce(&size, &largest, 1, MPI_INT, MPI_MAX, comm), "MPI_Allreduce");
  int consecutive = first + index == this->LocalRank && first % largest == 0 &&
    (size == largest || first + size == this->Ranks);
  Check(MPI_Allreduce(MPI_IN_PLACE, &consecutive, 1, MPI_INT, MPI_MIN, comm), "MPI_Allreduce");
  this->PerNode = consecutive ? largest : 1;
}

void DirectSend::Exchange(const std::vector<Outbox>& outboxes, std::size_t itemBytes,
  std::vector<ExchangeCounters>& counters, const Inbox& inbox)
{
  const int size = this->Ranks, rank = this->LocalRank;
  const std::vector<std::uint64_t> counts(outboxes[0].Counts, outboxes[0].Counts + size);
  ExchangeCounters& c = counters[0];
  const device::Invoker serial(device::DeviceAdapter::Serial);
  std::vector<std::uint64_t> offsets, inOffsets;
  c.Sent += serial.ExclusiveScan(counts, offsets);
  std::vector<std::uint64_t> incoming(size, 0);
  Check(MPI_Alltoall(counts.data(), 1, MPI_UINT64_T, incoming.data(), 1, MPI_UINT64_T,
          Comm(this->Communicator)),
    "MPI_Alltoall");
  const std::uint64_t receivedItems = serial.ExclusiveScan(incoming, inOffsets);
  c.Received += receivedItems;

  // Every receiver allocates before any message moves, so one that cannot leaves no sender
  // waiting.
  unsigned char* in = nullptr;
  AgreeOnAllocation(*this, [&] { in = inbox(0, receivedItems); });
  const unsigned char* out = outboxes[0].Items;
  if (counts[rank] > 0)
    std::memcpy(in + inOffsets[rank] * itemBytes, out + offsets[rank] * itemBytes,
      counts[rank] * itemBytes);
  MPI_Comm comm = Comm(this->Communicator);
  MPI_Datatype item;
  Check(MPI_Type_contiguous(int(itemBytes), MPI_BYTE, &item), "MPI_Type_contiguous");
  MPI_Type_commit(&item);
  std::vector<MPI_Request> requests;
  for (int r = 0; r < size; ++r)
    if (r != rank && incoming[r] > 0)
    {
      Post(false, in + inOffsets[r] * itemBytes, incoming[r], item, itemBytes, r, comm, requests);
      c.BytesReceived += incoming[r] * itemBytes;
      ++c.MessagesReceived;
    }
  for (int r = 0; r < size; ++r)
    if (r != rank && counts[r] > 0)
    {
      Post(true, const_cast<unsigned char*>(out) + offsets[r] * itemBytes, counts[r], item,
        itemBytes, r, comm, requests);
      c.BytesSent += counts[r] * itemBytes;
      ++c.MessagesSent;
    }
  const int status = MPI_Waitall(int(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
  MPI_Type_free(&item);
  Check(status, "MPI_Waitall");
}

std::vector<float> DirectSend::GatherTiles(
  const std::vector<std::vector<float>>& tiles, const std::vector<std::uint64_t>& lengths)
{
  const int size = this->Ranks, rank = this->LocalRank;
  // Point to point rather than MPI_Gatherv, whose int counts and displacements overflow above
  // about 536 M pixels; up the binomial tree of GatherTreeSpan rather than straight to rank 0.
  MPI_Comm comm = Comm(this->Communicator);
  std::vector<std::uint64_t> offsets(size + 1, 0);
  for (int r = 0; r < size; ++r)
    offsets[r + 1] = offsets[r] + lengths[r];
  const int span = GatherTreeSpan(rank, size);
  std::vector<float> held;
  AgreeOnAllocation(*this, [&] {
    if (tiles[0].size() != lengths[rank])
      throw Error("this rank's tile has " + std::to_string(tiles[0].size()) + " values where " +
        std::to_string(lengths[rank]) + " were expected");
    held.resize(offsets[rank + span] - offsets[rank]);
  });
  std::copy(tiles[0].begin(), tiles[0].end(), held.begin());
  for (int k = 1; k < size; k <<= 1)
  {
    std::vector<MPI_Request> requests;
    const bool sends = (rank & k) != 0;
    if (!sends && rank + k >= size)
      continue;
    const int peer = sends ? rank - k : rank + k;
    const std::uint64_t from = sends ? offsets[rank] : offsets[peer];
    const std::uint64_t to = sends ? offsets[rank + span] : offsets[peer + GatherTreeSpan(peer, size)];
    Post(sends, reinterpret_cast<unsigned char*>(held.data() + (from - offsets[rank])), to - from,
      MPI_FLOAT, sizeof(float), peer, comm, requests);
    Check(MPI_Waitall(int(requests.size()), requests.data(), MPI_STATUSES_IGNORE), "MPI_Waitall");
    if (sends)
      return std::vector<float>();
  }
  return held;
}

void DirectSend::AllReduce(std::vector<double>& values, std::size_t n, Reduction reduction)
{
  values.resize(n);
  Check(MPI_Allreduce(MPI_IN_PLACE, values.data(), int(n), MPI_DOUBLE,
          reduction == Reduction::Minimum ? MPI_MIN : MPI_MAX, Comm(this->Communicator)),
    "MPI_Allreduce");
}

void DirectSend::SumOverProcesses(std::vector<double>& values)
{
  Check(MPI_Allreduce(MPI_IN_PLACE, values.data(), int(values.size()), MPI_DOUBLE, MPI_SUM,
          Comm(this->Communicator)),
    "MPI_Allreduce");
}

std::vector<double> DirectSend::Gather(const std::vector<double>& values, std::size_t n)
{
  std::vector<double> all(this->LocalRank == 0 ? n * std::size_t(this->Ranks) : 0);
  Check(MPI_Gather(values.data(), int(n), MPI_DOUBLE, all.data(), int(n), MPI_DOUBLE, 0,
          Comm(this->Communicator)),
    "MPI_Gather");
  return all;
}

std::string DirectSend::AgreeOnError(const std::vector<std::string>& errors)
{
  const std::string& local = errors[0];
  const int size = this->Ranks;
  MPI_Comm comm = Comm(this->Communicator);
  int mine = local.empty() ? 0 : 1;
  std::vector<int> failed(size, 0);
  Check(MPI_Allgather(&mine, 1, MPI_INT, failed.data(), 1, MPI_INT, comm), "MPI_Allgather");
  const int first = int(std::find(failed.begin(), failed.end(), 1) - failed.begin());
  if (first == size)
    return std::string();
  std::uint64_t length = local.size();
  Check(MPI_Bcast(&length, 1, MPI_UINT64_T, first, comm), "MPI_Bcast");
  std::string text = local;
  text.resize(length);
  // A message is a sentence; one MPI count is plenty.
  if (length > 0)
    Check(MPI_Bcast(&text[0], int(std::min<std::uint64_t>(length, INT_MAX)), MPI_CHAR, first,
            comm),
      "MPI_Bcast");
  return size > 1 ? FailedRanksPrefix(failed) + text : text;
}

void DirectSend::Barrier()
{
  Check(MPI_Barrier(Comm(this->Communicator)), "MPI_Barrier");
}

} // namespace hvr
