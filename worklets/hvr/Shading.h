// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Gradient-based Blinn-Phong shading (Effects::Shading), constant over each cell's stretch of a
// ray.
//
// The scalar is linear in a tetrahedron, f(P) = sum_i f_i l_i(P), so its gradient
// grad f = sum_i f_i g_i (g_i the barycentric gradients, TetrahedronFrame) is one vector a cell,
// and the normal N = grad f / |grad f| with it. The lights are directional and fixed to the
// camera (vtkLightKit's and VTK's headlight are camera lights), so each has one direction L in
// the world, and a pixel's view direction V = -D / |D| is one vector along its ray. A sample of
// colour c (the transfer function's) then emits, for every sample a cell owns on a pixel's ray,
//   c' = (Ambient + Diffuse sum_l I_l |N . L_l|) c + Specular sum_l I_l max(N_l . H_l, 0)^p,
// with I_l the light's colour times its intensity, H_l = (L_l + V) / |L_l + V| the half vector,
// p = SpecularPower, and N_l = N turned to face light l (the sign of N . L_l): two-sided
// lighting, as vtkRenderer's default TwoSidedLighting gives VTK's volume mappers, so the sign of
// the gradient does not matter. Its opacity is unchanged. A cell whose scalar is constant has no
// gradient and no normal: it gets the ambient term alone, c' = Ambient c, as VTK's GPU ray cast
// mapper gives a zero gradient (its normal is the zero vector). No clamping: c' may exceed 1
// where several lights add, as in VTK, and the image's conversion to 8 bits clamps.
//
// So a cell-pixel pair has one factor pair (ShadingFactors), computed once, and a sample's
// shaded colour is one multiply-add a channel. The exact integration shades its segments the
// same way: the factors are constant on a segment, so the integral of c' tau e^-D is
// (Ambient + diffuse) times the unshaded colour plus the specular term times the opacity.
//
// VTK's GPU volume mapper evaluates the specular term with Phong's reflection vector, max(R . V,
// 0)^p; this is Blinn-Phong's half vector, as asked of the renderer. For the headlight, whose
// direction is the view direction at the image centre, the two agree there.

