// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
// The kernels on meshes built here: closed forms, identities between paths, conservation.

#include "TestMeshes.h"
#include "TestRender.h"

#include "hvr/AssessCells.h"
#include "hvr/BuildPartialComposites.h"
#include "hvr/Composite.h"
#include "hvr/Error.h"
#include "hvr/Render.h"
#include "hvr/SampleCells.h"
#include "hvr/ImageTiling.h"
#include "hvr/ThresholdModel.h"
#include "hvr/VirtualRanks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

using namespace hvr;

namespace
{

const float Transparent[4] = { 0, 0, 0, 0 };
const double Infinity = std::numeric_limits<double>::infinity();
using test::Constant;
using test::MaxDifference;
using test::Sum;


/// One rank's figures, with its counts as integers.
struct RenderStatistics
{
  RankFigures Figures;
  std::uint64_t Count(RankFigures::Metric metric) const
  {
    return std::uint64_t(this->Figures.Values[metric]);
  }
  std::uint64_t Samples() const { return this->Count(RankFigures::Samples); }
};

/// The pipeline on one rank.
Image Render(const TetMeshData& data, const SampleLattice& lattice,
  const TransferFunctionTable& table, double threshold, RenderStatistics& statistics,
  device::DeviceAdapter device = device::DeviceAdapter::Tbb)
{
  VirtualRanks one(1);
  std::vector<RankFigures> figures;
  const Image image = hvr::Render(
    one, device::Invoker(device), { data.View() }, lattice, table, threshold, Transparent, figures);
  statistics.Figures = figures.at(0);
  return image;
}


// Camera on the z axis of the unit cube, looking down -z, with the lattice bounds chosen so that
// the sample depths fall on z = 1 - k/16 exactly; with an odd image size the middle column and
// row of pixel centres lie in the planes x = 1/2 and y = 1/2, so their samples sit exactly on
// shared faces, edges and vertices of the cube grids.
SampleLattice AlignedCubeLattice(int size)
{
  Camera camera;
  camera.Position = { 0.5, 0.5, 3.0 };
  camera.FocalPoint = { 0.5, 0.5, 0.0 };
  camera.ViewUp = { 0, 1, 0 };
  const double bounds[6] = { 0, 1, 0, 1, 1.0 + 1.0 / 32 - 4.0, 1.0 + 1.0 / 32 };
  return SampleLattice::Make(camera, size, size, 64, bounds);
}

} // namespace

TEST(ClosedForm, SlabOfConstantOpacityGivesBeerLambert)
{
  // A slab [-2, 2]^2 x [0, 1] of constant scalar seen from (0, 0, 5): every ray crosses the
  // whole slab, n of its samples fall in it, and the sample spacing is Step |D|.
  const TetMeshData slab = test::MakeSlab();
  const Camera camera = test::CameraDownZ(0, 0, 5);
  const double bounds[6] = { -2, 2, -2, 2, -1, 1.5 };
  const SampleLattice lattice = SampleLattice::Make(camera, 31, 31, 200, bounds);
  const double a = 0.05, unit = 0.02;
  const double colour[3] = { 0.9, 0.4, 0.1 };
  const TransferFunctionTable table(
    Constant(0.0, 2.0, a, colour[0], colour[1], colour[2]), 0.f, 2.f, unit);
  RenderStatistics statistics;
  const Image image = Render(slab, lattice, table, Infinity, statistics);
  for (int y = 0; y < lattice.Height; y += 5)
    for (int x = 0; x < lattice.Width; x += 5)
    {
      const Vec3 d = lattice.RayDirection(x, y);
      int n = 0;
      for (int k = 0; k < lattice.SamplesPerRay; ++k)
      {
        const double z = lattice.SamplePoint(d, lattice.Depth(k)).Z;
        n += z >= 0.0 && z < 1.0;
      }
      const double spacing = lattice.Step * Length(d);
      const double alpha = 1.0 - std::pow(1.0 - a, n * spacing / unit);
      const float* pixel = &image.Rgba[4 * (y * lattice.Width + x)];
      EXPECT_NEAR(pixel[3], alpha, 1e-4) << x << "," << y;
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(pixel[c], colour[c] * alpha, 1e-4) << x << "," << y;
    }
}

