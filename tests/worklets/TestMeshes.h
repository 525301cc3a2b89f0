// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Small meshes built in the tests themselves, independent of the VTK conversion in filters/.

#include "hvr/SampleLattice.h"
#include "hvr/TetMesh.h"

#include <cmath>

#include <functional>
#include <random>

namespace hvr
{
namespace test
{

/// An n^3 grid of cubes over [lo, hi]^3, each cube split into the 6 tetrahedra around its
/// main diagonal (the same split in every cube, so faces match). jitter moves interior points by
/// up to jitter x spacing at random, which keeps the mesh valid for jitter < 0.25.
inline TetMeshData MakeCubeGrid(int n, double lo, double hi,
  const std::function<double(double, double, double)>& field, double jitter = 0.0,
  unsigned seed = 1)
{
  TetMeshData mesh;
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> offset(-jitter, jitter);
  const double h = (hi - lo) / n;
  for (int z = 0; z <= n; ++z)
    for (int y = 0; y <= n; ++y)
      for (int x = 0; x <= n; ++x)
      {
        double p[3] = { lo + x * h, lo + y * h, lo + z * h };
        const bool interior = x > 0 && x < n && y > 0 && y < n && z > 0 && z < n;
        for (double& c : p)
          c += interior && jitter > 0 ? offset(random) * h : 0.0;
        mesh.Points.insert(mesh.Points.end(), p, p + 3);
        mesh.Scalars.push_back(float(field(p[0], p[1], p[2])));
      }
  auto id = [n](int x, int y, int z) { return std::int64_t(x + (n + 1) * (y + (n + 1) * z)); };
  const int paths[6][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 }, { 2, 0, 1 },
    { 2, 1, 0 } };
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        for (const auto& path : paths)
        {
          int c[3] = { x, y, z };
          mesh.Connectivity.push_back(id(c[0], c[1], c[2]));
          for (int axis : path)
          {
            ++c[axis];
            mesh.Connectivity.push_back(id(c[0], c[1], c[2]));
          }
        }
  return mesh;
}

/// A slab [-2, 2]^2 x [0, 1] of constant scalar 1, of 4^3 cubes.
inline TetMeshData MakeSlab()
{
  TetMeshData slab = MakeCubeGrid(4, -2.0, 2.0, [](double, double, double) { return 1.0; });
  for (std::size_t i = 2; i < slab.Points.size(); i += 3)
    slab.Points[i] = (slab.Points[i] + 2.0) / 4.0; // z from [-2, 2] to [0, 1]
  return slab;
}

/// A jittered cube grid with a smooth field, for ObliqueLattice: rays cross many cells each.
inline TetMeshData ObliqueGrid()
{
  return MakeCubeGrid(12, -1.0, 1.0,
    [](double x, double y, double z) { return std::sin(3 * x) * std::cos(2 * y) + z * z; }, 0.2);
}

/// [-1, 1]^3 seen obliquely, 80 x 60 pixels, 300 samples per ray.
inline SampleLattice ObliqueLattice()
{
  Camera camera;
  camera.Position = { 1.5, -3.0, 1.2 };
  camera.FocalPoint = { 0, 0, 0 };
  camera.ViewUp = { 0, 0, 1 };
  const double bounds[6] = { -1, 1, -1, 1, -1, 1 };
  return SampleLattice::Make(camera, 80, 60, 300, bounds);
}

} // namespace test
} // namespace hvr
