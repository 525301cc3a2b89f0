// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The sample buffer of one image tile, which SampleCells fills and BuildPartialComposites reads.

#include "Shading.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

namespace hvr
{

/// The samples of one image tile: SamplesPerRay floats a pixel, NaN where no cell wrote, and for
/// each pixel the first and last depth index written. Sampling leaves only those ranges dirty,
/// and Clear restores them, so a buffer is filled with NaN once and then reused for every tile
/// its thread takes.
struct TileSampleBuffer
{
  int Pixels = 0;
  int SamplesPerRay = 0;
  std::vector<float> Values;
  std::vector<std::int32_t> First, Last;
  /// With shading on only (PrepareShading; empty otherwise): for every sample written, the index
  /// of its cell-pixel pair in Records, and after the pairs' factors are computed, the factors
  /// of each pair in Factors. Read only where Values is not NaN, so never cleared.
  std::vector<std::int32_t> ShadingIndex;
  std::vector<ShadingRecord> Records;
  std::vector<ShadingFactors> Factors;

  void Prepare(int pixels, int samplesPerRay)
  {
    if (pixels <= this->Pixels && samplesPerRay == this->SamplesPerRay)
      return;
    this->Pixels = pixels;
    this->SamplesPerRay = samplesPerRay;
    this->Values.assign(std::size_t(pixels) * samplesPerRay, std::numeric_limits<float>::quiet_NaN());
    this->First.assign(pixels, std::numeric_limits<std::int32_t>::max());
    this->Last.assign(pixels, -1);
  }

  /// Sizes ShadingIndex to Values (after Prepare).
  void PrepareShading()
  {
    if (this->ShadingIndex.size() != this->Values.size())
      this->ShadingIndex.assign(this->Values.size(), 0);
    this->Records.clear();
    this->Factors.clear();
  }

  void Clear(int pixels)
  {
    for (int p = 0; p < pixels; ++p)
    {
      if (this->Last[p] >= this->First[p])
      {
        float* column = &this->Values[std::size_t(p) * this->SamplesPerRay];
        std::fill(column + this->First[p], column + this->Last[p] + 1,
          std::numeric_limits<float>::quiet_NaN());
      }
      this->First[p] = std::numeric_limits<std::int32_t>::max();
      this->Last[p] = -1;
    }
  }
};

} // namespace hvr
