// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkSMHVRArrayTransferFunctionDomain.h"

#include <vtkDataObject.h>
#include <vtkObjectFactory.h>
#include <vtkPVArrayInformation.h>
#include <vtkPVDataInformation.h>
#include <vtkPVXMLElement.h>
#include <vtkSMPropertyHelper.h>
#include <vtkSMProxy.h>
#include <vtkSMProxyProperty.h>
#include <vtkSMStringVectorProperty.h>
#include <vtkSMTransferFunctionManager.h>
#include <vtkSMTransferFunctionProxy.h>

#include <cstring>

vtkStandardNewMacro(vtkSMHVRArrayTransferFunctionDomain);

vtkSMHVRArrayTransferFunctionDomain::vtkSMHVRArrayTransferFunctionDomain() = default;

vtkSMHVRArrayTransferFunctionDomain::~vtkSMHVRArrayTransferFunctionDomain() = default;

int vtkSMHVRArrayTransferFunctionDomain::ReadXMLAttributes(
  vtkSMProperty* property, vtkPVXMLElement* element)
{
  if (!this->Superclass::ReadXMLAttributes(property, element))
    return 0;
  const char* function = element->GetAttribute("function");
  if (!function || (std::strcmp(function, "color") != 0 && std::strcmp(function, "opacity") != 0))
  {
    vtkErrorMacro("HVRArrayTransferFunctionDomain needs function=\"color\" or "
                  "function=\"opacity\", not '"
      << (function ? function : "") << "'.");
    return 0;
  }
  this->Opacity = std::strcmp(function, "opacity") == 0;
  return 1;
}

int vtkSMHVRArrayTransferFunctionDomain::SetDefaultValues(
  vtkSMProperty* property, bool use_unchecked_values)
{
  auto* target = vtkSMProxyProperty::SafeDownCast(property);
  auto* selection =
    vtkSMStringVectorProperty::SafeDownCast(this->GetRequiredProperty("ArraySelection"));
  vtkSMProxy* owner = property ? property->GetParent() : nullptr;
  if (!target || !selection || !owner)
    return 0;
  // SelectInputScalars: association, then the array's name.
  vtkSMPropertyHelper helper(selection);
  helper.SetUseUnchecked(use_unchecked_values);
  const char* name = helper.GetInputArrayNameToProcess();
  if (!name || !*name)
    return 0;

  vtkNew<vtkSMTransferFunctionManager> manager;
  vtkSMSessionProxyManager* proxies = owner->GetSessionProxyManager();
  vtkSMProxy* function = this->Opacity ? manager->GetOpacityTransferFunction(name, proxies)
                                       : manager->GetColorTransferFunction(name, proxies);
  if (!function)
    return 0;

  // Ranged to the data, as a representation's ColorBy ranges a new colour map, unless the user
  // fixed the range. The opacity function follows its colour map's mode.
  vtkSMProxy* colors =
    this->Opacity ? manager->GetColorTransferFunction(name, proxies) : function;
  const bool fixed = colors && colors->GetProperty("AutomaticRescaleRangeMode") &&
    vtkSMPropertyHelper(colors, "AutomaticRescaleRangeMode").GetAsInt() ==
      vtkSMTransferFunctionManager::NEVER;
  vtkPVDataInformation* data = this->GetInputDataInformation("Input");
  const int association = helper.GetInputArrayAssociation();
  vtkPVArrayInformation* array = data ? data->GetArrayInformation(name, association) : nullptr;
  if (!fixed && array && array->GetNumberOfComponents() == 1)
  {
    const double* range = array->GetComponentRange(0);
    vtkSMTransferFunctionProxy::RescaleTransferFunction(function, range[0], range[1], false);
  }

  if (use_unchecked_values)
    target->SetUncheckedProxy(0, function);
  else
    target->SetProxy(0, function);
  return 1;
}

void vtkSMHVRArrayTransferFunctionDomain::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Function: " << (this->Opacity ? "opacity" : "color") << "\n";
}