TEST(PartialComposites, RandomRunsCompositeToTheDirectResult)
{
  // One pixel, one column of random scalars, cut into random runs. Each run goes through
  // BuildPartialComposites alone; the sorted partials go through Composite. The reference
  // composites every sample with equation (1) directly.
  Camera camera;
  const double bounds[6] = { -1, 1, -1, 1, -1, 1 };
  const SampleLattice lattice = SampleLattice::Make(camera, 1, 1, 1000, bounds);
  TransferFunction f;
  f.Colors = { { 0, 1, 0, 0 }, { 0.5, 0, 1, 0 }, { 1, 0, 0, 1 } };
  f.Opacities = { { 0, 0.0 }, { 0.3, 0.02 }, { 1, 0.08 } };
  const TransferFunctionTable table(f, 0.f, 1.f, lattice.Step);
  std::mt19937 random(7);
  std::uniform_real_distribution<float> value(0.f, 1.f);
  std::vector<float> column(1000);
  for (float& v : column)
    v = value(random);

  for (int trial = 0; trial < 20; ++trial)
  {
    std::vector<PartialComposite> partials;
    TileSampleBuffer buffer;
    buffer.Prepare(1, 1000);
    const PixelWindow tile{ 0, 0, 1, 1 };
    int k = 0;
    std::uniform_int_distribution<int> length(1, 120);
    while (k < 1000)
    {
      const int end = std::min(1000, k + length(random));
      for (int i = k; i < end; ++i)
        buffer.Values[i] = column[i];
      buffer.First[0] = k;
      buffer.Last[0] = end - 1;
      worklet::BuildPartialComposites(lattice, table, tile, buffer)(0, partials);
      buffer.Clear(1);
      k = end;
    }
    std::shuffle(partials.begin(), partials.end(), random);
    SortPartialComposites(device::Invoker(), partials);
    float composited[4];
    CompositeWindow(device::Invoker(), partials, lattice, tile, Transparent, composited);

    double r = 0, g = 0, b = 0, a = 0;
    const double ratio = lattice.Step * Length(lattice.RayDirection(0, 0)) / lattice.Step;
    for (float v : column)
    {
      float cr, cg, cb, logTransparency;
      table.Lookup(v, cr, cg, cb, logTransparency);
      const double alpha = 1.0 - std::exp2(double(logTransparency) * ratio);
      r += (1 - a) * alpha * cr;
      g += (1 - a) * alpha * cg;
      b += (1 - a) * alpha * cb;
      a += (1 - a) * alpha;
    }
    EXPECT_NEAR(composited[0], r, 1e-5);
    EXPECT_NEAR(composited[1], g, 1e-5);
    EXPECT_NEAR(composited[2], b, 1e-5);
    EXPECT_NEAR(composited[3], a, 1e-5);
  }
}

TEST(Watertight, SixTetrahedraAndThousandsGiveTheSameImageAndEverySampleOnce)
{
  auto field = [](double x, double y, double z) { return x + 2 * y + 3 * z; };
  const TetMeshData coarse = test::MakeCubeGrid(1, 0.0, 1.0, field);
  const TetMeshData fine = test::MakeCubeGrid(8, 0.0, 1.0, field);
  ASSERT_EQ(coarse.Connectivity.size() / 4, 6u);
  ASSERT_EQ(fine.Connectivity.size() / 4, 3072u);
  const SampleLattice lattice = AlignedCubeLattice(33);
  const TransferFunctionTable table(Constant(0, 6, 0.05, 1, 1, 1), 0.f, 6.f, lattice.Step);
  // The opacity is constant but the colour follows the field, so a lost or doubled sample shows.
  TransferFunction ramp = Constant(0, 6, 0.05, 0, 0, 0);
  ramp.Colors = { { 0, 0, 0, 1 }, { 6, 1, 0.5, 0 } };
  const TransferFunctionTable colours(ramp, 0.f, 6.f, lattice.Step);
  const std::uint64_t expected = test::LatticeSamplesInUnitCube(lattice);
  ASSERT_GT(expected, 0u);
  for (double threshold : { 1.0, Infinity })
  {
    RenderStatistics a, b;
    const Image one = Render(coarse, lattice, colours, threshold, a);
    const Image many = Render(fine, lattice, colours, threshold, b);
    EXPECT_EQ(a.Samples(), expected);
    EXPECT_EQ(b.Samples(), expected);
    EXPECT_LE(MaxDifference(one, many), 1e-5);
    EXPECT_GT(Sum(one), 1.0);
  }
}

TEST(Watertight, JitteredGridFromAnObliqueCameraCountsEverySampleOnce)
{
  const TetMeshData mesh =
    test::MakeCubeGrid(10, 0.0, 1.0, [](double x, double, double) { return x; }, 0.2, 3);
  Camera camera;
  camera.Position = { 2.1, -1.7, 2.6 };
  camera.FocalPoint = { 0.5, 0.5, 0.5 };
  camera.ViewUp = { 0, 0, 1 };
  const double bounds[6] = { 0, 1, 0, 1, 0, 1 };
  const SampleLattice lattice = SampleLattice::Make(camera, 64, 48, 128, bounds);
  const TransferFunctionTable table(Constant(0, 1, 0.01, 1, 1, 1), 0.f, 1.f, lattice.Step);
  RenderStatistics statistics;
  Render(mesh, lattice, table, 16.0, statistics);
  // The jitter moves only interior points, so the mesh still fills the unit cube exactly.
  EXPECT_EQ(statistics.Samples(),
    test::LatticeSamplesInUnitCube(lattice));
}

