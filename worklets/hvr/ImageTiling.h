// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The image divided into one tile per rank (paper 3.3.1). The paper's tiles are
// (W / sqrt(N)) x (H / sqrt(N)); for any N this uses a Columns x Rows grid with Rows the largest
// divisor of N not above sqrt(N), so a prime N gives N vertical strips. Tile boundaries are
// i * W / Columns, so an image that does not divide evenly gets tiles one pixel apart in size,
// and an image narrower than the grid gets empty tiles.

#include "PixelWindow.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace hvr
{

struct ImageTiling
{
  int Width = 0, Height = 0, Columns = 1, Rows = 1;

  ImageTiling(int width, int height, int ranks)
    : Width(width)
    , Height(height)
  {
    for (int r = int(std::sqrt(double(ranks))); r >= 1; --r)
      if (ranks % r == 0)
      {
        this->Rows = r;
        break;
      }
    this->Columns = ranks / this->Rows;
    for (int c = 0; c <= this->Columns; ++c)
      this->ColumnEdges.push_back(int(std::int64_t(c) * this->Width / this->Columns));
    for (int r = 0; r <= this->Rows; ++r)
      this->RowEdges.push_back(int(std::int64_t(r) * this->Height / this->Rows));
  }

  int Count() const { return this->Columns * this->Rows; }

  PixelWindow Tile(int rank) const
  {
    const int c = rank % this->Columns, r = rank / this->Columns;
    return { ColumnStart(c), RowStart(r), ColumnStart(c + 1), RowStart(r + 1) };
  }

  /// The tile column holding pixel column x, and the tile row holding pixel row y.
  int ColumnOf(int x) const { return Part(this->ColumnEdges, x); }
  int RowOf(int y) const { return Part(this->RowEdges, y); }

  /// The rank owning pixel (x, y).
  int Owner(int x, int y) const { return this->RowOf(y) * this->Columns + this->ColumnOf(x); }

  int ColumnStart(int c) const { return this->ColumnEdges[c]; }
  int RowStart(int r) const { return this->RowEdges[r]; }

  /// Calls each(tile, pixels) for every tile that the pixel box [x0, x1] x [y0, y1] (inside the
  /// image, not empty) overlaps, with the number of the box's pixels in that tile (empty tiles,
  /// which no pixel is in, are passed over). The assessment's footprints go through here on
  /// every frame, so it searches the edges rather than dividing.
  template <typename Each>
  void ForEachOverlap(int x0, int x1, int y0, int y1, Each&& each) const
  {
    const int c0 = this->ColumnOf(x0), c1 = this->ColumnOf(x1);
    const int r0 = this->RowOf(y0), r1 = this->RowOf(y1);
    for (int r = r0; r <= r1; ++r)
    {
      const int rows = std::min(y1 + 1, this->RowEdges[r + 1]) - std::max(y0, this->RowEdges[r]);
      if (rows <= 0)
        continue;
      for (int c = c0; c <= c1; ++c)
      {
        const int columns =
          std::min(x1 + 1, this->ColumnEdges[c + 1]) - std::max(x0, this->ColumnEdges[c]);
        if (columns > 0)
          each(r * this->Columns + c, double(columns) * double(rows));
      }
    }
  }

private:
  /// Tile edges i * size / parts for i = 0 to parts.
  std::vector<int> ColumnEdges, RowEdges;

  /// The part p with edges[p] <= v < edges[p + 1] (0 below the first, the last above it).
  static int Part(const std::vector<int>& edges, int v)
  {
    return int(std::upper_bound(edges.begin() + 1, edges.end() - 1, v) - edges.begin()) - 1;
  }
};

} // namespace hvr
