# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
# The "HVR Volume" representation: a volume mapper that runs the hybrid renderer at the render
# view's camera and size, and the representation that gives it the local piece of the data;
# and the server-manager domain that defaults the filter's transfer functions to the array's.
vtk_module_add_module(HVR::Representation
  CLASSES vtkHVRVolumeMapper vtkHVRVolumeRepresentation vtkSMHVRArrayTransferFunctionDomain)
