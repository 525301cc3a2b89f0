// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// What the kernel tests share: the pipeline on virtual ranks over plain meshes, image
// comparisons, and a constant transfer function.

#include "hvr/Render.h"
#include "hvr/VirtualRanks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace hvr
{
namespace test
{

inline double MaxDifference(const Image& a, const Image& b)
{
  EXPECT_EQ(a.Rgba.size(), b.Rgba.size());
  double worst = 0;
  for (std::size_t i = 0; i < a.Rgba.size() && i < b.Rgba.size(); ++i)
    worst = std::max(worst, double(std::fabs(a.Rgba[i] - b.Rgba[i])));
  return worst;
}

inline double Sum(const Image& image)
{
  double sum = 0;
  for (float v : image.Rgba)
    sum += v;
  return sum;
}

inline bool AllFinite(const Image& image)
{
  return std::all_of(
    image.Rgba.begin(), image.Rgba.end(), [](float v) { return std::isfinite(v); });
}

inline TransferFunction Constant(double minimum, double maximum, double opacity, double r, double g,
  double b)
{
  TransferFunction f;
  f.Colors = { { minimum, r, g, b }, { maximum, r, g, b } };
  f.Opacities = { { minimum, opacity }, { maximum, opacity } };
  return f;
}

/// The pipeline on ranks virtual ranks, the tetrahedra dealt out round robin (every rank's cells
/// scattered over the whole mesh); samples receives the total sample (exact mode: segment)
/// count. effects: the effects the render calls for; sizing: how the image is cut into tiles;
/// figures, if given, receives every rank's figures.
inline Image RenderOnRanks(const TetMeshData& data, const SampleLattice& lattice,
  const TransferFunctionTable& table, double threshold, IntegrationMode integration,
  double* samples = nullptr, device::DeviceAdapter device = device::DeviceAdapter::Tbb,
  int ranks = 1, const Effects& effects = Effects(), TileSizing sizing = TileSizing::ByWork,
  std::vector<RankFigures>* figuresOut = nullptr)
{
  std::vector<TetMeshData> shares(ranks);
  for (int r = 0; r < ranks; ++r)
  {
    shares[r].Points = data.Points;
    shares[r].Scalars = data.Scalars;
    for (std::size_t t = r; t < data.Connectivity.size() / 4; t += ranks)
      shares[r].Connectivity.insert(shares[r].Connectivity.end(),
        data.Connectivity.begin() + 4 * t, data.Connectivity.begin() + 4 * t + 4);
  }
  std::vector<TetMesh> views;
  for (const TetMeshData& s : shares)
    views.push_back(s.View());
  VirtualRanks virtualRanks(ranks);
  std::vector<RankFigures> figures;
  const float transparent[4] = { 0, 0, 0, 0 };
  const Image image = hvr::Render(virtualRanks, device::Invoker(device), views, lattice, table,
    threshold, transparent, figures, nullptr, 0, integration, effects, sizing);
  if (figuresOut)
    *figuresOut = figures;
  if (samples)
  {
    *samples = 0;
    for (const RankFigures& f : figures)
      *samples += f.Values[RankFigures::Samples];
  }
  return image;
}

// Counts the lattice samples inside the half-open box [0, 1)^3, the convention the symbolic
// perturbation P + (e, e^2, e^3) gives on the cube's own faces.
inline std::uint64_t LatticeSamplesInUnitCube(const SampleLattice& l)
{
  std::uint64_t count = 0;
  for (int y = 0; y < l.Height; ++y)
    for (int x = 0; x < l.Width; ++x)
    {
      const Vec3 d = l.RayDirection(x, y);
      for (int k = 0; k < l.SamplesPerRay; ++k)
      {
        const Vec3 p = l.SamplePoint(d, l.Depth(k));
        count += p.X >= 0 && p.X < 1 && p.Y >= 0 && p.Y < 1 && p.Z >= 0 && p.Z < 1;
      }
    }
  return count;
}

/// A camera at (x, y, z) looking down -z, view up +y.
inline Camera CameraDownZ(double x, double y, double z, double viewAngle = 30.0)
{
  Camera camera;
  camera.Position = { x, y, z };
  camera.FocalPoint = { x, y, z - 1.0 };
  camera.ViewUp = { 0, 1, 0 };
  camera.ViewAngle = viewAngle;
  return camera;
}

} // namespace test
} // namespace hvr
