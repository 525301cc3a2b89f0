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
#include <cstring>
#include <emmintrin.h>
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
    // The four faces side by side in vector lanes: the per-pixel bounds below are then one
    // vector division and a few vector operations instead of four of each (the same operations
    // in the same order on every lane as on a scalar, so the same numbers).
    const Double4 gx = { g[0].X, g[1].X, g[2].X, g[3].X };
    const Double4 gy = { g[0].Y, g[1].Y, g[2].Y, g[3].Y };
    const Double4 gz = { g[0].Z, g[1].Z, g[2].Z, g[3].Z };
    // b_i = g_i . D(x, y) with D = Forward + sx(x) Right + sy(y) Up (SampleLattice::RayDirection)
    // is affine in sx along a row and in sy along a column: b_i = (g_i . Forward + sy g_i . Up)
    // + sx g_i . Right, a multiply-add a face and pixel once the row's part is known. The
    // formula depends on the cell and the pixel alone (not on the tile or the footprint), so
    // every pass, tile and rank that samples the cell at a pixel computes the same b_i.
    const Vec3& forward = l.Forward;
    const Vec3& right = l.Right;
    const Vec3& up = l.Up;
    const Double4 gForward = (gx * forward.X + gy * forward.Y) + gz * forward.Z;
    const Double4 gRight = (gx * right.X + gy * right.Y) + gz * right.Z;
    const Double4 gUp = (gx * up.X + gy * up.Y) + gz * up.Z;
    const Double4 av = { a[0], a[1], a[2], a[3] };
    const Double4 absA = { std::fabs(a[0]), std::fabs(a[1]), std::fabs(a[2]), std::fabs(a[3]) };
    const Double4 one = { 1.0, 1.0, 1.0, 1.0 };
    const Double4 tolerance = 1e-9 * (one + absA);
    const Double4 huge = { HUGE_VAL, HUGE_VAL, HUGE_VAL, HUGE_VAL };
    // What the bounds of every pixel share: 1 + |a_i| and which faces a parallel ray would lie
    // outside of.
    const Double4 onePlusAbsA = one + absA;
    const auto outsideIfParallel = av < -tolerance;
    const double near = l.Near, step = l.Step;
    // The value at the eye, the same for every pixel's ray.
    const double fa = a[0] * f[0] + a[1] * f[1] + a[2] * f[2] + a[3] * f[3];
    // The projected vertices, to clip each row of the footprint to the cell's silhouette
    // before any work per pixel (RowSpan). Only for footprints of more than a few pixels, where
    // it pays for the four projections, and when every vertex lies beyond the lattice's first
    // plane; otherwise each row keeps the footprint's full width.
    double px[4], py[4];
    bool clip = x1 - x0 >= 2 && y1 > y0;
    for (int i = 0; i < 4 && clip; ++i)
    {
      double depth;
      l.Project(v[i], px[i], py[i], depth);
      clip = depth >= l.Near && std::isfinite(px[i]) && std::isfinite(py[i]);
    }
    const Silhouette hull = clip ? Silhouette(px, py) : Silhouette();
    std::uint64_t written = 0;
    for (int y = y0; y <= y1; ++y)
    {
      int rx0 = x0, rx1 = x1;
      if (clip)
        RowSpan(hull, y, rx0, rx1);
      const double sy = ((y + 0.5) * l.TwoOverHeight - 1.0) * l.TanHalfHeight;
      const Double4 rowB = gForward + sy * gUp;
      for (int x = rx0; x <= rx1; ++x)
      {
        const double sx = ((x + 0.5) * l.TwoOverWidth - 1.0) * l.TanHalfWidth;
        // [enter, leave]: where every l_i >= -1.01 strict_i, the candidates: no depth outside it
        // is owned (below). [inner0, inner1]: where every l_i exceeds strict_i, the largest
        // tolerance Owns could use on this ray, so a sample strictly inside needs no test (Owns
        // would say yes without its exact path). l_i(s) >= t bounds s from below where b_i > 0,
        // from above where b_i < 0; where b_i = 0 the ray is parallel to the face, and outside
        // it when a_i < -tolerance.
        //
        // Why no owned depth lies outside [enter, leave]: Owns accepts s only where every
        // computed a_i + s b_i >= -tol_i(s), tol_i(s) = 1e-9 (1 + |a_i| + |s b_i|), so the exact
        // a_i + s b_i >= -(1 + 1e-6) tol_i(s) (the roundings are below 1e-15 (|a_i| + |s b_i|)),
        // and tol_i(s) <= strict_i up to its rounding, since every lattice depth has |s| <=
        // farthest. The 1 % more of strict_i is far above these and the roundings of the bound
        // (a few ulp of (|a_i| + 1.01 strict_i) / |b_i|), so the computed bound lies on the loose
        // side of the exact one: a depth outside [enter, leave] is never owned.
        const Double4 bv = rowB + sx * gRight;
        const Double4 absFarB = { std::fabs(farthest * bv[0]), std::fabs(farthest * bv[1]),
          std::fabs(farthest * bv[2]), std::fabs(farthest * bv[3]) };
        const Double4 strict = 1e-9 * (onePlusAbsA + absFarB);
        const Double4 r = one / bv;
        const Double4 from = (-1.01 * strict - av) * r, innerFrom = (strict - av) * r;
        const auto rising = bv > 0.0, falling = bv < 0.0;
        double enter = Max4(rising ? from : -huge), leave = Min4(falling ? from : huge);
        double inner0 = Max4(rising ? innerFrom : -huge);
        const double inner1 = Min4(falling ? innerFrom : huge);
        // A ray parallel to a face (b_i exactly 0) is outside it where a_i < -tolerance_i, and
        // not strictly inside it where a_i <= strict_i: rare, so tested once for all faces.
        const auto parallel = bv == 0.0;
        if (Any(parallel))
        {
          if (Any(parallel & outsideIfParallel))
            enter = HUGE_VAL;
          if (Any(parallel & !(av > strict)))
            inner0 = HUGE_VAL;
        }
        const double b[4] = { bv[0], bv[1], bv[2], bv[3] };
        if (!(enter <= leave))
          continue;
        int k0, k1;
        l.DepthIndexRange(enter, leave, k0, k1);
        // One more candidate at each end against rounding in the index arithmetic, then each
        // end settled against [enter, leave] with the very depths Owns would be given: a depth
        // outside is not owned, and most pixels of a small cell lie between two lattice depths
        // and keep no candidate at all, with no Owns. (The index arithmetic is off by at most
        // one, so two steps at each end settle it; a candidate left over is Owns' to decide.)
        k0 = std::max(k0 - 1, 0);
        k1 = std::min(k1 + 1, l.LastSample(std::size_t(y) * std::size_t(l.Width) + x));
        k0 += l.Depth(k0) < enter;
        k0 += l.Depth(k0) < enter;
        k1 -= l.Depth(k1) > leave;
        k1 -= l.Depth(k1) > leave;
        if (k0 > k1)
          continue;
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
        // A candidate near the interval's ends: Owns decides it.
        const auto candidate = [&](int j) {
          if (this->Owns(v, av, bv, absA, l.Depth(j), x, y))
          {
            if (Interpolate)
              column[j] = float(fa + l.Depth(j) * fb);
            if (Shade)
              pair[j] = recordIndex;
            first = std::min(first, j);
            last = j;
            ++written;
          }
        };
        for (; k <= k1 && !(l.Depth(k) > inner0); ++k)
          candidate(k);
        // The samples strictly inside: a prefix of [middle, k1] (depth grows with k), found
        // from the index arithmetic and settled with the same test the loop would make, then
        // filled without a test: up to 8 by one masked vector write (FillShort), more by a
        // loop the compiler vectorises.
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
        if (Interpolate && stop - k <= 8 && k + 8 <= spr)
          FillShort(column, k, stop - k, fa, fb, near, step);
        else if (Interpolate)
          for (int j = k; j < stop; ++j)
            column[j] = float(fa + (near + (j + 0.5) * step) * fb);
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
          candidate(k);
        // With no sample, first and last leave First and Last as they are: no branch on it.
        this->Buffer.First[local] = std::min(this->Buffer.First[local], first);
        this->Buffer.Last[local] = std::max(this->Buffer.Last[local], last);
        if (Shade && last >= 0)
        {
          record.Local = local;
          this->Buffer.Records.push_back(record);
        }
      }
    }
    return written;
  }

  /// Four doubles in one vector (GCC's vector extension, which Clang accepts too).
  using Double4 = double __attribute__((vector_size(32)));
  using Long4 = std::int64_t __attribute__((vector_size(32)));
  using Float8 = float __attribute__((vector_size(32)));
  using Int8 = std::int32_t __attribute__((vector_size(32)));

  /// column[k + j] = float(fa + (near + (k + j + 0.5) step) fb) for 0 <= j < n (n <= 8, k + 8
  /// within the column): the fill loop's numbers (k + j + 0.5 is exact either way), written
  /// through a mask with one read and one write of 8 floats and no branch on n, where the loop's
  /// exit after a handful of samples was mispredicted pixel after pixel.
  static void FillShort(
    float* column, int k, int n, double fa, double fb, double near, double step)
  {
    const double base = double(k);
    const Double4 low = (base + Double4{ 0.5, 1.5, 2.5, 3.5 }) * step + near;
    const Double4 high = (base + Double4{ 4.5, 5.5, 6.5, 7.5 }) * step + near;
    using Float4 = float __attribute__((vector_size(16)));
    const Float4 lowValues = __builtin_convertvector(fa + low * fb, Float4);
    const Float4 highValues = __builtin_convertvector(fa + high * fb, Float4);
    const Float8 values = __builtin_shufflevector(lowValues, highValues, 0, 1, 2, 3, 4, 5, 6, 7);
    Float8 old;
    std::memcpy(&old, column + k, sizeof old);
    const Int8 lanes = { 0, 1, 2, 3, 4, 5, 6, 7 };
    const Float8 merged = lanes < n ? values : old;
    std::memcpy(column + k, &merged, sizeof merged);
  }

  /// Is any lane of the comparison mask m set? Two SSE2 sign-bit masks (movmskpd, in both the
  /// AVX2 and the baseline build), where testing the four lanes one by one moved each to a
  /// general register.
  static bool Any(const Long4& m)
  {
    __m128d low, high;
    std::memcpy(&low, &m, sizeof low);
    std::memcpy(&high, reinterpret_cast<const char*>(&m) + sizeof low, sizeof high);
    return (_mm_movemask_pd(low) | _mm_movemask_pd(high)) != 0;
  }
  static double Max4(const Double4& v)
  {
    const double p = v[0] > v[1] ? v[0] : v[1], q = v[2] > v[3] ? v[2] : v[3];
    return p > q ? p : q;
  }
  static double Min4(const Double4& v)
  {
    const double p = v[0] < v[1] ? v[0] : v[1], q = v[2] < v[3] ? v[2] : v[3];
    return p < q ? p : q;
  }

  /// The projected tetrahedron, as RowSpan reads it: the four vertices (px, py) in the lanes of
  /// VertexX and VertexY, and the six segments between them, from point i to point j, in two
  /// vectors of four lanes (the last two lanes of the second hold a segment that crosses no
  /// line): their ends' y, the x of the first end and dx / dy. dx / dy is computed once a cell
  /// rather than once a row and line.
  struct Silhouette
  {
    Double4 VertexX, VertexY;
    Double4 FromX[2], FromY[2], ToY[2], Slope[2];

    Silhouette() = default;
    Silhouette(const double px[4], const double py[4])
    {
      static constexpr int From[8] = { 0, 0, 0, 1, 1, 2, 0, 0 };
      static constexpr int To[8] = { 1, 2, 3, 2, 3, 3, 0, 0 };
      for (int i = 0; i < 4; ++i)
      {
        this->VertexX[i] = px[i];
        this->VertexY[i] = py[i];
      }
      for (int e = 0; e < 8; ++e)
      {
        const int i = From[e], j = To[e], v = e / 4, lane = e % 4;
        const bool segment = e < 6;
        this->FromX[v][lane] = px[i];
        this->FromY[v][lane] = segment ? py[i] : std::numeric_limits<double>::quiet_NaN();
        this->ToY[v][lane] = segment ? py[j] : std::numeric_limits<double>::quiet_NaN();
        this->Slope[v][lane] =
          segment && py[j] != py[i] ? (px[j] - px[i]) / (py[j] - py[i]) : 0.0;
      }
    }
  };

  /// The pixels [x0, x1] of row y, narrowed to those within a margin of the silhouette of the
  /// tetrahedron whose vertices project to (px, py): the convex hull of the four points. A pixel
  /// is kept when its centre lies within Margin (in both x and y) of the hull, that is when x
  /// lies within Margin of the x-extent of the hull's part in the band [y - Margin, y + Margin]:
  /// the hull's vertices in the band and the crossings of its edges (among the six segments
  /// between the points) with the band's two lines. A row that misses the hull gets x0 > x1.
  /// Any sample the cell owns lies geometrically in the cell (Owns decides exactly), so its
  /// pixel lies in the silhouette up to the rounding of the projection, far below Margin: the
  /// pixels left out own no sample, and the sample set is the one the whole row gives. The
  /// extent is the minimum and maximum of the same numbers in any order, computed for all the
  /// points and segments at once in vector lanes, with no branch.
  static void RowSpan(const Silhouette& hull, int y, int& x0, int& x1)
  {
    const double low = y - Margin, high = y + Margin;
    const Double4 huge = { HUGE_VAL, HUGE_VAL, HUGE_VAL, HUGE_VAL };
    const auto inBand = (hull.VertexY >= low) & (hull.VertexY <= high);
    Double4 xmin = inBand ? hull.VertexX : huge;
    Double4 xmax = inBand ? hull.VertexX : -huge;
    for (int v = 0; v < 2; ++v)
      for (const double line : { low, high })
      {
        const Double4 x = hull.FromX[v] + (line - hull.FromY[v]) * hull.Slope[v];
        const auto crosses = ((hull.FromY[v] < line) & (hull.ToY[v] > line)) |
          ((hull.FromY[v] > line) & (hull.ToY[v] < line));
        const Double4 lower = crosses ? x : huge, upper = crosses ? x : -huge;
        xmin = lower < xmin ? lower : xmin;
        xmax = upper > xmax ? upper : xmax;
      }
    const double left = Min4(xmin), right = Max4(xmax);
    if (!(left <= right))
    {
      x1 = x0 - 1;
      return;
    }
    x0 = std::max(x0, CeilClamped(left - Margin, x0, x1 + 1));
    x1 = std::min(x1, FloorClamped(right + Margin, x0 - 1, x1));
  }

  /// RowSpan's margin in pixels: a thousand times the footprint's (AssessCells.h), which the
  /// sampling already relies on at the footprint's edges.
  static constexpr double Margin = 1e-3;

  /// Does the tetrahedron own the sample at depth s on the ray of pixel (x, y)? a, b: the four
  /// a_i and b_i, absA the |a_i|. The first test runs on the four lanes at once, with the same
  /// operations on each as on a scalar; the exact path alone needs the ray direction.
  bool Owns(const Vec3 v[4], const Double4& av, const Double4& bv, const Double4& absA, double s,
    int x, int y) const
  {
    const Double4 sb = s * bv;
    const Double4 lambda = av + sb;
    const Double4 absSb = { std::fabs(sb[0]), std::fabs(sb[1]), std::fabs(sb[2]),
      std::fabs(sb[3]) };
    const Double4 tol = 1e-9 * ((1.0 + absA) + absSb);
    const auto out = lambda < -tol, near = lambda <= tol;
    if (Any(out))
      return false;
    if (!Any(near))
      return true;
    const double a[4] = { av[0], av[1], av[2], av[3] };
    const double b[4] = { bv[0], bv[1], bv[2], bv[3] };
    const Vec3 p = this->Lattice.SamplePoint(this->Lattice.RayDirection(x, y), s);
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
  /// With early ray termination in the sampled mode: each rank first culls its cells hidden
  /// behind an opaque front of its own cells (CullOccluded.h), within the same bound. Off by
  /// default: on the built-in head the pass costs about what it saves (docs/accuracy.md).
  bool OcclusionCulling = false;
  /// Gradient-based Blinn-Phong shading (Shading.h), in both integration modes. Off
  /// (Shading.Enabled false) by default.
  ShadingParameters Shading;
};

