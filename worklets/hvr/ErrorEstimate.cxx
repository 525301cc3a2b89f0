// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "ErrorEstimate.h"

#include <algorithm>
#include <cmath>

namespace hvr
{
namespace errorestimate
{

double RmsDifference(const Image& image, const Image& reference)
{
  double sum = 0;
  std::size_t count = 0;
  const std::size_t pixels = std::size_t(reference.Width) * std::size_t(reference.Height);
  if (image.Rgba.size() != reference.Rgba.size() || reference.Rgba.size() < 4 * pixels)
    return 0.0;
  for (std::size_t p = 0; p < pixels; ++p)
  {
    const float* a = image.Rgba.data() + 4 * p;
    const float* b = reference.Rgba.data() + 4 * p;
    if (!(b[3] > 1e-3f))
      continue;
    for (int c = 0; c < 3; ++c)
    {
      const double d = double(a[c]) - double(b[c]);
      sum += d * d;
    }
    count += 3;
  }
  return count ? std::sqrt(sum / double(count)) : 0.0;
}

void Model::AddPilot(int samples, double difference)
{
  this->Samples.push_back(samples);
  this->Differences.push_back(this->Samples.size() > 1 ? difference : 0.0);
}

double Model::Order() const
{
  const std::size_t k = this->Differences.size();
  if (k < 3 || !(this->Differences[k - 1] > 0))
    return 1.0;
  const double ratio = this->Differences[k - 2] / this->Differences[k - 1];
  return std::min(2.0, std::max(1.0, std::log2(ratio)));
}

double Model::ErrorAt(double samples) const
{
  if (!this->Ready())
    return HUGE_VAL;
  const double p = this->Order();
  const double last = this->LastPilotSamples();
  const double atLast = this->Differences.back() / std::sqrt(std::pow(4.0, p) + 1.0);
  return samples <= last ? atLast * std::pow(last / samples, p) : atLast * last / samples;
}

double Model::SamplesFor(double target) const
{
  const double goal = target / SafetyFactor;
  const double p = this->Order();
  const double last = this->LastPilotSamples();
  const double atLast = this->ErrorAt(last);
  if (atLast <= 0)
    return 1.0;
  // The inverse of ErrorAt, piece by piece.
  const double n = atLast <= goal ? last * std::pow(atLast / goal, 1.0 / p) : last * atLast / goal;
  return std::max(1.0, std::ceil(n * (1.0 - 1e-12)));
}

bool Model::Enough(double target) const
{
  return this->Ready() &&
    (this->SamplesFor(target) <= ExtrapolationLimit * this->LastPilotSamples() ||
      this->LastPilotSamples() >= MaximumPilotSamples);
}

void PilotImageSize(int width, int height, int& pilotWidth, int& pilotHeight)
{
  const int longest = std::max(width, height);
  if (longest <= PilotSize)
  {
    pilotWidth = width;
    pilotHeight = height;
    return;
  }
  const double scale = double(PilotSize) / double(longest);
  pilotWidth = std::max(1, int(std::lround(width * scale)));
  pilotHeight = std::max(1, int(std::lround(height * scale)));
}

} // namespace errorestimate
} // namespace hvr