TEST(Modes, ObjectImageAndHybridGiveTheSameImage)
{
  const TetMeshData mesh = test::MakeCubeGrid(12, -1.0, 1.0,
    [](double x, double y, double z) { return std::sin(3 * x) * std::cos(2 * y) + z * z; }, 0.2);
  Camera camera;
  camera.Position = { 1.5, -3.0, 1.2 };
  camera.FocalPoint = { 0, 0, 0 };
  camera.ViewUp = { 0, 0, 1 };
  const double bounds[6] = { -1, 1, -1, 1, -1, 1 };
  const SampleLattice lattice = SampleLattice::Make(camera, 80, 60, 300, bounds);
  const TransferFunction f = TransferFunction::MakePreset(OpacityPreset::Dense, -1.0, 2.0);
  const TransferFunctionTable table(f, -1.f, 2.f, 0.02);
  RenderStatistics reference;
  const Image objectOrder = Render(mesh, lattice, table, Infinity, reference);
  EXPECT_GT(reference.Count(RankFigures::CulledCells), 0u); // the ramp leaves the low end transparent
  EXPECT_GT(Sum(objectOrder), 10.0);
  for (double threshold : { 1.0, 8.0, 64.0 })
  {
    RenderStatistics statistics;
    const Image image = Render(mesh, lattice, table, threshold, statistics);
    EXPECT_LE(MaxDifference(image, objectOrder), 1e-5) << "threshold " << threshold;
    EXPECT_EQ(statistics.Samples(),
      reference.Samples());
    EXPECT_EQ(statistics.Count(RankFigures::CulledCells), reference.Count(RankFigures::CulledCells));
    if (threshold == 1.0)
      EXPECT_EQ(statistics.Count(RankFigures::SmallCells), 0u);
  }
}

TEST(Devices, TbbAndSerialGiveTheSameImage)
{
  const TetMeshData mesh = test::MakeCubeGrid(10, -1.0, 1.0,
    [](double x, double y, double z) { return x * y + z; }, 0.15);
  Camera camera;
  camera.Position = { -2.0, -3.0, 2.0 };
  const double bounds[6] = { -1, 1, -1, 1, -1, 1 };
  const SampleLattice lattice = SampleLattice::Make(camera, 70, 50, 200, bounds);
  const TransferFunctionTable table(
    TransferFunction::MakePreset(OpacityPreset::Middle, -2.0, 2.0), -2.f, 2.f, 0.05);
  for (double threshold : { 1.0, 16.0, Infinity })
  {
    RenderStatistics tbb, serial;
    const Image a = Render(mesh, lattice, table, threshold, tbb, device::DeviceAdapter::Tbb);
    const Image b = Render(mesh, lattice, table, threshold, serial, device::DeviceAdapter::Serial);
    EXPECT_EQ(MaxDifference(a, b), 0.0);
    EXPECT_EQ(tbb.Samples(),
      serial.Samples());
  }
}

/// The fixed-block reduce adds every item once, and its floating-point sum does not depend on
/// the device: it is the block-by-block sum in block order, on TBB as on Serial.
TEST(Devices, BlockReduceAddsEveryItemOnceInTheSameOrderOnEveryDevice)
{
  struct Sums
  {
    double Harmonic = 0;
    std::uint64_t Items = 0, IndexSum = 0;
  };
  auto reduce = [](device::DeviceAdapter adapter, std::size_t n, std::size_t block) {
    Sums into;
    into.Harmonic = 0.5; // what `into` held before: block 0 adds to it
    device::Invoker(adapter).BlockReduce(n, block, into, Sums(),
      [](std::size_t begin, std::size_t end, Sums& sums) {
        for (std::size_t i = begin; i < end; ++i)
        {
          sums.Harmonic += 1.0 / double(i + 1);
          ++sums.Items;
          sums.IndexSum += i;
        }
      },
      [](Sums& sums, const Sums& b) {
        sums.Harmonic += b.Harmonic;
        sums.Items += b.Items;
        sums.IndexSum += b.IndexSum;
      });
    return into;
  };
  for (const auto& [n, block] : std::vector<std::pair<std::size_t, std::size_t>>{
         { 0, 16 }, { 1, 16 }, { 1000, 16 }, { 1000003, 1000 }, { 5000, 100000 } })
  {
    SCOPED_TRACE("n " + std::to_string(n) + ", block " + std::to_string(block));
    const Sums tbb = reduce(device::DeviceAdapter::Tbb, n, block);
    const Sums serial = reduce(device::DeviceAdapter::Serial, n, block);
    EXPECT_EQ(tbb.Items, n);
    EXPECT_EQ(tbb.IndexSum, n ? n * (n - 1) / 2 : 0);
    EXPECT_EQ(serial.Items, n);
    EXPECT_EQ(tbb.Harmonic, serial.Harmonic);
    // The same sum written out: blocks of at least n / MaxBlocks items, each summed alone and
    // added in order to what block 0 added to `into`.
    const std::size_t size = std::max(
      { block, std::size_t(1), (n + device::Invoker::MaxBlocks - 1) / device::Invoker::MaxBlocks });
    double expected = 0.5;
    for (std::size_t b = 0; b * size < n; ++b)
    {
      double sum = b == 0 ? expected : 0.0;
      for (std::size_t i = b * size; i < std::min(n, (b + 1) * size); ++i)
        sum += 1.0 / double(i + 1);
      expected = b == 0 ? sum : expected + sum;
    }
    EXPECT_EQ(tbb.Harmonic, expected);
  }
}

