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
#include <vector>

namespace hvr
{
namespace worklet
{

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
    // At most 1e30: a unit distance of 1e-40 would make the ratio infinite, and a transparent
    // sample's exponent 0 x infinity NaN; 1e30 is opaque after one sample all the same.
    const double ratio = l.Step * Length(l.RayDirection(x, y)) / this->Table.GetUnitDistance();
    const float distanceRatio = float(ratio < 1e30 ? ratio : 1e30);
    const float* column = &this->Buffer.Values[std::size_t(local) * l.SamplesPerRay];
    int k = first;
    while (k <= last)
    {
      while (k <= last && std::isnan(column[k]))
        ++k;
      if (k > last)
        break;
      const int start = k;
      int end = k;
      while (end + 1 <= last && !std::isnan(column[end + 1]))
        ++end;
      k = end + 1;
      // Red, green and blue in lanes 0 to 2 (lane 3 is carried along and not used).
      TransferFunctionTable::Float4 color = { 0.f, 0.f, 0.f, 0.f };
      // Equation (1) through the transmittance T = 1 - A: each sample multiplies it by
      // 1 - a_in = 2^(log2(1 - a) Step |D| / UnitDistance), so after sample k it is 2^S_k with
      // S_k the running sum of the exponents, and the sample's weight (1 - A) a_in is
      // T_{k-1} - T_k. The only chain from sample to sample is then the sum, one addition,
      // and the lookups and the powers of two run as vector loops over a chunk of the run.
      // The running sum is kept in double, so its rounding does not grow with the run's length.
      double exponent = 0.0;
      float transmittance = 1.f;
      if (Upto == Step::Runs)
      {
        out.push_back({ 0.f, 0.f, 0.f, 0.f, l.GlobalIndex(pixel, start), l.GlobalIndex(pixel, k - 1) });
        continue;
      }
      for (int chunk = start; chunk <= end && exponent >= -40.0; chunk += Chunk)
      {
        // Below 2^-40 the rest of the run adds nothing in float precision.
        const int n = end - chunk + 1 < Chunk ? end - chunk + 1 : Chunk;
        TransferFunctionTable::Float4 entry[Chunk];
        float power[Chunk];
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
          for (int j = 0; j < n; ++j)
            color += entry[j];
          continue;
        }
        for (int j = 0; j < n; ++j)
        {
          exponent += double(entry[j][3] * distanceRatio);
          power[j] = float(exponent);
        }
        for (int j = 0; j < n; ++j)
          power[j] = FastExp2(power[j]);
        for (int j = 0; j < n; ++j)
        {
          const float weight = transmittance - power[j];
          color += weight * entry[j];
          transmittance = power[j];
        }
      }
      const float a = Upto == Step::Lookup ? 1.f + color[3] : 1.f - transmittance;
      if (a > 0.f)
        out.push_back({ color[0], color[1], color[2], a, l.GlobalIndex(pixel, start), l.GlobalIndex(pixel, k - 1) });
    }
  }

  static constexpr int Chunk = 64;
  const SampleLattice& Lattice;
  const TransferFunctionTable& Table;
  PixelWindow Tile;
  const TileSampleBuffer& Buffer;
};

} // namespace worklet
} // namespace hvr
