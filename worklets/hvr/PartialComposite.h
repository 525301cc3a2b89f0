// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// A partial composite (paper 3.1): a run of consecutive samples along one pixel's ray,
// composited front to back with equation (1) into premultiplied RGB and opacity A, plus the
// global lattice indices of the run's first and last sample (SampleLattice.h). The pixel is
// Start / SamplesPerRay, so the record needs no pixel id, and ordering partial composites by
// Start orders them by pixel, then front to back along the ray.

#include <cstdint>

namespace hvr
{

struct PartialComposite
{
  float R, G, B, A;
  std::uint32_t Start; ///< global index of the first sample of the run
  std::uint32_t End;   ///< global index of the last sample of the run (inclusive)
};

static_assert(sizeof(PartialComposite) == 24, "a partial composite is 24 bytes (paper 3.1.2)");

} // namespace hvr
