// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Exact per-cell integration (the integration mode "exact"): instead of sampling, every ray
// segment through a tetrahedron is integrated exactly and becomes one partial composite.
//
// The segment. Along the ray Eye + s D the barycentric coordinates are l_i(s) = a_i + s b_i
// (SampleCells.h), so the ray is inside the cell for s in [max over b_i > 0 of -a_i / b_i,
// min over b_i < 0 of -a_i / b_i], clipped to the lattice's depth range [Near, Far] (the range
// the sampled mode samples and hvr-reference integrates). Two cells sharing a face compute the
// crossing depth from their own coordinates, so the segments meet to rounding. A ray that lies
// in a face (l_i within rounding of zero along the whole ray) would otherwise be counted by both
// cells that share the face: it goes to the one cell on whose side the eye lies under the
// canonical face orientation and its symbolic perturbation (CanonicalFaceSide, SampleCells.h),
// which both cells evaluate with the same numbers.
//
// The integral. The scalar is linear along the segment, so is its table position
// (TransferFunctionTable::ExactPosition), and the renderer's transfer function is linear in
// colour c and in q = log2(1 - a) between table entries (constant beyond the ends). The segment
// splits at the entries it crosses into pieces on which c and the extinction
// tau = -ln(2) q / UnitDistance are linear in the world distance x. On a piece of length h,
//   D(x) = tau0 x + (tau1 - tau0) x^2 / (2 h),   transmittance e^-D(h) = e^-(tau0 + tau1) h / 2,
// and, integrating by parts (tau e^-D = -(e^-D)'), the emitted premultiplied colour is
//   integral of c tau e^-D = c0 - c1 e^-D(h) + (c1 - c0) M,   M = (1/h) integral of e^-D,
// exact but for M, which is Gauss-Legendre quadrature (relative error about 1e-9, below float
// rounding; see IntegratePiece), up to the depth where D reaches 40
// (e^-40 = 4e-18 of the light is left beyond it). Pieces are composited front to back with
// equation (1). The table itself is the sampled mode's: the difference between the table and
// the transfer function's definition is measured in docs/accuracy.md (RMSE below 3e-4 of 1/255).
//
// Keys and order. The segment's partial composite carries Start and End = the global indices of
// the depth intervals [Near + k Step, Near + (k + 1) Step) of the key lattice (ExactKeyLattice)
// that hold its entry and its exit. Segments of one ray are disjoint, so ordering by (Start,
// End) is front to back except between segments that both start and end in one interval; the
// key lattice is as fine as 32-bit indices allow (65535 intervals a ray at 256 x 256), so such
// ties are segments shorter than 1/65535 of the depth range, and among them the order is made
// deterministic by their values (SortPartialComposites with exact ties), the same for every
// rank count, mode and device. Misordering two segments of opacities a1, a2 changes the pixel by
// at most a1 a2 times their colour difference.

#include "PartialComposite.h"
#include "PixelWindow.h"
#include "SampleCells.h"
#include "SampleLattice.h"
#include "TransferFunction.h"

#include <cmath>
#include <cstdint>
#include <vector>

namespace hvr
{

/// The lattice whose depth intervals key the exact mode's partial composites: the same rays and
/// depth range, with as many intervals as 32-bit global indices allow (at most 2^24), so the
/// exact image does not depend on the sampled lattice's SamplesPerRay.
inline SampleLattice ExactKeyLattice(const SampleLattice& lattice)
{
  SampleLattice keys = lattice;
  const double pixels = double(lattice.PixelCount());
  const double most = std::floor(4294967295.0 / (pixels > 1 ? pixels : 1));
  keys.SamplesPerRay = int(most < 16777216.0 ? most : 16777216.0);
  const double range = lattice.Step * lattice.SamplesPerRay;
  keys.Step = range / keys.SamplesPerRay;
  keys.InverseStep = 1.0 / keys.Step;
  return keys;
}

namespace worklet
{

struct IntegrateCells
{
  /// keys: the ExactKeyLattice.
  IntegrateCells(const TetMesh& mesh, const SampleLattice& keys, const TransferFunctionTable& table,
    const PixelWindow& tile, std::vector<PartialComposite>& out)
    : Mesh(mesh)
    , Keys(keys)
    , Table(table)
    , Tile(tile)
    , Out(out)
  {
  }

