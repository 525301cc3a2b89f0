// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The device layer: the few data-parallel primitives the worklets need (parallel for, exclusive
// scan, sort by key, thread-count control), on two device adapters chosen at
// run time. Tbb is the default; Serial runs the same worklets in index order, for debugging and
// for checking that the parallel device gives the same answer.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

namespace hvr
{
namespace device
{

enum class DeviceAdapter
{
  Tbb,
  Serial
};

/// Parses "tbb" or "serial"; throws hvr::Error on anything else.
DeviceAdapter ParseDeviceAdapter(const std::string& name);

/// Caps the number of TBB worker threads while alive (0 = no cap). Serial ignores it.
class ScopedThreadLimit
{
public:
  explicit ScopedThreadLimit(int threads);

private:
  std::unique_ptr<oneapi::tbb::global_control> Control;
};

/// An allocator whose vector resize leaves the elements uninitialised (default-initialised), for
/// per-cell arrays that a worklet fills: then the worklet's threads are the first to touch the
/// memory, in parallel, instead of one thread zeroing it all beforehand.
template <typename T>
struct UninitializedAllocator : std::allocator<T>
{
  template <typename U>
  struct rebind
  {
    using other = UninitializedAllocator<U>;
  };
  UninitializedAllocator() = default;
  template <typename U>
  UninitializedAllocator(const UninitializedAllocator<U>&) noexcept
  {
  }
  template <typename U>
  void construct(U* p) noexcept
  {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args)
  {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};
template <typename T>
using UninitializedVector = std::vector<T, UninitializedAllocator<T>>;

/// Launches worklets onto the device it was made for.
class Invoker
{
public:
  explicit Invoker(DeviceAdapter device = DeviceAdapter::Tbb)
    : Device(device)
  {
  }

  /// Calls worklet(i) for every i in [0, count). Grain is the smallest chunk a thread takes;
  /// use 1 for items of very unequal cost (image tiles).
  template <typename Worklet>
  void operator()(std::size_t count, const Worklet& worklet, std::size_t grain = 256) const
  {
    if (this->Device == DeviceAdapter::Serial || count <= 1)
    {
      for (std::size_t i = 0; i < count; ++i)
      {
        worklet(i);
      }
      return;
    }
    auto body = [&worklet](const oneapi::tbb::blocked_range<std::size_t>& range) {
      for (std::size_t i = range.begin(); i != range.end(); ++i)
      {
        worklet(i);
      }
    };
    if (grain <= 1)
    {
      oneapi::tbb::parallel_for(oneapi::tbb::blocked_range<std::size_t>(0, count, 1), body,
        oneapi::tbb::simple_partitioner());
    }
    else
    {
      oneapi::tbb::parallel_for(oneapi::tbb::blocked_range<std::size_t>(0, count, grain), body);
    }
  }

  /// Adds the items [0, count) into `into` in fixed blocks: worklet(begin, end, sums) adds the
  /// items [begin, end) to sums. The first block adds to `into` itself, every other to a copy of
  /// `zero` of its own, in parallel, and fold(into, sums) then adds those to `into` in block
  /// order. The blocks depend on count and block only (at most MaxBlocks of them: larger blocks
  /// past that), never on the device or its threads, so floating-point sums come out the same
  /// bitwise on every device; a count of one block runs as one loop, with no copy.
  static constexpr std::size_t MaxBlocks = 64;
  template <typename Sums, typename Worklet, typename Fold>
  void BlockReduce(std::size_t count, std::size_t block, Sums& into, const Sums& zero,
    const Worklet& worklet, const Fold& fold) const
  {
    block = std::max({ block, std::size_t(1), (count + MaxBlocks - 1) / MaxBlocks });
    const std::size_t blocks = (count + block - 1) / block;
    if (blocks <= 1)
    {
      if (count > 0)
        worklet(std::size_t(0), count, into);
      return;
    }
    std::vector<Sums> partial(blocks - 1, zero);
    (*this)(blocks, [&](std::size_t b) {
      worklet(b * block, std::min(count, (b + 1) * block), b == 0 ? into : partial[b - 1]);
    }, 1);
    for (const Sums& sums : partial)
      fold(into, sums);
  }

  /// offsets[i] = sum of counts[0..i); returns the total. Count-then-fill for variable-sized
  /// output, like Viskores' ScatterCounting.
  template <typename T>
  T ExclusiveScan(const std::vector<T>& counts, std::vector<T>& offsets) const
  {
    offsets.resize(counts.size());
    // A scan is memory bound; the serial loop is as fast as two threads on these sizes.
    T total = 0;
    for (std::size_t i = 0; i < counts.size(); ++i)
    {
      offsets[i] = total;
      total += counts[i];
    }
    return total;
  }

