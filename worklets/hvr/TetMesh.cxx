// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "TetMesh.h"

#include "Error.h"
#include "device/Device.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace hvr
{

namespace
{
void CheckArrays(const TetMesh& mesh)
{
  if (mesh.NumberOfTets > 0 &&
    (!mesh.Points || !mesh.Connectivity || !mesh.Scalars || mesh.NumberOfPoints == 0))
    throw Error("a mesh of " + std::to_string(mesh.NumberOfTets) +
      " tetrahedra has no points, connectivity or scalars");
}
}

void TetMesh::Validate() const
{
  CheckArrays(*this);
  this->ValidateTets(0, this->NumberOfTets);
}

void TetMesh::Validate(const device::Invoker& invoker) const
{
  CheckArrays(*this);
  // Each block checked apart; the first block that fails is checked again, alone, so that the
  // error is the one the serial check gives.
  const std::size_t block = 1 << 15;
  const std::size_t blocks = (this->NumberOfTets + block - 1) / block;
  std::vector<unsigned char> failed(blocks, 0);
  invoker(blocks, [&](std::size_t b) {
    try
    {
      this->ValidateTets(b * block, std::min(this->NumberOfTets, (b + 1) * block));
    }
    catch (const Error&)
    {
      failed[b] = 1;
    }
  }, 1);
  for (std::size_t b = 0; b < blocks; ++b)
    if (failed[b])
      this->ValidateTets(b * block, std::min(this->NumberOfTets, (b + 1) * block));
}

void TetMesh::ValidateTets(std::size_t begin, std::size_t end) const
{
  for (std::size_t i = 4 * begin; i < 4 * end; ++i)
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
