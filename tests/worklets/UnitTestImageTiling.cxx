// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
// Image tiles sized by work (ImageTiling.h, TileWork.h): they cover every pixel once for any work
// and rank count, share a known work out evenly, and leave the image as equal tiles make it.

#include "TestMeshes.h"
#include "TestRender.h"

#include "hvr/ImageTiling.h"
#include "hvr/TileWork.h"
#include "hvr/VirtualRanks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

using namespace hvr;

namespace
{
const double Infinity = std::numeric_limits<double>::infinity();

/// Tiles of equal shares of a whole pixel work map (row after row), cut as TileWork cuts them:
/// the bands from the rows' work, then each band's tiles from its columns' work, the tiles
/// spread over the ranks.
ImageTiling TilesOfWork(int width, int height, int ranks, const std::vector<double>& pixels)
{
  const std::vector<int> bandTiles = ImageTiling::BandTilesForWork(width, height, ranks);
  std::vector<double> rows(height, 0.0), bandTargets;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      rows[y] += pixels[std::size_t(y) * width + x];
  for (int tiles : bandTiles)
    bandTargets.push_back(double(tiles));
  const std::vector<int> rowEdges = ImageTiling::CutByWork(rows, bandTargets);
  std::vector<int> columnEdges;
  for (std::size_t b = 0; b < bandTiles.size(); ++b)
  {
    std::vector<double> columns(width, 0.0);
    for (int y = rowEdges[b]; y < rowEdges[b + 1]; ++y)
      for (int x = 0; x < width; ++x)
        columns[x] += pixels[std::size_t(y) * width + x];
    const std::vector<int> edges =
      ImageTiling::CutByWork(columns, std::vector<double>(bandTiles[b], 1.0));
    columnEdges.insert(columnEdges.end(), edges.begin(), edges.end());
  }
  return ImageTiling(
    width, height, bandTiles, rowEdges, columnEdges, ImageTiling::SpreadRanks(ranks));
}

/// Every pixel lies in exactly one tile, its owner's; a box's overlaps count each pixel once.
void ExpectEveryPixelInOneTile(const ImageTiling& tiling, int ranks, std::mt19937& rng)
{
  const int width = tiling.Width, height = tiling.Height;
  ASSERT_EQ(tiling.Count(), ranks);
  std::vector<int> owner(std::size_t(width) * height, -1);
  for (int t = 0; t < tiling.Count(); ++t)
  {
    const PixelWindow w = tiling.Tile(t);
    for (int y = w.Y0; y < w.Y1; ++y)
      for (int x = w.X0; x < w.X1; ++x)
      {
        ASSERT_EQ(owner[std::size_t(y) * width + x], -1) << "pixel in two tiles";
        owner[std::size_t(y) * width + x] = t;
      }
  }
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      ASSERT_EQ(tiling.Owner(x, y), owner[std::size_t(y) * width + x]) << x << ", " << y;
  for (int box = 0; box < 50; ++box)
  {
    int x0 = int(rng() % width), x1 = int(rng() % width);
    int y0 = int(rng() % height), y1 = int(rng() % height);
    if (x1 < x0)
      std::swap(x0, x1);
    if (y1 < y0)
      std::swap(y0, y1);
    std::vector<double> expected(tiling.Count(), 0.0), counted(tiling.Count(), 0.0);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        expected[owner[std::size_t(y) * width + x]] += 1;
    tiling.ForEachOverlap(x0, x1, y0, y1, [&](int t, double inside) {
      EXPECT_GT(inside, 0.0);
      counted[t] += inside;
    });
    ASSERT_EQ(counted, expected);
  }
}

/// A visible cell with the given estimate and footprint, for a synthetic assessment.
void AddCell(CellAssessment& a, CellClass kind, float estimate, CellFootprint f)
{
  const std::size_t n = a.Classes.size();
  a.Classes.resize(n + 1);
  a.Estimates.resize(n + 1);
  a.Footprints.resize(n + 1);
  a.Classes[n] = kind;
  a.Estimates[n] = estimate;
  a.Footprints[n] = f;
}
} // namespace