  /// Integrates tetrahedron tet along the rays of the tile's pixels inside [x0, x1] x [y0, y1]
  /// and appends one partial composite a segment. Returns the number of segments.
  std::uint64_t operator()(std::size_t tet, int x0, int x1, int y0, int y1) const
  {
    const SampleLattice& l = this->Keys;
    Vec3 v[4], g[4];
    float f[4];
    double a[4];
    if (!TetrahedronFrame(this->Mesh, tet, l.Eye, v, f, g, a))
      return 0; // a flat tetrahedron has no volume to integrate
    x0 = std::max(x0, this->Tile.X0);
    x1 = std::min(x1, this->Tile.X1 - 1);
    y0 = std::max(y0, this->Tile.Y0);
    y1 = std::min(y1, this->Tile.Y1 - 1);
    const double near = l.Near, far = l.Near + l.Step * l.SamplesPerRay;
    // Whether the ray lies in face i is decided once a cell, at the eye: both cells sharing the
    // face compute the same canonical orientation.
    int eyeSide[4];
    for (int i = 0; i < 4; ++i)
      eyeSide[i] = 2; // not evaluated yet
    std::uint64_t segments = 0;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
      {
        const Vec3 d = l.RayDirection(x, y);
        double enter = near, leave = far;
        bool inside = true;
        for (int i = 0; i < 4 && inside; ++i)
        {
          const double b = Dot(g[i], d);
          const double tolerance = 1e-9 * (1.0 + std::fabs(a[i]));
          if (std::fabs(a[i]) <= tolerance && std::fabs(b) * far <= tolerance)
          {
            if (eyeSide[i] == 2)
              eyeSide[i] = CanonicalFaceSide(
                v[(i + 1) & 3], v[(i + 2) & 3], v[(i + 3) & 3], l.Eye, v[i]);
            inside = eyeSide[i] > 0;
          }
          else if (b > 0.0)
            enter = Max(enter, -a[i] / b);
          else if (b < 0.0)
            leave = Min(leave, -a[i] / b);
          else
            inside = a[i] >= 0.0;
        }
        if (!inside || !(enter < leave))
          continue;
        // Early ray termination: no segment that starts at or behind the pixel's stop.
        const int local = (y - this->Tile.Y0) * this->Tile.Width() + (x - this->Tile.X0);
        if (this->Stops && IntervalOf(enter) >= this->Stops[local])
          continue;
        const double fa = a[0] * f[0] + a[1] * f[1] + a[2] * f[2] + a[3] * f[3];
        double fb = 0.0;
        for (int i = 0; i < 4; ++i)
          fb += Dot(g[i], d) * f[i];
        PartialComposite p;
        if (!this->Integrate(fa + enter * fb, fa + leave * fb, (leave - enter) * Length(d), p))
          continue;
        const std::size_t pixel = std::size_t(y) * l.Width + x;
        p.Start = l.GlobalIndex(pixel, IntervalOf(enter));
        p.End = l.GlobalIndex(pixel, IntervalOf(leave));
        this->Out.push_back(p);
        if (this->Records)
        {
          ShadingRecord record;
          CellNormal(f, g, record.Normal);
          record.Local = (y - this->Tile.Y0) * this->Tile.Width() + (x - this->Tile.X0);
          this->Records->push_back(record);
        }
        ++segments;
      }
    return segments;
  }

  /// The key interval holding depth s (SampleLattice: sample k sits in the middle of interval k).
  int IntervalOf(double s) const
  {
    return FloorClamped((s - this->Keys.Near) * this->Keys.InverseStep, 0,
      this->Keys.SamplesPerRay - 1);
  }

