// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
// Occlusion culling for early ray termination (CullOccluded.h): which cells it culls, and the
// bound it keeps the image within, in every mode and on any number of ranks.

#include "TestMeshes.h"
#include "TestRender.h"
#include "hvr/AssessCells.h"
#include "hvr/CullOccluded.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>

using namespace hvr;

namespace
{

const double Infinity = std::numeric_limits<double>::infinity();

/// A slab [-1, 1]^2 x [0.6, 1] of scalar 1 (4 x 4 x 2 cubes) in front of a block
/// [-0.5, 0.5]^2 x [-0.5, 0.5] of scalar 0 (3^3 cubes), seen from z = 5 down the z axis: every
/// ray through the block crosses the whole slab first. The slab's cells come first.
TetMeshData SlabInFront(std::size_t& slabCells)
{
  TetMeshData slab = test::MakeCubeGrid(4, -1.0, 1.0, [](double, double, double) { return 1.0; });
  // Two layers of cubes in z: keep the grid's lower half, moved to [0.6, 1].
  TetMeshData mesh;
  mesh.Points = slab.Points;
  mesh.Scalars = slab.Scalars;
  for (std::size_t i = 2; i < mesh.Points.size(); i += 3)
    mesh.Points[i] = 0.6 + 0.4 * (mesh.Points[i] + 1.0) / 2.0;
  mesh.Connectivity = slab.Connectivity;
  slabCells = mesh.Connectivity.size() / 4;
  const TetMeshData block =
    test::MakeCubeGrid(3, -0.5, 0.5, [](double, double, double) { return 0.0; });
  const std::int64_t offset = std::int64_t(mesh.Points.size() / 3);
  mesh.Points.insert(mesh.Points.end(), block.Points.begin(), block.Points.end());
  mesh.Scalars.insert(mesh.Scalars.end(), block.Scalars.begin(), block.Scalars.end());
  for (std::int64_t id : block.Connectivity)
    mesh.Connectivity.push_back(id + offset);
  return mesh;
}

SampleLattice FromAbove()
{
  Camera camera;
  // A hair off the axis: no pixel's ray then lies in a face of the grid (a ray inside a face
  // has no sample strictly inside a cell, so the pass counts none there and culls less).
  camera.Position = { 0.013, 0.021, 5 };
  camera.FocalPoint = { 0.013, 0.021, 0 };
  camera.ViewUp = { 0, 1, 0 };
  const double bounds[6] = { -1, 1, -1, 1, -1, 1 };
  return SampleLattice::Make(camera, 48, 48, 200, bounds);
}

/// Opacity slabOpacity a unit distance at scalar 1 and 0.001 at scalar 0, unit distance 0.01
/// (about a sample's step): the slab is about 40 samples deep.
TransferFunctionTable SlabTable(double slabOpacity)
{
  TransferFunction f;
  f.Colors = { { 0.0, 0.2, 0.4, 0.8 }, { 1.0, 0.9, 0.5, 0.1 } };
  f.Opacities = { { 0.0, 0.001 }, { 1.0, slabOpacity } };
  return TransferFunctionTable(f, 0.f, 1.f, 0.01);
}

Effects Culling(bool on)
{
  Effects effects;
  effects.EarlyRayTermination = true;
  effects.OcclusionCulling = on;
  return effects;
}

double Sum(const std::vector<RankFigures>& figures, RankFigures::Metric metric)
{
  double sum = 0;
  for (const RankFigures& f : figures)
    sum += f.Values[metric];
  return sum;
}

} // namespace

// Behind a slab whose every ray keeps less than 1e-4 of its light (0.5 a sample over ~40
// samples: 2^-40), every cell of the block is culled; no cell on the slab's front face is (nothing
// lies in front of it). Behind a slab that keeps 0.9^40 = 1.5% of it, and a block that keeps
// most of it, nothing is culled.
TEST(OcclusionCulling, CullsExactlyTheCellsBehindAnOpaqueSlab)
{
  std::size_t slabCells = 0;
  const TetMeshData data = SlabInFront(slabCells);
  const TetMesh mesh = data.View();
  const SampleLattice lattice = FromAbove();
  const device::Invoker invoker(device::DeviceAdapter::Serial);
  for (const double opacity : { 0.5, 0.1 })
  {
    const TransferFunctionTable table = SlabTable(opacity);
    CellAssessment assessment = AssessAllCells(invoker, mesh, lattice, table, Infinity, false, true);
    const std::uint64_t visibleBefore = assessment.SmallCells + assessment.LargeCells;
    for (std::size_t c = slabCells; c < mesh.NumberOfTets; ++c)
      ASSERT_EQ(assessment.Classes[c], CellClass::Small) << c; // every block cell is in view
    const std::uint64_t culled = CullOccludedCells(invoker, mesh, lattice, table, assessment);
    EXPECT_EQ(assessment.SmallCells + assessment.LargeCells + culled, visibleBefore);
    std::size_t blockCulled = 0;
    for (std::size_t c = slabCells; c < mesh.NumberOfTets; ++c)
      blockCulled += assessment.Classes[c] == CellClass::Culled;
    for (std::size_t c = 0; c < slabCells; ++c)
    {
      bool onFrontFace = false;
      for (int i = 0; i < 4; ++i)
        onFrontFace = onFrontFace || mesh.Point(mesh.Connectivity[4 * c + i]).Z == 1.0;
      if (onFrontFace)
        EXPECT_NE(assessment.Classes[c], CellClass::Culled) << c;
    }
    if (opacity == 0.5)
      EXPECT_EQ(blockCulled, mesh.NumberOfTets - slabCells);
    else
      EXPECT_EQ(culled, 0u);
  }
}

