// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
// Run under mpiexec at 1, 2, 3 and 4 ranks: the image on rank 0 equals the one-process image
// (rendered on rank 0 alone with a dummy controller) and the counts are conserved.

#include "FilterTestSupport.h"

#include "hvr/PhaseTimer.h"

#include <gtest/gtest.h>

#include <vtkDummyController.h>
#include <vtkImageData.h>
#include <vtkMPIController.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkPartitionedDataSet.h>
#include <vtkPartitionedDataSetCollection.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <cmath>
#include <limits>

using namespace hvr;
using namespace hvr::test;

namespace
{
vtkMultiProcessController* World()
{
  return vtkMultiProcessController::GetGlobalController();
}
int Rank()
{
  return World()->GetLocalProcessId();
}
int RankCount()
{
  return World()->GetNumberOfProcesses();
}
const double Infinity = std::numeric_limits<double>::infinity();

/// Renders this rank's piece over all ranks and compares with whole rendered in one process.
void ExpectPiecesMatch(vtkDataObject* piece, vtkDataObject* whole, Settings s)
{
  vtkNew<vtkDummyController> alone;
  Rendered reference;
  if (Rank() == 0)
  {
    reference = RunFilter(whole, s, alone);
    ASSERT_TRUE(reference.Ok) << reference.Error;
  }
  const Rendered r = RunFilter(piece, s);
  ASSERT_TRUE(r.Ok) << r.Error;
  if (Rank() != 0)
    return;
  EXPECT_LE(MaxDifference(r.Rgba, reference.Rgba), 1e-5);
  EXPECT_GT(Total(reference.Rgba), 0.0);
  // Conservation: every sample once; everything sent arrives.
  EXPECT_EQ(r.Sum("Samples"), reference.Figure("Samples"));
  EXPECT_EQ(r.Sum("PartialCompositesSent"), r.Sum("PartialCompositesReceived"));
  EXPECT_EQ(r.Sum("LargeCellsSent"), r.Sum("ReceivedCells"));
  EXPECT_EQ(r.Sum("BytesSent"), r.Sum("BytesReceived"));
  EXPECT_EQ(r.Sum("SmallCells") + r.Sum("LargeCells") + r.Sum("CulledCells"),
    reference.Figure("SmallCells") + reference.Figure("LargeCells") +
      reference.Figure("CulledCells"));
  EXPECT_EQ(r.Figures->GetArray("Samples")->GetNumberOfTuples(), RankCount());
}

/// Renders data split by decomposition over all ranks and compares with one process.
void ExpectDistributedMatches(vtkDataObject* whole, const std::string& array,
  Decomposition decomposition, Settings s, bool emptyLastRank = false)
{
  vtkSmartPointer<vtkDataObject> piece = DecomposeInput(
    whole, array, decomposition, Rank(), emptyLastRank ? std::max(1, RankCount() - 1) : RankCount());
  if (emptyLastRank && RankCount() > 1 && Rank() == RankCount() - 1)
    piece = vtkSmartPointer<vtkUnstructuredGrid>::New();
  s.Array = array;
  ExpectPiecesMatch(piece, DecomposeInput(whole, array, decomposition, 0, 1), s);
}

enum class Composite
{
  MultiBlock,
  PartitionedDataSet,
  PartitionedDataSetCollection
};

/// This rank's share of whole as a composite of several blocks: pieces Rank() and
/// Rank() + RankCount() of 2 RankCount() random pieces, and an empty block, in the given composite kind.
vtkSmartPointer<vtkDataObject> SeveralBlocks(
  vtkDataObject* whole, const std::string& array, Composite kind)
{
  const int pieces = 2 * RankCount();
  auto a = DecomposeInput(whole, array, Decomposition::Random, Rank(), pieces);
  auto b = DecomposeInput(whole, array, Decomposition::Random, Rank() + RankCount(), pieces);
  vtkNew<vtkUnstructuredGrid> empty;
  switch (kind)
  {
    case Composite::MultiBlock:
    {
      // Nested, with an empty leaf and a null one, as readers of multi-block files give.
      auto inner = vtkSmartPointer<vtkMultiBlockDataSet>::New();
      inner->SetBlock(0, b);
      inner->SetBlock(1, empty);
      auto outer = vtkSmartPointer<vtkMultiBlockDataSet>::New();
      outer->SetBlock(0, a);
      outer->SetBlock(1, nullptr);
      outer->SetBlock(2, inner);
      return outer;
    }
    case Composite::PartitionedDataSet:
    {
      auto partitioned = vtkSmartPointer<vtkPartitionedDataSet>::New();
      partitioned->SetPartition(0, a);
      partitioned->SetPartition(1, empty);
      partitioned->SetPartition(2, b);
      return partitioned;
    }
    case Composite::PartitionedDataSetCollection:
    {
      auto collection = vtkSmartPointer<vtkPartitionedDataSetCollection>::New();
      for (vtkDataObject* block : { static_cast<vtkDataObject*>(a), static_cast<vtkDataObject*>(b) })
      {
        vtkNew<vtkPartitionedDataSet> partitioned;
        partitioned->SetPartition(0, vtkDataSet::SafeDownCast(block));
        collection->SetPartitionedDataSet(collection->GetNumberOfPartitionedDataSets(), partitioned);
      }
      return collection;
    }
  }
  return nullptr;
}
} // namespace

