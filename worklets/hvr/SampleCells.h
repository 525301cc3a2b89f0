// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Cell sampling: writes the scalar at every lattice sample a tetrahedron owns, for the pixels of
// one image tile, into that tile's sample buffer.
//
// Along the ray P(s) = Eye + s D of a pixel the barycentric coordinates of the tetrahedron are
// affine in the view depth s, l_i(s) = a_i + s b_i, and so is the linearly interpolated scalar,
// f(s) = sum_i l_i(s) f_i. A sample at depth s belongs to the tetrahedron when every l_i(s) >= 0.
//
// Ownership is exact, so a sample on a face, an edge or a vertex shared by several cells goes to
// exactly one of them. Where some l_i is within rounding of zero the sign is decided again with
// an orientation test on the face opposite vertex i, evaluated with the face's vertices in
// lexicographic coordinate order: both cells that share the face then compute the very same
// number, with opposite meaning. A point exactly on the face is pushed off it by the symbolic
// perturbation P + (e, e^2, e^3) (simulation of simplicity), which every face sees alike, so the
// perturbed point lies in exactly one cell. Coordinates rather than point ids fix the order so
// that two ranks holding the two sides of a face with different local ids still agree.

#include "PixelWindow.h"
#include "SampleLattice.h"
#include "Shading.h"
#include "TetMesh.h"
#include "TileSampleBuffer.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace hvr
{

namespace worklet
{

/// Sign of the orientation of p against the face (a, b, c) in canonical order, with the
/// symbolic perturbation deciding the exact zero. Returns +1 or -1 (0 for a degenerate face).
inline int CanonicalFaceSide(Vec3 a, Vec3 b, Vec3 c, const Vec3& p, const Vec3& opposite)
{
  if (LexicographicLess(b, a))
    std::swap(a, b);
  if (LexicographicLess(c, b))
    std::swap(b, c);
  if (LexicographicLess(b, a))
    std::swap(a, b);
  const Vec3 n = Cross(b - a, c - a);
  const double side = Dot(n, opposite - a);
  double o = Dot(n, p - a);
  if (o == 0.0)
    o = n.X != 0.0 ? n.X : (n.Y != 0.0 ? n.Y : n.Z);
  if (o == 0.0 || side == 0.0)
    return 0;
  return (o > 0.0) == (side > 0.0) ? 1 : -1;
}

/// The affine frame of tetrahedron tet seen from eye: its vertices v, scalars f, barycentric
/// gradients g (rows of the inverse of [v1 - v0, v2 - v0, v3 - v0], g0 = -(g1 + g2 + g3)) and
/// barycentric coordinates of the eye a_i = l_i(Eye), so that along the ray Eye + s D,
/// l_i(s) = a_i + s (g_i . D). False for a flat (or non-finite) tetrahedron, which has no frame.
inline bool TetrahedronFrame(
  const TetMesh& mesh, std::size_t tet, const Vec3& eye, Vec3 v[4], float f[4], Vec3 g[4],
  double a[4])
{
  const std::int64_t* c = mesh.Connectivity + 4 * tet;
  for (int i = 0; i < 4; ++i)
    v[i] = mesh.Point(c[i]);
  mesh.TetScalars(tet, f);
  const Vec3 e1 = v[1] - v[0], e2 = v[2] - v[0], e3 = v[3] - v[0];
  const Vec3 c23 = Cross(e2, e3), c31 = Cross(e3, e1), c12 = Cross(e1, e2);
  const double det = Dot(e1, c23);
  if (det == 0.0 || !std::isfinite(det))
    return false;
  const double inv = 1.0 / det;
  g[1] = inv * c23;
  g[2] = inv * c31;
  g[3] = inv * c12;
  g[0] = { -(g[1].X + g[2].X + g[3].X), -(g[1].Y + g[2].Y + g[3].Y),
    -(g[1].Z + g[2].Z + g[3].Z) };
  // a[i] = l_i(Eye) = g_i . (Eye - v_j) for a vertex v_j where l_i vanishes.
  for (int i = 0; i < 4; ++i)
    a[i] = Dot(g[i], eye - v[i == 0 ? 1 : 0]);
  return true;
}

struct SampleCells
{
  SampleCells(const TetMesh& mesh, const SampleLattice& lattice, const PixelWindow& tile,
    TileSampleBuffer& buffer)
    : Mesh(mesh)
    , Lattice(lattice)
    , Tile(tile)
    , Buffer(buffer)
  {
  }

  /// Samples tetrahedron tet over the pixels of the tile inside [x0, x1] x [y0, y1] (its
  /// footprint). Returns the number of samples written.
  std::uint64_t operator()(std::size_t tet, int x0, int x1, int y0, int y1) const
  {
    return this->Sample<true>(tet, x0, x1, y0, y1);
  }

  /// operator() with shading (Effects::Shading): also writes, for every sample, the index of its
  /// cell-pixel pair in the buffer's Records (ShadingIndex), and appends a record with the
  /// cell's normal for every pair that wrote a sample. The buffer must be PrepareShading'd.
  std::uint64_t Shaded(std::size_t tet, int x0, int x1, int y0, int y1) const
  {
    return this->Sample<true, true>(tet, x0, x1, y0, y1);
  }

  /// operator() with Interpolate true. With Interpolate false it does the lattice search alone
  /// (the ray-interval bounds, the depth index ranges and the ownership tests) and writes no
  /// value but the First and Last of each pixel, so that hvr-bench-core can time the search and
  /// the interpolation apart on the same cells; the renderer never uses it. Shade: see Shaded
  /// (a template argument, so that the unshaded pass runs the code it ran before shading).
  template <bool Interpolate, bool Shade = false>
  std::uint64_t Sample(std::size_t tet, int x0, int x1, int y0, int y1) const
  {
    const SampleLattice& l = this->Lattice;
    Vec3 v[4], g[4];
    float f[4];
    double a[4];
    if (!TetrahedronFrame(this->Mesh, tet, l.Eye, v, f, g, a))
      return 0; // a flat tetrahedron owns no volume, hence no sample
    ShadingRecord record{};
    if (Shade)
      CellNormal(f, g, record.Normal);

    x0 = std::max(x0, this->Tile.X0);
    x1 = std::min(x1, this->Tile.X1 - 1);
    y0 = std::max(y0, this->Tile.Y0);
    y1 = std::min(y1, this->Tile.Y1 - 1);
    const int spr = l.SamplesPerRay;
    const double farthest = std::fabs(l.Depth(spr - 1));
    const int tileWidth = this->Tile.Width();
    std::uint64_t written = 0;
    for (int y = y0; y <= y1; ++y)
    {
      for (int x = x0; x <= x1; ++x)
      {
        const Vec3 d = l.RayDirection(x, y);
        double b[4];
        // [enter, leave]: where every l_i >= -tolerance, the candidates. [inner0, inner1]: where
        // every l_i exceeds the largest tolerance Owns could use on this ray, so a sample
        // strictly inside needs no test (Owns would say yes without its exact path).
        double enter = -HUGE_VAL, leave = HUGE_VAL, inner0 = -HUGE_VAL, inner1 = HUGE_VAL;
        for (int i = 0; i < 4; ++i)
        {
          b[i] = Dot(g[i], d);
          const double tolerance = 1e-9 * (1.0 + std::fabs(a[i]));
          const double strict = 1e-9 * (1.0 + std::fabs(a[i]) + std::fabs(farthest * b[i]));
          // l_i(s) >= t bounds s from below where b_i > 0, from above where b_i < 0. (Inline
          // comparisons rather than std::fmax, which is a library call; none of these is NaN.)
          if (b[i] > 0.0)
          {
            const double r = 1.0 / b[i];
            const double from = -(a[i] + tolerance) * r, innerFrom = (strict - a[i]) * r;
            enter = from > enter ? from : enter;
            inner0 = innerFrom > inner0 ? innerFrom : inner0;
          }
          else if (b[i] < 0.0)
          {
            const double r = 1.0 / b[i];
            const double to = -(a[i] + tolerance) * r, innerTo = (strict - a[i]) * r;
            leave = to < leave ? to : leave;
            inner1 = innerTo < inner1 ? innerTo : inner1;
          }
          else
          {
            if (a[i] < -tolerance)
              enter = HUGE_VAL; // parallel to the face, outside it
            if (!(a[i] > strict))
              inner0 = HUGE_VAL;
          }
        }
        if (!(enter <= leave))
          continue;
        int k0, k1;
        l.DepthIndexRange(enter, leave, k0, k1);
        if (k0 > k1 + 1)
          continue;
        // One more candidate at each end against rounding in the index arithmetic; Owns decides.
        k0 = std::max(k0 - 1, 0);
        k1 = std::min(k1 + 1, l.LastSample(std::size_t(y) * std::size_t(l.Width) + x));
        const double fa = a[0] * f[0] + a[1] * f[1] + a[2] * f[2] + a[3] * f[3];
        const double fb = b[0] * f[0] + b[1] * f[1] + b[2] * f[2] + b[3] * f[3];
        const int local = (y - this->Tile.Y0) * tileWidth + (x - this->Tile.X0);
        // Early ray termination: nothing from the pixel's stop on.
        if (this->Stops && this->Stops[local] <= k1)
          k1 = this->Stops[local] - 1;
        float* column = &this->Buffer.Values[std::size_t(local) * spr];
        std::int32_t* pair =
          Shade ? &this->Buffer.ShadingIndex[std::size_t(local) * spr] : nullptr;
        const std::int32_t recordIndex = Shade ? std::int32_t(this->Buffer.Records.size()) : 0;
        int first = std::numeric_limits<int>::max(), last = -1;
        int k = k0;
        for (; k <= k1 && !(l.Depth(k) > inner0); ++k)
          if (this->Owns(v, a, b, l.Depth(k), d))
          {
            if (Interpolate)
              column[k] = float(fa + l.Depth(k) * fb);
            if (Shade)
              pair[k] = recordIndex;
            first = std::min(first, k);
            last = k;
            ++written;
          }
        // The samples strictly inside: a prefix of [middle, k1] (depth grows with k), found
        // from the index arithmetic and settled with the same test the loop would make, then
        // filled by a loop without a test, which the compiler vectorises.
        const int middle = k;
        int stop = k1 + 1;
        if (inner1 < HUGE_VAL)
        {
          int from, to;
          l.DepthIndexRange(-HUGE_VAL, inner1, from, to);
          stop = to + 1 < middle ? middle : (to + 1 > k1 + 1 ? k1 + 1 : to + 1);
          while (stop > middle && !(l.Depth(stop - 1) < inner1))
            --stop;
          while (stop <= k1 && l.Depth(stop) < inner1)
            ++stop;
        }
        const double near = l.Near, step = l.Step;
        if (Interpolate)
          for (; k < stop; ++k)
            column[k] = float(fa + (near + (k + 0.5) * step) * fb);
        else
          k = stop > k ? stop : k;
        if (Shade)
          for (int j = middle; j < k; ++j)
            pair[j] = recordIndex;
        if (k > middle)
        {
          first = std::min(first, middle);
          last = k - 1;
          written += std::uint64_t(k - middle);
        }
        for (; k <= k1; ++k)
          if (this->Owns(v, a, b, l.Depth(k), d))
          {
            if (Interpolate)
              column[k] = float(fa + l.Depth(k) * fb);
            if (Shade)
              pair[k] = recordIndex;
            first = std::min(first, k);
            last = k;
            ++written;
          }
        if (last >= 0)
        {
          this->Buffer.First[local] = std::min(this->Buffer.First[local], first);
          this->Buffer.Last[local] = std::max(this->Buffer.Last[local], last);
          if (Shade)
          {
            record.Local = local;
            this->Buffer.Records.push_back(record);
          }
        }
      }
    }
    return written;
  }

  /// Does the tetrahedron own the sample at depth s on ray d?
  bool Owns(const Vec3 v[4], const double a[4], const double b[4], double s, const Vec3& d) const
  {
    bool exact = false;
    for (int i = 0; i < 4; ++i)
    {
      const double lambda = a[i] + s * b[i];
      const double tolerance = 1e-9 * (1.0 + std::fabs(a[i]) + std::fabs(s * b[i]));
      if (lambda < -tolerance)
        return false;
      if (lambda <= tolerance)
        exact = true;
    }
    if (!exact)
      return true;
    const Vec3 p = this->Lattice.SamplePoint(d, s);
    for (int i = 0; i < 4; ++i)
    {
      const double lambda = a[i] + s * b[i];
      const double tolerance = 1e-9 * (1.0 + std::fabs(a[i]) + std::fabs(s * b[i]));
      if (lambda > tolerance)
        continue;
      const Vec3& f0 = v[(i + 1) & 3];
      const Vec3& f1 = v[(i + 2) & 3];
      const Vec3& f2 = v[(i + 3) & 3];
      if (CanonicalFaceSide(f0, f1, f2, p, v[i]) <= 0)
        return false;
    }
    return true;
  }

  TetMesh Mesh;
  const SampleLattice& Lattice;
  PixelWindow Tile;
  TileSampleBuffer& Buffer;
  /// Early ray termination (SampleCells.cxx): for each pixel of the tile, the first depth index
  /// no longer sampled. Null: every ray runs to its last sample.
  const std::int32_t* Stops = nullptr;
};

} // namespace worklet
} // namespace hvr

