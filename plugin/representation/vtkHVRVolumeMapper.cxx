// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkHVRVolumeMapper.h"

#include "vtkHybridVolumeRenderer.h"

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataSet.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkMath.h>
#include <vtkMatrix4x4.h>
#include <vtkMultiProcessController.h>
#include <vtkObjectFactory.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkOpenGLState.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkRenderer.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>
#include <vtk_glew.h>

#include <algorithm>
#include <limits>
#include <vector>

vtkStandardNewMacro(vtkHVRVolumeMapper);

vtkHVRVolumeMapper::vtkHVRVolumeMapper()
{
  // Transparent, so that the image is the volume alone, premultiplied, ready for the over blend.
  this->HybridRenderer->SetBackground(0, 0, 0, 0);
  this->HybridRenderer->SetInputIsLocalPiece(true);
}

vtkHVRVolumeMapper::~vtkHVRVolumeMapper() = default;

vtkHybridVolumeRenderer* vtkHVRVolumeMapper::GetHybridRenderer()
{
  return this->HybridRenderer;
}

vtkMTimeType vtkHVRVolumeMapper::GetMTime()
{
  return std::max(this->Superclass::GetMTime(), this->HybridRenderer->GetMTime());
}

int vtkHVRVolumeMapper::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
  return 1;
}

double* vtkHVRVolumeMapper::GetBounds()
{
  if (this->VolumeBounds[0] <= this->VolumeBounds[1])
  {
    std::copy(this->VolumeBounds, this->VolumeBounds + 6, this->Bounds);
    return this->Bounds;
  }
  vtkMath::UninitializeBounds(this->Bounds);
  vtkDataObject* data = this->GetNumberOfInputConnections(0) ? this->GetInputDataObject(0, 0)
                                                             : nullptr;
  if (auto* set = vtkDataSet::SafeDownCast(data))
    set->GetBounds(this->Bounds);
  else if (auto* composite = vtkCompositeDataSet::SafeDownCast(data))
    composite->GetBounds(this->Bounds);
  return this->Bounds;
}