/// Object and image order with one decomposition, hybrid at thresholds 1, 8, 64, inf with another.
void ExpectAllModesAndThresholdsMatch(vtkDataObject* whole, const std::string& array,
  Decomposition modes, Decomposition thresholds, Settings s)
{
  for (int mode : { vtkHybridVolumeRenderer::OBJECT_ORDER, vtkHybridVolumeRenderer::IMAGE_ORDER })
  {
    s.Mode = mode;
    ExpectDistributedMatches(whole, array, modes, s);
  }
  s.Mode = vtkHybridVolumeRenderer::HYBRID;
  for (double threshold : { 1.0, 8.0, 64.0, Infinity })
  {
    s.Threshold = threshold;
    ExpectDistributedMatches(whole, array, thresholds, s);
  }
}

TEST(Distributed, MriTetrahedraInterleavedAllModesAndThresholds)
{
  Settings s;
  s.Width = 64;
  s.Height = 48;
  s.SamplesPerRay = 150;
  ExpectAllModesAndThresholdsMatch(
    MriHead(10), "", Decomposition::RoundRobin, Decomposition::RoundRobin, s);
}

TEST(Distributed, FireRoomAllModesAndThresholds)
{
  ExpectAllModesAndThresholdsMatch(
    FireRoom(), "t", Decomposition::Contiguous, Decomposition::RoundRobin, Settings());
}

TEST(Distributed, NonConvexAndRandomDomainsFromInside)
{
  auto head = MriHead(10);
  Settings s;
  s.Camera = vtkHybridVolumeRenderer::CAMERA_INSIDE;
  s.Threshold = 16;
  ExpectDistributedMatches(head, "", Decomposition::Spatial, s);
  ExpectDistributedMatches(head, "", Decomposition::Random, s);
}

TEST(Distributed, CompositeInputsWithSeveralBlocksPerRank)
{
  auto fire = FireRoom();
  Settings s;
  s.Array = "t";
  s.Threshold = 8;
  for (Composite kind :
    { Composite::MultiBlock, Composite::PartitionedDataSet, Composite::PartitionedDataSetCollection })
  {
    SCOPED_TRACE(int(kind));
    ExpectPiecesMatch(SeveralBlocks(fire, "t", kind), DecomposeInput(fire, "t",
      Decomposition::Contiguous, 0, 1), s);
  }
}

