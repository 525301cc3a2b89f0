// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "TetMesh.h"

#include "Error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace hvr
{

void TetMesh::Validate() const
{
  if (this->NumberOfTets > 0 &&
    (!this->Points || !this->Connectivity || !this->Scalars || this->NumberOfPoints == 0))
    throw Error("a mesh of " + std::to_string(this->NumberOfTets) +
      " tetrahedra has no points, connectivity or scalars");
  for (std::size_t i = 0; i < 4 * this->NumberOfTets; ++i)
  {
    const std::int64_t id = this->Connectivity[i];
    // Named only on error: a string for each of millions of ids would cost more than the check.
    auto tet = [i] { return "tetrahedron " + std::to_string(i / 4); };
    if (id < 0 || std::uint64_t(id) >= this->NumberOfPoints)
      throw Error(tet() + " refers to point id " + std::to_string(id) + ", but the mesh has " +
        std::to_string(this->NumberOfPoints) + " points (ids 0 to " +
        std::to_string(this->NumberOfPoints - 1) + "); its connectivity is corrupt");
    const double* p = this->Points + 3 * id;
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw Error(tet() + " uses point " + std::to_string(id) +
        ", whose coordinates are not finite; fix or remove that point");
    const float s = this->CellScalars ? this->Scalars[i / 4] : this->Scalars[id];
    if (!std::isfinite(s))
      throw Error(tet() + " has a scalar that is not finite (" + std::to_string(s) +
        "); replace non-finite values before rendering");
  }
}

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
