// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The whole pipeline in one process. The distributed filter runs the same phases with the
// exchange between the object-order and image-order sampling.

#include "AssessCells.h"
#include "Composite.h"
#include "SampleCells.h"
#include "SampleLattice.h"
#include "TetMesh.h"
#include "TransferFunction.h"
#include "device/Device.h"

#include <string>
#include <vector>

namespace hvr
{

/// The three modes are three thresholds (paper Fig. 2).
enum class RenderMode
{
  ObjectOrder,
  ImageOrder,
  Hybrid
};

RenderMode ParseRenderMode(const std::string& name);
const char* RenderModeName(RenderMode mode);

/// The hybrid default threshold: cells with fewer estimated samples are sampled in object order.
/// It is a 256th of the image's pixels, because the estimate (pixels covered x depth samples)
/// grows with the image area. The threshold sweeps in docs/performance.md found 256 best at 256²,
/// 1024 at 512² and 4096 at 1024².
inline double AutomaticSmallCellThreshold(int width, int height)
{
  const double threshold = double(width) * double(height) / 256.0;
  return threshold > 1.0 ? threshold : 1.0;
}

/// The threshold to use for a requested one: requested itself (at least 1) when positive, the
/// automatic one when 0.
inline double ChooseSmallCellThreshold(double requested, int width, int height)
{
  return requested > 0 ? (requested > 1.0 ? requested : 1.0)
                       : AutomaticSmallCellThreshold(width, height);
}

/// Object order: infinity; image order: 1; hybrid: the given threshold.
double EffectiveThreshold(RenderMode mode, double threshold);

struct RenderStatistics
{
  double AssessSeconds = 0;
  SamplingCounters ObjectOrder; ///< small cells
  SamplingCounters ImageOrder;  ///< large cells
  double CompositeSeconds = 0;
  double TotalSeconds = 0;
  std::uint64_t SmallCells = 0, LargeCells = 0, CulledCells = 0;
  std::uint64_t PartialCompositesComposited = 0;
};

struct Image
{
  int Width = 0, Height = 0;
  std::vector<float> Rgba; ///< 4 floats a pixel, row 0 at the bottom
};

/// Assess, sample small cells, sample large cells (per tile), composite.
Image RenderSingleProcess(const device::Invoker& invoker, const TetMesh& mesh,
  const SampleLattice& lattice, const TransferFunctionTable& table, double threshold,
  const float background[4], RenderStatistics& statistics,
  const ProgressCallback& progress = nullptr);

} // namespace hvr