  /// The segment on which the scalar goes linearly from f0 to f1 over world length length, into
  /// p's colour and opacity. False when it is fully transparent.
  bool Integrate(double f0, double f1, double length, PartialComposite& p) const
  {
    constexpr int last = TransferFunctionTable::TableSize - 1;
    const double p0 = this->Table.ExactPosition(f0), p1 = this->Table.ExactPosition(f1);
    const double span = p1 - p0;
    double colour[3] = { 0, 0, 0 };
    double transmittance = 1.0;
    // The pieces run between the table entries (integer positions in [0, last]) strictly
    // between p0 and p1, in the order the ray meets them.
    auto piece = [&](double ua, double ub) {
      const double h = span != 0.0 ? std::fabs((ub - ua) / span) * length : length;
      this->IntegratePiece(Clamp(ua), Clamp(ub), h, transmittance, colour);
    };
    double ua = p0;
    if (span > 0.0)
    {
      const int to = FloorClamped(std::ceil(p1) - 1.0, -1, last);
      for (int k = CeilClamped(std::floor(p0) + 1.0, 0, last + 1); k <= to; ++k)
      {
        piece(ua, k);
        ua = k;
        if (transmittance < 1e-12)
          break;
      }
    }
    else if (span < 0.0)
    {
      const int to = CeilClamped(std::floor(p1) + 1.0, 0, last + 1);
      for (int k = FloorClamped(std::ceil(p0) - 1.0, -1, last); k >= to; --k)
      {
        piece(ua, k);
        ua = k;
        if (transmittance < 1e-12)
          break;
      }
    }
    if (transmittance >= 1e-12)
      piece(ua, p1);
    p.R = float(colour[0]);
    p.G = float(colour[1]);
    p.B = float(colour[2]);
    p.A = float(1.0 - transmittance);
    return p.A > 0.f;
  }

  static double Clamp(double position)
  {
    constexpr double last = TransferFunctionTable::TableSize - 1;
    return position > 0.0 ? (position < last ? position : last) : 0.0;
  }

  /// One piece from table position u0 to u1 (within one entry interval) over world length h.
  void IntegratePiece(
    double u0, double u1, double h, double& transmittance, double colour[3]) const
  {
    if (!(h > 0.0))
      return;
    const double unit = this->Table.GetUnitDistance();
    double ca[4], cb[4];
    const int interval = Interval(u0 < u1 ? u0 : u1);
    this->Evaluate(interval, u0, ca);
    this->Evaluate(interval, u1, cb);
    // Extinction per world length: tau = -ln(2) log2(1 - a) / unit.
    const double tau0 = -M_LN2 * ca[3] / unit, tau1 = -M_LN2 * cb[3] / unit;
    const double depth = 0.5 * (tau0 + tau1) * h; // D(h)
    if (!(depth > 0.0))
      return; // transparent: no emission, no absorption
    double pieceTransmittance, mean;
    if (depth <= 0.05)
    {
      // A thin piece (most are: a table interval is short): with D = alpha t + beta t^2 over
      // t in [0, 1], e^-D(h) and M = integral of e^-D dt by their series to D^4 (the first term
      // left out is below 0.05^5 / 120 = 3e-9), with no exponential.
      const double alpha = tau0 * h, beta = 0.5 * (tau1 - tau0) * h;
      const double a2 = alpha * alpha, b2 = beta * beta;
      const double i1 = alpha / 2 + beta / 3;
      const double i2 = a2 / 3 + alpha * beta / 2 + b2 / 5;
      const double i3 = a2 * alpha / 4 + 3 * a2 * beta / 5 + alpha * b2 / 2 + b2 * beta / 7;
      const double i4 =
        a2 * a2 / 5 + 2 * a2 * alpha * beta / 3 + 6 * a2 * b2 / 7 + alpha * b2 * beta / 2 + b2 * b2 / 9;
      mean = 1.0 - i1 + i2 / 2 - i3 / 6 + i4 / 24;
      pieceTransmittance =
        1.0 - depth * (1.0 - depth / 2 * (1.0 - depth / 3 * (1.0 - depth / 4 * (1.0 - depth / 5))));
    }
    else
    {
      pieceTransmittance = std::exp(-depth);
      mean = this->MeanTransmittance(tau0, tau1, h, depth);
    }
    for (int i = 0; i < 3; ++i)
    {
      const double emitted = ca[i] - cb[i] * pieceTransmittance + (cb[i] - ca[i]) * mean;
      colour[i] += transmittance * emitted;
    }
    transmittance *= pieceTransmittance;
  }