TEST(Distributed, OneRankWithNoCells)
{
  Settings s;
  s.Threshold = 8;
  ExpectDistributedMatches(FireRoom(), "t", Decomposition::RoundRobin, s, true);
}

TEST(Distributed, UnevenAndTinyImages)
{
  auto fire = FireRoom();
  Settings s;
  for (const auto& size : { std::pair<int, int>{ 97, 61 }, { 3, 2 }, { 1, 1 } })
  {
    s.Width = size.first;
    s.Height = size.second;
    ExpectDistributedMatches(fire, "t", Decomposition::Random, s);
  }
}

/// Tiles sized by work on N MPI ranks give the image and the samples that equal tiles give in one
/// process, in object, image and hybrid order; every rank's tile has the pixels it has on N
/// virtual ranks (the ranks agree on the tiling), and the tiles hold every pixel once.
TEST(Distributed, WorkSizedTilesGiveTheEqualTilesImage)
{
  auto fire = FireRoom();
  vtkNew<vtkDummyController> alone;
  Settings s;
  s.Array = "t";
  s.Decomposition = vtkHybridVolumeRenderer::DECOMPOSITION_CONTIGUOUS;
  for (const auto& [mode, threshold] : std::vector<std::pair<int, double>>{
         { vtkHybridVolumeRenderer::OBJECT_ORDER, 0.0 },
         { vtkHybridVolumeRenderer::IMAGE_ORDER, 0.0 }, { vtkHybridVolumeRenderer::HYBRID, 0.0 },
         { vtkHybridVolumeRenderer::HYBRID, 16.0 } })
  {
    SCOPED_TRACE("mode " + std::to_string(mode) + ", threshold " + std::to_string(threshold));
    s.Mode = mode;
    s.Threshold = threshold;
    s.TileSizing = vtkHybridVolumeRenderer::TILES_BY_WORK;
    s.VirtualRanks = 0;
    const Rendered work = RunFilter(fire, s);
    ASSERT_TRUE(work.Ok) << work.Error;
    if (Rank() != 0)
      continue;
    s.VirtualRanks = RankCount();
    const Rendered virtualWork = RunFilter(fire, s, alone);
    s.VirtualRanks = 0;
    s.TileSizing = vtkHybridVolumeRenderer::TILES_EQUAL;
    const Rendered equal = RunFilter(fire, s, alone);
    ASSERT_TRUE(virtualWork.Ok && equal.Ok) << virtualWork.Error << equal.Error;
    EXPECT_LE(MaxDifference(work.Rgba, equal.Rgba), 1e-5);
    EXPECT_GT(Total(equal.Rgba), 0.0);
    EXPECT_EQ(work.Sum("Samples"), equal.Figure("Samples"));
    EXPECT_EQ(work.PerRank("TilePixels"), virtualWork.PerRank("TilePixels"));
    EXPECT_EQ(work.Sum("TilePixels"), double(s.Width) * s.Height);
  }
}

/// The whole input on every rank, split by each decomposition: N MPI ranks, N virtual ranks in
/// one process and one process give the same image, and every count of every rank is the same
/// in the N MPI ranks and the N virtual ranks.
void ExpectVirtualRanksMatchMpiRanks(vtkDataObject* whole, Settings s)
{
  vtkNew<vtkDummyController> alone;
  for (int d = vtkHybridVolumeRenderer::DECOMPOSITION_CONTIGUOUS;
       d <= vtkHybridVolumeRenderer::DECOMPOSITION_RANDOM; ++d)
  {
    SCOPED_TRACE("decomposition " + std::to_string(d));
    s.Decomposition = d;
    s.VirtualRanks = 0;
    const Rendered mpi = RunFilter(whole, s);
    ASSERT_TRUE(mpi.Ok) << mpi.Error;
    if (Rank() != 0)
      continue;
    const Rendered one = RunFilter(whole, s, alone);
    s.VirtualRanks = RankCount();
    const Rendered virtualRanks = RunFilter(whole, s, alone);
    ASSERT_TRUE(one.Ok && virtualRanks.Ok) << one.Error << virtualRanks.Error;
    EXPECT_LE(MaxDifference(mpi.Rgba, one.Rgba), 1e-5);
    EXPECT_LE(MaxDifference(virtualRanks.Rgba, one.Rgba), 1e-5);
    EXPECT_GT(Total(one.Rgba), 0.0);
    int count = 0;
    const char* const* names = vtkHybridVolumeRenderer::TimingMetricNames(count);
    for (int m = RankFigures::PhaseCount; m < count; ++m)
    {
      SCOPED_TRACE(names[m]);
      EXPECT_EQ(virtualRanks.PerRank(names[m]), mpi.PerRank(names[m]));
      EXPECT_EQ(int(mpi.PerRank(names[m]).size()), RankCount());
    }
    EXPECT_EQ(mpi.Sum("Samples"), one.Figure("Samples"));
    EXPECT_GT(one.Figure("Samples"), 0.0);
  }
}

