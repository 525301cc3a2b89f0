// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Cell assessment (paper 3.2.2). For one tetrahedron: the pixels whose centres its screen-space
// bounding box covers, the depth samples its view-depth range overlaps, and their product, the
// estimated number of samples, which over-estimates the real count. A cell is culled when the
// estimate is zero (outside the view or between two sample planes) or when its scalar range maps
// to zero opacity; otherwise it is small when the estimate is below the threshold and large when
// not. Threshold 1 makes every visible cell large (image order), infinity makes all small
// (object order). A cell culled for its scalar range gets no footprint (empty) and no estimate
// (0): nothing reads them.

#include "SampleLattice.h"
#include "TetMesh.h"
#include "TransferFunction.h"

#include <atomic>
#include <cmath>
#include <cstdint>

namespace hvr
{

enum class CellClass : std::uint8_t
{
  Culled = 0,
  Small = 1,
  Large = 2
};

/// Inclusive pixel range of a cell's screen-space bounding box.
struct CellFootprint
{
  std::int32_t X0, X1, Y0, Y1;
};

/// A view depth rounded down to a float: a float key no sample at that depth or behind lies in
/// front of. Early ray termination orders cells by the depth of their nearest vertex so rounded.
inline float DepthRoundedDown(double depth)
{
  const float down = float(depth);
  return double(down) > depth ? std::nextafter(down, -HUGE_VALF) : down;
}

namespace worklet
{

struct AssessCells
{
  AssessCells(const TetMesh& mesh, const SampleLattice& lattice,
    const TransferFunctionTable& table, double threshold, CellFootprint* footprints,
    CellClass* classes, float* estimates, std::atomic<bool>* invalid, bool exact = false)
    : Mesh(mesh)
    , Lattice(lattice)
    , Table(table)
    , Threshold(threshold)
    , Footprints(footprints)
    , Classes(classes)
    , Estimates(estimates)
    , Exact(exact)
    , Invalid(invalid)
  {
  }

  void operator()(std::size_t tet) const
  {
    const SampleLattice& l = this->Lattice;
    double xmin = HUGE_VAL, xmax = -HUGE_VAL, ymin = HUGE_VAL, ymax = -HUGE_VAL;
    double zmin = HUGE_VAL, zmax = -HUGE_VAL;
    const std::int64_t* c = this->Mesh.Connectivity + 4 * tet;
    auto cover = [&](double px, double py) {
      xmin = Min(xmin, px);
      xmax = Max(xmax, px);
      ymin = Min(ymin, py);
      ymax = Max(ymax, py);
    };
    // The mesh's own check (TetMesh::Validate), made as the cell is read: a cell that refers
    // to a point outside the mesh is not read further, and the caller checks the mesh again
    // serially for the error to report.
    for (int i = 0; i < 4; ++i)
      if (std::uint64_t(c[i]) >= this->Mesh.NumberOfPoints)
      {
        this->Invalid->store(true, std::memory_order_relaxed);
        this->Cull(tet);
        return;
      }
    // A cell whose scalar range maps to zero opacity is culled before its geometry is looked
    // at: often most of a data set (the air around a scan).
    float s[4];
    this->Mesh.TetScalars(tet, s);
    if (!(std::isfinite(s[0]) && std::isfinite(s[1]) && std::isfinite(s[2]) && std::isfinite(s[3])))
      this->Invalid->store(true, std::memory_order_relaxed);
    const float low = Min(Min(s[0], s[1]), Min(s[2], s[3]));
    const float high = Max(Max(s[0], s[1]), Max(s[2], s[3]));
    if (this->Table.IsTransparent(low, high))
    {
      // The projection checked every point already; where there is none, check these.
      if (!this->Projected)
        for (int i = 0; i < 4; ++i)
        {
          const Vec3 p = this->Mesh.Point(c[i]);
          if (!(std::isfinite(p.X) && std::isfinite(p.Y) && std::isfinite(p.Z)))
            this->Invalid->store(true, std::memory_order_relaxed);
        }
      this->Cull(tet);
      return;
    }
    bool beyond = false; // every vertex at or beyond the first plane, projected already
    if (this->Projected)
    {
      beyond = true;
      for (int i = 0; i < 4; ++i)
      {
        const double* p = this->Projected + 3 * c[i];
        zmin = Min(zmin, p[2]);
        zmax = Max(zmax, p[2]);
        beyond = beyond && p[2] >= l.Near;
      }
      if (beyond)
        for (int i = 0; i < 4; ++i)
          cover(this->Projected[3 * c[i]], this->Projected[3 * c[i] + 1]);
      else
        zmin = HUGE_VAL, zmax = -HUGE_VAL;
    }
    if (!beyond)
    {
      Vec3 v[4];
      double z[4];
      for (int i = 0; i < 4; ++i)
      {
        v[i] = this->Mesh.Point(c[i]);
        if (!(std::isfinite(v[i].X) && std::isfinite(v[i].Y) && std::isfinite(v[i].Z)))
          this->Invalid->store(true, std::memory_order_relaxed);
        z[i] = Dot(v[i] - l.Eye, l.Forward);
        zmin = Min(zmin, z[i]);
        zmax = Max(zmax, z[i]);
      }
      auto project = [&](const Vec3& p) {
        double px, py, depth;
        l.Project(p, px, py, depth);
        cover(px, py);
      };
      // No sample lies nearer than the lattice's first plane, so the footprint is that of the
      // part of the cell beyond it: the vertices beyond, and where edges cross the plane. This
      // keeps a cell that straddles the eye (camera inside the data) from covering the whole
      // image.
      for (int i = 0; i < 4; ++i)
      {
        if (z[i] >= l.Near)
          project(v[i]);
        for (int j = i + 1; j < 4; ++j)
          if ((z[i] < l.Near) != (z[j] < l.Near))
          {
            const double t = (l.Near - z[i]) / (z[j] - z[i]);
            project(v[i] + t * (v[j] - v[i]));
          }
      }
    }
    CellFootprint f{ 0, -1, 0, -1 };
    if (zmax >= l.Near)
    {
      // A hair of margin so a ray through a vertex or an edge is never left out by rounding;
      // SampleCells decides exactly which samples the cell owns.
      const double margin = 1e-6;
      f.X0 = CeilClamped(xmin - margin, 0, l.Width);
      f.X1 = FloorClamped(xmax + margin, -1, l.Width - 1);
      f.Y0 = CeilClamped(ymin - margin, 0, l.Height);
      f.Y1 = FloorClamped(ymax + margin, -1, l.Height - 1);
    }
    int k0, k1;
    l.DepthIndexRange(zmin - 1e-9 * std::fabs(zmin), zmax + 1e-9 * std::fabs(zmax), k0, k1);
    const std::uint64_t pixels = (f.X1 >= f.X0 && f.Y1 >= f.Y0)
      ? std::uint64_t(f.X1 - f.X0 + 1) * std::uint64_t(f.Y1 - f.Y0 + 1)
      : 0;
    // The exact mode integrates a cell between two sample planes too: it counts as one depth.
    const std::uint64_t depths = k1 >= k0 ? std::uint64_t(k1 - k0 + 1)
      : (this->Exact && zmax >= l.Near && zmin <= l.Near + l.Step * l.SamplesPerRay) ? 1
                                                                                    : 0;
    const std::uint64_t estimate = pixels * depths;
    this->Footprints[tet] = f;
    this->Estimates[tet] = float(estimate);
    if (this->Nearest)
      this->Nearest[tet] = DepthRoundedDown(zmin);
    if (estimate == 0)
      this->Classes[tet] = CellClass::Culled;
    else
      this->Classes[tet] = double(estimate) < this->Threshold ? CellClass::Small : CellClass::Large;
  }

