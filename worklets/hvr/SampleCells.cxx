// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "SampleCells.h"

#include "BuildPartialComposites.h"
#include "Error.h"
#include "IntegrateCells.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <utility>

namespace hvr
{

namespace
{
using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double>(b - a).count();
}

/// This thread's tile sample buffer. It outlives the pass, so a pass (and each of many virtual
/// ranks) does not fill a new one with NaN: SampleTile leaves it clean after every tile.
TileSampleBuffer& ThreadBuffer()
{
  thread_local TileSampleBuffer buffer;
  return buffer;
}

struct TileTimes
{
  std::uint64_t Samples = 0;
  double Sampling = 0, Partials = 0, Termination = 0, Shading = 0;
};

/// Shading: the factors of every cell-pixel pair the tile's sampling recorded.
void ComputeShadingFactors(const WorldLights& lights, const SampleLattice& lattice,
  const PixelWindow& tile, TileSampleBuffer& buffer)
{
  const TileShading shading(lights, lattice, tile, buffer.Records.size());
  buffer.Factors.resize(buffer.Records.size());
  for (std::size_t i = 0; i < buffer.Records.size(); ++i)
    buffer.Factors[i] = shading.Factors(buffer.Records[i]);
}

// The hot loop of every pass: sample one tile's cells, then build its partial composites. Built
// twice, for AVX2 and for the baseline, and chosen when the library loads (GCC function
// multi-versioning; flatten inlines the worklets into each build). The sample fill loop and the
// powers-of-two loop vectorise, with the same operations in the same order on every element, so
// both builds give the same numbers. lights: null without shading, which then runs the very
// loops it ran before shading existed.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
__attribute__((target_clones("avx2", "default"), flatten))
#endif
TileTimes SampleTile(const TetMesh& mesh, const std::uint32_t* cells, std::size_t count,
  const CellFootprint* footprints, const SampleLattice& lattice,
  const TransferFunctionTable& table, const PixelWindow& tile, TileSampleBuffer& buffer,
  std::vector<PartialComposite>& out, const WorldLights* lights)
{
  TileTimes times;
  buffer.Prepare(TileSize * TileSize, lattice.SamplesPerRay);
  const Clock::time_point t0 = Clock::now();
  const worklet::SampleCells sample(mesh, lattice, tile, buffer);
  if (lights)
  {
    buffer.PrepareShading();
    for (std::size_t p = 0; p < count; ++p)
    {
      const CellFootprint& f = footprints[cells[p]];
      times.Samples += sample.Shaded(cells[p], f.X0, f.X1, f.Y0, f.Y1);
    }
  }
  else
    for (std::size_t p = 0; p < count; ++p)
    {
      const CellFootprint& f = footprints[cells[p]];
      times.Samples += sample(cells[p], f.X0, f.X1, f.Y0, f.Y1);
    }
  const Clock::time_point t1 = Clock::now();
  if (lights)
    ComputeShadingFactors(*lights, lattice, tile, buffer);
  const Clock::time_point t2 = Clock::now();
  const worklet::BuildPartialComposites build(lattice, table, tile, buffer);
  const int pixels = tile.Width() * tile.Height();
  if (lights)
    for (int local = 0; local < pixels; ++local)
      build.Shaded(local, out);
  else
    for (int local = 0; local < pixels; ++local)
      build(local, out);
  buffer.Clear(pixels);
  times.Sampling = Seconds(t0, t1);
  times.Shading = lights ? Seconds(t1, t2) : 0; // with shading off it costs nothing, and says so
  times.Partials = Seconds(t2, Clock::now());
  return times;
}

/// The transfer function table's entry below a scalar, as its lookup finds it
/// (TransferFunctionTable::LookupRun) up to rounding.
int TableEntry(const TransferFunctionTable& table, float value)
{
  const double t = table.ExactPosition(value);
  constexpr int last = TransferFunctionTable::TableSize - 2;
  return t > 0.0 ? (t < double(last) ? int(t) : last) : 0;
}

/// For each entry i of the table, the larger (the less opaque) log2(1 - opacity) of entries i
/// and i + 1: what a sample between them has at least, since the lookup interpolates between
/// them. Early ray termination follows the rays with it, so its transmittance is never below
/// the true one, and it costs one read a sample rather than a lookup.
std::vector<float> LeastOpacity(const TransferFunctionTable& table)
{
  std::vector<float> least(TransferFunctionTable::TableSize - 1);
  for (std::size_t i = 0; i < least.size(); ++i)
    least[i] = std::max(table.Entry(int(i))[3], table.Entry(int(i) + 1)[3]);
  return least;
}

/// The view depth of a tetrahedron's nearest vertex rounded down to a float: no sample it owns
/// lies nearer (but for the rounding tolerance of SampleCells, a hair).
float NearestDepth(const TetMesh& mesh, std::uint32_t tet, const SampleLattice& lattice)
{
  const std::int64_t* c = mesh.Connectivity + 4 * std::size_t(tet);
  double nearest = HUGE_VAL;
  for (int i = 0; i < 4; ++i)
    nearest = std::min(nearest, Dot(mesh.Point(c[i]) - lattice.Eye, lattice.Forward));
  return DepthRoundedDown(nearest);
}

/// The cells of a tile (count in all) sampled before the next following of its rays, after a
/// slab of slab cells; darkest: the least transmittance of a ray still running after it.
/// Following costs a pass over the tile's pixels, small against sampling a dozen cells, and small
/// slabs stop rays sooner (16 cells or 1/64 of the tile's rather than 64 or 1/32: 7% fewer samples
/// on the nearly-opaque head). While every running ray keeps more than 1% of its light, far from
/// the stop at 1e-4, the slab doubles, up to 256 cells: transparent data is followed less often.
std::size_t NextSlab(std::size_t slab, std::size_t count, double darkest)
{
  const std::size_t least = std::max<std::size_t>(16, count / 64);
  return darkest < 0.01 ? least : std::min(2 * slab, std::max<std::size_t>(256, least));
}

} // namespace

