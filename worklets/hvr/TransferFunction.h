// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Transfer function: a colour map and a piecewise-linear opacity function over the scalar; the
// table adds an opacity unit distance with VTK's meaning (ScalarOpacityUnitDistance): an opacity
// a holds for a sample spacing equal to the unit distance, and a spacing d gets
// 1 - (1 - a)^(d / unit).
//
// The renderer reads it through a table of TableSize entries over the global scalar range. Each
// entry holds the colour and log2(1 - a); both are interpolated linearly between entries, so an
// interval of the scalar maps to zero opacity exactly when every table entry it touches does,
// which is what cell culling tests.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace hvr
{

/// 2^x for x <= 0, to about 2e-7 relative: x = n + f with n the nearest integer and |f| <= 1/2,
/// 2^n from the exponent bits, 2^f from its degree-6 Taylor polynomial (the next term is below
/// 1.3e-7). The per-sample opacity correction needs it, and the library exp2f is several times
/// slower. Below -126 it returns about 2^-126 (1e-38), which stands for zero. It has no branch
/// and no comparison other than one max, so loops of it vectorise.
inline float FastExp2(float x)
{
  const float clamped = x > -126.f ? x : -126.f;
  // Nearest integer: adding and taking away 1.5 * 2^23 rounds away the fraction.
  const float n = (clamped + 12582912.f) - 12582912.f;
  const float f = clamped - n;
  float p = 1.5403530e-4f;
  p = p * f + 1.3333558e-3f;
  p = p * f + 9.6181291e-3f;
  p = p * f + 5.5504109e-2f;
  p = p * f + 2.4022651e-1f;
  p = p * f + 6.9314718e-1f;
  p = p * f + 1.0f;
  const std::uint32_t bits = std::uint32_t(int(n) + 127) << 23;
  float scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return p * scale;
}

/// x moved from the range [from, to] to [minimum, maximum], as ParaView stretches a preset's
/// control points to the data range (a range of one point goes to minimum).
inline double StretchToRange(double x, double from, double to, double minimum, double maximum)
{
  return to > from ? minimum + (x - from) / (to - from) * (maximum - minimum) : minimum;
}

struct ColorPoint
{
  double X, R, G, B;
};

struct OpacityPoint
{
  double X, A;
};

/// The paper's five opacity settings (Fig. 4).
enum class OpacityPreset
{
  AlmostTransparent,
  Light,
  Middle,
  Dense,
  NearlyOpaque
};

OpacityPreset ParseOpacityPreset(const std::string& name);

struct TransferFunction
{
  std::vector<ColorPoint> Colors;       ///< sorted by X, in data units
  std::vector<OpacityPoint> Opacities;  ///< sorted by X, in data units, A in [0, 1]

  void EvaluateColor(double x, double rgb[3]) const;
  double EvaluateOpacity(double x) const;

  /// The three points of ParaView's default "Cool to Warm" map (EvaluateColor interpolates them
  /// in RGB; the filter's default goes through vtkColorTransferFunction in the diverging space
  /// instead) and an opacity ramp from zero at 10% of the range to the preset's peak at the top,
  /// over [minimum, maximum].
  static TransferFunction MakePreset(OpacityPreset preset, double minimum, double maximum);

  /// Stretches the control points of both functions from their own range to [minimum, maximum],
  /// as ParaView does when it applies a colour-map preset to an array.
  void RescaleTo(double minimum, double maximum);

  /// Throws hvr::Error naming the problem (no points, unsorted, out-of-range values).
  void Validate() const;
};

class TransferFunctionTable
{
public:
  static constexpr int TableSize = 1024;

  TransferFunctionTable() = default;
  /// range: global scalar range of the data; unitDistance > 0 in world units.
  TransferFunctionTable(const TransferFunction& function, float minimum, float maximum,
    double unitDistance);

  /// Red, green, blue and log2(1 - opacity) in the four lanes of one vector (GCC's vector
  /// extension, which Clang accepts too): an entry is read and interpolated as one vector.
  using Float4 = float __attribute__((vector_size(16)));

  /// Colour and log2(1 - opacity) of a scalar value.
  void Lookup(float value, float& r, float& g, float& b, float& logTransparency) const
  {
    Float4 entry;
    this->LookupRun(&value, 1, &entry);
    r = entry[0];
    g = entry[1];
    b = entry[2];
    logTransparency = entry[3];
  }

  /// Lookup of n values at once, each into one Float4. The loops have no branch and no call:
  /// the positions of a block of values in one vector loop, then for each value the entry below
  /// it and the difference to the next (Pairs), interpolated in all four lanes at once; it keeps
  /// the table reads out of the compositing loop.
  void LookupRun(const float* __restrict values, int n, Float4* __restrict out) const
  {
    if (this->InverseStepScale == 1.f)
      this->LookupRunScaled<false>(values, n, out);
    else
      this->LookupRunScaled<true>(values, n, out);
  }

  /// True when every table entry that [low, high] touches has zero opacity, so that every scalar
  /// in it looks up zero opacity: a cell with that scalar range is culled.
  bool IsTransparent(float low, float high) const;

  double GetUnitDistance() const { return this->UnitDistance; }

  /// The table position of a scalar in double precision, unclamped: entry i sits at position i
  /// and Lookup interpolates linearly between entries, constant beyond the first and the last.
  /// The exact integration (IntegrateCells.h) splits ray segments at these positions.
  double ExactPosition(double value) const
  {
    return (value - double(this->Minimum)) * this->InversePositionStep;
  }
  /// Entry i: red, green, blue, log2(1 - opacity).
  const float* Entry(int i) const { return this->Entries.data() + 4 * i; }

private:
  float Minimum = 0.f;
  float InverseStep = 0.f;
  double InversePositionStep = 0.0; ///< InverseStep in double
  double UnitDistance = 1.0;
  std::vector<float> Entries;           // 4 per entry
  std::vector<std::int32_t> OpaquePrefix; // OpaquePrefix[i] = entries in [0, i) with opacity > 0
  /// (TableSize - 1) / span is InverseStep x InverseStepScale: InverseStepScale is 1 but for
  /// scalar spans below about 3e-36, whose inverse overflows a float on its own (2^64 then).
  float InverseStepScale = 1.f;

  /// Entry i and its difference to entry i + 1, side by side (8 floats an entry, for i up to
  /// TableSize - 2): the lookup reads both with one 32-byte load, and e_i + w (e_{i+1} - e_i)
  /// with the difference rounded once here is the very number it would compute in the loop.
  std::vector<float> Pairs;

  /// Values a LookupRun converts to positions at a time: the positions, entry indices and
  /// weights of a block are one vector loop, then the reads one loop without arithmetic on
  /// the index.
  static constexpr int LookupBlock = 64;

  template <bool Scaled>
  void LookupRunScaled(const float* __restrict values, int n, Float4* __restrict out) const
  {
    const float* __restrict pairs = this->Pairs.data();
    const float minimum = this->Minimum, inverseStep = this->InverseStep;
    const float scale = this->InverseStepScale;
    for (int base = 0; base < n; base += LookupBlock)
    {
      const int m = n - base < LookupBlock ? n - base : LookupBlock;
      std::int32_t index[LookupBlock];
      float weight[LookupBlock];
      for (int j = 0; j < m; ++j)
      {
        const float t = Scaled ? ClampedPosition(values[base + j], minimum, inverseStep, scale)
                               : ClampedPosition(values[base + j], minimum, inverseStep);
        const std::int32_t i = std::int32_t(t);
        index[j] = i < TableSize - 2 ? i : TableSize - 2;
        weight[j] = t - float(index[j]);
      }
      for (int j = 0; j < m; ++j)
      {
        Float4 e0, d;
        std::memcpy(&e0, pairs + 8 * index[j], sizeof e0);
        std::memcpy(&d, pairs + 8 * index[j] + 4, sizeof d);
        out[base + j] = e0 + weight[j] * d;
      }
    }
  }

  /// Table position of a value, clamped to [0, TableSize - 1]. Written as x > y ? x : y, which
  /// compiles to maxss and minss: the nested form of the same clamp compiles to branches, twice
  /// as slow in the lookup loop.
  static float Clamp(float t)
  {
    t = t > 0.f ? t : 0.f;
    return t < float(TableSize - 1) ? t : float(TableSize - 1);
  }
  static float ClampedPosition(float value, float minimum, float inverseStep)
  {
    return Clamp((value - minimum) * inverseStep);
  }
  static float ClampedPosition(float value, float minimum, float inverseStep, float scale)
  {
    return Clamp(((value - minimum) * scale) * inverseStep);
  }
  float Position(float value) const
  {
    return this->InverseStepScale == 1.f
      ? ClampedPosition(value, this->Minimum, this->InverseStep)
      : ClampedPosition(value, this->Minimum, this->InverseStep, this->InverseStepScale);
  }
};

} // namespace hvr
