// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "RenderPipeline.h"

#include "Error.h"

#include <chrono>
#include <limits>

namespace hvr
{

RenderMode ParseRenderMode(const std::string& name)
{
  if (name == "object")
    return RenderMode::ObjectOrder;
  if (name == "image")
    return RenderMode::ImageOrder;
  if (name == "hybrid")
    return RenderMode::Hybrid;
  throw Error("unknown mode '" + name + "': use object, image or hybrid");
}

const char* RenderModeName(RenderMode mode)
{
  switch (mode)
  {
    case RenderMode::ObjectOrder:
      return "object";
    case RenderMode::ImageOrder:
      return "image";
    case RenderMode::Hybrid:
      return "hybrid";
  }
  return "?";
}

double EffectiveThreshold(RenderMode mode, double threshold)
{
  switch (mode)
  {
    case RenderMode::ObjectOrder:
      return std::numeric_limits<double>::infinity();
    case RenderMode::ImageOrder:
      return 1.0;
    case RenderMode::Hybrid:
      return threshold;
  }
  return threshold;
}

Image RenderSingleProcess(const device::Invoker& invoker, const TetMesh& mesh,
  const SampleLattice& lattice, const TransferFunctionTable& table, double threshold,
  const float background[4], RenderStatistics& statistics, const ProgressCallback& progress)
{
  using Clock = std::chrono::steady_clock;
  auto since = [](Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  };
  const Clock::time_point start = Clock::now();
  auto report = [&](double from, double to) -> ProgressCallback {
    if (!progress)
      return nullptr;
    return [&progress, from, to](double f) { progress(from + f * (to - from)); };
  };

  const CellAssessment assessment = AssessAllCells(invoker, mesh, lattice, table, threshold);
  statistics.SmallCells = assessment.SmallCells;
  statistics.LargeCells = assessment.LargeCells;
  statistics.CulledCells = assessment.CulledCells;
  statistics.AssessSeconds = since(start);

  const PixelWindow image{ 0, 0, lattice.Width, lattice.Height };
  std::vector<PartialComposite> partials = SampleCellsInWindow(invoker, mesh,
    assessment.Select(invoker, CellClass::Small), assessment.Footprints.data(), lattice, table,
    image, statistics.ObjectOrder, report(0.0, 0.5));
  std::vector<PartialComposite> large = SampleCellsInWindow(invoker, mesh,
    assessment.Select(invoker, CellClass::Large), assessment.Footprints.data(), lattice, table,
    image, statistics.ImageOrder, report(0.5, 1.0));
  partials.insert(partials.end(), large.begin(), large.end());
  std::vector<PartialComposite>().swap(large);

  const Clock::time_point compositing = Clock::now();
  SortPartialComposites(invoker, partials);
  Image result;
  result.Width = lattice.Width;
  result.Height = lattice.Height;
  result.Rgba.resize(4 * lattice.PixelCount());
  statistics.PartialCompositesComposited =
    CompositeWindow(invoker, partials, lattice, image, background, result.Rgba.data());
  statistics.CompositeSeconds = since(compositing);
  statistics.TotalSeconds = since(start);
  return result;
}

} // namespace hvr
