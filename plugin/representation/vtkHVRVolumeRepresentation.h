// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// ParaView's "HVR Volume" representation: each rank keeps its own piece of the data, as the
// pipeline gave it (no redistribution and no ordered compositing: the hybrid scheme needs
// neither), and vtkHVRVolumeMapper renders the pieces together at the view's camera, size and
// background with the representation's colour map, scalar opacity function and scalar opacity
// unit distance (vtkVolumeRepresentation's volume property).

#include "hvrRepresentationModule.h"

#include <vtkNew.h>
#include <vtkSmartPointer.h>
#include <vtkVolumeRepresentation.h>

class vtkHVRVolumeMapper;

class HVRREPRESENTATION_EXPORT vtkHVRVolumeRepresentation : public vtkVolumeRepresentation
{
public:
  static vtkHVRVolumeRepresentation* New();
  vtkTypeMacro(vtkHVRVolumeRepresentation, vtkVolumeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  int ProcessViewRequest(vtkInformationRequestKey* request, vtkInformation* inInfo,
    vtkInformation* outInfo) override;

  ///@{
  /// Forwarded to the hybrid renderer (vtkHybridVolumeRenderer's properties and defaults):
  /// mode (default hybrid), small-cell threshold (default 0: automatic), samples per ray of a
  /// still render (default 1000), device (default TBB) and threads (default 0: all).
  void SetMode(int mode);
  void SetSmallCellThreshold(double threshold);
  void SetSamplesPerRay(int samples);
  void SetErrorTarget(double target); ///< still renders only (default 0: SamplesPerRay)
  void SetDevice(int device);
  void SetNumberOfThreads(int threads);
  ///@}

  ///@{
  /// Volume shading, under the names of ParaView's volume representations (its Shade, Ambient,
  /// Diffuse, Specular and Specular Power): forwarded to the hybrid renderer, which lights with
  /// ParaView's default light kit (vtkHybridVolumeRenderer::Shade). Defaults off, 0, 1, 0, 100.
  void SetShade(bool shade);
  void SetAmbient(double ambient);
  void SetDiffuse(double diffuse);
  void SetSpecular(double specular);
  void SetSpecularPower(double power);
  ///@}

  ///@{
  /// Level of detail while the user interacts: image and samples-per-ray reductions (defaults
  /// 2 and 4).
  void SetInteractiveImageReduction(int reduction);
  void SetInteractiveSampleReduction(int reduction);
  ///@}

  vtkHVRVolumeMapper* GetMapper() { return this->Mapper; }

protected:
  vtkHVRVolumeRepresentation();
  ~vtkHVRVolumeRepresentation() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  bool AddToView(vtkView* view) override;
  bool RemoveFromView(vtkView* view) override;

  void ForwardProgress(vtkObject* caller, unsigned long, void*);

  vtkNew<vtkHVRVolumeMapper> Mapper;
  vtkSmartPointer<vtkDataObject> LocalPiece;

private:
  vtkHVRVolumeRepresentation(const vtkHVRVolumeRepresentation&) = delete;
  void operator=(const vtkHVRVolumeRepresentation&) = delete;
};