int FrontIndex(const SampleLattice& lattice, IntegrationMode integration, double nearest)
{
  if (integration == IntegrationMode::Sampled)
    return lattice.LastSampleBefore(nearest);
  return FloorClamped(
           (nearest - lattice.Near) * lattice.InverseStep, 0, lattice.SamplesPerRay - 1) - 1;
}

std::vector<std::uint32_t> FrontToBack(const device::Invoker& invoker, const TetMesh& mesh,
  const std::vector<std::uint32_t>& cells, const SampleLattice& lattice,
  IntegrationMode integration, const float* known, std::vector<float>& nearest)
{
  if (!known)
    nearest.assign(mesh.NumberOfTets, 0.f);
  // The tiles need their cells in the order of the front index alone, which takes one counting
  // pass where the depths as floats took four radix passes.
  std::vector<std::uint32_t> keys(cells.size()), ordered(cells);
  invoker(cells.size(), [&](std::size_t i) {
    const float depth = known ? known[cells[i]] : NearestDepth(mesh, cells[i], lattice);
    if (!known)
      nearest[cells[i]] = depth;
    keys[i] = std::uint32_t(FrontIndex(lattice, integration, depth) + 1);
  });
  invoker.SortByKey(keys, ordered);
  return ordered;
}

namespace
{

/// Early ray termination: the pixels of footprint f that a cell whose samples start at index
/// front still reaches. All of f while front lies in front of nearestStop, the tile's smallest
/// stop; else the bounding box of f's pixels inside tile whose stop (stop, one a pixel of the
/// tile) lies behind front, empty (X0 > X1) when every one has stopped.
CellFootprint RunningBox(const CellFootprint& f, const PixelWindow& tile,
  const std::int32_t* stop, int nearestStop, int front)
{
  if (front < nearestStop)
    return f;
  const int x0 = std::max(f.X0, tile.X0), x1 = std::min(f.X1, tile.X1 - 1);
  const int y0 = std::max(f.Y0, tile.Y0), y1 = std::min(f.Y1, tile.Y1 - 1);
  CellFootprint box{ x1 + 1, x0 - 1, y1 + 1, y0 - 1 };
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (stop[(y - tile.Y0) * tile.Width() + (x - tile.X0)] > front)
      {
        box.X0 = std::min(box.X0, x);
        box.X1 = std::max(box.X1, x);
        box.Y0 = std::min(box.Y0, y);
        box.Y1 = std::max(box.Y1, y);
      }
  return box;
}

/// Early ray termination within one tile (Effects::EarlyRayTermination). The tile's cells come
/// front to back by their nearest depth (FrontToBack, nearest) and are sampled in slabs. After a
/// slab, every sample in front of the next cell's nearest depth that this tile's cells own is in
/// the buffer, so each pixel's transmittance over them is known up to that depth; a pixel whose
/// transmittance has dropped below TerminationTransmittance stops there. A cell is then skipped
/// when every pixel of its footprint in the tile stopped in front of it, and the samples behind a
/// pixel's stop are dropped before the partial composites are built.
///
/// The bound: along a ray, the transmittance of all cells (every rank's, every pass's) in front
/// of a depth is at most that of this tile's cells in front of it. The dropped samples all lie
/// behind the nearest stop d of the passes that sample the pixel, so the terminated and the full
/// image agree on everything in front of d, and behind d each adds at most T(d) <= 1e-4 to a
/// channel (colours and the background at most 1): the two differ by at most 1e-4 a channel.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
__attribute__((target_clones("avx2", "default"), flatten))
#endif
TileTimes TerminatedSampleTile(const TetMesh& mesh, const std::uint32_t* cells,
  std::size_t count, const CellFootprint* footprints, const float* nearest,
  const SampleLattice& lattice, const TransferFunctionTable& table, const float* leastOpacity,
  const PixelWindow& tile, TileSampleBuffer& buffer, std::vector<PartialComposite>& out,
  const WorldLights* lights)
{
  TileTimes times;
  const int spr = lattice.SamplesPerRay;
  buffer.Prepare(TileSize * TileSize, spr);
  const Clock::time_point t0 = Clock::now();
  double termination = 0;

  // Each pixel's stop (the first depth index it no longer needs; spr while it runs on), how far
  // its samples have been followed, the log2 of its transmittance so far, and the distance
  // ratio of its samples' opacity (as BuildPartialComposites computes it).
  const int width = tile.Width(), pixels = width * tile.Height();
  std::int32_t stop[TileSize * TileSize];
  int followed[TileSize * TileSize];
  double exponent[TileSize * TileSize];
  float distanceRatio[TileSize * TileSize];
  for (int local = 0; local < pixels; ++local)
  {
    stop[local] = spr;
    followed[local] = 0;
    exponent[local] = 0.0;
    const int x = tile.X0 + local % width, y = tile.Y0 + local / width;
    distanceRatio[local] = worklet::DistanceRatio(lattice, table, x, y);
  }
  const double limit = std::log2(TerminationTransmittance);
  int running = pixels;   // pixels that have not stopped
  int nearestStop = spr;  // the smallest stop of the tile

  const Clock::time_point t1 = Clock::now();
  termination += Seconds(t0, t1);
  worklet::SampleCells sampler(mesh, lattice, tile, buffer);
  sampler.Stops = stop;
  if (lights)
    buffer.PrepareShading();
  auto sample = [&](std::size_t cell, int x0, int x1, int y0, int y1) {
    return lights ? sampler.Shaded(cell, x0, x1, y0, y1) : sampler(cell, x0, x1, y0, y1);
  };
  std::size_t slab = NextSlab(0, count, 0.0);
  std::size_t p = 0;
  while (p < count && running > 0)
  {
    const Clock::time_point s0 = Clock::now();
    for (const std::size_t end = std::min(count, p + slab); p < end; ++p)
    {
      const std::uint32_t cell = cells[p];
      const CellFootprint& f = footprints[cell];
      // One index in front of the nearest depth, against the sampling's rounding tolerance.
      const int front = FrontIndex(lattice, IntegrationMode::Sampled, nearest[cell]);
      // Sample only the box of the footprint's pixels that have not stopped in front of the
      // cell (and skip the cell when there are none).
      const CellFootprint box = RunningBox(f, tile, stop, nearestStop, front);
      if (box.X0 <= box.X1)
        times.Samples += sample(cell, box.X0, box.X1, box.Y0, box.Y1);
    }
    const Clock::time_point s1 = Clock::now();
    times.Sampling += Seconds(s0, s1);

    // With no cell left there is nothing more to skip.
    if (p == count)
      break;
    // Every sample in front of the next cell's nearest depth is in the buffer (one index of
    // margin, again): follow each running pixel's transmittance up to there.
    const int complete = FrontIndex(lattice, IntegrationMode::Sampled, nearest[cells[p]]) - 1;
    double darkest = 0.0; // log2 of the least transmittance of a running ray
    for (int local = 0; local < pixels; ++local)
    {
      if (stop[local] < spr)
        continue;
      const float* column = &buffer.Values[std::size_t(local) * spr];
      int k = std::max(followed[local], buffer.First[local]);
      const int last = std::min(complete, int(buffer.Last[local]));
      double e = exponent[local];
      const double ratio = distanceRatio[local];
      for (; k <= last; ++k)
      {
        const float value = column[k];
        if (value != value)
          continue; // no sample here (NaN)
        e += ratio * leastOpacity[TableEntry(table, value)];
        if (e < limit)
        {
          stop[local] = k + 1;
          --running;
          nearestStop = std::min(nearestStop, stop[local]);
          break;
        }
      }
      exponent[local] = e;
      followed[local] = std::max(followed[local], complete + 1);
      if (stop[local] == spr)
        darkest = std::min(darkest, e);
    }
    slab = NextSlab(slab, count, std::exp2(darkest));
    termination += Seconds(s1, Clock::now());
  }

  // Drop the samples behind each pixel's stop; the buffer stays clean outside [First, Last].
  const Clock::time_point t2 = Clock::now();
  for (int local = 0; local < pixels; ++local)
  {
    if (stop[local] > buffer.Last[local])
      continue;
    float* column = &buffer.Values[std::size_t(local) * spr];
    const int from = std::max(stop[local], int(buffer.First[local]));
    std::fill(column + from, column + buffer.Last[local] + 1,
      std::numeric_limits<float>::quiet_NaN());
    buffer.Last[local] = stop[local] - 1;
    if (buffer.Last[local] < buffer.First[local])
    {
      buffer.First[local] = std::numeric_limits<std::int32_t>::max();
      buffer.Last[local] = -1;
    }
  }
  const Clock::time_point t3 = Clock::now();
  termination += Seconds(t2, t3);
  if (lights)
    ComputeShadingFactors(*lights, lattice, tile, buffer);
  const Clock::time_point t4 = Clock::now();
  const worklet::BuildPartialComposites build(lattice, table, tile, buffer);
  for (int local = 0; local < pixels; ++local)
    if (lights)
      build.Shaded(local, out);
    else
      build(local, out);
  buffer.Clear(pixels);
  times.Shading = lights ? Seconds(t3, t4) : 0;
  times.Partials = Seconds(t4, Clock::now());
  times.Termination = termination;
  return times;
}

// Shading in the exact mode (Effects::Shading): each segment's colour C becomes Diffuse C +
// Specular A, from the factors of its record (records[i] for segments[i]).
void ShadeSegments(const WorldLights& lights, const std::vector<ShadingRecord>& records,
  const SampleLattice& keys, const PixelWindow& tile, PartialComposite* segments)
{
  const TileShading shading(lights, keys, tile, records.size());
  for (std::size_t i = 0; i < records.size(); ++i)
  {
    const ShadingFactors s = shading.Factors(records[i]);
    PartialComposite& p = segments[i];
    p.R = p.R * s.Diffuse[0] + s.Specular[0] * p.A;
    p.G = p.G * s.Diffuse[1] + s.Specular[1] * p.A;
    p.B = p.B * s.Diffuse[2] + s.Specular[2] * p.A;
  }
}

// The exact mode's counterpart of SampleTile: one partial composite a cell-pixel segment, no
// sample buffer. With shading, each segment's factors are constant, so its integrated colour C
// and opacity A become Diffuse C + Specular A (Shading.h).
TileTimes IntegrateTile(const TetMesh& mesh, const std::uint32_t* cells, std::size_t count,
  const CellFootprint* footprints, const SampleLattice& keys, const TransferFunctionTable& table,
  const PixelWindow& tile, std::vector<PartialComposite>& out, const WorldLights* lights)
{
  TileTimes times;
  const Clock::time_point t0 = Clock::now();
  const std::size_t before = out.size();
  std::vector<ShadingRecord> records;
  worklet::IntegrateCells integrate(mesh, keys, table, tile, out);
  if (lights)
    integrate.Records = &records;
  for (std::size_t p = 0; p < count; ++p)
  {
    const CellFootprint& f = footprints[cells[p]];
    times.Samples += integrate(cells[p], f.X0, f.X1, f.Y0, f.Y1);
  }
  const Clock::time_point t1 = Clock::now();
  times.Sampling = Seconds(t0, t1);
  if (lights)
  {
    ShadeSegments(*lights, records, keys, tile, out.data() + before);
    times.Shading = Seconds(t1, Clock::now());
  }
  return times;
}
/// Early ray termination in the exact mode, as TerminatedSampleTile does it in the sampled one.
/// The tile's cells are integrated front to back by their nearest depth, in slabs. No cell yet to
/// come has a segment that starts in front of the next cell's nearest depth (less one key
/// interval against rounding), so after a slab the segments of each pixel that start in front of
/// it are all known, and the product of their (1 - A) is the transmittance of this tile's cells up
/// to there. A pixel where it has dropped below TerminationTransmittance stops at that key
/// interval: segments that start at or behind the stop are no longer integrated, and those the
/// tile made before are dropped. The bound is TerminatedSampleTile's: every pass keeps every
/// segment that starts in front of the nearest stop on the ray, whose transmittance is below
/// 1e-4, and the segments behind add at most that to a channel.
TileTimes TerminatedIntegrateTile(const TetMesh& mesh, const std::uint32_t* cells,
  std::size_t count, const CellFootprint* footprints, const float* nearest,
  const SampleLattice& keys,
  const TransferFunctionTable& table, const PixelWindow& tile, std::vector<PartialComposite>& out,
  const WorldLights* lights)
{
  TileTimes times;
  const Clock::time_point t0 = Clock::now();
  double termination = 0;
  const std::size_t before = out.size();
  std::vector<ShadingRecord> records;
  const int spr = keys.SamplesPerRay;
  // The key interval in front of the one holding view depth s: no segment of a cell whose nearest
  // depth is s starts in front of it.
  auto front = [&](double s) { return FrontIndex(keys, IntegrationMode::Exact, s); };

  // Each pixel's stop (the first key interval where no segment may start; spr while it runs on)
  // and the log2 of the transmittance of its segments counted so far.
  const int width = tile.Width(), pixels = width * tile.Height();
  std::int32_t stop[TileSize * TileSize];
  double exponent[TileSize * TileSize];
  for (int local = 0; local < pixels; ++local)
  {
    stop[local] = spr;
    exponent[local] = 0.0;
  }
  const double limit = std::log2(TerminationTransmittance);
  int running = pixels;  // pixels that have not stopped
  int nearestStop = spr; // the smallest stop of the tile
  // The segments made but not counted yet, because they start at or behind the depth up to
  // which the rays have been followed.
  std::vector<std::size_t> pending;
  // Counts segment i into its pixel's transmittance if it starts in front of key interval
  // complete; false if not.
  auto follow = [&](std::size_t i, int complete) {
    const std::uint32_t start = out[i].Start;
    const std::size_t pixel = keys.PixelOf(start);
    if (int(start - keys.GlobalIndex(pixel, 0)) >= complete)
      return false;
    const int x = int(pixel % std::size_t(keys.Width)), y = int(pixel / std::size_t(keys.Width));
    exponent[(y - tile.Y0) * width + (x - tile.X0)] += std::log2(1.0 - double(out[i].A));
    return true;
  };

  worklet::IntegrateCells integrate(mesh, keys, table, tile, out);
  integrate.Stops = stop;
  if (lights)
    integrate.Records = &records;
  std::size_t slab = NextSlab(0, count, 0.0);
  termination += Seconds(t0, Clock::now());
  std::size_t p = 0;
  while (p < count && running > 0)
  {
    const Clock::time_point s0 = Clock::now();
    const std::size_t made = out.size();
    for (const std::size_t end = std::min(count, p + slab); p < end; ++p)
    {
      const std::uint32_t cell = cells[p];
      const CellFootprint& f = footprints[cell];
      // Integrate only over the box of the footprint's pixels that have not stopped in front of
      // the cell (and skip the cell when there are none).
      const CellFootprint box = RunningBox(f, tile, stop, nearestStop, front(nearest[cell]));
      if (box.X0 <= box.X1)
        times.Samples += integrate(cell, box.X0, box.X1, box.Y0, box.Y1);
    }
    const Clock::time_point s1 = Clock::now();
    times.Sampling += Seconds(s0, s1);
    if (p == count)
      break;
    const int complete = front(nearest[cells[p]]);
    std::size_t kept = 0;
    for (const std::size_t i : pending)
      if (!follow(i, complete))
        pending[kept++] = i;
    pending.resize(kept);
    for (std::size_t i = made; i < out.size(); ++i)
      if (!follow(i, complete))
        pending.push_back(i);
    double darkest = 0.0; // log2 of the least transmittance of a running ray
    for (int local = 0; local < pixels; ++local)
    {
      if (stop[local] < spr)
        continue;
      if (exponent[local] < limit)
      {
        stop[local] = complete;
        --running;
        nearestStop = std::min(nearestStop, complete);
      }
      else
        darkest = std::min(darkest, exponent[local]);
    }
    slab = NextSlab(slab, count, std::exp2(darkest));
    termination += Seconds(s1, Clock::now());
  }

  // Shade the segments (their opacity, which the termination followed, stays as it is), then
  // drop those made before their pixel stopped that start at or behind its stop.
  const Clock::time_point t2 = Clock::now();
  if (lights)
  {
    ShadeSegments(*lights, records, keys, tile, out.data() + before);
    times.Shading = Seconds(t2, Clock::now());
  }
  const Clock::time_point t3 = Clock::now();
  if (running < pixels)
    out.erase(std::remove_if(out.begin(), out.end(),
                [&](const PartialComposite& segment) {
                  const std::size_t pixel = keys.PixelOf(segment.Start);
                  const int x = int(pixel % std::size_t(keys.Width));
                  const int y = int(pixel / std::size_t(keys.Width));
                  return int(segment.Start - keys.GlobalIndex(pixel, 0)) >=
                    stop[(y - tile.Y0) * width + (x - tile.X0)];
                }),
      out.end());
  times.Termination = termination + Seconds(t3, Clock::now());
  return times;
}
} // namespace