  /// M = (1/h) integral of e^-D over [0, h], D(x) = tau0 x + (tau1 - tau0) x^2 / (2 h), by
  /// Gauss-Legendre quadrature; depth = D(h).
  static double MeanTransmittance(double tau0, double tau1, double h, double depth)
  {
    // M = (1/h) integral of e^-D over [0, h]; beyond D = 40 nothing is left to integrate.
    auto opticalDepth = [&](double x) { return x * (tau0 + (tau1 - tau0) * (0.5 * x / h)); };
    double reach = h;
    if (depth > 40.0)
    {
      // D increases on [0, h]: the root of k x^2 + tau0 x = 40 there, in the form without
      // cancellation (k may be negative; D(h) > 40 puts a root in [0, h]).
      const double k = 0.5 * (tau1 - tau0) / h;
      const double discriminant = tau0 * tau0 + 160.0 * k;
      const double root = 80.0 / (tau0 + std::sqrt(discriminant > 0.0 ? discriminant : 0.0));
      reach = root < h ? root : h;
    }
    // Gauss-Legendre on [0, 1]: 3 points where the optical depth is at most 1/2, else 5 points on
    // sub-pieces of optical depth at most 2 (relative errors about 1e-9 and 4e-10).
    static constexpr double node3[3] = { 0.5 - 0.3872983346207417, 0.5, 0.5 + 0.3872983346207417 };
    static constexpr double weight3[3] = { 5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0 };
    static constexpr double node5[5] = { 0.5 - 0.4530899229693320, 0.5 - 0.2692346550528416, 0.5,
      0.5 + 0.2692346550528416, 0.5 + 0.4530899229693320 };
    static constexpr double weight5[5] = { 0.1184634425280945, 0.2393143352496832,
      0.2844444444444444, 0.2393143352496832, 0.1184634425280945 };
    const double reachDepth = opticalDepth(reach);
    const bool few = reachDepth <= 0.5;
    const int nodes = few ? 3 : 5;
    const double* node = few ? node3 : node5;
    const double* weight = few ? weight3 : weight5;
    const double sub = std::ceil(reachDepth / 2.0); // at most 21 but for rounding
    const int parts = few ? 1 : (sub < 32.0 ? int(sub) : 32);
    const double width = reach / parts;
    // Node j of every sub-piece: x = (p + node_j) width, equally spaced in p, so e^-D there is a
    // running product: with D(x) = tau0 x + k x^2, e^-D(x + w) = e^-D(x) r(x) where
    // r(x) = e^-((tau0 + 2 k x) w + k w^2), and r(x + w) = r(x) e^(-2 k w^2). Two exponentials
    // a node instead of one a node and sub-piece; the products' rounding grows as parts x 1e-16.
    const double k = 0.5 * (tau1 - tau0) / h;
    const double growth = parts > 1 ? std::exp(-2.0 * k * width * width) : 1.0;
    double integral = 0.0;
    for (int j = 0; j < nodes; ++j)
    {
      const double x = node[j] * width;
      double value = std::exp(-opticalDepth(x));
      if (parts == 1)
      {
        integral += weight[j] * value;
        continue;
      }
      double ratio = std::exp(-((tau0 + 2.0 * k * x) * width + k * width * width));
      double sum = 0.0;
      for (int q = 0; q < parts; ++q)
      {
        sum += value;
        value *= ratio;
        ratio *= growth;
      }
      integral += weight[j] * sum;
    }
    return integral * width / h;
  }

  /// The entry interval [i, i + 1] a piece starting at the smaller position u lies in.
  static int Interval(double u)
  {
    constexpr int last = TransferFunctionTable::TableSize - 1;
    const int i = int(u);
    return i < last - 1 ? i : last - 1;
  }

  /// Colour and log2(1 - a) at table position u, interpolated in entry interval i.
  void Evaluate(int i, double u, double out[4]) const
  {
    const double w = u - i;
    const float* e = this->Table.Entry(i);
    for (int c = 0; c < 4; ++c)
      out[c] = double(e[c]) + w * (double(e[4 + c]) - double(e[c]));
  }

  TetMesh Mesh;
  const SampleLattice& Keys;
  const TransferFunctionTable& Table;
  PixelWindow Tile;
  std::vector<PartialComposite>& Out;
  /// Early ray termination (SampleCells.cxx): for each pixel of the tile, the first key interval
  /// in which no segment may start. Null: every segment is integrated.
  const std::int32_t* Stops = nullptr;
  /// Shading (Effects::Shading): when set, one record with the cell's normal for every partial
  /// composite appended to Out, in the same order. Null: no shading.
  std::vector<ShadingRecord>* Records = nullptr;
};

} // namespace worklet
} // namespace hvr