// The image with culling stays within the termination's bound of the full image and of the
// terminated image without culling, in object, image and hybrid order, on 1 and 3 ranks. The
// cells a rank culls depend on its own cells only, not on the order: the same count in every
// mode. Every cell is still counted once (small + large + culled).
TEST(OcclusionCulling, StaysWithinTheTerminationBoundInEveryModeAndOnAnyRanks)
{
  const TetMeshData mesh = test::ObliqueGrid();
  const SampleLattice lattice = test::ObliqueLattice();
  const TransferFunctionTable table(
    TransferFunction::MakePreset(OpacityPreset::NearlyOpaque, -1.0, 2.0), -1.f, 2.f, 0.02);
  const IntegrationMode sampled = IntegrationMode::Sampled;
  const Image reference = test::RenderOnRanks(mesh, lattice, table, Infinity, sampled);
  const double cells = double(mesh.Connectivity.size() / 4);
  for (int ranks : { 1, 3 })
  {
    double occluded = -1;
    for (double threshold : { Infinity, 1.0, 8.0 })
    {
      const std::string where =
        std::to_string(ranks) + " ranks, threshold " + std::to_string(threshold);
      double full = 0, culled = 0;
      std::vector<RankFigures> figures;
      const Image whole = test::RenderOnRanks(
        mesh, lattice, table, threshold, sampled, &full, device::DeviceAdapter::Tbb, ranks);
      const Image without = test::RenderOnRanks(mesh, lattice, table, threshold, sampled,
        nullptr, device::DeviceAdapter::Tbb, ranks, Culling(false));
      const Image with = test::RenderOnRanks(mesh, lattice, table, threshold, sampled, &culled,
        device::DeviceAdapter::Tbb, ranks, Culling(true), TileSizing::ByWork, &figures);
      EXPECT_LE(test::MaxDifference(with, whole), TerminationTransmittance + 1e-6) << where;
      EXPECT_LE(test::MaxDifference(with, without), TerminationTransmittance + 1e-6) << where;
      EXPECT_LE(test::MaxDifference(with, reference), TerminationTransmittance + 1e-5) << where;
      // Culling and termination only drop samples (fewer cells per tile change the
      // termination's slabs, so the count may differ either way from termination's alone).
      EXPECT_LE(culled, full) << where;
      if (ranks == 1)
        EXPECT_LT(culled, 0.5 * full) << where;
      EXPECT_EQ(Sum(figures, RankFigures::SmallCells) + Sum(figures, RankFigures::LargeCells) +
          Sum(figures, RankFigures::CulledCells),
        cells)
        << where;
      const double count = Sum(figures, RankFigures::OccludedCells);
      EXPECT_GT(count, 0.0) << where;
      if (occluded >= 0)
        EXPECT_EQ(count, occluded) << where;
      occluded = count;
    }
  }
}

// The pass walks each band of rows front to back in one thread: TBB and Serial cull the same
// cells and give the same image.
TEST(OcclusionCulling, TbbAndSerialGiveTheSameImage)
{
  const TetMeshData mesh = test::ObliqueGrid();
  const SampleLattice lattice = test::ObliqueLattice();
  const TransferFunctionTable table(
    TransferFunction::MakePreset(OpacityPreset::NearlyOpaque, -1.0, 2.0), -1.f, 2.f, 0.02);
  for (double threshold : { Infinity, 8.0 })
  {
    std::vector<RankFigures> tbb, serial;
    const Image a = test::RenderOnRanks(mesh, lattice, table, threshold,
      IntegrationMode::Sampled, nullptr, device::DeviceAdapter::Tbb, 2, Culling(true),
      TileSizing::ByWork, &tbb);
    const Image b = test::RenderOnRanks(mesh, lattice, table, threshold,
      IntegrationMode::Sampled, nullptr, device::DeviceAdapter::Serial, 2, Culling(true),
      TileSizing::ByWork, &serial);
    EXPECT_EQ(test::MaxDifference(a, b), 0.0);
    EXPECT_EQ(Sum(tbb, RankFigures::OccludedCells), Sum(serial, RankFigures::OccludedCells));
  }
}