// Equal tiles: every pixel in the tile its owner has, a box's overlaps counting each of its
// pixels once, for images wider and narrower than the tile grid.
TEST(ImageTiling, EveryPixelInOneTileAndEveryBoxCountedOnce)
{
  std::mt19937 rng(7);
  for (const auto& [width, height, ranks] :
    std::vector<std::array<int, 3>>{ { 64, 32, 2 }, { 100, 37, 6 }, { 5, 3, 7 }, { 3, 2, 16 },
      { 512, 512, 3072 }, { 1, 1, 1 } })
  {
    SCOPED_TRACE(std::to_string(width) + "x" + std::to_string(height) + " on " +
      std::to_string(ranks));
    ExpectEveryPixelInOneTile(ImageTiling(width, height, ranks), ranks, rng);
  }
}

TEST(ImageTiling, WorkSizedTilesCoverEveryPixelOnceForAnyWorkAndRankCount)
{
  std::mt19937 rng(11);
  for (const auto& [width, height, ranks] : std::vector<std::array<int, 3>>{ { 64, 32, 2 },
         { 100, 37, 7 }, { 5, 3, 7 }, { 3, 2, 16 }, { 1, 1, 3 }, { 97, 61, 13 },
         { 128, 128, 97 }, { 512, 512, 3072 }, { 40, 30, 1 } })
  {
    SCOPED_TRACE(std::to_string(width) + "x" + std::to_string(height) + " on " +
      std::to_string(ranks));
    // Random work, then work in one blob only, then none at all.
    std::vector<double> pixels(std::size_t(width) * height);
    for (double& p : pixels)
      p = (rng() % 4 == 0) ? double(rng() % 1000) : 0.0;
    ExpectEveryPixelInOneTile(TilesOfWork(width, height, ranks, pixels), ranks, rng);
    std::fill(pixels.begin(), pixels.end(), 0.0);
    pixels[std::size_t(height / 2) * width + width / 3] = 5.0;
    ExpectEveryPixelInOneTile(TilesOfWork(width, height, ranks, pixels), ranks, rng);
    std::fill(pixels.begin(), pixels.end(), 0.0);
    ExpectEveryPixelInOneTile(TilesOfWork(width, height, ranks, pixels), ranks, rng);
  }
}

// Work w(x, y) = x + y + 1 on 500 x 300 pixels and 37 ranks (a prime: no grid of equal tiles
// fits it). 37 tiles come in 5 bands of 8, 8, 7, 7, 7. A band's work is off its share by at most
// half a row's work at each end, and a tile's by at most half a column of its band at each end
// more, which bounds every tile's work within 6 % of the mean here: a row is at most
// 550 * 500 = 2.8e5 of a band's 1.1e7 or more (2.5 %), a band's column at most 800 * 70 = 5.6e4
// of a tile's 1.6e6 (3.5 %). Equal tiles (37 strips of 13 or 14 columns) give the strip on the
// right more than 1.8 times the work of the one on the left.
TEST(ImageTiling, WorkSizedTilesShareAKnownWorkEvenly)
{
  const int width = 500, height = 300, ranks = 37;
  std::vector<double> pixels(std::size_t(width) * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      pixels[std::size_t(y) * width + x] = double(x + y + 1);
  auto tileWork = [&](const ImageTiling& tiling) {
    std::vector<double> work(tiling.Count(), 0.0);
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x)
        work[tiling.Owner(x, y)] += pixels[std::size_t(y) * width + x];
    return work;
  };
  const std::vector<double> work = tileWork(TilesOfWork(width, height, ranks, pixels));
  const double mean = std::accumulate(work.begin(), work.end(), 0.0) / ranks;
  EXPECT_DOUBLE_EQ(mean, (double(width) * height * (width + height) / 2.0) / ranks);
  EXPECT_EQ(
    ImageTiling::BandTilesForWork(width, height, ranks), (std::vector<int>{ 8, 8, 7, 7, 7 }));
  for (double w : work)
  {
    EXPECT_LE(w, 1.06 * mean);
    EXPECT_GE(w, 0.94 * mean);
  }
  const std::vector<double> equal = tileWork(ImageTiling(width, height, ranks));
  EXPECT_GT(*std::max_element(equal.begin(), equal.end()),
    1.8 * *std::min_element(equal.begin(), equal.end()));
}