  /// A stable counting sort of the items [0, count) into buckets, in at most MaxBlocks fixed
  /// blocks of at least `block` items: bucketsOf(i, to) calls to(k) for each bucket k item i goes
  /// to, allocate(total) is told how many copies there are in all, and put(i, slot) copies item i
  /// to slot. Each block counts its items by bucket, a scan gives each block its first slot in
  /// every bucket (after every earlier block's), and the blocks put their items in parallel:
  /// each bucket holds its items in index order, on every device. Returns each bucket's first
  /// slot, and the total last (buckets + 1 entries).
  template <typename BucketsOf, typename Allocate, typename Put>
  std::vector<std::size_t> ScatterByBucket(std::size_t count, std::size_t buckets,
    std::size_t block, const BucketsOf& bucketsOf, const Allocate& allocate, const Put& put) const
  {
    block = std::max({ block, std::size_t(1), (count + MaxBlocks - 1) / MaxBlocks });
    const std::size_t blocks = (count + block - 1) / block;
    // slots[buckets b + k]: block b's count of bucket k, then the next slot of its items there.
    std::vector<std::size_t> slots(blocks * buckets, 0), start(buckets + 1);
    (*this)(blocks, [&](std::size_t b) {
      std::size_t* counts = &slots[b * buckets];
      for (std::size_t i = b * block; i < std::min(count, (b + 1) * block); ++i)
        bucketsOf(i, [counts](std::size_t k) { ++counts[k]; });
    }, 1);
    std::size_t total = 0;
    for (std::size_t k = 0; k < buckets; ++k)
    {
      start[k] = total;
      for (std::size_t b = 0; b < blocks; ++b)
        total += std::exchange(slots[b * buckets + k], total);
    }
    start[buckets] = total;
    allocate(total);
    (*this)(blocks, [&](std::size_t b) {
      std::size_t* next = &slots[b * buckets];
      for (std::size_t i = b * block; i < std::min(count, (b + 1) * block); ++i)
        bucketsOf(i, [&](std::size_t k) { put(i, next[k]++); });
    }, 1);
    return start;
  }

  /// Stable sort of values by unsigned integer keys (LSD radix sort, 8 bits a pass, skipping
  /// passes above the largest key), each pass a ScatterByBucket on 256 digits; keys below
  /// SmallKeys take one ScatterByBucket on largest + 1 buckets instead (depth indices, for early
  /// ray termination's front-to-back order). keys and values are permuted together; a stable
  /// sort has one result, the same on every device.
  template <typename Key, typename Value>
  void SortByKey(std::vector<Key>& keys, std::vector<Value>& values) const
  {
    static_assert(std::is_unsigned<Key>::value, "SortByKey takes unsigned integer keys");
    const std::size_t n = keys.size();
    if (n < 2)
    {
      return;
    }
    constexpr std::size_t block = std::size_t(1) << 16;
    Key largest = 0;
    this->BlockReduce(n, block, largest, Key(0),
      [&](std::size_t begin, std::size_t end, Key& most) {
        for (std::size_t i = begin; i < end; ++i)
        {
          most = std::max(most, keys[i]);
        }
      },
      [](Key& into, Key most) { into = std::max(into, most); });
    std::vector<Key> keysOut(n);
    std::vector<Value> valuesOut(n);
    if (largest < SmallKeys)
    {
      this->ScatterByBucket(n, std::size_t(largest) + 1, block,
        [&](std::size_t i, auto&& to) { to(std::size_t(keys[i])); }, [](std::size_t) {},
        [&](std::size_t i, std::size_t slot) {
          keysOut[slot] = keys[i];
          valuesOut[slot] = values[i];
        });
      keys.swap(keysOut);
      values.swap(valuesOut);
      return;
    }
    for (unsigned shift = 0; shift < 8 * sizeof(Key) && (largest >> shift) != 0; shift += 8)
    {
      this->ScatterByBucket(n, 256, block,
        [&](std::size_t i, auto&& to) { to(std::size_t((keys[i] >> shift) & 0xFF)); },
        [](std::size_t) {},
        [&](std::size_t i, std::size_t slot) {
          keysOut[slot] = keys[i];
          valuesOut[slot] = values[i];
        });
      keys.swap(keysOut);
      values.swap(valuesOut);
    }
  }

  /// SortByKey sorts keys below this in one counting pass (at most MaxBlocks x SmallKeys counts).
  static constexpr std::size_t SmallKeys = std::size_t(1) << 12;

private:
  DeviceAdapter Device;
};

} // namespace device
} // namespace hvr