#include "AssessCells.h"
#include "PartialComposite.h"
#include "TransferFunction.h"
#include "device/Device.h"

#include "Progress.h"

namespace hvr
{

/// Figures of one sampling pass.
struct SamplingCounters
{
  std::uint64_t Samples = 0;
  std::uint64_t PartialComposites = 0;
  double SamplingSeconds = 0;         ///< wall time of the pass spent sampling cells
  double PartialCompositeSeconds = 0; ///< wall time of the pass spent building partials
  /// wall time of the pass spent on early ray termination: ordering the cells and following the
  /// opacity along the rays (0 with it off)
  double EarlyRayTerminationSeconds = 0;
  /// wall time of the pass spent computing each cell-pixel pair's shading factors (0 with
  /// shading off; applying them, a multiply-add a sample, is part of building partials)
  double ShadingSeconds = 0;
};

/// The effects a render may call for. All are off by default, and a pass with all off runs
/// the very code it ran before they existed.
struct Effects
{
  /// Early ray termination: once the opacity a pass has accumulated along a ray passes
  /// 1 - TerminationTransmittance, the pass skips its samples behind that point. Every rank's
  /// cells together are at least as opaque as one pass's own, so the light that is lost is at
  /// most TerminationTransmittance of the pixel's colour and opacity.
  bool EarlyRayTermination = false;
  /// Gradient-based Blinn-Phong shading (Shading.h), in both integration modes. Off
  /// (Shading.Enabled false) by default.
  ShadingParameters Shading;
};

/// Early ray termination stops a ray where the transmittance of the cells already sampled drops
/// below this (the opacity passes 1 - 1e-4).
constexpr double TerminationTransmittance = 1e-4;

/// Side of the square image tiles a thread samples at a time. The tile's sample buffer, the only
/// memory a pass needs beyond its cell lists and its output, is TileSize^2 x SamplesPerRay floats
/// a thread: 1 MB at 1000 samples per ray.
constexpr int TileSize = 16;

/// How a ray's colour is computed: sampled at the lattice's SamplesPerRay planes (the paper's
/// method), or integrated exactly over every cell (IntegrateCells.h).
enum class IntegrationMode
{
  Sampled,
  Exact
};

/// "sampled" or "exact"; throws hvr::Error on anything else.
IntegrationMode ParseIntegrationMode(const std::string& name);

/// Samples the given cells of the mesh over the pixels of window and turns the samples into
/// partial composites (SampleCells then BuildPartialComposites, one tile at a time).
/// footprints is indexed by tetrahedron id. With IntegrationMode::Exact the cells are integrated
/// exactly instead (IntegrateCells.h, one partial composite a segment, counted in Samples),
/// lattice is then the ExactKeyLattice. effects: the effects the render calls for (early ray
/// termination applies to the sampled mode, tile by tile: SampleCells.cxx).
std::vector<PartialComposite> SampleCellsInWindow(const device::Invoker& invoker,
  const TetMesh& mesh, const std::vector<std::uint32_t>& cells, const CellFootprint* footprints,
  const SampleLattice& lattice, const TransferFunctionTable& table, const PixelWindow& window,
  SamplingCounters& counters, const ProgressCallback& progress = nullptr,
  IntegrationMode integration = IntegrationMode::Sampled, const Effects& effects = Effects());

} // namespace hvr
