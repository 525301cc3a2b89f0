// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "TetMesh.h"

#include <algorithm>
#include <limits>

namespace hvr
{

void TetMesh::Bounds(double bounds[6]) const
{
  for (int a = 0; a < 3; ++a)
  {
    bounds[2 * a] = std::numeric_limits<double>::max();
    bounds[2 * a + 1] = -std::numeric_limits<double>::max();
  }
  // Only the points some tetrahedron uses: a piece of a distributed mesh may carry others.
  for (std::size_t i = 0; i < 4 * this->NumberOfTets; ++i)
  {
    const double* p = this->Points + 3 * this->Connectivity[i];
    for (int a = 0; a < 3; ++a)
    {
      bounds[2 * a] = std::min(bounds[2 * a], p[a]);
      bounds[2 * a + 1] = std::max(bounds[2 * a + 1], p[a]);
    }
  }
}

void TetMesh::ScalarRange(float range[2]) const
{
  range[0] = std::numeric_limits<float>::max();
  range[1] = -std::numeric_limits<float>::max();
  if (this->CellScalars)
  {
    for (std::size_t t = 0; t < this->NumberOfTets; ++t)
    {
      range[0] = std::min(range[0], this->Scalars[t]);
      range[1] = std::max(range[1], this->Scalars[t]);
    }
    return;
  }
  for (std::size_t i = 0; i < 4 * this->NumberOfTets; ++i)
  {
    const float s = this->Scalars[this->Connectivity[i]];
    range[0] = std::min(range[0], s);
    range[1] = std::max(range[1], s);
  }
}

} // namespace hvr
