// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The mesh the kernels sample: tetrahedra over a point array, with one scalar per point (linear
// interpolation in each tetrahedron) or one per tetrahedron (constant in it). A view over arrays
// someone else owns, so a caller can hand over its own memory without a copy; TetMeshData owns
// its arrays for the callers that build the tetrahedra themselves.

#include "Math.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace hvr
{

namespace device
{
class Invoker;
}

struct TetMesh
{
  const double* Points = nullptr;         ///< 3 per point
  const std::int64_t* Connectivity = nullptr; ///< 4 point ids per tetrahedron
  const float* Scalars = nullptr;         ///< per point, or per tetrahedron when CellScalars
  bool CellScalars = false;
  std::size_t NumberOfPoints = 0;
  std::size_t NumberOfTets = 0;

  Vec3 Point(std::int64_t id) const
  {
    const double* p = this->Points + 3 * id;
    return { p[0], p[1], p[2] };
  }

  /// The four vertex scalars of tetrahedron t.
  void TetScalars(std::size_t t, float s[4]) const
  {
    if (this->CellScalars)
    {
      s[0] = s[1] = s[2] = s[3] = this->Scalars[t];
      return;
    }
    const std::int64_t* c = this->Connectivity + 4 * t;
    for (int i = 0; i < 4; ++i)
      s[i] = this->Scalars[c[i]];
  }

  /// Throws hvr::Error naming the first tetrahedron that refers to a point id outside
  /// [0, NumberOfPoints), or uses a point or scalar that is not finite: the kernels index and
  /// interpolate without checks, so a mesh is checked once where it enters the pipeline.
  void Validate() const;
  /// Validate in parallel blocks: the same checks and, on failure, the same error (that of the
  /// first bad tetrahedron).
  void Validate(const device::Invoker& invoker) const;
  /// The checks of Validate for the tetrahedra [begin, end) alone, without the null checks.
  void ValidateTets(std::size_t begin, std::size_t end) const;

  /// Bounds of the points the tetrahedra use: {xmin, xmax, ymin, ymax, zmin, zmax}. An empty mesh
  /// gives an inverted box (min = +max double) that a bounds reduction can take as is.
  void Bounds(double bounds[6]) const;
  /// Scalar range over what the tetrahedra use; inverted (min > max) when empty.
  void ScalarRange(float range[2]) const;
};

struct TetMeshData
{
  std::vector<double> Points;
  std::vector<std::int64_t> Connectivity;
  std::vector<float> Scalars;
  bool CellScalars = false;

  TetMesh View() const
  {
    TetMesh m;
    m.Points = this->Points.data();
    m.Connectivity = this->Connectivity.data();
    m.Scalars = this->Scalars.data();
    m.CellScalars = this->CellScalars;
    m.NumberOfPoints = this->Points.size() / 3;
    m.NumberOfTets = this->Connectivity.size() / 4;
    return m;
  }
};

} // namespace hvr