TEST(Distributed, VirtualRanksMatchMpiRanksInImageAndEveryCount)
{
  Settings s;
  s.Array = "t";
  s.Threshold = 16;
  ExpectVirtualRanksMatchMpiRanks(FireRoom(), s);
  // The threshold chosen for the frame: the same on every rank, and the same for N virtual
  // ranks as for N MPI ranks (it is one of the counts compared), with either tiling.
  s.Threshold = 0;
  ExpectVirtualRanksMatchMpiRanks(FireRoom(), s);
  s.TileSizing = vtkHybridVolumeRenderer::TILES_EQUAL;
  ExpectVirtualRanksMatchMpiRanks(FireRoom(), s);
  s.TileSizing = vtkHybridVolumeRenderer::TILES_BY_WORK;
  Settings head;
  head.Width = 64;
  head.Height = 48;
  head.SamplesPerRay = 150;
  head.Camera = vtkHybridVolumeRenderer::CAMERA_INSIDE;
  ExpectVirtualRanksMatchMpiRanks(MriHead(10), head);
}

/// The exchange through the nodes, with 2 ranks a node (so that ranks on one machine act as
/// nodes: ranks 0 and 1 on node 0, 2 and 3 on node 1, a lone rank 2 at 3 ranks): N MPI ranks
/// give the image and every count of every rank that N virtual ranks with the same nodes give,
/// and the image of a direct send, bitwise, with the same items sent and received. With one
/// node (1 or 2 ranks) it is the direct send exactly, every count included.
TEST(Distributed, ExchangeThroughTheNodesMatchesVirtualRanksAndTheDirectSend)
{
  vtkNew<vtkDummyController> alone;
  int count = 0;
  const char* const* names = vtkHybridVolumeRenderer::TimingMetricNames(count);
  const bool nodes = RankCount() > 2;
  auto fire = FireRoom();
  for (int mode : { vtkHybridVolumeRenderer::OBJECT_ORDER, vtkHybridVolumeRenderer::HYBRID,
         vtkHybridVolumeRenderer::IMAGE_ORDER })
  {
    SCOPED_TRACE("mode " + std::to_string(mode));
    Settings s;
    s.Array = "t";
    s.Mode = mode;
    s.Threshold = 16;
    s.Decomposition = vtkHybridVolumeRenderer::DECOMPOSITION_ROUND_ROBIN;
    s.RanksPerNode = 2;
    s.Exchange = vtkHybridVolumeRenderer::EXCHANGE_DIRECT;
    const Rendered direct = RunFilter(fire, s);
    s.Exchange = vtkHybridVolumeRenderer::EXCHANGE_PER_NODE;
    const Rendered perNode = RunFilter(fire, s);
    ASSERT_TRUE(direct.Ok && perNode.Ok) << direct.Error << perNode.Error;
    if (Rank() != 0)
      continue;
    s.VirtualRanks = RankCount();
    const Rendered virtualRanks = RunFilter(fire, s, alone);
    ASSERT_TRUE(virtualRanks.Ok) << virtualRanks.Error;
    EXPECT_EQ(perNode.Rgba, direct.Rgba);
    EXPECT_EQ(virtualRanks.Rgba, perNode.Rgba);
    EXPECT_GT(Total(direct.Rgba), 0.0);
    for (int m = RankFigures::PhaseCount; m < count; ++m)
    {
      SCOPED_TRACE(names[m]);
      EXPECT_EQ(virtualRanks.PerRank(names[m]), perNode.PerRank(names[m]));
      const std::string name = names[m];
      if (!nodes ||
        (name.find("Bytes") == std::string::npos && name.find("Messages") == std::string::npos))
        EXPECT_EQ(perNode.PerRank(names[m]), direct.PerRank(names[m]));
    }
    // Through two nodes the bundles' heads travel too, and what crosses between ranks arrives.
    if (nodes)
      EXPECT_GT(perNode.Sum("BytesSent"), direct.Sum("BytesSent"));
    EXPECT_EQ(perNode.Sum("BytesSent"), perNode.Sum("BytesReceived"));
    EXPECT_EQ(perNode.Sum("MessagesSent"), perNode.Sum("MessagesReceived"));
  }
}

