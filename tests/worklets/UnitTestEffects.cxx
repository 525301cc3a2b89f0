// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
// The effects a render may call for (hvr::Effects): early ray termination and shading, in both
// integration modes.

#include "TestMeshes.h"
#include "TestRender.h"
#include "hvr/Error.h"
#include "hvr/Shading.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

using namespace hvr;

namespace
{

const double Infinity = std::numeric_limits<double>::infinity();

TetMeshData Mesh()
{
  return test::ObliqueGrid();
}

SampleLattice Lattice()
{
  return test::ObliqueLattice();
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

// Termination on demand (SomeRayCanTerminate, the filter's Auto): a constant opacity a a unit
// distance u leaves a ray of length L the transmittance (1 - a)^(L / u). The longest ray through
// the lattice's depth range is the corner ray's, L = SamplesPerRay Step |D|, so some ray can reach
// 1e-4 from a* = 1 - 1e-4^(u / L) on, and none below it. Just below a*, termination stops no ray:
// the image and the samples are those of the full render.
TEST(EarlyRayTermination, OnDemandOnlyWhereTheLongestRayCanBecomeOpaque)
{
  const TetMeshData mesh = Mesh();
  const SampleLattice lattice = Lattice();
  const double unit = 0.02;
  double longest = 0;
  for (int x : { 0, lattice.Width - 1 })
    for (int y : { 0, lattice.Height - 1 })
    {
      const Vec3 d = lattice.RayDirection(x, y);
      longest = std::max(longest, std::sqrt(d.X * d.X + d.Y * d.Y + d.Z * d.Z));
    }
  const double length = lattice.SamplesPerRay * lattice.Step * longest;
  const double critical = 1.0 - std::pow(TerminationTransmittance, unit / length);
  auto table = [&](double opacity) {
    return TransferFunctionTable(
      test::Constant(-1.0, 2.0, opacity, 1.0, 0.5, 0.25), -1.f, 2.f, unit);
  };
  EXPECT_FALSE(SomeRayCanTerminate(lattice, table(critical * 0.999)));
  EXPECT_TRUE(SomeRayCanTerminate(lattice, table(critical * 1.001)));
  EXPECT_FALSE(SomeRayCanTerminate(lattice, table(0.0)));
  EXPECT_TRUE(SomeRayCanTerminate(lattice, table(1.0)));
  // The presets on this mesh: the almost-transparent one cannot stop a ray, the nearly-opaque
  // one can (and does: OpaqueDataStaysWithinTheBoundAndTakesFewerSamples).
  EXPECT_FALSE(SomeRayCanTerminate(lattice, TransferFunctionTable(TransferFunction::MakePreset(
    OpacityPreset::AlmostTransparent, -1.0, 2.0), -1.f, 2.f, unit)));
  EXPECT_TRUE(SomeRayCanTerminate(lattice, TransferFunctionTable(TransferFunction::MakePreset(
    OpacityPreset::NearlyOpaque, -1.0, 2.0), -1.f, 2.f, unit)));
  for (IntegrationMode mode : Modes)
  {
    const TransferFunctionTable below = table(critical * 0.999);
    double full = 0, cut = 0;
    const Image whole = test::RenderOnRanks(mesh, lattice, below, 8.0, mode, &full);
    ASSERT_LT(MaxAlpha(whole), 1.0 - TerminationTransmittance) << Name(mode);
    const Image terminated = test::RenderOnRanks(mesh, lattice, below, 8.0, mode, &cut,
      device::DeviceAdapter::Tbb, 1, Terminating());
    EXPECT_EQ(test::MaxDifference(terminated, whole), 0.0) << Name(mode);
    EXPECT_EQ(cut, full) << Name(mode);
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

namespace
{

/// Shading with the given coefficients and lights.
Effects Shaded(double ambient, double diffuse, double specular, double power,
  LightingPreset lights = LightingPreset::LightKit)
{
  Effects effects;
  effects.Shading.Enabled = true;
  effects.Shading.Ambient = ambient;
  effects.Shading.Diffuse = diffuse;
  effects.Shading.Specular = specular;
  effects.Shading.SpecularPower = power;
  effects.Shading.Lights = MakeLights(lights);
  return effects;
}

/// A linear field of gradient (1, 0.5, 0) on an unjittered cube grid, and a constant colour
/// (0.8, 0.6, 0.4) and opacity over its range [-1.5, 1.5].
TetMeshData LinearMesh()
{
  return test::MakeCubeGrid(6, -1.0, 1.0, [](double x, double y, double) { return x + 0.5 * y; });
}

TransferFunctionTable ConstantTable(double opacity)
{
  return TransferFunctionTable(
    test::Constant(-1.5, 1.5, opacity, 0.8, 0.6, 0.4), -1.5f, 1.5f, 0.5);
}

} // namespace

// The closed form (Shading.h): every cell has the normal N = (1, 0.5, 0) / |(1, 0.5, 0)|, and the
// headlight lies along L = -Forward, so every sample of pixel (x, y) is shaded by the same
// D = Ambient + Diffuse |N.L| and S = Specular max(N'.H, 0)^p (N' = N turned towards L,
// H = (L + V) / |L + V|, V = -D(x, y) / |D(x, y)|). Compositing is linear in the colour, so the
// shaded pixel is D C + S A of the unshaded pixel's premultiplied colour C and opacity A, in
// both integration modes.
TEST(Shading, HeadlightMatchesTheClosedFormBlinnPhong)
{
  const TetMeshData mesh = LinearMesh();
  const SampleLattice lattice = Lattice();
  const TransferFunctionTable table = ConstantTable(0.3);
  const double ambient = 0.1, diffuse = 0.7, specular = 0.5, power = 20.0;
  const Effects effects = Shaded(ambient, diffuse, specular, power, LightingPreset::Headlight);
  const Vec3 n = Normalized(Vec3{ 1.0, 0.5, 0.0 });
  const Vec3 light = -1.0 * lattice.Forward;
  for (IntegrationMode integration : { IntegrationMode::Sampled, IntegrationMode::Exact })
  {
    const Image plain = test::RenderOnRanks(mesh, lattice, table, 8.0, integration);
    const Image shaded = test::RenderOnRanks(
      mesh, lattice, table, 8.0, integration, nullptr, device::DeviceAdapter::Tbb, 1, effects);
    ASSERT_EQ(plain.Rgba.size(), shaded.Rgba.size());
    int lit = 0;
    double worst = 0;
    for (int y = 0; y < lattice.Height; ++y)
      for (int x = 0; x < lattice.Width; ++x)
      {
        const float* p = &plain.Rgba[4 * (std::size_t(y) * lattice.Width + x)];
        const float* s = &shaded.Rgba[4 * (std::size_t(y) * lattice.Width + x)];
        const Vec3 view = Normalized(-1.0 * lattice.RayDirection(x, y));
        const double nl = Dot(n, light);
        const Vec3 facing = (nl < 0 ? -1.0 : 1.0) * n;
        const double nh = Dot(facing, Normalized(light + view));
        const double d = ambient + diffuse * std::fabs(nl);
        const double highlight = specular * std::pow(std::max(nh, 0.0), power);
        for (int c = 0; c < 3; ++c)
          worst = std::max(worst, std::fabs(s[c] - (d * p[c] + highlight * p[3])));
        EXPECT_EQ(s[3], p[3]); // shading leaves the opacity alone
        lit += p[3] > 0.1f;
      }
    EXPECT_LE(worst, 2e-6) << (integration == IntegrationMode::Exact ? "exact" : "sampled");
    EXPECT_GT(lit, lattice.Width * lattice.Height / 4); // the cube covers much of the image
  }
}

// A constant field has no gradient: every sample keeps Ambient times its colour, whatever the
// lights (VTK's volume mappers give a zero gradient the ambient term alone).
TEST(Shading, ConstantFieldGetsTheAmbientTermAlone)
{
  const TetMeshData mesh = test::MakeCubeGrid(6, -1.0, 1.0, [](double, double, double) { return 0.25; }, 0.2);
  const SampleLattice lattice = Lattice();
  const TransferFunctionTable table(test::Constant(-1.5, 1.5, 0.3, 0.8, 0.6, 0.4), -1.5f, 1.5f, 0.5);
  for (IntegrationMode integration : { IntegrationMode::Sampled, IntegrationMode::Exact })
  {
    const Image plain = test::RenderOnRanks(mesh, lattice, table, 8.0, integration);
    const Image shaded = test::RenderOnRanks(mesh, lattice, table, 8.0, integration, nullptr,
      device::DeviceAdapter::Tbb, 1, Shaded(0.25, 1.0, 1.0, 10.0));
    double worst = 0, sum = 0;
    for (std::size_t i = 0; i < plain.Rgba.size(); ++i)
    {
      const double expected = i % 4 == 3 ? plain.Rgba[i] : 0.25 * plain.Rgba[i];
      worst = std::max(worst, std::fabs(shaded.Rgba[i] - expected));
      sum += plain.Rgba[i];
    }
    EXPECT_LE(worst, 1e-6);
    EXPECT_GT(sum, 100.0);
  }
}

// Ambient 1, Diffuse 0, Specular 0 make every factor exactly c' = 1 c + 0: the shaded path,
// records, factors and all, must give the unshaded image bit for bit (and so must shading off
// with any coefficients), with and without early ray termination, in both modes.
TEST(Shading, UnitFactorsGiveTheUnshadedImageBitForBit)
{
  const TetMeshData mesh = Mesh();
  const SampleLattice lattice = Lattice();
  const TransferFunctionTable table(
    TransferFunction::MakePreset(OpacityPreset::Dense, -1.0, 2.0), -1.f, 2.f, 0.02);
  Effects off = Shaded(0.3, 0.2, 0.9, 5.0);
  off.Shading.Enabled = false;
  for (IntegrationMode integration : { IntegrationMode::Sampled, IntegrationMode::Exact })
    for (bool terminate : { false, true })
      for (double threshold : { Infinity, 8.0 })
      {
        Effects unit = Shaded(1.0, 0.0, 0.0, 100.0);
        unit.EarlyRayTermination = terminate;
        Effects plainEffects;
        plainEffects.EarlyRayTermination = terminate;
        off.EarlyRayTermination = terminate;
        const Image plain = test::RenderOnRanks(mesh, lattice, table, threshold, integration,
          nullptr, device::DeviceAdapter::Tbb, 2, plainEffects);
        const Image shaded = test::RenderOnRanks(mesh, lattice, table, threshold, integration,
          nullptr, device::DeviceAdapter::Tbb, 2, unit);
        const Image disabled = test::RenderOnRanks(mesh, lattice, table, threshold, integration,
          nullptr, device::DeviceAdapter::Tbb, 2, off);
        ASSERT_GT(test::Sum(plain), 10.0);
        EXPECT_TRUE(plain.Rgba == shaded.Rgba) << "terminate " << terminate << " threshold "
                                              << threshold << " exact "
                                              << (integration == IntegrationMode::Exact);
        EXPECT_TRUE(plain.Rgba == disabled.Rgba);
      }
}

// Shading is a property of each cell-pixel pair, so it does not depend on which path sampled
// the cell: object order = image order = hybrid, 1 rank = 3 ranks (to the 1e-5 of the unshaded
// Modes test, UnitTestRenderer), TBB = Serial bit for bit; and it does change the image.
TEST(Shading, ModesRanksAndDevicesAgree)
{
  const TetMeshData mesh = Mesh();
  const SampleLattice lattice = Lattice();
  const TransferFunctionTable table(
    TransferFunction::MakePreset(OpacityPreset::Dense, -1.0, 2.0), -1.f, 2.f, 0.02);
  const Effects effects = Shaded(0.1, 0.8, 0.4, 30.0);
  for (IntegrationMode integration : { IntegrationMode::Sampled, IntegrationMode::Exact })
  {
    const char* name = integration == IntegrationMode::Exact ? "exact" : "sampled";
    const Image reference = test::RenderOnRanks(mesh, lattice, table, Infinity, integration,
      nullptr, device::DeviceAdapter::Tbb, 1, effects);
    const Image plain = test::RenderOnRanks(mesh, lattice, table, Infinity, integration);
    EXPECT_GT(test::MaxDifference(reference, plain), 0.05) << name;
    for (int ranks : { 1, 3 })
      for (double threshold : { Infinity, 1.0, 8.0 })
      {
        const Image image = test::RenderOnRanks(mesh, lattice, table, threshold, integration,
          nullptr, device::DeviceAdapter::Tbb, ranks, effects);
        EXPECT_LE(test::MaxDifference(image, reference), 1e-5)
          << name << ", " << ranks << " ranks, threshold " << threshold;
      }
    const Image tbb = test::RenderOnRanks(mesh, lattice, table, 8.0, integration, nullptr,
      device::DeviceAdapter::Tbb, 2, effects);
    const Image serial = test::RenderOnRanks(mesh, lattice, table, 8.0, integration, nullptr,
      device::DeviceAdapter::Serial, 2, effects);
    EXPECT_EQ(test::MaxDifference(tbb, serial), 0.0) << name;
  }
}

// An effect the scene does not call for costs nothing, and the timing table says so: with
// shading off, every rank's ShadingSeconds is exactly 0 in every order, with and without early
// ray termination; with it on, the line is there.
TEST(Shading, OffIsZeroInTheTimingTable)
{
  const TetMeshData mesh = Mesh();
  const SampleLattice lattice = Lattice();
  const TransferFunctionTable table(
    TransferFunction::MakePreset(OpacityPreset::Dense, -1.0, 2.0), -1.f, 2.f, 0.02);
  for (bool terminating : { false, true })
    for (double threshold : { Infinity, 1.0, 8.0 })
    {
      Effects off;
      off.EarlyRayTermination = terminating;
      Effects on = Shaded(0.1, 0.8, 0.4, 30.0);
      on.EarlyRayTermination = terminating;
      std::vector<RankFigures> plain, shaded;
      test::RenderOnRanks(mesh, lattice, table, threshold, IntegrationMode::Sampled, nullptr,
        device::DeviceAdapter::Tbb, 2, off, TileSizing::ByWork, &plain);
      test::RenderOnRanks(mesh, lattice, table, threshold, IntegrationMode::Sampled, nullptr,
        device::DeviceAdapter::Tbb, 2, on, TileSizing::ByWork, &shaded);
      double sum = 0;
      for (std::size_t r = 0; r < plain.size(); ++r)
      {
        EXPECT_EQ(plain[r].Values[RankFigures::ShadingSeconds], 0.0)
          << "rank " << r << ", threshold " << threshold << ", termination " << terminating;
        sum += shaded[r].Values[RankFigures::ShadingSeconds];
      }
      EXPECT_GT(sum, 0.0) << "threshold " << threshold << ", termination " << terminating;
    }
}

// A tile's factors with each pixel's half vectors computed once (TileShading, where a tile has
// more cell-pixel pairs than pixels) are those of each pair computed alone, bit for bit; and the
// highlight taken by squaring for a whole power is std::pow's to float precision.
TEST(Shading, TileFactorsAreThoseOfEachPairAlone)
{
  const SampleLattice lattice = Lattice();
  const PixelWindow tile{ 3, 40, 19, 56 }; // 16 x 16 pixels, off the image's corner
  std::mt19937 random(7);
  std::normal_distribution<double> normal;
  std::vector<ShadingRecord> records;
  for (int i = 0; i < 1000; ++i)
  {
    const Vec3 random3{ normal(random), normal(random), normal(random) };
    const Vec3 n = i % 17 == 0 ? Vec3{ 0, 0, 0 } : Normalized(random3); // some constant cells
    records.push_back({ { float(n.X), float(n.Y), float(n.Z) }, std::int32_t(i % 256) });
  }
  for (double power : { 100.0, 7.5, 0.0 })
    for (double specular : { 0.3, 0.0 })
    {
      ShadingParameters parameters;
      parameters.Enabled = true;
      parameters.Ambient = 0.1;
      parameters.Specular = specular;
      parameters.SpecularPower = power;
      const WorldLights lights(parameters, lattice);
      for (std::size_t count : { records.size(), std::size_t(100) }) // with and without the table
      {
        const TileShading shading(lights, lattice, tile, count);
        for (std::size_t i = 0; i < count; ++i)
        {
          const ShadingFactors a = shading.Factors(records[i]);
          const ShadingFactors b =
            lights.Factors(records[i], lattice, tile.X0, tile.Y0, tile.Width());
          EXPECT_EQ(0, std::memcmp(&a, &b, sizeof a)) << "record " << i << ", power " << power;
        }
      }
    }
  ShadingParameters parameters;
  parameters.SpecularPower = 100;
  const WorldLights lights(parameters, lattice);
  for (double nh : { 1.0, 0.999, 0.99, 0.9, 0.5, 1e-3 })
    EXPECT_NEAR(lights.Highlight(nh), std::pow(nh, 100.0), 1e-14 * std::pow(nh, 100.0) + 1e-300);
}

// The factors of one sample by hand: a normal along the headlight gives Ambient + Diffuse and,
// seen along the light, a highlight of Specular; the opposite normal the same (two-sided).
TEST(Shading, FactorsOfANormalFacingTheHeadlight)
{
  const SampleLattice lattice = Lattice();
  ShadingParameters parameters;
  parameters.Enabled = true;
  parameters.Ambient = 0.2;
  parameters.Diffuse = 0.5;
  parameters.Specular = 0.25;
  parameters.SpecularPower = 7;
  parameters.Lights = MakeLights(LightingPreset::Headlight);
  const WorldLights lights(parameters, lattice);
  const Vec3 towardsEye = -1.0 * lattice.Forward;
  for (double sign : { 1.0, -1.0 })
  {
    const ShadingFactors f = lights.Factors(sign * towardsEye, towardsEye);
    for (int c = 0; c < 3; ++c)
    {
      EXPECT_NEAR(f.Diffuse[c], 0.7, 1e-6);
      EXPECT_NEAR(f.Specular[c], 0.25, 1e-6);
    }
  }
  // At 45 degrees to the light (and to H, which is L when the eye looks along the light):
  // N.L = N.H = cos 45 degrees.
  const ShadingFactors side =
    lights.Factors(Normalized(towardsEye + lattice.Right), towardsEye);
  EXPECT_NEAR(side.Diffuse[0], 0.2 + 0.5 * std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(side.Specular[0], 0.25 * std::pow(std::sqrt(0.5), 7.0), 1e-6);
  EXPECT_THROW(
    [&] {
      ShadingParameters bad = parameters;
      bad.Specular = -1;
      bad.Validate();
    }(),
    Error);
}