/// Early ray termination stops a ray where the transmittance of the cells already sampled drops
/// below this (the opacity passes 1 - 1e-4).
constexpr double TerminationTransmittance = 1e-4;

/// Early ray termination on demand: false when no ray of the lattice can reach opacity
/// 1 - TerminationTransmittance, so that termination would stop none and cost time for nothing.
/// The bound: the table's largest extinction (its most negative log2(1 - opacity) a unit
/// distance, which neither the lookup's interpolation nor the exact mode's linear pieces exceed)
/// over the longest stretch of a ray inside the lattice's depth range (SamplesPerRay x Step at
/// the image's corner rays, which are the longest), in units of the table's unit distance.
/// In both integration modes a ray's log2 transmittance is at least that product.
bool SomeRayCanTerminate(const SampleLattice& lattice, const TransferFunctionTable& table);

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

/// Early ray termination: the depth index in front of a cell whose nearest vertex lies at view
/// depth nearest (DepthRoundedDown). Sampled: the last sample in front of that depth (one index
/// of margin against the sampling's rounding tolerance), so the cell owns no sample at or in
/// front of it but for that margin. Exact (lattice is then the ExactKeyLattice): the key
/// interval in front of the one holding that depth, in front of which none of the cell's
/// segments starts. In [-1, SamplesPerRay - 1], and never smaller for a farther nearest depth:
/// cells in the order of this index are front to back as the tiles need them (SampleCells.cxx).
int FrontIndex(const SampleLattice& lattice, IntegrationMode integration, double nearest);

