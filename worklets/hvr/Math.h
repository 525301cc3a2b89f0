// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cmath>

namespace hvr
{

struct Vec3
{
  double X = 0, Y = 0, Z = 0;
};

inline Vec3 operator+(const Vec3& a, const Vec3& b)
{
  return { a.X + b.X, a.Y + b.Y, a.Z + b.Z };
}
inline Vec3 operator-(const Vec3& a, const Vec3& b)
{
  return { a.X - b.X, a.Y - b.Y, a.Z - b.Z };
}
inline Vec3 operator*(double s, const Vec3& a)
{
  return { s * a.X, s * a.Y, s * a.Z };
}
inline double Dot(const Vec3& a, const Vec3& b)
{
  return a.X * b.X + a.Y * b.Y + a.Z * b.Z;
}
inline Vec3 Cross(const Vec3& a, const Vec3& b)
{
  return { a.Y * b.Z - a.Z * b.Y, a.Z * b.X - a.X * b.Z, a.X * b.Y - a.Y * b.X };
}
inline double Length(const Vec3& a)
{
  return std::sqrt(Dot(a, a));
}
inline Vec3 Normalized(const Vec3& a)
{
  const double length = Length(a);
  return length > 0 ? (1.0 / length) * a : a;
}

/// The smaller and the larger of two values, where b is ignored if it is NaN (as std::fmin
/// and std::fmax do), inline: the library calls cost more than the rest of the kernels' work.
template <typename T>
inline T Min(T a, T b)
{
  return b < a ? b : a;
}
template <typename T>
inline T Max(T a, T b)
{
  return b > a ? b : a;
}

/// ceil(v) and floor(v) clamped to [low, high], by truncation after the clamp (which also keeps
/// an infinite v in range); NaN gives low.
inline int CeilClamped(double v, int low, int high)
{
  const double c = v > double(low) ? (v < double(high) ? v : double(high)) : double(low);
  const int i = int(c);
  return double(i) < c ? i + 1 : i;
}
inline int FloorClamped(double v, int low, int high)
{
  const double c = v > double(low) ? (v < double(high) ? v : double(high)) : double(low);
  const int i = int(c);
  return double(i) > c ? i - 1 : i;
}

/// Lexicographic order on coordinates. Used wherever two cells (possibly on two ranks, with
/// different local point ids) must make the same choice about a shared face.
inline bool LexicographicLess(const Vec3& a, const Vec3& b)
{
  if (a.X != b.X)
    return a.X < b.X;
  if (a.Y != b.Y)
    return a.Y < b.Y;
  return a.Z < b.Z;
}

} // namespace hvr
