// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
// The device layer's sort by key (device/Device.h): on both devices and any thread count it gives
// what a stable sort gives, whether the keys fit in one radix pass or four (or one counting pass for small keys), in one
// block or many.

#include "hvr/device/Device.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <random>
#include <utility>
#include <vector>

using namespace hvr;

namespace
{
/// n keys below limit (many equal), each with its index as the value; sorted on device with at
/// most threads threads, and by std::stable_sort: the two must agree element for element.
void ExpectStable(std::size_t n, std::uint32_t limit, device::DeviceAdapter adapter, int threads)
{
  std::mt19937 random(unsigned(n) + limit);
  std::uniform_int_distribution<std::uint32_t> draw(0, limit - 1);
  std::vector<std::uint32_t> keys(n), values(n);
  for (std::size_t i = 0; i < n; ++i)
    keys[i] = draw(random);
  std::iota(values.begin(), values.end(), 0u);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> expected(n);
  for (std::size_t i = 0; i < n; ++i)
    expected[i] = { keys[i], values[i] };
  std::stable_sort(expected.begin(), expected.end(),
    [](const auto& a, const auto& b) { return a.first < b.first; });
  {
    device::ScopedThreadLimit limitThreads(threads);
    device::Invoker(adapter).SortByKey(keys, values);
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    ASSERT_EQ(keys[i], expected[i].first) << "element " << i << " of " << n;
    ASSERT_EQ(values[i], expected[i].second) << "element " << i << " of " << n;
  }
}
} // namespace

TEST(Device, SortByKeyIsAStableSortOnBothDevices)
{
  for (device::DeviceAdapter adapter : { device::DeviceAdapter::Serial, device::DeviceAdapter::Tbb })
    for (int threads : { 1, 2 })
    {
      ExpectStable(0, 10, adapter, threads);
      ExpectStable(1, 10, adapter, threads);
      ExpectStable(1000, 7, adapter, threads);          // one pass, one block
      ExpectStable(300001, 200, adapter, threads);      // one pass, five blocks
      ExpectStable(300001, 1001, adapter, threads);     // one pass on 1001 buckets
      ExpectStable(300001, 4096, adapter, threads);     // one pass on 4096 buckets
      ExpectStable(300001, 4097, adapter, threads);     // two passes
      ExpectStable(300001, 1u << 20, adapter, threads); // three passes
      ExpectStable(200000, 0xFFFFFFFFu, adapter, threads); // four passes
    }
}

TEST(Device, SortByKeyOfEqualKeysKeepsTheOrder)
{
  std::vector<std::uint16_t> keys(140000, 3);
  std::vector<int> values(keys.size());
  std::iota(values.begin(), values.end(), 0);
  device::Invoker().SortByKey(keys, values);
  for (std::size_t i = 0; i < values.size(); ++i)
    ASSERT_EQ(values[i], int(i));
}