/// Early ray termination: the cells front to back by FrontIndex of the depth of their nearest
/// vertex (a stable sort, so ties keep their order; one counting pass over the depth indices).
/// known: that depth of every cell, indexed by tetrahedron id, as the assessment found it
/// (CellAssessment::NearestDepths); null: it is computed here, into nearest. Binned in this
/// order, every tile's cells are front to back.
std::vector<std::uint32_t> FrontToBack(const device::Invoker& invoker, const TetMesh& mesh,
  const std::vector<std::uint32_t>& cells, const SampleLattice& lattice,
  IntegrationMode integration, const float* known, std::vector<float>& nearest);

/// Samples the given cells of the mesh over the pixels of window and turns the samples into
/// partial composites (SampleCells then BuildPartialComposites, one tile at a time).
/// footprints is indexed by tetrahedron id. With IntegrationMode::Exact the cells are integrated
/// exactly instead (IntegrateCells.h, one partial composite a segment, counted in Samples),
/// lattice is then the ExactKeyLattice. effects: the effects the render calls for (early ray
/// termination works tile by tile, in both modes: SampleCells.cxx). nearestDepths: for early
/// ray termination, the assessment's CellAssessment::NearestDepths, indexed by tetrahedron id, so
/// that the cells' points are not read again to order them; null: they are computed here.
/// frontToBack: the cells come in FrontToBack's order already (CellAssessment::ListSmallAndLarge
/// listed them so, from nearestDepths), and early ray termination bins them as they come.
std::vector<PartialComposite> SampleCellsInWindow(const device::Invoker& invoker,
  const TetMesh& mesh, const std::vector<std::uint32_t>& cells, const CellFootprint* footprints,
  const SampleLattice& lattice, const TransferFunctionTable& table, const PixelWindow& window,
  SamplingCounters& counters, const ProgressCallback& progress = nullptr,
  IntegrationMode integration = IntegrationMode::Sampled, const Effects& effects = Effects(),
  const float* nearestDepths = nullptr, bool frontToBack = false);

} // namespace hvr
