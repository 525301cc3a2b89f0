// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Partial composites (paper 3.1): every run of consecutive samples in a pixel's column of the
// tile sample buffer becomes one PartialComposite, composited front to back with equation (1),
//   C += (1 - A) a_in c_in,   A += (1 - A) a_in,
// where the sample opacity is corrected for the distance between samples on this pixel's ray,
// a_in = 1 - (1 - a)^(Step |D| / UnitDistance) = 1 - 2^(log2(1 - a) Step |D| / UnitDistance).
// Runs that come out fully transparent carry nothing and are not emitted. With shading
// (Shaded), each sample's colour is first shaded by its cell-pixel pair's factors (Shading.h),
// c' = Diffuse c + Specular a channel; the opacity is not changed.

#include "PartialComposite.h"
#include "PixelWindow.h"
#include "TileSampleBuffer.h"
#include "SampleLattice.h"
#include "TransferFunction.h"

#include <cmath>
#include <cstring>
#include <vector>

namespace hvr
{
namespace worklet
{

/// The length of a sample of pixel (x, y)'s ray in unit distances, which the opacity's
/// exponent is scaled by. At most 1e30: a unit distance of 1e-40 would make the ratio infinite,
/// and a transparent sample's exponent 0 x infinity NaN; 1e30 is opaque after one sample all
/// the same.
inline float DistanceRatio(
  const SampleLattice& l, const TransferFunctionTable& table, int x, int y)
{
  const double ratio = l.Step * Length(l.RayDirection(x, y)) / table.GetUnitDistance();
  return float(ratio < 1e30 ? ratio : 1e30);
}

struct BuildPartialComposites
{
  BuildPartialComposites(const SampleLattice& lattice, const TransferFunctionTable& table,
    const PixelWindow& tile, const TileSampleBuffer& buffer)
    : Lattice(lattice)
    , Table(table)
    , Tile(tile)
    , Buffer(buffer)
  {
  }

  /// Appends the partial composites of the tile's local pixel `local` to out.
  void operator()(int local, std::vector<PartialComposite>& out) const
  {
    this->Build<Step::All>(local, out);
  }

  /// operator() with each sample's colour shaded by the buffer's Factors (through its
  /// ShadingIndex).
  void Shaded(int local, std::vector<PartialComposite>& out) const
  {
    this->Build<Step::All, true>(local, out);
  }

  /// How far Build goes, for hvr-bench-core's breakdown of the time on the same samples (the
  /// renderer builds them all): the runs alone (one partial composite a run, colour zero), the
  /// runs and the transfer-function lookups (colour the sum of the looked-up values), or all.
  enum class Step
  {
    Runs,
    Lookup,
    All
  };

  template <Step Upto, bool Shade = false>
  void Build(int local, std::vector<PartialComposite>& out) const
  {
    const int first = this->Buffer.First[local];
    const int last = this->Buffer.Last[local];
    if (last < first)
      return;
    const SampleLattice& l = this->Lattice;
    const int x = this->Tile.X0 + local % this->Tile.Width();
    const int y = this->Tile.Y0 + local / this->Tile.Width();
    const std::size_t pixel = std::size_t(y) * l.Width + x;
    const float distanceRatio = DistanceRatio(l, this->Table, x, y);
    const float* column = &this->Buffer.Values[std::size_t(local) * l.SamplesPerRay];
    int k = first;
    while (k <= last)
    {
      while (k <= last && std::isnan(column[k]))
        ++k;
      if (k > last)
        break;
      const int start = k;
      const int end = RunEnd(column, k, last);
      k = end + 1;
      // Equation (1) through the transmittance T = 1 - A: each sample multiplies it by
      // 1 - a_in = 2^(log2(1 - a) Step |D| / UnitDistance), so after sample k it is 2^S_k with
      // S_k the running sum of the exponents, and the sample's weight (1 - A) a_in is
      // T_{k-1} - T_k. No step then waits on the one before but the sum, and the lookups, the
      // sums, the powers of two and the weights run as vector loops over a chunk of the run.
      // The running sum is kept in double, so its rounding does not grow with the run's length;
      // it is summed four samples at a time (PrefixSums), and the colour in four partial sums
      // (sample j into sum j mod 4), so that neither waits on one addition a sample.
      double exponent = 0.0;
      float transmittance = 1.f;
      if (Upto == Step::Runs)
      {
        out.push_back({ 0.f, 0.f, 0.f, 0.f, l.GlobalIndex(pixel, start), l.GlobalIndex(pixel, k - 1) });
        continue;
      }
      // Red, green and blue in lanes 0 to 2 (lane 3 is carried along and not used).
      TransferFunctionTable::Float4 sums[4] = {};
      for (int chunk = start; chunk <= end && exponent >= -40.0; chunk += Chunk)
      {
        // Below 2^-40 the rest of the run adds nothing in float precision.
        const int n = end - chunk + 1 < Chunk ? end - chunk + 1 : Chunk;
        TransferFunctionTable::Float4 entry[Chunk];
        float power[Chunk + 1];
        this->Table.LookupRun(column + chunk, n, entry);
        if (Shade)
        {
          const std::int32_t* pair =
            &this->Buffer.ShadingIndex[std::size_t(local) * l.SamplesPerRay + chunk];
          const ShadingFactors* factors = this->Buffer.Factors.data();
          for (int j = 0; j < n; ++j)
          {
            const ShadingFactors& s = factors[pair[j]];
            entry[j][0] = entry[j][0] * s.Diffuse[0] + s.Specular[0];
            entry[j][1] = entry[j][1] * s.Diffuse[1] + s.Specular[1];
            entry[j][2] = entry[j][2] * s.Diffuse[2] + s.Specular[2];
          }
        }
        if (Upto == Step::Lookup)
        {
          SumInFour(entry, nullptr, n, sums);
          continue;
        }
        // power[0] is the transmittance before the chunk, power[j + 1] the one after sample j.
        float terms[Chunk];
        for (int j = 0; j < n; ++j)
          terms[j] = entry[j][3] * distanceRatio;
        exponent = PrefixSums(terms, n, exponent, power + 1);
        for (int j = 1; j <= n; ++j)
          power[j] = FastExp2(power[j]);
        power[0] = transmittance;
        float weight[Chunk];
        for (int j = 0; j < n; ++j)
          weight[j] = power[j] - power[j + 1];
        SumInFour(entry, weight, n, sums);
        transmittance = power[n];
      }
      const TransferFunctionTable::Float4 color = (sums[0] + sums[1]) + (sums[2] + sums[3]);
      const float a = Upto == Step::Lookup ? 1.f + color[3] : 1.f - transmittance;
      if (a > 0.f)
        out.push_back({ color[0], color[1], color[2], a, l.GlobalIndex(pixel, start), l.GlobalIndex(pixel, k - 1) });
    }
  }

