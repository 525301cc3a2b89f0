// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
// Run under mpiexec at 1, 2, 3 and 4 ranks: the image on rank 0 equals the one-process image
// (rendered on rank 0 alone with a dummy controller) and the counts are conserved.

#include "FilterTestSupport.h"

#include <gtest/gtest.h>

#include <vtkDummyController.h>
#include <vtkMPIController.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkPartitionedDataSet.h>
#include <vtkPartitionedDataSetCollection.h>
#include <vtkUnstructuredGrid.h>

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
int Ranks()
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
  EXPECT_EQ(r.Figures->GetArray("Samples")->GetNumberOfTuples(), Ranks());
}

/// Renders data split by decomposition over all ranks and compares with one process.
void ExpectDistributedMatches(vtkDataObject* whole, const std::string& array,
  Decomposition decomposition, Settings s, bool emptyLastRank = false)
{
  vtkSmartPointer<vtkDataObject> piece = DecomposeInput(
    whole, array, decomposition, Rank(), emptyLastRank ? std::max(1, Ranks() - 1) : Ranks());
  if (emptyLastRank && Ranks() > 1 && Rank() == Ranks() - 1)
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
/// Rank() + Ranks() of 2 Ranks() random pieces, and an empty block, in the given composite kind.
vtkSmartPointer<vtkDataObject> SeveralBlocks(
  vtkDataObject* whole, const std::string& array, Composite kind)
{
  const int pieces = 2 * Ranks();
  auto a = DecomposeInput(whole, array, Decomposition::Random, Rank(), pieces);
  auto b = DecomposeInput(whole, array, Decomposition::Random, Rank() + Ranks(), pieces);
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
