// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// VTK's transfer functions and ParaView's colour-map presets to hvr::TransferFunction.

#include "hvrFiltersModule.h"

#include "hvr/TransferFunction.h"

#include <string>

class vtkColorTransferFunction;
class vtkPiecewiseFunction;

namespace hvr
{

/// Samples the functions as VTK evaluates them (their colour space, midpoints and sharpness
/// included) at TransferFunctionTable::TableSize points over [minimum, maximum]. A null opacity
/// function takes the preset's opacity; a null colour function is ParaView's Cool to Warm,
/// interpolated in the diverging space as ParaView does.
HVRFILTERS_EXPORT TransferFunction SampleVtkTransferFunction(vtkColorTransferFunction* colors,
  vtkPiecewiseFunction* opacity, OpacityPreset preset, double minimum, double maximum);

/// Reads a ParaView colour-map preset file (the JSON that "Export preset" writes: a list of
/// presets with "RGBPoints", "ColorSpace" and optionally "Points" for opacity) into VTK functions,
/// stretched to [minimum, maximum] as ParaView does when it applies a preset. name picks a preset
/// in the file (empty: the first). Returns false when the preset has no opacity points (the
/// opacity function is then left empty). Throws hvr::Error naming what is wrong with the file.
HVRFILTERS_EXPORT bool ReadColorMapPreset(const std::string& path, const std::string& name,
  double minimum, double maximum, vtkColorTransferFunction* colors, vtkPiecewiseFunction* opacity);

} // namespace hvr
