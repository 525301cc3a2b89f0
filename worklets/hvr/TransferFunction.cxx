// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "TransferFunction.h"

#include "Error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hvr
{

OpacityPreset ParseOpacityPreset(const std::string& name)
{
  if (name == "almost-transparent")
    return OpacityPreset::AlmostTransparent;
  if (name == "light")
    return OpacityPreset::Light;
  if (name == "middle")
    return OpacityPreset::Middle;
  if (name == "dense")
    return OpacityPreset::Dense;
  if (name == "nearly-opaque")
    return OpacityPreset::NearlyOpaque;
  throw Error("unknown transfer function preset '" + name +
    "': use almost-transparent, light, middle, dense or nearly-opaque, or a ParaView colour-map "
    "preset JSON file");
}

namespace
{
template <typename Point, typename Get>
void Interpolate(const std::vector<Point>& points, double x, Get get, double* out, int n)
{
  if (x <= points.front().X)
  {
    get(points.front(), out);
    return;
  }
  if (x >= points.back().X)
  {
    get(points.back(), out);
    return;
  }
  const auto upper = std::upper_bound(
    points.begin(), points.end(), x, [](double v, const Point& p) { return v < p.X; });
  const Point& b = *upper;
  const Point& a = *(upper - 1);
  double va[4], vb[4];
  get(a, va);
  get(b, vb);
  const double w = b.X > a.X ? (x - a.X) / (b.X - a.X) : 0.0;
  for (int i = 0; i < n; ++i)
    out[i] = va[i] + w * (vb[i] - va[i]);
}
} // namespace

void TransferFunction::EvaluateColor(double x, double rgb[3]) const
{
  Interpolate(
    this->Colors, x,
    [](const ColorPoint& p, double* v) {
      v[0] = p.R;
      v[1] = p.G;
      v[2] = p.B;
    },
    rgb, 3);
}

double TransferFunction::EvaluateOpacity(double x) const
{
  double a = 0;
  Interpolate(
    this->Opacities, x, [](const OpacityPoint& p, double* v) { v[0] = p.A; }, &a, 1);
  return a;
}

TransferFunction TransferFunction::MakePreset(OpacityPreset preset, double minimum, double maximum)
{
  TransferFunction f;
  const double span = maximum - minimum;
  f.Colors = { { minimum, 0.231373, 0.298039, 0.752941 },
    { minimum + 0.5 * span, 0.865003, 0.865003, 0.865003 },
    { maximum, 0.705882, 0.015686, 0.149020 } };
  double peak = 0;
  switch (preset)
  {
    case OpacityPreset::AlmostTransparent:
      peak = 0.01;
      break;
    case OpacityPreset::Light:
      peak = 0.05;
      break;
    case OpacityPreset::Middle:
      peak = 0.15;
      break;
    case OpacityPreset::Dense:
      peak = 0.4;
      break;
    case OpacityPreset::NearlyOpaque:
      peak = 0.9;
      break;
  }
  f.Opacities = { { minimum, 0.0 }, { minimum + 0.1 * span, 0.0 }, { maximum, peak } };
  return f;
}

void TransferFunction::RescaleTo(double minimum, double maximum)
{
  auto rescale = [minimum, maximum](auto& points) {
    if (points.empty())
      return;
    const double a = points.front().X;
    const double b = points.back().X;
    for (auto& p : points)
      p.X = StretchToRange(p.X, a, b, minimum, maximum);
  };
  rescale(this->Colors);
  rescale(this->Opacities);
}

void TransferFunction::Validate() const
{
  if (this->Colors.empty())
    throw Error("transfer function has no colour points");
  if (this->Opacities.empty())
    throw Error("transfer function has no opacity points");
  for (std::size_t i = 0; i < this->Colors.size(); ++i)
  {
    const ColorPoint& p = this->Colors[i];
    if (!std::isfinite(p.X) || !(p.R >= 0 && p.R <= 1 && p.G >= 0 && p.G <= 1 && p.B >= 0 &&
                                  p.B <= 1))
      throw Error("transfer function colour point " + std::to_string(i) +
        " is not finite or has a component outside [0, 1]");
    if (i > 0 && p.X < this->Colors[i - 1].X)
      throw Error("transfer function colour points are not sorted by scalar value");
  }
  for (std::size_t i = 0; i < this->Opacities.size(); ++i)
  {
    const OpacityPoint& p = this->Opacities[i];
    if (!std::isfinite(p.X) || !(p.A >= 0 && p.A <= 1))
      throw Error("transfer function opacity point " + std::to_string(i) +
        " is not finite or outside [0, 1]");
    if (i > 0 && p.X < this->Opacities[i - 1].X)
      throw Error("transfer function opacity points are not sorted by scalar value");
  }
}

TransferFunctionTable::TransferFunctionTable(
  const TransferFunction& function, float minimum, float maximum, double unitDistance)
  : Minimum(minimum)
  , UnitDistance(unitDistance)
{
  function.Validate();
  if (!(unitDistance > 0) || !std::isfinite(unitDistance))
    throw Error("the opacity unit distance must be positive and finite");
  const double span = double(maximum) - double(minimum);
  this->InverseStep = span > 0 ? float((TableSize - 1) / span) : 0.f;
  if (!std::isfinite(this->InverseStep))
  {
    // A span below about 3e-36: the differences to the minimum are scaled up by 2^64 first.
    this->InverseStepScale = std::ldexp(1.f, 64);
    this->InverseStep = float((TableSize - 1) / span / std::ldexp(1.0, 64));
  }
  this->InversePositionStep = span > 0 ? (TableSize - 1) / span : 0.0;
  this->Entries.resize(4 * TableSize);
  this->OpaquePrefix.resize(TableSize + 1);
  this->OpaquePrefix[0] = 0;
  for (int i = 0; i < TableSize; ++i)
  {
    const double x = double(minimum) + span * i / (TableSize - 1);
    double rgb[3];
    function.EvaluateColor(x, rgb);
    // Opacity 1 would be log2(0); 1 - 2^-40 is opaque to float precision.
    const double a = std::min(function.EvaluateOpacity(x), 1.0 - std::ldexp(1.0, -40));
    this->Entries[4 * i + 0] = float(rgb[0]);
    this->Entries[4 * i + 1] = float(rgb[1]);
    this->Entries[4 * i + 2] = float(rgb[2]);
    this->Entries[4 * i + 3] = a > 0 ? float(std::log2(1.0 - a)) : 0.f;
    this->OpaquePrefix[i + 1] = this->OpaquePrefix[i] + (a > 0 ? 1 : 0);
  }
  this->Pairs.resize(8 * (TableSize - 1));
  for (int i = 0; i + 1 < TableSize; ++i)
    for (int c = 0; c < 4; ++c)
    {
      this->Pairs[8 * i + c] = this->Entries[4 * i + c];
      this->Pairs[8 * i + 4 + c] = this->Entries[4 * (i + 1) + c] - this->Entries[4 * i + c];
    }
}

bool TransferFunctionTable::IsTransparent(float low, float high) const
{
  // Lookup interpolates between entry i and i + 1, so [low, high] touches entries from
  // Position(low) to Position(high) + 1.
  const int first = int(this->Position(low));
  const int last = std::min(int(this->Position(high)) + 1, TableSize - 1);
  return this->OpaquePrefix[last + 1] - this->OpaquePrefix[first] == 0;
}

} // namespace hvr