// The cut's edges sit where the running work meets the running targets, to the nearest part.
TEST(ImageTiling, CutByWorkMeetsTheTargetsToTheNearestPart)
{
  EXPECT_EQ(
    ImageTiling::CutByWork({ 1, 1, 1, 1, 1, 1 }, { 1, 1, 1 }), (std::vector<int>{ 0, 2, 4, 6 }));
  EXPECT_EQ(ImageTiling::CutByWork({ 0, 0, 9, 0, 0, 3 }, { 3, 1 }), (std::vector<int>{ 0, 3, 6 }));
  EXPECT_EQ(ImageTiling::CutByWork({ 4, 0, 0, 4 }, { 1, 0, 1 }), (std::vector<int>{ 0, 1, 1, 4 }));
  // No work: every part counts one; no targets: every target one.
  EXPECT_EQ(ImageTiling::CutByWork({ 0, 0, 0, 0 }, { 1, 3 }), (std::vector<int>{ 0, 1, 4 }));
  EXPECT_EQ(ImageTiling::CutByWork({ 1, 1, 1, 1 }, { 0, 0 }), (std::vector<int>{ 0, 2, 4 }));
  // More runs than parts: empty runs.
  EXPECT_EQ(ImageTiling::CutByWork({ 5 }, { 1, 1, 1 }), (std::vector<int>{ 0, 0, 1, 1 }));
  EXPECT_THROW(ImageTiling(4, 4, { 2 }, { 0, 4 }, { 0, 3, 2 }), Error);
  EXPECT_THROW(ImageTiling(4, 4, { 1, 1 }, { 0, 4 }, { 0, 4, 0, 4 }), Error);
  EXPECT_THROW(ImageTiling(4, 4, { 2 }, { 0, 4 }, { 0, 2, 4 }, { 1, 1 }), Error);
  // The spread of the tiles over the ranks is a permutation for every count.
  for (int ranks : { 1, 2, 3, 4, 10, 37, 3072, 8192 })
  {
    std::vector<int> spread = ImageTiling::SpreadRanks(ranks);
    std::sort(spread.begin(), spread.end());
    std::vector<int> identity(ranks);
    std::iota(identity.begin(), identity.end(), 0);
    EXPECT_EQ(spread, identity) << ranks;
  }
}

// The level of the ranks' own work: the least busy ranks are filled up to it with the pixels'
// work, and a rank above it gets none.
TEST(TileWork, LevelTargetsFillTheLeastBusyRanksToOneLevel)
{
  EXPECT_EQ(TileWork::LevelTargets({ 0, 1, 5 }, 4), (std::vector<double>{ 2.5, 1.5, 0 }));
  EXPECT_EQ(TileWork::LevelTargets({ 2, 2 }, 6), (std::vector<double>{ 3, 3 }));
  EXPECT_EQ(TileWork::LevelTargets({ 7, 0, 0, 1 }, 2), (std::vector<double>{ 0, 1, 1, 0 }));
}

