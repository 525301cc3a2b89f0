// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#ifndef vtkSMHVRArrayTransferFunctionDomain_h
#define vtkSMHVRArrayTransferFunctionDomain_h

#include "hvrRepresentationModule.h"

#include <vtkSMDomain.h>

#include <string>

/**
 * The default of the Hybrid Volume Renderer filter's ColorTransferFunction and
 * ScalarOpacityFunction: the selected array's own colour map or opacity function, the ones
 * ParaView's colour map editor edits (its transfer function manager's, as a representation's
 * ColorBy takes them), ranged to the array's data unless the user fixed its range
 * (AutomaticRescaleRangeMode Never). In XML:
 *
 *   <HVRArrayTransferFunctionDomain name="array_function" function="color">  (or "opacity")
 *     <RequiredProperties>
 *       <Property name="Input" function="Input" />
 *       <Property name="SelectInputScalars" function="ArraySelection" />
 *     </RequiredProperties>
 *   </HVRArrayTransferFunctionDomain>
 */
class HVRREPRESENTATION_EXPORT vtkSMHVRArrayTransferFunctionDomain : public vtkSMDomain
{
public:
  static vtkSMHVRArrayTransferFunctionDomain* New();
  vtkTypeMacro(vtkSMHVRArrayTransferFunctionDomain, vtkSMDomain);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  int SetDefaultValues(vtkSMProperty* property, bool use_unchecked_values) override;

protected:
  vtkSMHVRArrayTransferFunctionDomain();
  ~vtkSMHVRArrayTransferFunctionDomain() override;

  int ReadXMLAttributes(vtkSMProperty* property, vtkPVXMLElement* element) override;

private:
  vtkSMHVRArrayTransferFunctionDomain(const vtkSMHVRArrayTransferFunctionDomain&) = delete;
  void operator=(const vtkSMHVRArrayTransferFunctionDomain&) = delete;

  bool Opacity = false;
};

#endif