TEST(Camera, InsidePresetSeesTheDataAroundIt)
{
  const TetMeshData mesh =
    test::MakeCubeGrid(6, -1.0, 1.0, [](double x, double, double) { return x; });
  const double bounds[6] = { -1, 1, -1, 1, -1, 1 };
  const Camera camera = MakePresetCamera(CameraPreset::Inside, bounds);
  ASSERT_LT(std::fabs(camera.Position.Y), 1.0);
  const SampleLattice lattice = SampleLattice::Make(camera, 32, 32, 100, bounds);
  const TransferFunctionTable table(Constant(-1, 1, 0.02, 1, 1, 1), -1.f, 1.f, 0.05);
  RenderStatistics statistics;
  const Image image = Render(mesh, lattice, table, 8.0, statistics);
  // Every ray starts inside the cube, so every pixel sees some of it.
  for (int p = 0; p < 32 * 32; ++p)
    EXPECT_GT(image.Rgba[4 * p + 3], 0.0f) << p;
}

TEST(BadInput, ErrorsNameTheProblem)
{
  Camera camera;
  const double bounds[6] = { -1, 1, -1, 1, -1, 1 };
  auto message = [](const std::function<void()>& f) {
    try
    {
      f();
    }
    catch (const Error& e)
    {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([&] { SampleLattice::Make(camera, 0, 10, 10, bounds); }).find("image size"),
    std::string::npos);
  EXPECT_NE(message([&] { SampleLattice::Make(camera, 10, 10, 0, bounds); })
              .find("samples per ray"),
    std::string::npos);
  EXPECT_NE(message([&] { SampleLattice::Make(camera, 4096, 4096, 1000, bounds); }).find("2^32"),
    std::string::npos);
  Camera bad = camera;
  bad.ViewUp = { 0, 0, 1 }; // parallel to the default view direction
  EXPECT_NE(message([&] { SampleLattice::Make(bad, 10, 10, 10, bounds); }).find("view up"),
    std::string::npos);
  EXPECT_NE(message([] { ParseRenderMode("fast"); }).find("object, image or hybrid"),
    std::string::npos);
  EXPECT_NE(message([] { ParseOpacityPreset("foggy"); }).find("almost-transparent"),
    std::string::npos);
  EXPECT_NE(message([] { ParseCameraPreset("far"); }).find("zoom-out"), std::string::npos);
  EXPECT_NE(message([] { device::ParseDeviceAdapter("cuda"); }).find("tbb or serial"),
    std::string::npos);
  TransferFunction unsorted = Constant(0, 1, 0.1, 1, 1, 1);
  unsorted.Opacities = { { 1, 0.1 }, { 0, 0.2 } };
  EXPECT_NE(message([&] { TransferFunctionTable(unsorted, 0.f, 1.f, 1.0); }).find("not sorted"),
    std::string::npos);
  const TetMeshData mesh = test::MakeCubeGrid(1, 0, 1, [](double, double, double) { return 0; });
  const SampleLattice lattice = SampleLattice::Make(camera, 4, 4, 4, bounds);
  const TransferFunctionTable table(Constant(0, 1, 0.1, 1, 1, 1), 0.f, 1.f, 1.0);
  EXPECT_NE(message([&] {
    AssessAllCells(device::Invoker(), mesh.View(), lattice, table, 0.5);
  }).find("at least 1"),
    std::string::npos);
}

namespace
{
/// An assessment of n cells of one estimate and footprint, none culled.
CellAssessment Cells(std::size_t n, float estimate, CellFootprint footprint)
{
  CellAssessment a;
  a.Classes.assign(n, CellClass::Small);
  a.Estimates.assign(n, estimate);
  a.Footprints.assign(n, footprint);
  return a;
}
} // namespace

// Tiny cells spread over both ranks: object order is balanced and sends only partial
// composites, while image order would ship every cell; the model keeps them small.
TEST(ThresholdModel, TinyCellsSpreadOverTheRanksStayInObjectOrder)
{
  VirtualRanks ranks(2);
  const ImageTiling tiling(64, 32, 2);
  const CellAssessment a = Cells(1000, 2.f, { 3, 3, 5, 5 });
  const CellAssessment b = Cells(1000, 2.f, { 40, 40, 7, 7 });
  const double threshold = ThresholdForFrame(ranks, tiling, { &a, &b });
  EXPECT_GT(threshold, 2.0);
}

// Large cells all on one rank but covering both tiles: in object order one rank does all the
// sampling, in image order each tile owner does half; the model makes them large.
TEST(ThresholdModel, LargeCellsOnOneRankGoToTheTileOwners)
{
  VirtualRanks ranks(2);
  const ImageTiling tiling(64, 32, 2);
  const CellAssessment a = Cells(200, 20000.f, { 0, 63, 0, 31 });
  const CellAssessment b = Cells(0, 1.f, { 0, 0, 0, 0 });
  const double threshold = ThresholdForFrame(ranks, tiling, { &a, &b });
  EXPECT_LE(threshold, 20000.0);
}

// What crosses between ranks is priced by its bytes at each end: nothing for one rank, a rank's
// share of a node's interface between nodes, a record of 112 bytes against 24-byte partial
// composites. Cells all on one rank, spread over the tiles: without the bytes the tile owners
// sample them (image order splits the work 24 ways); where a record's bytes cost far more than
// the cell's own sampling, the cells stay small.
TEST(ThresholdModel, TheBytesOfARecordAgainstThoseOfItsPartialCompositesDecide)
{
  ThresholdCosts k;
  EXPECT_EQ(k.PerByteMoved(1), 0.0);
  EXPECT_DOUBLE_EQ(k.PerByteMoved(12), 1 / 5e9);
  EXPECT_DOUBLE_EQ(k.PerByteMoved(13), 12 / 10e9);
  EXPECT_DOUBLE_EQ(k.RecordBytes(3072), 112 * 12 / 10e9);
  EXPECT_DOUBLE_EQ(k.PartialBytesPerPixel(3072), 24 * 0.048 * 12 / 10e9);
  const int n = 24;
  VirtualRanks ranks(n);
  const ImageTiling tiling(96, 64, n);
  std::vector<CellAssessment> cells(n, Cells(0, 1.f, { 0, 0, 0, 0 }));
  for (int y = 0; y < 64; y += 4)
    for (int x = 0; x < 96; x += 4)
    {
      const CellAssessment one = Cells(4, 100.f, { x, x, y, y });
      cells[0].Classes.insert(cells[0].Classes.end(), one.Classes.begin(), one.Classes.end());
      cells[0].Estimates.insert(cells[0].Estimates.end(), one.Estimates.begin(), one.Estimates.end());
      cells[0].Footprints.insert(
        cells[0].Footprints.end(), one.Footprints.begin(), one.Footprints.end());
    }
  std::vector<const CellAssessment*> assessments;
  for (const CellAssessment& a : cells)
    assessments.push_back(&a);
  ThresholdCosts free = k;
  free.InterfaceBandwidth = free.LocalBandwidth = 1e30;
  EXPECT_LE(ThresholdForFrame(ranks, tiling, assessments, free), 100.0);
  ThresholdCosts slow = k;
  slow.InterfaceBandwidth = 5e7; // 240 ns a byte at each end: 54 us a record
  EXPECT_GT(ThresholdForFrame(ranks, tiling, assessments, slow), 100.0);
}

// The chosen threshold is one of the candidates, and the same whichever rank asks.
TEST(ThresholdModel, TheChoiceIsACandidateAndTheSameOnEveryRank)
{
  VirtualRanks ranks(3);
  const ImageTiling tiling(48, 48, 3);
  const CellAssessment a = Cells(300, 50.f, { 0, 10, 0, 10 });
  const CellAssessment b = Cells(30, 5000.f, { 5, 40, 5, 40 });
  const CellAssessment c = Cells(3000, 3.f, { 20, 22, 30, 31 });
  const double t1 = ThresholdForFrame(ranks, tiling, { &a, &b, &c });
  const double t2 = ThresholdForFrame(ranks, tiling, { &c, &b, &a });
  EXPECT_EQ(t1, t2);
  bool candidate = false;
  for (int j = 0; j < ThresholdCandidates; ++j)
    candidate = candidate || t1 == CandidateThreshold(j);
  EXPECT_TRUE(candidate);
}

// The memory budget is checked on bounds of what each rank sends and receives. Here every cell
// is on rank 1 and every pixel they cover is in rank 0's tile (the left half of the image), so
// rank 0 sends nothing and receives all.
TEST(Memory, TheBudgetCoversWhatARankReceivesAsWellAsWhatItSends)
{
  using F = RankFigures;
  const TetMeshData mesh =
    test::MakeCubeGrid(6, -1.0, 1.0, [](double x, double y, double z) { return x + y + z; });
  TetMeshData none;
  none.Points = mesh.Points;
  none.Scalars = mesh.Scalars;
  const std::vector<TetMesh> views = { none.View(), mesh.View() };
  const double bounds[6] = { -1, 1, -1, 1, -1, 1 };
  const SampleLattice lattice =
    SampleLattice::Make(test::CameraDownZ(1.2, 0.0, 6.0), 64, 48, 200, bounds);
  const TransferFunctionTable table(Constant(-3.0, 3.0, 0.5, 1, 0.5, 0.2), -3.f, 3.f, 0.5);
  const device::Invoker invoker(device::DeviceAdapter::Tbb);
  auto render = [&](double threshold, double budget, std::vector<RankFigures>& figures) {
    // Equal tiles: the data lies in rank 0's half of the image, whatever the ranks' work.
    VirtualRanks ranks(2);
    return hvr::Render(ranks, invoker, views, lattice, table, threshold, Transparent, figures,
      nullptr, budget, IntegrationMode::Sampled, Effects(), TileSizing::Equal);
  };
  for (const double threshold : { 1.0, Infinity })
  {
    SCOPED_TRACE(threshold == 1.0 ? "image order" : "object order");
    std::vector<RankFigures> figures;
    render(threshold, 0.0, figures);
    ASSERT_EQ(figures.size(), 2u);
    // The set-up: rank 0 sends nothing, rank 1 receives nothing, and rank 0 receives.
    EXPECT_EQ(figures[0].Values[F::EstimatedBytesSent], 0.0);
    EXPECT_EQ(figures[1].Values[F::EstimatedBytesReceived], 0.0);
    EXPECT_GT(figures[0].Values[F::BytesReceived], 0.0);
    for (const RankFigures& f : figures)
    {
      EXPECT_GE(f.Values[F::EstimatedBytesSent], f.Values[F::BytesSent]);
      EXPECT_GE(f.Values[F::EstimatedBytesReceived], f.Values[F::BytesReceived]);
    }
    // Rank 0 receives what rank 1 sends, so the bound of one is the bound of the other.
    EXPECT_EQ(figures[0].Values[F::EstimatedBytesReceived], figures[1].Values[F::EstimatedBytesSent]);
    // A budget below what rank 1 sends, packed and in its lists, fails on both ranks.
    const double sent = 2 * figures[1].Values[F::EstimatedBytesSent];
    try
    {
      render(threshold, sent - 1, figures);
      ADD_FAILURE() << "a budget below the bytes sent passed";
    }
    catch (const Error& e)
    {
      EXPECT_EQ(std::string(e.what()).find("ranks 0, 1 failed; rank 0: rank 0's partial "
                                           "composites"), 0u) << e.what();
    }
    if (threshold == 1.0)
    {
      // In image order rank 0 also unpacks the cells and samples them: a budget that covers what
      // rank 1 sends is not enough for it, and the error names it alone.
      try
      {
        render(threshold, sent + 1, figures);
        ADD_FAILURE() << "a budget below the bytes rank 0 receives and unpacks passed";
      }
      catch (const Error& e)
      {
        EXPECT_EQ(std::string(e.what()).find("rank 0: rank 0's partial composites"), 0u)
          << e.what();
      }
    }
    else
      EXPECT_NO_THROW(render(threshold, sent + 1, figures));
  }
}

namespace
{
/// The assessment tests' scene: a jittered grid of n^3 cubes over [-1, 1]^3 holding x y + z,
/// with the middle opacity preset over [-2, 2].
struct AssessmentScene
{
  explicit AssessmentScene(int n)
    : Data(test::MakeCubeGrid(n, -1.0, 1.0, [](double x, double y, double z) { return x * y + z; },
        0.2))
    , Table(TransferFunction::MakePreset(OpacityPreset::Middle, -2.0, 2.0), -2.f, 2.f, 0.05)
  {
  }
  TetMeshData Data;
  const double Bounds[6] = { -1, 1, -1, 1, -1, 1 };
  TransferFunctionTable Table;
};
} // namespace

// The one scatter that classes and lists the cells gives what classing, selecting and sorting
// give apart: the small cells in id order, or in FrontToBack's order for early ray termination,
// and the large ones in id order, on both devices.
TEST(Assessment, ListingGivesTheSelectedCellsAndTheFrontToBackOrder)
{
  const AssessmentScene scene(12);
  const TetMesh mesh = scene.Data.View();
  const double* bounds = scene.Bounds;
  const TransferFunctionTable& table = scene.Table;
  const SampleLattice lattice =
    SampleLattice::Make(MakePresetCamera(CameraPreset::MidZoom, bounds), 97, 61, 300, bounds);
  for (const device::DeviceAdapter adapter :
    { device::DeviceAdapter::Serial, device::DeviceAdapter::Tbb })
    for (const bool frontToBack : { false, true })
    {
      const device::Invoker invoker(adapter);
      CellAssessment listed = AssessAllCells(invoker, mesh, lattice, table, HUGE_VAL, false, true);
      CellAssessment apart = listed;
      // The median estimate of the visible cells: about half small, half large.
      std::vector<float> visible;
      for (std::size_t i = 0; i < listed.Classes.size(); ++i)
        if (listed.Classes[i] != CellClass::Culled)
          visible.push_back(listed.Estimates[i]);
      std::nth_element(visible.begin(), visible.begin() + visible.size() / 2, visible.end());
      const double threshold = visible[visible.size() / 2];
      std::vector<std::uint32_t> small, large;
      listed.ListSmallAndLarge(
        invoker, true, threshold, small, large, frontToBack ? &lattice : nullptr);
      for (std::size_t i = 0; i < apart.Classes.size(); ++i)
        if (apart.Classes[i] != CellClass::Culled)
          apart.Classes[i] =
            double(apart.Estimates[i]) < threshold ? CellClass::Small : CellClass::Large;
      std::vector<std::uint32_t> expectedSmall = apart.Select(invoker, CellClass::Small);
      const std::vector<std::uint32_t> expectedLarge = apart.Select(invoker, CellClass::Large);
      ASSERT_GT(expectedSmall.size(), 100u);
      ASSERT_GT(expectedLarge.size(), 100u);
      if (frontToBack)
      {
        std::vector<float> unused;
        const std::vector<std::uint32_t> ordered = FrontToBack(invoker, mesh, expectedSmall,
          lattice, IntegrationMode::Sampled, apart.NearestDepths.data(), unused);
        ASSERT_NE(ordered, expectedSmall); // the order is not id order
        expectedSmall = ordered;
      }
      EXPECT_EQ(small, expectedSmall);
      EXPECT_EQ(large, expectedLarge);
      EXPECT_EQ(listed.SmallCells, expectedSmall.size());
      EXPECT_EQ(listed.LargeCells, expectedLarge.size());
      for (std::size_t i = 0; i < apart.Classes.size(); ++i)
        ASSERT_EQ(listed.Classes[i], apart.Classes[i]) << "cell " << i;
    }
}

// The assessment with each point projected once gives every cell the footprint, estimate and
// class that projecting its own four vertices gives, for every camera preset, the inside one
// (cells straddling the first plane) included.
TEST(Assessment, PointsProjectedOnceGiveEveryCellsOwnFootprint)
{
  const AssessmentScene scene(10);
  const TetMesh mesh = scene.Data.View();
  const double* bounds = scene.Bounds;
  const TransferFunctionTable& table = scene.Table;
  for (const CameraPreset preset : { CameraPreset::ZoomOut, CameraPreset::MidZoom,
         CameraPreset::ZoomIn, CameraPreset::Inside })
  {
    const SampleLattice lattice =
      SampleLattice::Make(MakePresetCamera(preset, bounds), 97, 61, 300, bounds);
    const std::size_t n = mesh.NumberOfTets;
    std::vector<CellFootprint> footprints[2];
    std::vector<CellClass> classes[2];
    std::vector<float> estimates[2];
    std::vector<double> projected(3 * mesh.NumberOfPoints);
    for (std::size_t i = 0; i < mesh.NumberOfPoints; ++i)
      lattice.Project(mesh.Point(std::int64_t(i)), projected[3 * i], projected[3 * i + 1],
        projected[3 * i + 2]);
    for (int way = 0; way < 2; ++way)
    {
      footprints[way].resize(n);
      classes[way].resize(n);
      estimates[way].resize(n);
      std::atomic<bool> invalid{ false };
      worklet::AssessCells assess(mesh, lattice, table, 64.0, footprints[way].data(),
        classes[way].data(), estimates[way].data(), &invalid);
      if (way == 1)
        assess.Projected = projected.data();
      for (std::size_t t = 0; t < n; ++t)
        assess(t);
    }
    std::size_t visible = 0, straddling = 0;
    for (std::size_t t = 0; t < n; ++t)
    {
      double zmin = HUGE_VAL, zmax = -HUGE_VAL;
      for (int i = 0; i < 4; ++i)
      {
        zmin = std::min(zmin, projected[3 * mesh.Connectivity[4 * t + i] + 2]);
        zmax = std::max(zmax, projected[3 * mesh.Connectivity[4 * t + i] + 2]);
      }
      straddling += zmin < lattice.Near && zmax >= lattice.Near;
      ASSERT_EQ(footprints[0][t].X0, footprints[1][t].X0) << t;
      ASSERT_EQ(footprints[0][t].X1, footprints[1][t].X1) << t;
      ASSERT_EQ(footprints[0][t].Y0, footprints[1][t].Y0) << t;
      ASSERT_EQ(footprints[0][t].Y1, footprints[1][t].Y1) << t;
      ASSERT_EQ(estimates[0][t], estimates[1][t]) << t;
      ASSERT_EQ(classes[0][t], classes[1][t]) << t;
      visible += classes[0][t] != CellClass::Culled;
    }
    EXPECT_GT(visible, n / 20) << "the camera sees the grid";
    if (preset == CameraPreset::Inside)
      EXPECT_GT(straddling, 0u) << "the inside camera has cells across its first plane";
  }
}

// The assessment validates the mesh as it reads it (TetMesh::Validate is no longer a pass of its
// own in the pipeline): each corruption is refused with Validate's own error, the first in
// tetrahedron order, on both devices, with the points projected once (cells sharing points) and
// without (four points a cell); a point no cell uses may be anything.
TEST(Assessment, RefusesWhatValidateRefusesWithItsError)
{
  const SampleLattice lattice = test::ObliqueLattice();
  const TransferFunctionTable table(test::Constant(-2, 2, 0.5, 1, 1, 1), -2.f, 2.f, lattice.Step);
  const TetMeshData shared = test::ObliqueGrid();
  // The same cells with four points of their own each.
  TetMeshData apart;
  for (std::size_t i = 0; i < shared.Connectivity.size(); ++i)
  {
    const std::int64_t id = shared.Connectivity[i];
    apart.Points.insert(apart.Points.end(), &shared.Points[3 * id], &shared.Points[3 * id] + 3);
    apart.Scalars.push_back(shared.Scalars[id]);
    apart.Connectivity.push_back(std::int64_t(i));
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  using Corrupt = std::function<void(TetMeshData&)>;
  const std::vector<std::pair<std::string, Corrupt>> corruptions = {
    { "id past the points", [](TetMeshData& m) { m.Connectivity[4 * 700 + 2] = 1 << 30; } },
    { "negative id", [](TetMeshData& m) { m.Connectivity[4 * 300 + 1] = -5; } },
    { "two ids", [](TetMeshData& m) {
        m.Connectivity[4 * 900] = -1;
        m.Connectivity[4 * 200 + 3] = std::int64_t(m.Points.size());
      } },
    { "NaN coordinate", [&](TetMeshData& m) { m.Points[3 * m.Connectivity[4 * 500 + 1] + 1] = nan; } },
    { "infinite coordinate",
      [](TetMeshData& m) { m.Points[3 * m.Connectivity[4 * 10 + 3]] = HUGE_VAL; } },
    { "NaN scalar", [&](TetMeshData& m) { m.Scalars[m.Connectivity[4 * 1000 + 2]] = float(nan); } },
    { "infinite scalar", [](TetMeshData& m) { m.Scalars[m.Connectivity[4 * 50]] = -HUGE_VALF; } },
  };
  for (const TetMeshData* whole : std::vector<const TetMeshData*>{ &shared, &apart })
    for (device::DeviceAdapter adapter : { device::DeviceAdapter::Serial, device::DeviceAdapter::Tbb })
    {
      const device::Invoker invoker(adapter);
      for (const auto& [name, corrupt] : corruptions)
      {
        TetMeshData bad = *whole;
        corrupt(bad);
        std::string expected, got;
        try
        {
          bad.View().Validate();
        }
        catch (const Error& e)
        {
          expected = e.what();
        }
        ASSERT_FALSE(expected.empty()) << name;
        try
        {
          AssessAllCells(invoker, bad.View(), lattice, table, 64.0, false, true);
        }
        catch (const Error& e)
        {
          got = e.what();
        }
        EXPECT_EQ(got, expected) << name << (whole == &shared ? ", shared points" : ", apart");
      }
      // A point no cell uses, NaN: the mesh is whole, and assessed as without that point.
      TetMeshData extra = *whole;
      extra.Points.insert(extra.Points.end(), { nan, 0.0, nan });
      extra.Scalars.push_back(float(nan));
      const CellAssessment a = AssessAllCells(invoker, whole->View(), lattice, table, 64.0);
      const CellAssessment b = AssessAllCells(invoker, extra.View(), lattice, table, 64.0);
      EXPECT_GT(a.SmallCells + a.LargeCells, 0u);
      EXPECT_EQ(a.SmallCells, b.SmallCells);
      EXPECT_EQ(a.LargeCells, b.LargeCells);
      EXPECT_EQ(a.CulledCells, b.CulledCells);
      EXPECT_TRUE(std::equal(a.Estimates.begin(), a.Estimates.end(), b.Estimates.begin()));
    }
}