  /// The last index of the run of values (not NaN) that starts at start, up to last: eight
  /// values at a time while none is NaN, then one at a time. The eight are multiplied by zero
  /// and summed, in one vector: the sum is NaN when one of them is NaN (or infinite, which only
  /// sends the scan on one value at a time), and 0 otherwise.
  static int RunEnd(const float* column, int start, int last)
  {
    using Float8 = float __attribute__((vector_size(32)));
    int end = start;
    while (end + 8 <= last)
    {
      Float8 v;
      std::memcpy(&v, column + end + 1, sizeof v);
      v *= 0.f;
      const float sum = ((v[0] + v[1]) + (v[2] + v[3])) + ((v[4] + v[5]) + (v[6] + v[7]));
      if (sum != sum)
        break;
      end += 8;
    }
    while (end + 1 <= last && !std::isnan(column[end + 1]))
      ++end;
    return end;
  }

  /// sums[j mod 4] += weight[j] entry[j] for j < n (weight 1 when null).
  static void SumInFour(const TransferFunctionTable::Float4* entry, const float* weight, int n,
    TransferFunctionTable::Float4 sums[4])
  {
    TransferFunctionTable::Float4 s0 = sums[0], s1 = sums[1], s2 = sums[2], s3 = sums[3];
    int j = 0;
    for (; j + 4 <= n; j += 4)
    {
      s0 += (weight ? weight[j] : 1.f) * entry[j];
      s1 += (weight ? weight[j + 1] : 1.f) * entry[j + 1];
      s2 += (weight ? weight[j + 2] : 1.f) * entry[j + 2];
      s3 += (weight ? weight[j + 3] : 1.f) * entry[j + 3];
    }
    if (j < n)
      s0 += (weight ? weight[j] : 1.f) * entry[j];
    if (j + 1 < n)
      s1 += (weight ? weight[j + 1] : 1.f) * entry[j + 1];
    if (j + 2 < n)
      s2 += (weight ? weight[j + 2] : 1.f) * entry[j + 2];
    sums[0] = s0;
    sums[1] = s1;
    sums[2] = s2;
    sums[3] = s3;
  }

  /// sums[j] = float(offset + terms[0] + ... + terms[j]) for j < n, summed in double; returns
  /// the last sum in double (offset for n = 0). Four terms at a time: their prefix sums within
  /// the four lanes of a vector (two shifted additions), then the running offset added to all
  /// four, so that one addition per four terms waits on the sum before.
  static double PrefixSums(const float* terms, int n, double offset, float* sums)
  {
    using Float4 = TransferFunctionTable::Float4;
    using Double4 = double __attribute__((vector_size(32)));
    int j = 0;
    for (; j + 4 <= n; j += 4)
    {
      Float4 t;
      std::memcpy(&t, terms + j, sizeof t);
      Double4 x = __builtin_convertvector(t, Double4);
      x += Double4{ 0.0, x[0], x[1], x[2] };
      x += Double4{ 0.0, 0.0, x[0], x[1] };
      x += offset;
      const Float4 rounded = __builtin_convertvector(x, Float4);
      std::memcpy(sums + j, &rounded, sizeof rounded);
      offset = x[3];
    }
    for (; j < n; ++j)
    {
      offset += double(terms[j]);
      sums[j] = float(offset);
    }
    return offset;
  }

  static constexpr int Chunk = 64;
  const SampleLattice& Lattice;
  const TransferFunctionTable& Table;
  PixelWindow Tile;
  const TileSampleBuffer& Buffer;
};

} // namespace worklet
} // namespace hvr