// Four ranks: rank 0 holds many small cells with many samples, all on one pixel (object-order
// work of its own, far above the others'), the others only
// large cells over the left half of a 64 x 64 image. The tiles are cut from the work as
// summed over the ranks: each rank's own work plus its tile's comes out the same within the
// granularity of one column, and rank 0, far above the level, gets an empty tile. Every rank's
// assessment order gives the same tiling.
TEST(TileWork, EachRanksOwnAndTileWorkComeOutTheSame)
{
  const int width = 64, height = 64, ranks = 4;
  std::vector<CellAssessment> cells(ranks);
  for (int i = 0; i < 10000; ++i)
    AddCell(cells[0], CellClass::Small, 4000.f, { 40, 40, 40, 40 });
  for (int r = 1; r < ranks; ++r)
    for (int i = 0; i < 100; ++i)
      AddCell(cells[r], CellClass::Large, 20000.f, { 0, 31, 0, 63 });
  auto tilingFor = [&](const std::vector<int>& order) {
    VirtualRanks virtualRanks(ranks);
    TileWork work(width, height, ranks);
    for (int r : order)
      work.AddRows(r, cells[r]);
    work.CutBands(virtualRanks);
    for (int r : order)
      work.AddColumns(cells[r]);
    const ImageTiling tiling = work.CutTiles(virtualRanks);
    return std::make_pair(tiling, work);
  };
  const auto [tiling, work] = tilingFor({ 0, 1, 2, 3 });
  EXPECT_TRUE(tilingFor({ 3, 1, 0, 2 }).first == tiling);
  const std::vector<double>& own = work.OwnWork();
  const std::vector<double>& targets = work.TileTargets();
  EXPECT_EQ(targets[0], 0.0);
  EXPECT_TRUE(tiling.Tile(0).Empty());
  // The pixels' work by hand: a large cell's samples and unpacking over its 32 x 64 pixels, one
  // partial composite a pixel, and every pixel's own cost.
  const ThresholdCosts k;
  // Every pixel: compositing, and sending it in the gather.
  const double pixelCost = k.PerTilePixel + k.PerGatheredPixel;
  // The cells' bytes, received by the tile owners: a large cell's record, a small cell's
  // partial composites (ThresholdCosts::PerByteMoved).
  const double perLeftPixel = 300 *
      ((k.PerEstimatedSample * 20000 + k.PerReceivedCell + k.RecordBytes(ranks)) / (32 * 64) +
        k.PerCompositedPartial) +
    pixelCost;
  std::vector<double> tileWork(ranks, 0.0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
    {
      double w = pixelCost;
      if (x < 32)
        w = perLeftPixel;
      if (x == 40 && y == 40)
        w += 10000 * (k.PerCompositedPartial + k.PartialBytesPerPixel(ranks));
      tileWork[tiling.Owner(x, y)] += w;
    }
  const double level = own[1] + targets[1];
  for (int r = 1; r < ranks; ++r)
  {
    SCOPED_TRACE(r);
    EXPECT_NEAR(own[r] + targets[r], level, 1e-12 * level);
    // Off by at most one column of the image's heaviest band at each end.
    EXPECT_NEAR(own[r] + tileWork[r], level, 2 * 64 * perLeftPixel);
  }
  EXPECT_GT(own[0], level);
}

// Work-sized tiles and equal tiles give the same image and the same samples, in object, image
// and hybrid order, on 1 to 4 ranks.
TEST(TileWork, WorkSizedAndEqualTilesGiveTheSameImage)
{
  const TetMeshData mesh = test::MakeCubeGrid(10, -1.0, 1.0,
    [](double x, double y, double z) { return std::sin(3 * x) * std::cos(2 * y) + z * z; }, 0.2);
  Camera camera;
  camera.Position = { 1.5, -3.0, 1.2 };
  camera.FocalPoint = { 0.3, 0, 0 };
  camera.ViewUp = { 0, 0, 1 };
  const double bounds[6] = { -1, 1, -1, 1, -1, 1 };
  const SampleLattice lattice = SampleLattice::Make(camera, 61, 47, 200, bounds);
  const TransferFunctionTable table(
    TransferFunction::MakePreset(OpacityPreset::Dense, -1.0, 2.0), -1.f, 2.f, 0.02);
  for (int ranks = 1; ranks <= 4; ++ranks)
    for (double threshold : { Infinity, 1.0, 16.0, 0.0 })
    {
      SCOPED_TRACE(std::to_string(ranks) + " ranks, threshold " + std::to_string(threshold));
      double equalSamples = 0, workSamples = 0;
      std::vector<RankFigures> equalFigures, workFigures;
      const Image equal = test::RenderOnRanks(mesh, lattice, table, threshold,
        IntegrationMode::Sampled, &equalSamples, device::DeviceAdapter::Tbb, ranks, Effects(),
        TileSizing::Equal, &equalFigures);
      const Image work = test::RenderOnRanks(mesh, lattice, table, threshold,
        IntegrationMode::Sampled, &workSamples, device::DeviceAdapter::Tbb, ranks, Effects(),
        TileSizing::ByWork, &workFigures);
      EXPECT_LE(test::MaxDifference(equal, work), 1e-5);
      EXPECT_GT(test::Sum(equal), 1.0);
      EXPECT_EQ(equalSamples, workSamples);
      double pixels = 0;
      for (const RankFigures& f : workFigures)
        pixels += f.Values[RankFigures::TilePixels];
      EXPECT_EQ(pixels, double(lattice.Width) * lattice.Height);
    }
}

// The coverage grid, by hand: on a 64 x 64 image, 32 x 32 blocks of 2 x 2 pixels. A cell over the
// left half covers 512 blocks; one more on pixel (40, 40), on another rank, covers block (20, 20);
// a culled cell covers none.
TEST(TileWork, CoveredFractionCountsTheBlocksUnderVisibleCells)
{
  const int width = 64, height = 64, ranks = 2;
  std::vector<CellAssessment> cells(ranks);
  AddCell(cells[0], CellClass::Large, 2000.f, { 0, 31, 0, 63 });
  AddCell(cells[1], CellClass::Small, 10.f, { 40, 40, 40, 40 });
  AddCell(cells[1], CellClass::Culled, 0.f, { 33, 63, 0, 63 });
  VirtualRanks virtualRanks(ranks);
  TileWork work(width, height, ranks);
  for (int r = 0; r < ranks; ++r)
    work.AddRows(r, cells[r]);
  work.CutBands(virtualRanks);
  EXPECT_EQ(work.CoveredFraction(), 513.0 / 1024.0);
}

TEST(TileWork, EarlyRayTerminationCutsEqualTilesWhereTheCellsFillTheView)
{
  // Under early ray termination the estimate counts the samples behind the opaque front, so
  // where the visible cells fill the view the tiles are the equal ones (Render.cxx); a view the
  // cells fill only in part keeps its tiles by work, as does a render without termination.
  const TetMeshData mesh = test::MakeCubeGrid(8, -1.0, 1.0,
    [](double x, double y, double z) { return x + 0.5 * y * z; }, 0.25);
  const double bounds[6] = { -1, 1, -1, 1, -1, 1 };
  const TransferFunctionTable table(
    TransferFunction::MakePreset(OpacityPreset::Dense, -1.5, 1.5), -1.5f, 1.5f, 0.02);
  const int ranks = 4;
  for (double distance : { 1.6, 4.0 })
    for (bool termination : { false, true })
    {
      SCOPED_TRACE(std::to_string(distance) + (termination ? ", termination" : ""));
      Camera camera;
      camera.Position = { 0.3, -distance, 0.2 };
      camera.FocalPoint = { 0.3, 0, 0.2 }; // off centre: tiles by work differ from equal ones
      camera.ViewUp = { 0, 0, 1 };
      const SampleLattice lattice = SampleLattice::Make(camera, 53, 41, 100, bounds);
      const ImageTiling equal(lattice.Width, lattice.Height, ranks);
      Effects effects;
      effects.EarlyRayTermination = termination;
      double samples = 0;
      std::vector<RankFigures> figures;
      test::RenderOnRanks(mesh, lattice, table, 0.0, IntegrationMode::Sampled, &samples,
        device::DeviceAdapter::Tbb, ranks, effects, TileSizing::ByWork, &figures);
      bool allEqual = true;
      for (int r = 0; r < ranks; ++r)
      {
        const PixelWindow t = equal.Tile(r);
        allEqual = allEqual &&
          figures[r].Values[RankFigures::TilePixels] == double(t.Width()) * t.Height();
      }
      EXPECT_EQ(allEqual, termination && distance < 2);
    }
}