/// A rank converts only its share of a whole input: its tetrahedra and, for a contiguous split
/// of an image, its slab's points and one layer more; the shares add up to the whole.
TEST(Distributed, EachRankHoldsOnlyItsShareOfAWholeInput)
{
  auto head = MriHead(10);
  TetMeshData whole;
  AppendTetrahedra(head, ScalarSelection(), whole);
  const std::uint64_t tets = whole.Connectivity.size() / 4, points = whole.Points.size() / 3;
  int dimensions[3];
  vtkImageData::SafeDownCast(head)->GetDimensions(dimensions);
  const std::uint64_t layer = std::uint64_t(dimensions[0]) * dimensions[1];
  for (Decomposition d : { Decomposition::Contiguous, Decomposition::RoundRobin,
         Decomposition::Spatial, Decomposition::Random })
  {
    SCOPED_TRACE(int(d));
    const TetrahedraShare share = ShareOf(head, d, Rank(), RankCount());
    TetMeshData mine;
    AppendTetrahedra(head, ScalarSelection(), mine, &share);
    const double held = double(mine.Connectivity.size() / 4);
    double sum = 0;
    World()->AllReduce(&held, &sum, 1, vtkCommunicator::SUM_OP);
    EXPECT_EQ(sum, double(tets));
    EXPECT_EQ(CountTetrahedra(head), tets);
    if (d == Decomposition::Contiguous || d == Decomposition::RoundRobin)
      EXPECT_LE(held, std::ceil(double(tets) / RankCount()));
    else
      EXPECT_LE(held, 1.2 * double(tets) / RankCount());
    // Every point a kept tetrahedron uses, and no other.
    EXPECT_LE(mine.Points.size() / 3, (d == Decomposition::Contiguous)
        ? points / std::uint64_t(RankCount()) + 2 * layer
        : points);
    std::vector<bool> used(mine.Points.size() / 3, false);
    for (std::int64_t id : mine.Connectivity)
      used[id] = true;
    EXPECT_EQ(std::count(used.begin(), used.end(), false), 0);
  }
}

int main(int argc, char* argv[])
{
  vtkNew<vtkMPIController> controller;
  controller->Initialize(&argc, &argv);
  vtkMultiProcessController::SetGlobalController(controller);
  ::testing::InitGoogleTest(&argc, argv);
  if (controller->GetLocalProcessId() != 0)
  {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  int status = RUN_ALL_TESTS();
  // Every rank exits with the worst status, so mpiexec fails when any rank failed.
  int worst = 0;
  controller->AllReduce(&status, &worst, 1, vtkCommunicator::MAX_OP);
  controller->Finalize();
  return worst;
}