void vtkHVRVolumeMapper::Render(vtkRenderer* renderer, vtkVolume* volume)
{
  vtkDataObject* data = this->GetNumberOfInputConnections(0) ? this->GetInputDataObject(0, 0)
                                                             : nullptr;
  auto* window = vtkOpenGLRenderWindow::SafeDownCast(renderer->GetRenderWindow());
  if (!data || !window)
    return;

  // A render at the window's interactive rate is a level of detail (ParaView asks for 5 frames
  // per second while the user interacts, 0.002 for a still render).
  this->LastRenderWasInteractive = window->GetDesiredUpdateRate() > 1.0;
  const int reduction = this->LastRenderWasInteractive ? this->InteractiveImageReduction : 1;
  int origin[2], size[2];
  renderer->GetTiledSizeAndOrigin(&size[0], &size[1], &origin[0], &origin[1]);
  if (size[0] < 1 || size[1] < 1)
    return;
  const int width = std::max(1, size[0] / reduction), height = std::max(1, size[1] / reduction);

  // The opaque image drawn so far. Across several ranks, the nearest opaque fragment of any rank
  // wins each pixel, as z-buffer compositing would pick it.
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  const bool distributed = controller && controller->GetNumberOfProcesses() > 1;
  const bool root = !distributed || controller->GetLocalProcessId() == 0;
  std::vector<float> windowDepth, color;
  ReadFramebuffer(window, origin, size, windowDepth, distributed ? &color : nullptr);
  // View depths compare across ranks whatever each rank's clipping range.
  std::vector<double> depth = ViewDepths(renderer, windowDepth);
  if (distributed)
    NearestOpaque(controller, depth, color);
  this->ComputeRayEndDepths(size, depth, reduction, width, height);

  vtkHybridVolumeRenderer* hvr = this->HybridRenderer;
  hvr->SetInputDataObject(data);
  hvr->SetInputArrayToProcess(0, 0, 0,
    this->ScalarMode == VTK_SCALAR_MODE_USE_CELL_FIELD_DATA
      ? vtkDataObject::FIELD_ASSOCIATION_CELLS
      : vtkDataObject::FIELD_ASSOCIATION_POINTS,
    this->ArrayName ? this->ArrayName : "");
  hvr->SetCamera(renderer->GetActiveCamera());
  hvr->SetImageSize(width, height);
  hvr->SetSamplesPerRay(this->LastRenderWasInteractive
      ? std::max(1, this->SamplesPerRay / this->InteractiveSampleReduction)
      : this->SamplesPerRay);
  hvr->SetErrorTarget(this->LastRenderWasInteractive ? 0.0 : this->ErrorTarget);
  vtkVolumeProperty* property = volume->GetProperty();
  hvr->SetColorTransferFunction(property->GetRGBTransferFunction(0));
  hvr->SetScalarOpacity(property->GetScalarOpacity(0));
  hvr->SetOpacityUnitDistance(property->GetScalarOpacityUnitDistance(0));
  hvr->SetRayEndDepths(this->RayEndDepths);
  hvr->Update();

  // Only rank 0 holds the image.
  vtkImageData* image = hvr->GetOutput();
  auto* rgba = vtkFloatArray::SafeDownCast(image->GetPointData()->GetArray("RGBAFloat"));
  int dimensions[3];
  image->GetDimensions(dimensions);
  if (!root || !rgba || dimensions[0] != width || dimensions[1] != height)
    return;

  // The over operator on premultiplied colour: C = C_vol + (1 - alpha_vol) C_opaque, and the
  // same for alpha.
  vtkOpenGLState* state = window->GetState();
  vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
  vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglDepthMask depthMask(state);
  vtkOpenGLState::ScopedglBlendFuncSeparate blendFunction(state);
  vtkOpenGLState::ScopedglViewport viewport(state);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglDepthMask(GL_FALSE);
  if (!distributed)
  {
    // The opaque image is the framebuffer's: blend there. The volume writes no depth.
    state->vtkglEnable(GL_BLEND);
    state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    window->DrawPixels(origin[0], origin[1], origin[0] + size[0] - 1, origin[1] + size[1] - 1, 0,
      0, width - 1, height - 1, width, height, 4, VTK_FLOAT, rgba->GetPointer(0));
    return;
  }
  // The opaque image is every rank's: blend over it here, and draw the finished picture at the
  // nearest depth, so that the ranks' depth compositing keeps rank 0's pixels everywhere.
  const float* volumeColor = rgba->GetPointer(0);
  for (int y = 0; y < size[1]; ++y)
    for (int x = 0; x < size[0]; ++x)
    {
      const std::size_t pixel = std::size_t(y) * size[0] + x;
      const std::size_t source = std::size_t(std::min(height - 1, y / reduction)) * width +
        std::size_t(std::min(width - 1, x / reduction));
      const float* v = volumeColor + 4 * source;
      for (int c = 0; c < 4; ++c)
        color[4 * pixel + c] = v[c] + (1.0f - v[3]) * color[4 * pixel + c];
    }
  state->vtkglDisable(GL_BLEND);
  window->DrawPixels(origin[0], origin[1], origin[0] + size[0] - 1, origin[1] + size[1] - 1, 0, 0,
    size[0] - 1, size[1] - 1, size[0], size[1], 4, VTK_FLOAT, color.data());
  vtkOpenGLState::ScopedglScissor scissor(state);
  vtkOpenGLState::ScopedglEnableDisable scissorTest(state, GL_SCISSOR_TEST);
  state->vtkglEnable(GL_SCISSOR_TEST);
  state->vtkglScissor(origin[0], origin[1], size[0], size[1]);
  state->vtkglDepthMask(GL_TRUE);
  state->vtkglClearDepth(0.0);
  state->vtkglClear(GL_DEPTH_BUFFER_BIT);
  state->vtkglClearDepth(1.0);
}

void vtkHVRVolumeMapper::ReadFramebuffer(vtkOpenGLRenderWindow* window, const int origin[2],
  const int size[2], std::vector<float>& depth, std::vector<float>* color)
{
  // The opaque geometry is drawn by now, into the framebuffer being drawn to.
  const std::size_t pixels = std::size_t(size[0]) * std::size_t(size[1]);
  depth.resize(pixels);
  vtkOpenGLState* state = window->GetState();
  GLint drawn = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &drawn);
  state->PushReadFramebufferBinding();
  state->vtkglBindFramebuffer(GL_READ_FRAMEBUFFER, drawn);
  state->vtkglPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(
    origin[0], origin[1], size[0], size[1], GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
  if (color)
  {
    color->resize(4 * pixels);
    glReadPixels(origin[0], origin[1], size[0], size[1], GL_RGBA, GL_FLOAT, color->data());
  }
  state->PopReadFramebufferBinding();
}

