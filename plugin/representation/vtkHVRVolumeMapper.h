// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// A volume mapper that renders its input with the hybrid renderer (vtkHybridVolumeRenderer) at
// the renderer's camera and size, with the volume property's colour map, scalar opacity and
// scalar opacity unit distance, over a transparent background, and blends the image over what
// the renderer has drawn: C = C_vol + (1 - alpha_vol) C_behind (the image is premultiplied by
// its own opacity, so this is the over operator of the paper's front-to-back composite).
//
// The input is any data set or composite data set the renderer takes, each rank its own piece:
// under MPI every rank must render every frame, since the render is collective. Rays end at the
// nearest opaque depth of the depth buffer. With several ranks, the ranks' opaque images are
// depth-composited first (one reduction of view depths, one of colours to rank 0; a third picks
// the lowest rank where depths tie), and rank 0 draws
// the finished picture at the nearest depth, so that the view's own depth compositing of the
// ranks' images keeps it.
// While the window asks for an interactive update rate, it renders a level of detail: the image
// reduced by InteractiveImageReduction and SamplesPerRay divided by InteractiveSampleReduction.

#include "hvrRepresentationModule.h"

#include <vtkAbstractVolumeMapper.h>
#include <vtkNew.h>

#include <vector>

class vtkFloatArray;
class vtkHybridVolumeRenderer;
class vtkMultiProcessController;
class vtkOpenGLRenderWindow;

class HVRREPRESENTATION_EXPORT vtkHVRVolumeMapper : public vtkAbstractVolumeMapper
{
public:
  static vtkHVRVolumeMapper* New();
  vtkTypeMacro(vtkHVRVolumeMapper, vtkAbstractVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  void Render(vtkRenderer* renderer, vtkVolume* volume) override;

  double* GetBounds() override;
  using vtkAbstractVolumeMapper::GetBounds;

  /// The hybrid renderer this mapper drives; its Mode, SmallCellThreshold, SamplesPerRay,
  /// Device and NumberOfThreads are the mapper's (the camera, size, transfer function and
  /// background are set on every render).
  vtkHybridVolumeRenderer* GetHybridRenderer();

  ///@{
  /// Level of detail while interacting (desired update rate above 1 frame per second): image
  /// width and height divided by InteractiveImageReduction (default 2), samples per ray divided
  /// by InteractiveSampleReduction (default 4).
  vtkSetClampMacro(InteractiveImageReduction, int, 1, 64);
  vtkGetMacro(InteractiveImageReduction, int);
  vtkSetClampMacro(InteractiveSampleReduction, int, 1, 1000);
  vtkGetMacro(InteractiveSampleReduction, int);
  ///@}

  ///@{
  /// Samples per ray of a still render. Default 1000, as vtkHybridVolumeRenderer's.
  vtkSetClampMacro(SamplesPerRay, int, 1, 100000);
  vtkGetMacro(SamplesPerRay, int);
  ///@}

  ///@{
  /// The error target of a still render (vtkHybridVolumeRenderer::ErrorTarget); interactive
  /// renders take the reduced SamplesPerRay instead, without the target's pilot renders.
  /// Default 0: SamplesPerRay.
  vtkSetClampMacro(ErrorTarget, double, 0.0, 1.0);
  vtkGetMacro(ErrorTarget, double);
  ///@}

  ///@{
  /// The bounds this volume reports: those of the whole data over all ranks (the
  /// representation sets them), or, when never set or inverted, the local input's.
  vtkSetVector6Macro(VolumeBounds, double);
  vtkGetVector6Macro(VolumeBounds, double);
  ///@}

  /// True when the last render was a level of detail.
  vtkGetMacro(LastRenderWasInteractive, bool);

  vtkMTimeType GetMTime() override;

protected:
  vtkHVRVolumeMapper();
  ~vtkHVRVolumeMapper() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;

  /// The depth buffer (window depths) and, when color is given, the RGBA colour of what has been
  /// drawn in the renderer's viewport.
  static void ReadFramebuffer(vtkOpenGLRenderWindow* window, const int origin[2],
    const int size[2], std::vector<float>& depth, std::vector<float>* color);
  /// The view depth (distance along the view direction) of every window depth.
  static std::vector<double> ViewDepths(
    vtkRenderer* renderer, const std::vector<float>& windowDepth);
  /// Depth compositing of every rank's opaque image: depth becomes the nearest view depth of any
  /// rank on every rank, and color, on rank 0, the colour of that nearest fragment.
  static void NearestOpaque(
    vtkMultiProcessController* controller, std::vector<double>& depth, std::vector<float>& color);
  /// RayEndDepths: the view depths at every pixel of the HVR image.
  void ComputeRayEndDepths(
    const int size[2], const std::vector<double>& depth, int reduction, int width, int height);

  vtkNew<vtkHybridVolumeRenderer> HybridRenderer;
  vtkNew<vtkFloatArray> RayEndDepths;
  int InteractiveImageReduction = 2;
  int InteractiveSampleReduction = 4;
  int SamplesPerRay = 1000;
  double ErrorTarget = 0.0;
  bool LastRenderWasInteractive = false;
  double VolumeBounds[6] = { 1, -1, 1, -1, 1, -1 };

private:
  vtkHVRVolumeMapper(const vtkHVRVolumeMapper&) = delete;
  void operator=(const vtkHVRVolumeMapper&) = delete;
};