IntegrationMode ParseIntegrationMode(const std::string& name)
{
  if (name == "sampled")
    return IntegrationMode::Sampled;
  if (name == "exact")
    return IntegrationMode::Exact;
  throw Error("unknown integration mode '" + name + "': use sampled or exact");
}

bool SomeRayCanTerminate(const SampleLattice& lattice, const TransferFunctionTable& table)
{
  double extinction = 0.0; // the most negative log2(1 - opacity) a unit distance
  for (int i = 0; i < TransferFunctionTable::TableSize; ++i)
    extinction = std::min(extinction, double(table.Entry(i)[3]));
  double longest = 0.0; // the longest ray direction, at a corner of the image
  for (const int x : { 0, lattice.Width - 1 })
    for (const int y : { 0, lattice.Height - 1 })
      longest = std::max(longest, Length(lattice.RayDirection(x, y)));
  const double units =
    double(lattice.SamplesPerRay) * lattice.Step * longest / table.GetUnitDistance();
  // A hair of margin for the rounding of the sums along a ray; an infinite or NaN product (an
  // opaque entry, a vanishing unit distance) can terminate.
  const double least = extinction * units * (1.0 + 1e-6);
  return !(least > std::log2(TerminationTransmittance));
}

std::vector<PartialComposite> SampleCellsInWindow(const device::Invoker& invoker,
  const TetMesh& mesh, const std::vector<std::uint32_t>& cells, const CellFootprint* footprints,
  const SampleLattice& lattice, const TransferFunctionTable& table, const PixelWindow& window,
  SamplingCounters& counters, const ProgressCallback& progress, IntegrationMode integration,
  const Effects& effects, const float* nearestDepths, bool frontToBack)
{
  if (window.Empty() || cells.empty())
    return {};
  const Clock::time_point begin = Clock::now();
  const int tilesX = (window.Width() + TileSize - 1) / TileSize;
  const int tilesY = (window.Height() + TileSize - 1) / TileSize;
  const std::size_t tiles = std::size_t(tilesX) * tilesY;

  // Bin the cells by the tiles their footprints overlap.
  auto tileRange = [&](const CellFootprint& f, int& tx0, int& tx1, int& ty0, int& ty1) {
    const int x0 = std::max(f.X0, window.X0), x1 = std::min(f.X1, window.X1 - 1);
    const int y0 = std::max(f.Y0, window.Y0), y1 = std::min(f.Y1, window.Y1 - 1);
    if (x1 < x0 || y1 < y0)
    {
      tx0 = ty0 = 0;
      tx1 = ty1 = -1;
      return;
    }
    tx0 = (x0 - window.X0) / TileSize;
    tx1 = (x1 - window.X0) / TileSize;
    ty0 = (y0 - window.Y0) / TileSize;
    ty1 = (y1 - window.Y0) / TileSize;
  };
  // Early ray termination bins the cells front to back (the binning keeps the order, so each
  // tile's cells are front to back).
  const Clock::time_point ordering = Clock::now();
  std::vector<float> nearest;
  const bool order = effects.EarlyRayTermination && !(frontToBack && nearestDepths);
  const std::vector<std::uint32_t> ordered = order
    ? FrontToBack(invoker, mesh, cells, lattice, integration, nearestDepths, nearest)
    : std::vector<std::uint32_t>();
  const float* nearestDepth = nearestDepths ? nearestDepths : nearest.data();
  const double orderingSeconds = Seconds(ordering, Clock::now());
  const std::vector<std::uint32_t>& binned = order ? ordered : cells;
  // Each tile's cells, in their order above: a counting sort in parallel blocks.
  std::vector<std::uint32_t> cellOfPair;
  const std::vector<std::size_t> tileStart = invoker.ScatterByBucket(binned.size(), tiles,
    std::size_t(1) << 14,
    [&](std::size_t i, auto&& to) {
      int tx0, tx1, ty0, ty1;
      tileRange(footprints[binned[i]], tx0, tx1, ty0, ty1);
      for (int ty = ty0; ty <= ty1; ++ty)
        for (int tx = tx0; tx <= tx1; ++tx)
          to(std::size_t(ty) * std::size_t(tilesX) + std::size_t(tx));
    },
    [&](std::size_t pairs) { cellOfPair.resize(pairs); },
    [&](std::size_t i, std::size_t slot) { cellOfPair[slot] = binned[i]; });

  // The tiles some cell overlaps; a rank with few cells has few, in an image of thousands.
  std::vector<std::uint32_t> occupied;
  for (std::size_t t = 0; t < tiles; ++t)
    if (tileStart[t + 1] > tileStart[t])
      occupied.push_back(std::uint32_t(t));

  const std::vector<float> leastOpacity =
    effects.EarlyRayTermination ? LeastOpacity(table) : std::vector<float>();
  std::unique_ptr<WorldLights> worldLights;
  if (effects.Shading.Enabled)
  {
    effects.Shading.Validate();
    worldLights.reset(new WorldLights(effects.Shading, lattice));
  }
  const WorldLights* lights = worldLights.get();

  // Sample and build partial composites one tile at a time, each in its thread's buffer.
  const std::size_t work = occupied.size();
  std::vector<std::vector<PartialComposite>> tilePartials(work);
  std::vector<std::uint64_t> tileSamples(work, 0);
  std::vector<double> tileSamplingTime(work, 0), tilePartialTime(work, 0),
    tileTerminationTime(work, 0), tileShadingTime(work, 0);
  std::atomic<std::size_t> done{ 0 };
  std::mutex progressMutex;
  invoker(work, [&](std::size_t b) {
    const std::size_t t = occupied[b];
    PixelWindow tile;
    tile.X0 = window.X0 + int(t % tilesX) * TileSize;
    tile.Y0 = window.Y0 + int(t / tilesX) * TileSize;
    tile.X1 = std::min(tile.X0 + TileSize, window.X1);
    tile.Y1 = std::min(tile.Y0 + TileSize, window.Y1);
    const TileTimes times = integration == IntegrationMode::Exact
      ? (effects.EarlyRayTermination
            ? TerminatedIntegrateTile(mesh, cellOfPair.data() + tileStart[t],
                tileStart[t + 1] - tileStart[t], footprints, nearestDepth, lattice, table, tile,
                tilePartials[b], lights)
            : IntegrateTile(mesh, cellOfPair.data() + tileStart[t],
                tileStart[t + 1] - tileStart[t], footprints, lattice, table, tile,
                tilePartials[b], lights))
      : effects.EarlyRayTermination
      ? TerminatedSampleTile(mesh, cellOfPair.data() + tileStart[t],
          tileStart[t + 1] - tileStart[t], footprints, nearestDepth, lattice, table,
          leastOpacity.data(), tile, ThreadBuffer(), tilePartials[b], lights)
      : SampleTile(mesh, cellOfPair.data() + tileStart[t], tileStart[t + 1] - tileStart[t],
          footprints, lattice, table, tile, ThreadBuffer(), tilePartials[b], lights);
    tileSamples[b] = times.Samples;
    tileSamplingTime[b] = times.Sampling;
    tilePartialTime[b] = times.Partials;
    tileTerminationTime[b] = times.Termination;
    tileShadingTime[b] = times.Shading;
    const std::size_t finished = ++done;
    if (progress && (finished % 64 == 0 || finished == work))
    {
      std::lock_guard<std::mutex> lock(progressMutex);
      progress(double(finished) / double(work));
    }
  }, 1);

  // Gather the tiles' partial composites: count, scan, fill.
  std::vector<std::size_t> partialCounts(work), partialOffsets;
  for (std::size_t b = 0; b < work; ++b)
    partialCounts[b] = tilePartials[b].size();
  std::vector<PartialComposite> partials(invoker.ExclusiveScan(partialCounts, partialOffsets));
  invoker(work, [&](std::size_t b) {
    std::copy(tilePartials[b].begin(), tilePartials[b].end(), partials.begin() + partialOffsets[b]);
    std::vector<PartialComposite>().swap(tilePartials[b]);
  }, 1);

  double sampling = 0, building = 0, terminating = 0, shading = 0;
  for (std::size_t b = 0; b < work; ++b)
  {
    counters.Samples += tileSamples[b];
    sampling += tileSamplingTime[b];
    building += tilePartialTime[b];
    terminating += tileTerminationTime[b];
    shading += tileShadingTime[b];
  }
  counters.PartialComposites += partials.size();
  // The steps interleave tile by tile; split the pass's wall time by their thread time (but for
  // the ordering of the cells, which is early ray termination's alone).
  const double wall = Seconds(begin, Clock::now()) - orderingSeconds;
  const double busy = sampling + building + terminating + shading;
  counters.SamplingSeconds += busy > 0 ? wall * sampling / busy : wall;
  counters.PartialCompositeSeconds += busy > 0 ? wall * building / busy : 0;
  counters.EarlyRayTerminationSeconds +=
    orderingSeconds + (busy > 0 ? wall * terminating / busy : 0);
  counters.ShadingSeconds += busy > 0 ? wall * shading / busy : 0;
  return partials;
}

} // namespace hvr