void vtkHVRVolumeMapper::NearestOpaque(
  vtkMultiProcessController* controller, std::vector<double>& depth, std::vector<float>& color)
{
  // The nearest view depth of any rank (one reduction), then, where ranks tie, the lowest rank
  // that has it; rank 0 sums the winners' colours, every other colour being zero.
  const std::size_t pixels = depth.size();
  const double rank = controller->GetLocalProcessId();
  std::vector<double> nearest(pixels), candidate(pixels), winner(pixels);
  controller->AllReduce(depth.data(), nearest.data(), vtkIdType(pixels), vtkCommunicator::MIN_OP);
  for (std::size_t p = 0; p < pixels; ++p)
    candidate[p] = depth[p] == nearest[p] ? rank : VTK_DOUBLE_MAX;
  controller->AllReduce(
    candidate.data(), winner.data(), vtkIdType(pixels), vtkCommunicator::MIN_OP);
  for (std::size_t p = 0; p < pixels; ++p)
    if (winner[p] != rank)
      std::fill_n(&color[4 * p], 4, 0.0f);
  std::vector<float> sum(color.size());
  controller->Reduce(
    color.data(), sum.data(), vtkIdType(color.size()), vtkCommunicator::SUM_OP, 0);
  color.swap(sum);
  depth.swap(nearest);
}

std::vector<double> vtkHVRVolumeMapper::ViewDepths(
  vtkRenderer* renderer, const std::vector<float>& windowDepth)
{
  // Window depth to view depth s (distance along the view direction): with the perspective
  // projection's z row, z_ndc = (P22 z_eye + P23) / -z_eye, so s = -z_eye = P23 / (z_ndc + P22).
  // Where nothing was drawn (window depth 1) the ray runs through.
  vtkCamera* camera = renderer->GetActiveCamera();
  vtkMatrix4x4* projection =
    camera->GetProjectionTransformMatrix(renderer->GetTiledAspectRatio(), -1, 1);
  const double p22 = projection->GetElement(2, 2), p23 = projection->GetElement(2, 3);
  std::vector<double> depth(windowDepth.size());
  for (std::size_t p = 0; p < depth.size(); ++p)
  {
    const double w = windowDepth[p];
    depth[p] = w >= 1.0 ? std::numeric_limits<double>::infinity() : p23 / ((2.0 * w - 1.0) + p22);
  }
  return depth;
}

void vtkHVRVolumeMapper::ComputeRayEndDepths(
  const int size[2], const std::vector<double>& depth, int reduction, int width, int height)
{
  this->RayEndDepths->SetNumberOfValues(vtkIdType(width) * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
    {
      // A reduced image takes the depth at its pixel's centre.
      const int fx = std::min(size[0] - 1, x * reduction + reduction / 2);
      const int fy = std::min(size[1] - 1, y * reduction + reduction / 2);
      this->RayEndDepths->SetValue(
        vtkIdType(y) * width + x, float(depth[std::size_t(fy) * size[0] + fx]));
    }
  this->RayEndDepths->Modified();
}

void vtkHVRVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "InteractiveImageReduction: " << this->InteractiveImageReduction << "\n";
  os << indent << "InteractiveSampleReduction: " << this->InteractiveSampleReduction << "\n";
  os << indent << "SamplesPerRay: " << this->SamplesPerRay << "\n";
  os << indent << "VolumeBounds: " << this->VolumeBounds[0] << " " << this->VolumeBounds[1] << " "
     << this->VolumeBounds[2] << " " << this->VolumeBounds[3] << " " << this->VolumeBounds[4]
     << " " << this->VolumeBounds[5] << "\n";
  os << indent << "LastRenderWasInteractive: " << this->LastRenderWasInteractive << "\n";
  os << indent << "HybridRenderer: " << this->HybridRenderer.Get() << "\n";
}
