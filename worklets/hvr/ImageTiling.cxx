// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "ImageTiling.h"

#include "Error.h"

#include <numeric>
#include <string>

namespace hvr
{

TileSizing ParseTileSizing(const char* name)
{
  const std::string n = name ? name : "";
  if (n == "equal")
    return TileSizing::Equal;
  if (n == "work")
    return TileSizing::ByWork;
  throw Error("unknown tile sizing '" + n + "': use equal or work");
}

ImageTiling::ImageTiling(int width, int height, int ranks)
  : Width(width)
  , Height(height)
{
  if (ranks < 1)
    throw Error("an image needs at least one tile (one rank)");
  int rows = 1;
  for (int r = int(std::sqrt(double(ranks))); r >= 1; --r)
    if (ranks % r == 0)
    {
      rows = r;
      break;
    }
  const int columns = ranks / rows;
  for (int r = 0; r <= rows; ++r)
  {
    this->RowEdges.push_back(int(std::int64_t(r) * height / rows));
    this->BandFirst.push_back(r * columns);
    if (r == rows)
      break;
    for (int c = 0; c <= columns; ++c)
      this->ColumnEdges.push_back(int(std::int64_t(c) * width / columns));
  }
}

ImageTiling::ImageTiling(int width, int height, const std::vector<int>& bandTiles,
  const std::vector<int>& rowEdges, const std::vector<int>& columnEdges,
  const std::vector<int>& tileRanks)
  : Width(width)
  , Height(height)
  , RowEdges(rowEdges)
  , ColumnEdges(columnEdges)
  , TileRank(tileRanks)
{
  auto cuts = [](const int* edges, std::size_t parts, int size) {
    if (edges[0] != 0 || edges[parts] != size)
      return false;
    for (std::size_t i = 0; i < parts; ++i)
      if (edges[i + 1] < edges[i])
        return false;
    return true;
  };
  const std::size_t bands = bandTiles.size();
  bool valid = bands > 0 && rowEdges.size() == bands + 1 &&
    cuts(rowEdges.data(), bands, height);
  this->BandFirst.push_back(0);
  for (std::size_t b = 0; valid && b < bands; ++b)
  {
    valid = bandTiles[b] >= 1 &&
      columnEdges.size() >= std::size_t(this->BandFirst.back()) + b + bandTiles[b] + 1 &&
      cuts(columnEdges.data() + this->BandFirst.back() + b, std::size_t(bandTiles[b]), width);
    this->BandFirst.push_back(this->BandFirst.back() + bandTiles[b]);
  }
  if (!valid || columnEdges.size() != std::size_t(this->BandFirst.back()) + bands)
    throw Error("tile edges that do not cut the " + std::to_string(width) + "x" +
      std::to_string(height) + " image into bands of tiles (each band needs a tile, and edges "
      "from 0 to the image's size that never decrease)");
  if (!tileRanks.empty())
  {
    this->RankTile.assign(tileRanks.size(), -1);
    valid = tileRanks.size() == std::size_t(this->Count());
    for (std::size_t t = 0; valid && t < tileRanks.size(); ++t)
    {
      const int r = tileRanks[t];
      valid = r >= 0 && r < this->Count() && this->RankTile[r] < 0;
      if (valid)
        this->RankTile[r] = int(t);
    }
    if (!valid)
      throw Error("the ranks of the tiles are not each rank once");
  }
}

std::vector<int> ImageTiling::SpreadRanks(int ranks)
{
  std::int64_t stride = std::max<std::int64_t>(1, std::llround(0.6180339887 * ranks));
  while (std::gcd(stride, std::int64_t(ranks)) != 1)
    ++stride;
  std::vector<int> tileRanks(std::size_t(std::max(0, ranks)));
  for (std::size_t t = 0; t < tileRanks.size(); ++t)
    tileRanks[t] = int((std::int64_t(t) * stride) % ranks);
  return tileRanks;
}

std::vector<int> ImageTiling::BandTilesForWork(int width, int height, int ranks)
{
  const double aspect = width > 0 && height > 0 ? double(height) / double(width) : 1.0;
  int bands = int(std::lround(std::sqrt(double(ranks) * aspect)));
  bands = std::max(1, std::min({ bands, ranks, std::max(1, height) }));
  std::vector<int> tiles(bands, ranks / bands);
  for (int b = 0; b < ranks % bands; ++b)
    ++tiles[b];
  return tiles;
}

std::vector<int> ImageTiling::CutByWork(
  const std::vector<double>& work, const std::vector<double>& targets)
{
  const std::size_t n = work.size(), k = targets.size();
  std::vector<double> prefix(n + 1, 0.0), goals(k + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    prefix[i + 1] = prefix[i] + work[i];
  if (!(prefix[n] > 0))
    for (std::size_t i = 0; i <= n; ++i)
      prefix[i] = double(i);
  for (std::size_t i = 0; i < k; ++i)
    goals[i + 1] = goals[i] + targets[i];
  if (!(goals[k] > 0))
    for (std::size_t i = 0; i <= k; ++i)
      goals[i] = double(i);
  std::vector<int> edges(k + 1, 0);
  edges[k] = int(n);
  std::size_t previous = 0;
  for (std::size_t i = 1; i < k; ++i)
  {
    const double goal = prefix[n] * (goals[i] / goals[k]);
    std::size_t e = std::size_t(
      std::lower_bound(prefix.begin() + previous, prefix.end(), goal) - prefix.begin());
    e = std::min(e, n);
    if (e > previous && goal - prefix[e - 1] <= prefix[e] - goal)
      --e;
    edges[i] = int(e);
    previous = e;
  }
  return edges;
}

} // namespace hvr
