// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "Composite.h"

#include <algorithm>

namespace hvr
{

void SortPartialComposites(
  const device::Invoker& invoker, std::vector<PartialComposite>& partials, bool exactTies)
{
  std::vector<std::uint32_t> keys(partials.size());
  invoker(partials.size(), [&](std::size_t i) { keys[i] = partials[i].Start; });
  invoker.SortByKey(keys, partials);
  if (!exactTies)
    return;
  auto before = [](const PartialComposite& p, const PartialComposite& q) {
    if (p.End != q.End)
      return p.End < q.End;
    if (p.A != q.A)
      return p.A < q.A;
    if (p.R != q.R)
      return p.R < q.R;
    if (p.G != q.G)
      return p.G < q.G;
    return p.B < q.B;
  };
  for (std::size_t i = 0; i < partials.size();)
  {
    std::size_t j = i + 1;
    while (j < partials.size() && partials[j].Start == partials[i].Start)
      ++j;
    if (j - i > 1)
      std::sort(partials.begin() + i, partials.begin() + j, before);
    i = j;
  }
}

std::size_t CompositeWindow(const device::Invoker& invoker,
  const std::vector<PartialComposite>& sorted, const SampleLattice& lattice,
  const PixelWindow& window, const float background[4], float* rgba, bool inDouble)
{
  const std::size_t pixels = std::size_t(window.Width()) * std::size_t(window.Height());
  std::vector<std::size_t> begin(pixels, 0), end(pixels, 0);
  // Each pixel's partial composites are a run of the sorted list (PixelOf its Start):
  // the item that starts a run writes its begin, the one that ends it its end, one pass over
  // the list. A pixel of the window without any keeps the empty run [0, 0).
  const std::size_t n = sorted.size();
  auto windowPixel = [&](std::size_t pixel, std::size_t& i) {
    const int x = int(pixel % std::size_t(lattice.Width));
    const int y = int(pixel / std::size_t(lattice.Width));
    if (x < window.X0 || x >= window.X1 || y < window.Y0 || y >= window.Y1)
      return false;
    i = std::size_t(y - window.Y0) * std::size_t(window.Width()) + std::size_t(x - window.X0);
    return true;
  };
  invoker(n, [&](std::size_t j) {
    const std::size_t pixel = lattice.PixelOf(sorted[j].Start);
    std::size_t i;
    if (!windowPixel(pixel, i))
      return;
    if (j == 0 || lattice.PixelOf(sorted[j - 1].Start) != pixel)
      begin[i] = j;
    if (j + 1 == n || lattice.PixelOf(sorted[j + 1].Start) != pixel)
      end[i] = j + 1;
  });
  invoker(pixels, worklet::Composite(sorted.data(), begin.data(), end.data(), background, rgba, inDouble));
  std::size_t used = 0;
  for (std::size_t i = 0; i < pixels; ++i)
    used += end[i] - begin[i];
  return used;
}

std::vector<float> CompositeTile(const device::Invoker& invoker,
  std::vector<PartialComposite>& partials, const SampleLattice& lattice, const PixelWindow& tile,
  const float background[4], bool exactTies)
{
  if (tile.Empty())
    return {};
  SortPartialComposites(invoker, partials, exactTies);
  std::vector<float> rgba(4 * std::size_t(tile.Width()) * std::size_t(tile.Height()));
  CompositeWindow(invoker, partials, lattice, tile, background, rgba.data(), exactTies);
  std::vector<PartialComposite>().swap(partials);
  return rgba;
}

} // namespace hvr