  /// A cell culled before its footprint was found: no pixels, no samples.
  void Cull(std::size_t tet) const
  {
    this->Footprints[tet] = CellFootprint{ 0, -1, 0, -1 };
    this->Estimates[tet] = 0.f;
    if (this->Nearest)
      this->Nearest[tet] = HUGE_VALF;
    this->Classes[tet] = CellClass::Culled;
  }

  TetMesh Mesh;
  const SampleLattice& Lattice;
  const TransferFunctionTable& Table;
  double Threshold;
  CellFootprint* Footprints;
  CellClass* Classes;
  float* Estimates;
  bool Exact; ///< the integration mode is exact: no cell is culled for missing every plane
  /// Set when a cell fails one of TetMesh::Validate's checks (its point ids, its points'
  /// coordinates, its scalars), or a projected point's coordinates are not finite.
  std::atomic<bool>* Invalid;
  /// Optional: each point's projection (x and y in pixels, view depth), as
  /// SampleLattice::Project gives it, three doubles a point. A vertex is shared by many cells, so
  /// projecting each point once costs less than projecting every cell's four vertices; the
  /// footprints and estimates are the same either way.
  const double* Projected = nullptr;
  /// Optional: each cell's nearest vertex depth, DepthRoundedDown (for early ray termination).
  /// The projection's depth is the view depth Dot(p - Eye, Forward) either way.
  float* Nearest = nullptr;
};

} // namespace worklet
} // namespace hvr

#include "device/Device.h"

#include <vector>

namespace hvr
{

struct CellAssessment
{
  device::UninitializedVector<CellFootprint> Footprints;
  device::UninitializedVector<CellClass> Classes;
  device::UninitializedVector<float> Estimates; ///< estimated samples of each cell
  /// The view depth of each cell's nearest vertex, DepthRoundedDown; filled only when asked for
  /// (early ray termination orders the cells by it), empty otherwise.
  device::UninitializedVector<float> NearestDepths;
  std::uint64_t SmallCells = 0, LargeCells = 0, CulledCells = 0;

  /// Ids of the cells of one class, in id order (count, scan, fill).
  std::vector<std::uint32_t> Select(const device::Invoker& invoker, CellClass which) const;

  /// The small and the large cells' ids, each in id order, and their counts; with classify,
  /// the cells that are not culled are first classed again, small below threshold and large at
  /// or above. One stable counting scatter on the two classes (Invoker::ScatterByBucket): a pass
  /// that classes and counts, and one that fills. frontToBack (early ray termination in the
  /// sampled mode, the assessment holding NearestDepths): the small cells come instead in the
  /// order FrontToBack gives them (SampleCells.h), by FrontIndex on that lattice, ties in id order, from
  /// the same scatter on the small cells' front indices (the large cells stay in id order).
  void ListSmallAndLarge(const device::Invoker& invoker, bool classify, double threshold,
    std::vector<std::uint32_t>& small, std::vector<std::uint32_t>& large,
    const SampleLattice* frontToBack = nullptr);
};

/// Runs AssessCells over every tetrahedron of the mesh. It validates the mesh as it reads it:
/// throws TetMesh::Validate's error when the mesh fails it.
/// exact: for the exact integration mode (AssessCells::Exact). nearestDepths: also fill
/// CellAssessment::NearestDepths.
CellAssessment AssessAllCells(const device::Invoker& invoker, const TetMesh& mesh,
  const SampleLattice& lattice, const TransferFunctionTable& table, double threshold,
  bool exact = false, bool nearestDepths = false);

} // namespace hvr
