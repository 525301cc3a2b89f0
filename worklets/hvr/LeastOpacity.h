// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The least opacity a cell's samples can have, from its scalar range alone: what occlusion
// culling (CullOccluded.h) bounds a cell's transmittance with, and what the tiles' estimate of
// the opaque front (TileWork.h) counts a cell's opacity at.

#include "TransferFunction.h"

#include <algorithm>
#include <vector>

namespace hvr
{

/// The least opaque log2(1 - opacity) a unit distance that a scalar in [low, high] looks up: the
/// largest of the table entries the lookup interpolates between over that range, one entry more
/// on each side against the rounding of the sampled scalars, and a millionth less opaque against
/// the rounding of the lookup's interpolation. 0 when the range touches a transparent entry. The
/// largest over a range of entries comes from a sparse table (the largest of each run of 2^j
/// entries), two reads a cell.
class LeastOpacityOverRange
{
public:
  explicit LeastOpacityOverRange(const TransferFunctionTable& table)
    : Table(table)
  {
    this->Levels.push_back(std::vector<float>(Size));
    for (int i = 0; i < Size; ++i)
      this->Levels[0][i] = table.Entry(i)[3];
    for (int run = 2; run <= Size; run *= 2)
    {
      const std::vector<float>& below = this->Levels.back();
      std::vector<float> level(Size - run + 1);
      for (int i = 0; i + run <= Size; ++i)
        level[i] = std::max(below[i], below[i + run / 2]);
      this->Levels.push_back(std::move(level));
    }
  }

  double operator()(float low, float high) const
  {
    const int from = std::max(this->Entry(low) - 1, 0);
    const int to = std::min(this->Entry(high) + 2, Size - 1);
    int j = 0;
    while ((2 << j) <= to - from + 1)
      ++j;
    const float least =
      std::max(this->Levels[j][from], this->Levels[j][to + 1 - (1 << j)]);
    return double(least) * (1.0 - 1e-6);
  }

private:
  static constexpr int Size = TransferFunctionTable::TableSize;
  const TransferFunctionTable& Table;
  std::vector<std::vector<float>> Levels;

  int Entry(float value) const
  {
    const double t = this->Table.ExactPosition(value);
    return t > 0.0 ? (t < double(Size - 1) ? int(t) : Size - 1) : 0;
  }
};

} // namespace hvr
