// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The image divided into one tile per rank (paper 3.3.1): horizontal bands of rows, each cut
// into tiles by column edges of its own. Tile t is rank t's; the tiles are numbered band after
// band, left to right within a band. Every pixel is in exactly one tile; a tile may be empty
// (more ranks than pixels, or a rank given no image-order work).
//
// Two ways to cut:
//   - equal (the paper's (W / sqrt(N)) x (H / sqrt(N)) tiles): a Columns x Rows grid with Rows
//     the largest divisor of N not above sqrt(N), so a prime N gives N vertical strips; edges
//     i * W / Columns, so tiles differ by one pixel where the image does not divide evenly;
//   - by work (CutByWork): about sqrt(N) bands, N / bands tiles in each (one more in the first
//     N % bands), the row edges cut from the work of each row and each band's column edges from
//     the work of each column of the band, so that every tile gets its share of the work
//     (TileWork.h builds the work of a frame from the assessment).

#include "PixelWindow.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace hvr
{

/// How the image is cut into tiles.
enum class TileSizing
{
  Equal,  ///< equal rectangles, the paper's
  ByWork  ///< tiles of about equal estimated work, chosen for each frame (TileWork.h)
};

/// "equal" or "work"; throws hvr::Error on anything else.
TileSizing ParseTileSizing(const char* name);

class ImageTiling
{
public:
  int Width = 0, Height = 0;

  /// Equal tiles for the given number of ranks.
  ImageTiling(int width, int height, int ranks);

  /// Tiles from their edges: bandTiles[b] tiles in band b, rowEdges the bands' rows (bands + 1
  /// values from 0 to height, not decreasing), columnEdges each band's tile edges, band after
  /// band (bandTiles[b] + 1 values from 0 to width, not decreasing, for each band). Throws
  /// hvr::Error on edges that do not cut the image so. tileRanks: the rank of each tile, in the
  /// tiles' order (a permutation of the ranks); empty: tile t is rank t's.
  ImageTiling(int width, int height, const std::vector<int>& bandTiles,
    const std::vector<int>& rowEdges, const std::vector<int>& columnEdges,
    const std::vector<int>& tileRanks = {});

  /// The ranks of the tiles for work-sized tiles: tile t is rank t * s mod N's, with s about
  /// 0.618 N and prime to N. Neighbouring tiles, which are alike in size (a band of empty
  /// pixels makes a run of large tiles), so go to ranks far apart, and every branch of the
  /// gather's tree (Ranks.h, contiguous ranks) gets about its share of the image's pixels: in rank
  /// order, a run of large tiles in one branch would pass through every step of the tree.
  static std::vector<int> SpreadRanks(int ranks);

  /// The number of tiles in each band for work-sized tiles: about sqrt(N * H / W) bands (the
  /// tiles about square where the work is even), at most N, as evenly filled as can be.
  static std::vector<int> BandTilesForWork(int width, int height, int ranks);

  /// The edges cutting parts [0, n) of the given work (n values, none negative) into
  /// targets.size() runs whose work is in proportion to the targets (none negative): edge i is the
  /// one nearest where the running sum of the work reaches the running sum of the targets, so each
  /// run's work is off its share by at most one part's work on each side. With no work at all,
  /// every part counts as one; with all targets 0, every target as one.
  static std::vector<int> CutByWork(
    const std::vector<double>& work, const std::vector<double>& targets);

  int Count() const { return this->BandFirst.back(); }
  int Bands() const { return int(this->RowEdges.size()) - 1; }

  PixelWindow Tile(int rank) const
  {
    if (!this->RankTile.empty())
      rank = this->RankTile[rank];
    const int b = int(std::upper_bound(this->BandFirst.begin(), this->BandFirst.end(), rank) -
                    this->BandFirst.begin()) - 1;
    const int* columns = this->BandColumns(b);
    const int c = rank - this->BandFirst[b];
    return { columns[c], this->RowEdges[b], columns[c + 1], this->RowEdges[b + 1] };
  }

  /// The band holding pixel row y, and the tile of band b holding pixel column x (0 to the
  /// band's tiles - 1).
  int RowOf(int y) const { return Part(this->RowEdges.data(), this->Bands(), y); }
  int ColumnOf(int band, int x) const
  {
    return Part(this->BandColumns(band), this->BandFirst[band + 1] - this->BandFirst[band], x);
  }

  /// The rank owning pixel (x, y).
  int Owner(int x, int y) const
  {
    const int b = this->RowOf(y);
    return this->RankOf(this->BandFirst[b] + this->ColumnOf(b, x));
  }

  /// Calls each(rank, pixels) for the rank of every tile that the pixel box [x0, x1] x [y0, y1]
  /// (inside the image, not empty) overlaps, with the number of the box's pixels in that tile
  /// (empty tiles, which no pixel is in, are passed over). The assessment's footprints go through here on
  /// every frame, so it searches the edges rather than dividing.
  template <typename Each>
  void ForEachOverlap(int x0, int x1, int y0, int y1, Each&& each) const
  {
    const int b0 = this->RowOf(y0), b1 = this->RowOf(y1);
    for (int b = b0; b <= b1; ++b)
    {
      const int rows = std::min(y1 + 1, this->RowEdges[b + 1]) - std::max(y0, this->RowEdges[b]);
      if (rows <= 0)
        continue;
      const int* edges = this->BandColumns(b);
      const int c0 = this->ColumnOf(b, x0), c1 = this->ColumnOf(b, x1);
      for (int c = c0; c <= c1; ++c)
      {
        const int columns = std::min(x1 + 1, edges[c + 1]) - std::max(x0, edges[c]);
        if (columns > 0)
          each(this->RankOf(this->BandFirst[b] + c), double(columns) * double(rows));
      }
    }
  }

  bool operator==(const ImageTiling& o) const
  {
    return this->Width == o.Width && this->Height == o.Height && this->RowEdges == o.RowEdges &&
      this->BandFirst == o.BandFirst && this->ColumnEdges == o.ColumnEdges &&
      this->TileRank == o.TileRank;
  }

private:
  std::vector<int> RowEdges;    ///< bands + 1 row edges
  std::vector<int> BandFirst;   ///< bands + 1: the first tile of each band, then the count
  std::vector<int> ColumnEdges; ///< band b's tiles + 1 edges from BandFirst[b] + b on
  std::vector<int> TileRank, RankTile; ///< tile to rank and back; empty: the same number

  int RankOf(int tile) const { return this->TileRank.empty() ? tile : this->TileRank[tile]; }

  const int* BandColumns(int band) const
  {
    return this->ColumnEdges.data() + this->BandFirst[band] + band;
  }

  /// The part p with edges[p] <= v < edges[p + 1] of parts parts (0 below the first, the last
  /// above it).
  static int Part(const int* edges, int parts, int v)
  {
    return int(std::upper_bound(edges + 1, edges + parts, v) - edges) - 1;
  }
};

} // namespace hvr
