// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "Shading.h"

#include "Error.h"

#include <sstream>

namespace hvr
{

namespace
{
/// A camera light at elevation and azimuth in degrees, as vtkLight::SetDirectionAngle places it.
DirectionalLight CameraLight(double elevation, double azimuth, double intensity, const double rgb[3])
{
  const double e = elevation * M_PI / 180.0, a = azimuth * M_PI / 180.0;
  DirectionalLight light;
  light.Direction = { std::cos(e) * std::sin(a), std::sin(e), std::cos(e) * std::cos(a) };
  for (int c = 0; c < 3; ++c)
    light.Color[c] = intensity * rgb[c];
  return light;
}
} // namespace

LightingPreset ParseLightingPreset(const std::string& name)
{
  if (name == "kit")
    return LightingPreset::LightKit;
  if (name == "headlight")
    return LightingPreset::Headlight;
  throw Error("unknown lights '" + name + "': use kit (ParaView's light kit) or headlight");
}

std::vector<DirectionalLight> MakeLights(LightingPreset preset)
{
  if (preset == LightingPreset::Headlight)
  {
    const double white[3] = { 1, 1, 1 };
    return { CameraLight(0, 0, 1.0, white) };
  }
  // vtkLightKit's warmth table (a piecewise-linear function over 64 entries on [0, 1]) at the
  // default warmths 0.6 (key), 0.4 (fill) and 0.5 (back and head), as vtkLightKit's
  // GetKeyLightColor, GetFillLightColor, GetBackLightColor and GetHeadLightColor return them.
  const double key[3] = { 1.0, 0.97232, 0.90222 };
  const double fill[3] = { 0.90824, 0.93314, 1.0 };
  const double neutral[3] = { 0.9998, 0.9998, 0.9998 };
  const double intensity = 0.75;
  return { CameraLight(0, 0, intensity / 3.0, neutral), CameraLight(50, 10, intensity, key),
    CameraLight(-75, -10, intensity / 3.0, fill), CameraLight(0, 110, intensity / 3.5, neutral),
    CameraLight(0, -110, intensity / 3.5, neutral) };
}

void ShadingParameters::Validate() const
{
  const double values[4] = { this->Ambient, this->Diffuse, this->Specular, this->SpecularPower };
  const char* names[4] = { "Ambient", "Diffuse", "Specular", "SpecularPower" };
  for (int i = 0; i < 4; ++i)
    if (!(values[i] >= 0.0) || !std::isfinite(values[i]))
    {
      std::ostringstream text;
      text << "shading " << names[i] << " must be a finite number of at least 0 (ParaView's "
           << "range is 0 to 1, and 0 to 100 for SpecularPower), not " << values[i];
      throw Error(text.str());
    }
  for (const DirectionalLight& light : this->Lights)
    if (!(Length(light.Direction) > 0.0) || !std::isfinite(Length(light.Direction)))
      throw Error("a shading light has no direction: give each light a nonzero direction");
}

} // namespace hvr