#include "Math.h"
#include "PixelWindow.h"
#include "SampleLattice.h"

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace hvr
{

/// A directional light fixed to the camera: Direction points from the scene towards the light in
/// camera coordinates (x right, y up, z towards the viewer, vtkLight's camera-light frame), and
/// Color is its colour times its intensity.
struct DirectionalLight
{
  Vec3 Direction;
  double Color[3];
};

/// Which lights shade the volume.
enum class LightingPreset
{
  LightKit, ///< ParaView's default render view light kit (vtkLightKit's defaults)
  Headlight ///< one white light of intensity 1 at the eye (VTK's default light)
};

/// "kit" or "headlight"; throws hvr::Error on anything else.
LightingPreset ParseLightingPreset(const std::string& name);

/// The lights of a preset. LightKit: vtkLightKit's five lights with its defaults (ParaView's
/// render view uses them, UseLight on): key light intensity 0.75 at elevation 50, azimuth 10,
/// warmth 0.6; fill light 0.75 / 3 at -75, -10, warmth 0.4; two back lights 0.75 / 3.5 at 0, +110
/// and 0, -110, warmth 0.5; headlight 0.75 / 3, warmth 0.5. A light at elevation e and azimuth a
/// lies in direction (cos e sin a, sin e, cos e cos a) (vtkLight::SetDirectionAngle), and the
/// colours are vtkLightKit's warmth table at those warmths.
std::vector<DirectionalLight> MakeLights(LightingPreset preset);

/// Blinn-Phong parameters, with ParaView's volume representation defaults (Ambient 0,
/// Diffuse 1, Specular 0, SpecularPower 100) and the light kit.
struct ShadingParameters
{
  bool Enabled = false;
  double Ambient = 0.0;
  double Diffuse = 1.0;
  double Specular = 0.0;
  double SpecularPower = 100.0;
  std::vector<DirectionalLight> Lights = MakeLights(LightingPreset::LightKit);

  /// Throws hvr::Error naming a coefficient out of range (negative, not finite).
  void Validate() const;
};

/// What a cell-pixel pair does to a sample's colour c: c' = Diffuse c + Specular, a channel
/// (Diffuse here includes the ambient term).
struct ShadingFactors
{
  float Diffuse[3];
  float Specular[3];
};

/// The normal of a cell-pixel pair waiting for its factors (SampleCells records one for every
/// pair that wrote a sample): the unit gradient (zero for a constant cell) and the tile's local
/// pixel.
struct ShadingRecord
{
  float Normal[3];
  std::int32_t Local;
};

/// The lights in the world: camera coordinates turned into the lattice's frame.
struct WorldLights
{
  WorldLights(const ShadingParameters& shading, const SampleLattice& lattice)
    : Ambient(shading.Ambient)
    , Diffuse(shading.Diffuse)
    , Specular(shading.Specular)
    , SpecularPower(shading.SpecularPower)
    , WholePower(shading.SpecularPower >= 0.0 && shading.SpecularPower <= 4096.0 &&
          shading.SpecularPower == std::floor(shading.SpecularPower)
        ? int(shading.SpecularPower)
        : -1)
  {
    for (const DirectionalLight& light : shading.Lights)
    {
      const Vec3& c = light.Direction;
      DirectionalLight world = light;
      world.Direction = Normalized(
        c.X * lattice.Right + (c.Y * lattice.Up + (-c.Z) * lattice.Forward));
      this->Lights.push_back(world);
    }
  }

  /// The factors for unit normal n (or zero) seen along view direction v (unit, towards the
  /// eye).
  ShadingFactors Factors(const Vec3& n, const Vec3& v) const
  {
    return this->FactorsWith(n, [&](std::size_t l) { return this->HalfVector(l, v); });
  }

  /// The factors of a record of the tile whose first pixel is (x0, y0) and width width.
  ShadingFactors Factors(
    const ShadingRecord& r, const SampleLattice& lattice, int x0, int y0, int width) const
  {
    const Vec3 n{ r.Normal[0], r.Normal[1], r.Normal[2] };
    if (this->Specular == 0.0)
      return this->FactorsWith(n, [](std::size_t) { return Vec3{ 0, 0, 0 }; }); // no half vector
    return this->Factors(n, ViewDirection(lattice, x0 + r.Local % width, y0 + r.Local / width));
  }

  /// The unit vector towards the eye along the ray of pixel (x, y).
  static Vec3 ViewDirection(const SampleLattice& lattice, int x, int y)
  {
    return Normalized(-1.0 * lattice.RayDirection(x, y));
  }

  /// Light l's half vector for view direction v, (L + V) / |L + V|.
  Vec3 HalfVector(std::size_t l, const Vec3& v) const
  {
    return Normalized(this->Lights[l].Direction + v);
  }

  /// The factors for unit normal n (or zero), with half(l) the half vector of light l (read only
  /// when Specular is not 0).
  template <typename Half>
  ShadingFactors FactorsWith(const Vec3& n, const Half& half) const
  {
    double diffuse[3] = { 0, 0, 0 }, specular[3] = { 0, 0, 0 };
    if (Dot(n, n) > 0.0)
      for (std::size_t l = 0; l < this->Lights.size(); ++l)
      {
        const DirectionalLight& light = this->Lights[l];
        const double nl = Dot(n, light.Direction);
        const double side = nl < 0.0 ? -1.0 : 1.0; // two-sided: the normal faces the light
        for (int c = 0; c < 3; ++c)
          diffuse[c] += light.Color[c] * side * nl;
        if (this->Specular == 0.0)
          continue; // ParaView's default: no highlight to compute
        const double nh = side * Dot(n, half(l));
        const double highlight = nh > 0.0 ? this->Highlight(nh) : 0.0;
        for (int c = 0; c < 3; ++c)
          specular[c] += light.Color[c] * highlight;
      }
    ShadingFactors f;
    for (int c = 0; c < 3; ++c)
    {
      f.Diffuse[c] = float(this->Ambient + this->Diffuse * diffuse[c]);
      f.Specular[c] = float(this->Specular * specular[c]);
    }
    return f;
  }

  /// nh^SpecularPower for 0 < nh <= 1. A whole power (ParaView's default 100 among them) is
  /// taken by squaring, in at most 2 log2(p) multiplications, where std::pow took about 15 ns a
  /// call, for each light of each cell-pixel pair. Its rounding differs from std::pow's by a few
  /// units in the last place of the double, far below the float factor's.
  double Highlight(double nh) const
  {
    if (this->WholePower < 0)
      return std::pow(nh, this->SpecularPower);
    double result = 1.0, square = nh;
    for (int p = this->WholePower; p != 0; p >>= 1)
    {
      if (p & 1)
        result *= square;
      square *= square;
    }
    return result;
  }

  double Ambient, Diffuse, Specular, SpecularPower;
  /// SpecularPower when it is a whole number up to 4096, else -1 (Highlight calls std::pow).
  int WholePower = -1;
  std::vector<DirectionalLight> Lights;
};

/// The factors of the records of one tile, with each pixel's half vectors computed once: a tile
/// of TileSize^2 pixels has thousands of cell-pixel pairs, and normalising L + V for each light of
/// each pair cost more than the rest of its factors. The numbers are Factors(record, ...)'s, from
/// the same operations.
class TileShading
{
public:
  TileShading(const WorldLights& lights, const SampleLattice& lattice, const PixelWindow& tile,
    std::size_t records)
    : Lights(lights)
    , Lattice(lattice)
    , Tile(tile)
  {
    // Only where there are more pairs than pixels, and a highlight to compute.
    const std::size_t pixels = std::size_t(tile.Width()) * std::size_t(tile.Height());
    if (lights.Specular == 0.0 || records < pixels)
      return;
    const std::size_t count = lights.Lights.size();
    this->Halves.resize(pixels * count);
    for (std::size_t local = 0; local < pixels; ++local)
    {
      const Vec3 v = WorldLights::ViewDirection(lattice, tile.X0 + int(local) % tile.Width(),
        tile.Y0 + int(local) / tile.Width());
      for (std::size_t l = 0; l < count; ++l)
        this->Halves[local * count + l] = lights.HalfVector(l, v);
    }
  }

  ShadingFactors Factors(const ShadingRecord& r) const
  {
    if (this->Halves.empty())
      return this->Lights.Factors(r, this->Lattice, this->Tile.X0, this->Tile.Y0,
        this->Tile.Width());
    const Vec3* halves = &this->Halves[std::size_t(r.Local) * this->Lights.Lights.size()];
    return this->Lights.FactorsWith(Vec3{ r.Normal[0], r.Normal[1], r.Normal[2] },
      [halves](std::size_t l) { return halves[l]; });
  }

private:
  const WorldLights& Lights;
  const SampleLattice& Lattice;
  PixelWindow Tile;
  std::vector<Vec3> Halves; ///< pixel after pixel, the lights' half vectors
};

/// The unit gradient of a tetrahedron's linear scalar (zero when it is constant), from its
/// scalars f and barycentric gradients g (TetrahedronFrame). Written sum_i (f_i - f_0) g_i
/// (the g_i sum to zero), so that a constant cell's gradient is exactly zero rather than the
/// rounding of sum_i f_i g_i, which has no direction to shade with.
inline void CellNormal(const float f[4], const Vec3 g[4], float normal[3])
{
  Vec3 gradient{ 0, 0, 0 };
  for (int i = 1; i < 4; ++i)
    gradient = gradient + (double(f[i]) - double(f[0])) * g[i];
  const double length = Length(gradient);
  const bool usable = length > 0.0 && std::isfinite(length);
  normal[0] = usable ? float(gradient.X / length) : 0.f;
  normal[1] = usable ? float(gradient.Y / length) : 0.f;
  normal[2] = usable ? float(gradient.Z / length) : 0.f;
}

} // namespace hvr
