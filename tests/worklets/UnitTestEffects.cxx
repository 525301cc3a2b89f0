// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
// The effects a render may call for (hvr::Effects): early ray termination, in both integration
// modes.

#include "TestMeshes.h"
#include "TestRender.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

using namespace hvr;

namespace
{

const double Infinity = std::numeric_limits<double>::infinity();

/// A jittered cube grid with a smooth field, seen obliquely: rays cross many cells each.
TetMeshData Mesh()
{
  return test::MakeCubeGrid(12, -1.0, 1.0,
    [](double x, double y, double z) { return std::sin(3 * x) * std::cos(2 * y) + z * z; }, 0.2);
}

SampleLattice Lattice()
{
  Camera camera;
  camera.Position = { 1.5, -3.0, 1.2 };
  camera.FocalPoint = { 0, 0, 0 };
  camera.ViewUp = { 0, 0, 1 };
  const double bounds[6] = { -1, 1, -1, 1, -1, 1 };
  return SampleLattice::Make(camera, 80, 60, 300, bounds);
}

Effects Terminating()
{
  Effects effects;
  effects.EarlyRayTermination = true;
  return effects;
}

const IntegrationMode Modes[] = { IntegrationMode::Sampled, IntegrationMode::Exact };

std::string Name(IntegrationMode mode)
{
  return mode == IntegrationMode::Exact ? "exact" : "sampled";
}

/// The most opaque pixel's opacity.
double MaxAlpha(const Image& image)
{
  double most = 0;
  for (std::size_t i = 3; i < image.Rgba.size(); i += 4)
    most = std::max(most, double(image.Rgba[i]));
  return most;
}

} // namespace

// The bound (SampleCells.cxx): a terminated image differs from the full one by at most
// TerminationTransmittance in each channel, whatever the mode and the ranks, and float rounding
// adds a few 1e-7. Different modes and rank counts agree to 1e-5 without termination
// (UnitTestRenderer's Modes test; exactly in the exact mode, UnitTestExactIntegration), so with
// it to 1e-4 + 1e-5.
TEST(EarlyRayTermination, OpaqueDataStaysWithinTheBoundAndTakesFewerSamples)
{
  const TetMeshData mesh = Mesh();
  const SampleLattice lattice = Lattice();
  const TransferFunctionTable table(
    TransferFunction::MakePreset(OpacityPreset::NearlyOpaque, -1.0, 2.0), -1.f, 2.f, 0.02);
  for (IntegrationMode mode : Modes)
  {
    double referenceSamples = 0;
    const Image reference =
      test::RenderOnRanks(mesh, lattice, table, Infinity, mode, &referenceSamples);
    ASSERT_GT(MaxAlpha(reference), 1.0 - 1e-4) << Name(mode); // some rays do become opaque
    for (int ranks : { 1, 3 })
      for (double threshold : { Infinity, 1.0, 8.0 })
      {
        double full = 0, cut = 0;
        const Image whole = test::RenderOnRanks(
          mesh, lattice, table, threshold, mode, &full, device::DeviceAdapter::Tbb, ranks);
        const Image terminated = test::RenderOnRanks(mesh, lattice, table, threshold, mode, &cut,
          device::DeviceAdapter::Tbb, ranks, Terminating());
        const std::string where = Name(mode) + ", " + std::to_string(ranks) +
          " ranks, threshold " + std::to_string(threshold);
        EXPECT_LE(test::MaxDifference(terminated, whole), TerminationTransmittance + 1e-6)
          << where;
        EXPECT_LE(test::MaxDifference(terminated, reference), TerminationTransmittance + 1e-5)
          << where;
        EXPECT_EQ(full, referenceSamples) << where;
        // Each rank stops on its own cells' opacity: dealt out round robin over 3 ranks, a rank
        // holds a third of the cells along each ray, and stops later.
        EXPECT_LT(cut, (ranks == 1 ? 0.5 : 0.9) * full) << where;
      }
  }
}

// With no ray opaque enough to stop, termination samples every sample and changes nothing: the
// same samples (exact mode: segments), composited by the same code, in the same image.
TEST(EarlyRayTermination, TransparentDataGivesTheSameImageAndSamples)
{
  const TetMeshData mesh = Mesh();
  const SampleLattice lattice = Lattice();
  const TransferFunctionTable table(
    TransferFunction::MakePreset(OpacityPreset::AlmostTransparent, -1.0, 2.0), -1.f, 2.f, 0.02);
  for (IntegrationMode mode : Modes)
    for (double threshold : { Infinity, 1.0, 8.0 })
    {
      const std::string where = Name(mode) + ", threshold " + std::to_string(threshold);
      double full = 0, cut = 0;
      const Image whole = test::RenderOnRanks(mesh, lattice, table, threshold, mode, &full);
      ASSERT_LT(MaxAlpha(whole), 1.0 - 1e-4) << where;
      const Image terminated = test::RenderOnRanks(mesh, lattice, table, threshold, mode, &cut,
        device::DeviceAdapter::Tbb, 1, Terminating());
      EXPECT_EQ(test::MaxDifference(terminated, whole), 0.0) << where;
      EXPECT_EQ(cut, full) << where;
    }
}

// TBB and Serial follow the same rays in the same tiles: the same terminated image.
TEST(EarlyRayTermination, TbbAndSerialGiveTheSameImage)
{
  const TetMeshData mesh = Mesh();
  const SampleLattice lattice = Lattice();
  const TransferFunctionTable table(
    TransferFunction::MakePreset(OpacityPreset::NearlyOpaque, -1.0, 2.0), -1.f, 2.f, 0.02);
  for (IntegrationMode mode : Modes)
  {
    double tbbSamples = 0, serialSamples = 0;
    const Image tbb = test::RenderOnRanks(mesh, lattice, table, 8.0, mode, &tbbSamples,
      device::DeviceAdapter::Tbb, 2, Terminating());
    const Image serial = test::RenderOnRanks(mesh, lattice, table, 8.0, mode, &serialSamples,
      device::DeviceAdapter::Serial, 2, Terminating());
    EXPECT_EQ(test::MaxDifference(tbb, serial), 0.0) << Name(mode);
    EXPECT_EQ(tbbSamples, serialSamples) << Name(mode);
  }
}
