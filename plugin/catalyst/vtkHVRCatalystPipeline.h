// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The C++ Catalyst pipeline (no Python needed): every OutputEvery steps (and when the adaptor
// forces output) it renders the "input" grid each rank handed to Catalyst with
// vtkHybridVolumeRenderer over all ranks, and rank 0 writes the image to ImagePattern with the
// step number (printf style), and the float image to RawPattern if set.

#include <vtkCPPipeline.h>
#include <vtkNew.h>

#include <string>

class vtkHybridVolumeRenderer;

class vtkHVRCatalystPipeline : public vtkCPPipeline
{
public:
  static vtkHVRCatalystPipeline* New();
  vtkTypeMacro(vtkHVRCatalystPipeline, vtkCPPipeline);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Render every this many steps. Default 1.
  vtkSetClampMacro(OutputEvery, int, 1, VTK_INT_MAX);
  vtkGetMacro(OutputEvery, int);
  ///@}

  ///@{
  /// File name patterns with one integer field for the step. Defaults "hvr_%06d.png" and empty
  /// (no float image).
  vtkSetStdStringFromCharMacro(ImagePattern);
  vtkGetCharFromStdStringMacro(ImagePattern);
  vtkSetStdStringFromCharMacro(RawPattern);
  vtkGetCharFromStdStringMacro(RawPattern);
  ///@}

  /// The renderer the pipeline runs: set its properties (mode, size, array, camera, transfer
  /// function, ...) before the first step.
  vtkHybridVolumeRenderer* GetRenderer();

  /// Seconds the last render took on the slowest rank (its TotalSeconds), 0 before any.
  double GetLastRenderSeconds() const { return this->LastRenderSeconds; }

  int RequestDataDescription(vtkCPDataDescription* description) override;
  int CoProcess(vtkCPDataDescription* description) override;

protected:
  vtkHVRCatalystPipeline();
  ~vtkHVRCatalystPipeline() override;

private:
  vtkHVRCatalystPipeline(const vtkHVRCatalystPipeline&) = delete;
  void operator=(const vtkHVRCatalystPipeline&) = delete;

  int OutputEvery = 1;
  std::string ImagePattern = "hvr_%06d.png";
  std::string RawPattern;
  double LastRenderSeconds = 0;
  vtkNew<vtkHybridVolumeRenderer> Renderer;
};
