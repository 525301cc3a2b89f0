// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
//
// The plugin's server-manager XML against the filter: every property's command is a setter of
// vtkHybridVolumeRenderer, its default is the C++ default, and it is documented.

#include "vtkHybridVolumeRenderer.h"

#include "hvr/Render.h"

#include <gtest/gtest.h>

#include <vtkNew.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>

#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#ifndef HVR_PLUGIN_XML
#define HVR_PLUGIN_XML "plugin/HVRFilters.xml"
#endif

namespace
{

using Values = std::vector<double>;

template <int N>
Values Vector(const double* v)
{
  return Values(v, v + N);
}

/// The C++ default of each numeric property, by setter, read from a filter just made.
std::map<std::string, std::function<Values(vtkHybridVolumeRenderer*)>> Getters()
{
  using F = vtkHybridVolumeRenderer;
  return {
    { "SetMode", [](F* f) { return Values{ double(f->GetMode()) }; } },
    { "SetSmallCellThreshold", [](F* f) { return Values{ f->GetSmallCellThreshold() }; } },
    { "SetSamplesPerRay", [](F* f) { return Values{ double(f->GetSamplesPerRay()) }; } },
    { "SetIntegrationMode", [](F* f) { return Values{ double(f->GetIntegrationMode()) }; } },
    { "SetErrorTarget", [](F* f) { return Values{ f->GetErrorTarget() }; } },
    { "SetEarlyRayTermination",
      [](F* f) { return Values{ double(f->GetEarlyRayTermination()) }; } },
    { "SetShade", [](F* f) { return Values{ double(f->GetShade()) }; } },
    { "SetAmbient", [](F* f) { return Values{ f->GetAmbient() }; } },
    { "SetDiffuse", [](F* f) { return Values{ f->GetDiffuse() }; } },
    { "SetSpecular", [](F* f) { return Values{ f->GetSpecular() }; } },
    { "SetSpecularPower", [](F* f) { return Values{ f->GetSpecularPower() }; } },
    { "SetUseLightKit", [](F* f) { return Values{ double(f->GetUseLightKit()) }; } },
    { "SetImageSize",
      [](F* f) { return Values{ double(f->GetImageSize()[0]), double(f->GetImageSize()[1]) }; } },
    { "SetCameraMode", [](F* f) { return Values{ double(f->GetCameraMode()) }; } },
    { "SetCameraPosition", [](F* f) { return Vector<3>(f->GetCameraPosition()); } },
    { "SetCameraFocalPoint", [](F* f) { return Vector<3>(f->GetCameraFocalPoint()); } },
    { "SetCameraViewUp", [](F* f) { return Vector<3>(f->GetCameraViewUp()); } },
    { "SetCameraViewAngle", [](F* f) { return Values{ f->GetCameraViewAngle() }; } },
    { "SetOpacityPreset", [](F* f) { return Values{ double(f->GetOpacityPreset()) }; } },
    { "SetOpacityUnitDistance", [](F* f) { return Values{ f->GetOpacityUnitDistance() }; } },
    { "SetDevice", [](F* f) { return Values{ double(f->GetDevice()) }; } },
    { "SetNumberOfThreads", [](F* f) { return Values{ double(f->GetNumberOfThreads()) }; } },
    { "SetBackground", [](F* f) { return Vector<4>(f->GetBackground()); } },
    { "SetMemoryLimit", [](F* f) { return Values{ f->GetMemoryLimit() }; } },
    { "SetTileSizing", [](F* f) { return Values{ double(f->GetTileSizing()) }; } },
  };
}

Values Parse(const char* text)
{
  Values values;
  std::istringstream in(text ? text : "");
  double v;
  while (in >> v)
    values.push_back(v);
  return values;
}

} // namespace

TEST(PluginXml, EveryPropertyIsASetterWithTheCxxDefaultAndDocumented)
{
  vtkNew<vtkXMLDataParser> parser;
  parser->SetFileName(HVR_PLUGIN_XML);
  ASSERT_EQ(parser->Parse(), 1) << HVR_PLUGIN_XML;
  vtkXMLDataElement* proxy =
    parser->GetRootElement()->LookupElementWithName("SourceProxy");
  ASSERT_NE(proxy, nullptr);
  EXPECT_STREQ(proxy->GetAttribute("class"), "vtkHybridVolumeRenderer");

  vtkNew<vtkHybridVolumeRenderer> filter;
  const auto getters = Getters();
  std::set<std::string> seen;
  const std::set<std::string> others = { "SetInputConnection", "SetInputArrayToProcess",
    "SetColorTransferFunction", "SetScalarOpacity", "SetColorMapPresetFile" };
  for (int i = 0; i < proxy->GetNumberOfNestedElements(); ++i)
  {
    vtkXMLDataElement* property = proxy->GetNestedElement(i);
    const std::string kind = property->GetName();
    if (kind == "Documentation" || kind == "Hints")
      continue;
    const char* name = property->GetAttribute("name");
    const char* command = property->GetAttribute("command");
    ASSERT_NE(command, nullptr) << kind << " " << (name ? name : "?");
    EXPECT_NE(property->FindNestedElementWithName("Documentation"), nullptr)
      << name << " has no documentation";
    seen.insert(command);
    const auto getter = getters.find(command);
    if (getter == getters.end())
    {
      EXPECT_TRUE(others.count(command)) << command << " is not a known setter";
      continue;
    }
    EXPECT_EQ(std::string("Set") + name, command) << "the property is named after its setter";
    EXPECT_EQ(Parse(property->GetAttribute("default_values")), getter->second(filter))
      << name << ": the XML default is not the C++ default";
  }
  for (const auto& g : getters)
    EXPECT_TRUE(seen.count(g.first)) << g.first << " has no property in the XML";
  for (const std::string& o : others)
    EXPECT_TRUE(seen.count(o)) << o << " has no property in the XML";
  EXPECT_STREQ(filter->GetColorMapPresetFile(), "");
  // 0 is the threshold chosen for each frame; positive values below 1 count as 1.
  EXPECT_EQ(filter->GetSmallCellThreshold(), 0.0);
  EXPECT_EQ(hvr::RequestedSmallCellThreshold(0.0), 0.0);
  EXPECT_EQ(hvr::RequestedSmallCellThreshold(0.5), 1.0);
  EXPECT_EQ(hvr::RequestedSmallCellThreshold(64.0), 64.0);
}
