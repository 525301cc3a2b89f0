// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Partial composites (paper 3.1): every run of consecutive samples in a pixel's column of the
// tile sample buffer becomes one PartialComposite, composited front to back with equation (1),
//   C += (1 - A) a_in c_in,   A += (1 - A) a_in,
// where the sample opacity is corrected for the distance between samples on this pixel's ray,
// a_in = 1 - (1 - a)^(Step |D| / UnitDistance) = 1 - 2^(log2(1 - a) Step |D| / UnitDistance).
// Runs that come out fully transparent carry nothing and are not emitted.

#include "PartialComposite.h"
#include "SampleCells.h"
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
    const int first = this->Buffer.First[local];
    const int last = this->Buffer.Last[local];
    if (last < first)
      return;
    const SampleLattice& l = this->Lattice;
    const int x = this->Tile.X0 + local % this->Tile.Width();
    const int y = this->Tile.Y0 + local / this->Tile.Width();
    const std::size_t pixel = std::size_t(y) * l.Width + x;
    const float distanceRatio =
      float(l.Step * Length(l.RayDirection(x, y)) / this->Table.GetUnitDistance());
    const float* column = &this->Buffer.Values[std::size_t(local) * l.SamplesPerRay];
    int k = first;
    while (k <= last)
    {
      while (k <= last && std::isnan(column[k]))
        ++k;
      if (k > last)
        break;
      const int start = k;
      float r = 0.f, g = 0.f, b = 0.f, a = 0.f;
      for (; k <= last && !std::isnan(column[k]); ++k)
      {
        float cr, cg, cb, logTransparency;
        this->Table.Lookup(column[k], cr, cg, cb, logTransparency);
        const float alpha = 1.f - FastExp2(logTransparency * distanceRatio);
        const float weight = (1.f - a) * alpha;
        r += weight * cr;
        g += weight * cg;
        b += weight * cb;
        a += weight;
      }
      if (a > 0.f)
        out.push_back({ r, g, b, a, l.GlobalIndex(pixel, start), l.GlobalIndex(pixel, k - 1) });
    }
  }

  const SampleLattice& Lattice;
  const TransferFunctionTable& Table;
  PixelWindow Tile;
  const TileSampleBuffer& Buffer;
};

} // namespace worklet
} // namespace hvr
