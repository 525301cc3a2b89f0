// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// An error target instead of a sample count: the samples per ray a frame needs for an RMSE it is
// given, estimated a posteriori from pilot renders of the same frame.
//
// The error. The sampled mode evaluates the emission–absorption integral along each ray by the
// midpoint rule on N planes of view depth. Its error e(N) is the RMSE, over the R, G and B of the
// visible pixels (alpha above 1e-3), of the image against the exact one: the definition of
// scripts/hvraccuracy.py, in colour units (1/255 is one 8-bit step).
//
// The model. e(N) ≈ C N^-p with 1 ≤ p ≤ 2. The midpoint rule's error is of order N^-2 where
// the integrand (colour times extinction times transmittance) is smooth along the ray, and of
// order N^-1 where it jumps: the data's boundary when it is opaque, and the boundaries the
// transfer function makes opaque, which the sample planes cross at depths that vary from pixel
// to pixel. docs/accuracy.md measures both: fire and the cube fall as 1/N, the head as N^-2.1.
//
// The estimate. Pilot renders at N_k = N_0 2^k, at a reduced image size (PilotSize), give the
// differences D_k = RMSE(I(N_{k-1}) - I(N_k)) over the pixels visible in I(N_k). A pixel's errors
// at N and 2N are nearly uncorrelated (the planes meet the jumps at unrelated phases), so
//   D_k^2 ≈ e(N_{k-1})^2 + e(N_k)^2 = e(N_k)^2 (4^p + 1),   D_{k-1} / D_k ≈ 2^p,
// and with p_k = clamp(log2(D_{k-1} / D_k), 1, 2):
//   e(N_k) ≈ D_k / sqrt(4^p_k + 1).
// (Measured at 96x96 and 256x256, D_k / e(N_k) is 2.2 to 3.1 on fire and the cube, where the
// model gives sqrt(5) = 2.24, and 3.0 to 5.0 on the head, where it gives sqrt(17) = 4.12.)
// Below the last pilot the error grows at the fitted order; beyond it, it is extrapolated at the
// slowest order, p = 1, since the order can fall (the head's flattens past 2000 samples per ray):
//   e(N) ≈ e(N_k) (N_k / N)^p_k for N ≤ N_k,   e(N) ≈ e(N_k) N_k / N for N > N_k.
// The pilots double until the samples the target needs are at most ExtrapolationLimit N_k, so
// that no estimate reaches further than that beyond what was measured. The chosen N is the
// smallest with e(N) ≤ target / SafetyFactor: the factor covers the scatter of D_k / e(N_k)
// about the model and the pilots' smaller image.
//
// Exact integration instead. Where the sampled mode needs more than MaximumSamplesPerRay, or a
// target below its rounding floor (MinimumSampledTarget), or where a pilot of the exact mode at
// the pilot size is faster than the sampled pilots' time extrapolated (linearly in N) to the
// chosen N, the frame is integrated exactly (IntegrateCells.h), whose error is the transfer
// function table's alone.

#include "Image.h"

#include <vector>

namespace hvr
{
namespace errorestimate
{

constexpr int FirstPilotSamples = 16;
constexpr int MaximumPilotSamples = 4096;
constexpr int PilotSize = 128;            ///< longest side of the pilot images, in pixels
constexpr double SafetyFactor = 1.5;
constexpr double ExtrapolationLimit = 4.0;
/// The sampled mode's float rounding leaves an RMSE of about 0.002 to 0.006 of 1/255 however
/// many samples it takes (docs/accuracy.md); below this target only the exact mode reaches.
constexpr double MinimumSampledTarget = 0.02 / 255.0;

/// RMSE over R, G and B between two images of one size, over the pixels whose alpha in
/// reference exceeds 1e-3, in colour units; 0 when none is visible.
double RmsDifference(const Image& image, const Image& reference);

/// The pilots' differences, fitted as the header says.
class Model
{
public:
  /// Adds the pilot at samples (each pilot twice the previous one's) and its difference to the
  /// previous pilot (ignored for the first).
  void AddPilot(int samples, double difference);

  /// At least two pilots.
  bool Ready() const { return this->Samples.size() >= 2; }
  int LastPilotSamples() const { return this->Samples.empty() ? 0 : this->Samples.back(); }
  /// The order fitted at the last pilot, in [1, 2]; 1 with only one difference.
  double Order() const;
  /// The estimated RMSE at N samples per ray, in colour units.
  double ErrorAt(double samples) const;
  /// The smallest N (at least 1) with ErrorAt(N) ≤ target / SafetyFactor; may exceed the
  /// maximum samples per ray.
  double SamplesFor(double target) const;
  /// True when the samples the target needs are within the extrapolation limit of the last
  /// pilot, or the pilots have reached MaximumPilotSamples.
  bool Enough(double target) const;

private:
  std::vector<int> Samples;
  std::vector<double> Differences; ///< Differences[k]: pilot k against pilot k - 1; [0] unused
};

/// The pilot image size for an image of width x height: the longest side at most PilotSize,
/// the aspect ratio kept (to a pixel).
void PilotImageSize(int width, int height, int& pilotWidth, int& pilotHeight);

} // namespace errorestimate
} // namespace hvr
