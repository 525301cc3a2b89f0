// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
// hvr-bench-core: figures of the kernels in one process (make bench-core). Prints them and
// writes them as JSON. Not a test: it asserts nothing, it measures.

#include "hvrDataSetToTetrahedra.h"
#include "hvrInput.h"

#include "hvr/AssessCells.h"
#include "hvr/BuildPartialComposites.h"
#include "hvr/ProcessMemory.h"
#include "hvr/Render.h"
#include "hvr/SampleCells.h"
#include "hvr/VirtualRanks.h"

#include <vtkDataObject.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

#ifndef HVR_DATA_DIR
#define HVR_DATA_DIR ".cache/data"
#endif

using namespace hvr;

namespace
{

TetMeshData MriTetrahedra(int stride)
{
  vtkSmartPointer<vtkDataObject> head = ReadInput("", HVR_DATA_DIR, stride, 0, 1);
  TetMeshData mesh;
  AppendTetrahedra(head, ScalarSelection(), mesh);
  return mesh;
}

struct Run
{
  RankFigures Figures;
  double Seconds = 0;
  double Figure(RankFigures::Metric m) const { return this->Figures.Values[m]; }
};

/// The lattice and the transfer-function table every case renders with.
struct Scene
{
  SampleLattice Lattice;
  TransferFunctionTable Table;
};

Scene MakeScene(const TetMesh& view, CameraPreset preset, int size, int samplesPerRay)
{
  double bounds[6];
  view.Bounds(bounds);
  float range[2];
  view.ScalarRange(range);
  return { SampleLattice::Make(MakePresetCamera(preset, bounds), size, size, samplesPerRay, bounds),
    TransferFunctionTable(
      TransferFunction::MakePreset(OpacityPreset::Middle, range[0], range[1]), range[0], range[1],
      Length(Vec3{ bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4] }) / 500) };
}

Run Render(const TetMeshData& mesh, CameraPreset preset, int size, int samplesPerRay,
  double threshold, int threads)
{
  const device::ScopedThreadLimit limit(threads);
  const TetMesh view = mesh.View();
  const Scene scene = MakeScene(view, preset, size, samplesPerRay);
  const float background[4] = { 0, 0, 0, 1 };
  Run run;
  const auto start = std::chrono::steady_clock::now();
  VirtualRanks one(1);
  std::vector<RankFigures> figures;
  Render(one, device::Invoker(), { view }, scene.Lattice, scene.Table, threshold, background,
    figures);
  run.Figures = figures.at(0);
  run.Seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point& t)
{
  const Clock::time_point now = Clock::now();
  const double s = std::chrono::duration<double>(now - t).count();
  t = now;
  return s;
}

/// Where the time of an image-order render goes, in seconds on one thread.
struct Breakdown
{
  double Samples = 0;
  double Assess = 0;      ///< AssessCells over every tetrahedron
  double Search = 0;      ///< SampleCells without interpolation: ray-interval bounds, ownership
  double Interpolate = 0; ///< SampleCells with interpolation, less Search
  double Runs = 0;        ///< BuildPartialComposites finding the runs and emitting one each
  double Lookup = 0;      ///< BuildPartialComposites with the lookups, less Runs
  double Partials = 0;    ///< BuildPartialComposites in full, less the lookups and runs
  double Clear = 0;       ///< TileSampleBuffer::Clear after each tile
  double Final = 0;       ///< the final composite (the render's Compositing phase)
};

// One tile's steps, each run over the same cells and samples and timed apart. Built like the
// renderer's tile kernel (worklets/hvr/SampleCells.cxx: AVX2 and baseline clones, flattened, and
// this file compiled with -fno-trapping-math), so that it times the same code.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
__attribute__((target_clones("avx2", "default"), flatten))
#endif
void TimeTile(const TetMesh& view, const Scene& scene, const std::vector<std::uint32_t>& cells,
  const CellFootprint* footprints, const PixelWindow& tile, TileSampleBuffer& buffer,
  std::vector<PartialComposite>& out, Breakdown& times)
{
  using Build = worklet::BuildPartialComposites;
  const worklet::SampleCells sample(view, scene.Lattice, tile, buffer);
  const Build build(scene.Lattice, scene.Table, tile, buffer);
  const int pixels = tile.Width() * tile.Height();
  Clock::time_point t = Clock::now();
  for (std::uint32_t c : cells)
    sample.Sample<false>(c, footprints[c].X0, footprints[c].X1, footprints[c].Y0, footprints[c].Y1);
  times.Search += Since(t);
  buffer.Clear(pixels); // only First and Last: no value was written
  t = Clock::now();
  std::uint64_t samples = 0;
  for (std::uint32_t c : cells)
    samples += sample(c, footprints[c].X0, footprints[c].X1, footprints[c].Y0, footprints[c].Y1);
  times.Interpolate += Since(t);
  times.Samples += double(samples);
  for (int local = 0; local < pixels; ++local)
    build.Build<Build::Step::Runs>(local, out);
  times.Runs += Since(t);
  out.clear();
  for (int local = 0; local < pixels; ++local)
    build.Build<Build::Step::Lookup>(local, out);
  times.Lookup += Since(t);
  out.clear();
  for (int local = 0; local < pixels; ++local)
    build(local, out);
  times.Partials += Since(t);
  out.clear();
  buffer.Clear(pixels);
  times.Clear += Since(t);
}

/// The breakdown of an image-order render (threshold 1) on one thread: the renderer's own
/// worklets run one step at a time over the same tiles, cells and samples (the cells binned to
/// the renderer's tiles), each step's time less that of the step it extends.
Breakdown MeasureBreakdown(const TetMeshData& mesh, CameraPreset preset, int size,
  int samplesPerRay, double compositingSeconds)
{
  const device::ScopedThreadLimit limit(1);
  const device::Invoker invoker(device::DeviceAdapter::Serial);
  const TetMesh view = mesh.View();
  const Scene scene = MakeScene(view, preset, size, samplesPerRay);
  Breakdown times;
  Clock::time_point t = Clock::now();
  const CellAssessment assessment = AssessAllCells(invoker, view, scene.Lattice, scene.Table, 1.0);
  times.Assess = Since(t);
  const CellFootprint* footprints = assessment.Footprints.data();
  const int tilesX = (size + TileSize - 1) / TileSize;
  std::vector<std::vector<std::uint32_t>> bins(std::size_t(tilesX) * tilesX);
  for (std::uint32_t c : assessment.Select(invoker, CellClass::Large))
  {
    const CellFootprint& f = footprints[c];
    for (int ty = std::max(f.Y0, 0) / TileSize; ty <= std::min(f.Y1, size - 1) / TileSize; ++ty)
      for (int tx = std::max(f.X0, 0) / TileSize; tx <= std::min(f.X1, size - 1) / TileSize; ++tx)
        bins[std::size_t(ty) * tilesX + tx].push_back(c);
  }
  TileSampleBuffer buffer;
  buffer.Prepare(TileSize * TileSize, samplesPerRay);
  std::vector<PartialComposite> out;
  Breakdown sums;
  for (std::size_t b = 0; b < bins.size(); ++b)
  {
    if (bins[b].empty())
      continue;
    PixelWindow tile;
    tile.X0 = int(b % tilesX) * TileSize;
    tile.Y0 = int(b / tilesX) * TileSize;
    tile.X1 = std::min(tile.X0 + TileSize, size);
    tile.Y1 = std::min(tile.Y0 + TileSize, size);
    TimeTile(view, scene, bins[b], footprints, tile, buffer, out, sums);
  }
  times.Samples = sums.Samples;
  times.Search = sums.Search;
  times.Interpolate = sums.Interpolate - sums.Search;
  times.Runs = sums.Runs;
  times.Lookup = sums.Lookup - sums.Runs;
  times.Partials = sums.Partials - sums.Lookup;
  times.Clear = sums.Clear;
  times.Final = compositingSeconds;
  return times;
}

/// The per-core limit of the per-sample work, measured: one multiply-add for the value, one
/// transfer-function lookup, the opacity correction and the compositing of equation (1), fused
/// in one loop over a run with no sample buffer, no search and no test. Returns ns per sample.
double FusedSampleLimit(const TransferFunctionTable& table, float minimum, float maximum)
{
  constexpr int Run = 64;
  const int runs = 200000;
  float sink = 0.f;
  const Clock::time_point start = Clock::now();
  for (int i = 0; i < runs; ++i)
  {
    // A different value ramp each run, across the scalar range, as a cell's samples are.
    const float fa = minimum + (maximum - minimum) * float(i % 97) / 97.f;
    const float fb = (maximum - minimum) * 1e-3f * float(1 + i % 7);
    TransferFunctionTable::Float4 entry[Run];
    float power[Run], values[Run];
    for (int j = 0; j < Run; ++j)
      values[j] = fa + float(j) * fb;
    table.LookupRun(values, Run, entry);
    double exponent = 0.0;
    for (int j = 0; j < Run; ++j)
    {
      exponent += double(entry[j][3] * 0.5f);
      power[j] = float(exponent);
    }
    for (int j = 0; j < Run; ++j)
      power[j] = FastExp2(power[j]);
    float transmittance = 1.f;
    TransferFunctionTable::Float4 color = { 0.f, 0.f, 0.f, 0.f };
    for (int j = 0; j < Run; ++j)
    {
      const float weight = transmittance - power[j];
      color += weight * entry[j];
      transmittance = power[j];
    }
    sink += color[0] + color[1] + color[2] + transmittance;
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  volatile float keep = sink;
  (void)keep;
  return seconds * 1e9 / (double(runs) * Run);
}

/// The per-core limit of the sample buffer's traffic, measured: a tile buffer's worth (TileSize^2
/// x samplesPerRay floats) written, read and written again (a value, its read for the partial
/// composites, the NaN that clears it), as each sample costs. Returns ns per sample.
double BufferTrafficLimit(int samplesPerRay)
{
  std::vector<float> buffer(std::size_t(TileSize) * TileSize * samplesPerRay, 0.f);
  const int repeats = 40;
  float sum = 0.f;
  const Clock::time_point start = Clock::now();
  for (int r = 0; r < repeats; ++r)
  {
    for (std::size_t i = 0; i < buffer.size(); ++i)
      buffer[i] = float(i & 255) * float(r);
    // Sixteen sums, so the reads are not one chain of additions and the loop vectorises.
    float s[16] = {};
    for (std::size_t i = 0; i + 16 <= buffer.size(); i += 16)
      for (int j = 0; j < 16; ++j)
        s[j] += buffer[i + j];
    for (float x : s)
      sum += x;
    std::fill(buffer.begin(), buffer.end(), 0.f);
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  volatile float keep = sum;
  (void)keep;
  return seconds * 1e9 / (double(repeats) * double(buffer.size()));
}

/// Best of repeats, to keep a noisy neighbour out of the figure.
template <typename F>
Run Best(int repeats, F&& f)
{
  Run best = f();
  for (int i = 1; i < repeats; ++i)
  {
    Run r = f();
    if (r.Seconds < best.Seconds)
      best = r;
  }
  return best;
}

} // namespace

int main(int argc, char* argv[])
{
  std::string output = "bench-core.json";
  // --sampling-only: the large and middle regimes and the breakdown alone, to compare kernel
  // changes quickly (no memory case, no small cells: their figures are then 0).
  bool samplingOnly = false;
  // --regime large|middle (implies --sampling-only): that regime alone, for a quicker look.
  // --regime small: the small cells alone, with the time of each phase of their render.
  std::string only;
  for (int i = 1; i < argc; ++i)
  {
    if (std::string(argv[i]) == "--output" && i + 1 < argc)
      output = argv[++i];
    else if (std::string(argv[i]) == "--sampling-only")
      samplingOnly = true;
    else if (std::string(argv[i]) == "--regime" && i + 1 < argc)
    {
      only = argv[++i];
      samplingOnly = only != "small";
      if (only != "large" && only != "middle" && only != "small")
      {
        std::fprintf(stderr, "hvr-bench-core: unknown regime '%s': use large, middle or small\n",
          only.c_str());
        return 1;
      }
    }
  }

  // Peak memory first, while the process holds nothing else: 1024^2 x 1000 of the MRI head.
  const bool smallOnly = only == "small";
  const TetMeshData head = smallOnly ? TetMeshData() : MriTetrahedra(5);
  const double meshMB = double(head.Points.size() * 8 + head.Connectivity.size() * 8 +
                          head.Scalars.size() * 4) / 1e6;
  const double beforeMB = ResidentBytes() / 1e6;
  const Run big = samplingOnly || smallOnly ? Run() : Render(head, CameraPreset::MidZoom, 1024, 1000, 0.0, 0);
  const double peakMB = PeakResidentBytes() / 1e6;
  if (!samplingOnly && !smallOnly)
    std::printf("peak memory, 1024x1024 x 1000 samples, %zu tetrahedra: peak RSS %.0f MB, "
              "before render %.0f MB (mesh arrays %.0f MB), render adds %.0f MB, %.2f s\n",
    head.Connectivity.size() / 4, peakMB, beforeMB, meshMB, peakMB - beforeMB, big.Seconds);

  // Sampling rate of an image-order render (every visible cell large) at 512^2 x 1000, at 1
  // and 2 threads: the large-cell regime with a coarse head (stride 25, thousands of samples a
  // cell) and the middle regime with the default head (stride 5, tens of samples a cell).
  const TetMeshData coarse = only == "middle" || smallOnly ? TetMeshData() : MriTetrahedra(25);
  struct Regime
  {
    const char* Name;
    const TetMeshData* Mesh;
    double Rate[2] = { 0, 0 };
    double SamplesPerCell = 0;
    double CompositingSeconds = 0; ///< of the best 1-thread run
    Breakdown Steps;
  };
  Regime regimes[2] = { { "large", &coarse }, { "middle", &head } };
  auto skipped = [&](const Regime& regime) { return !only.empty() && only != regime.Name; };
  for (Regime& regime : regimes)
    for (int threads = 1; threads <= 2 && !skipped(regime); ++threads)
    {
      const Run r = Best(
        3, [&] { return Render(*regime.Mesh, CameraPreset::MidZoom, 512, 1000, 1.0, threads); });
      const double samples = r.Figure(RankFigures::Samples);
      const double sampling = r.Figure(RankFigures::ImageOrderSamplingSeconds);
      const double building = r.Figure(RankFigures::PartialCompositeSeconds);
      regime.Rate[threads - 1] = samples / (sampling + building);
      regime.SamplesPerCell = samples / r.Figure(RankFigures::LargeCells);
      if (threads == 1)
        regime.CompositingSeconds = r.Figure(RankFigures::CompositingSeconds);
      std::printf("%s cells, %d thread(s): %.1f M samples/s (%.1f M per core), %.1f samples a "
                  "visible cell, %zu tetrahedra; sampling %.0f%%, partial composites %.0f%% of "
                  "the time\n",
        regime.Name, threads, regime.Rate[threads - 1] / 1e6,
        regime.Rate[threads - 1] / threads / 1e6, regime.SamplesPerCell,
        regime.Mesh->Connectivity.size() / 4, 100 * sampling / (sampling + building),
        100 * building / (sampling + building));
    }

  // Where each nanosecond of a sample goes, one thread, the better of two measurements.
  auto stepsSeconds = [](const Breakdown& b) {
    return b.Search + b.Interpolate + b.Runs + b.Lookup + b.Partials + b.Clear;
  };
  for (Regime& regime : regimes)
  {
    if (skipped(regime) || smallOnly)
      continue;
    regime.Steps = MeasureBreakdown(
      *regime.Mesh, CameraPreset::MidZoom, 512, 1000, regime.CompositingSeconds);
    const Breakdown again = MeasureBreakdown(
      *regime.Mesh, CameraPreset::MidZoom, 512, 1000, regime.CompositingSeconds);
    if (stepsSeconds(again) < stepsSeconds(regime.Steps))
      regime.Steps = again;
  }
  float headRange[2] = { 0, 1 };
  if (!smallOnly)
    head.View().ScalarRange(headRange);
  const double fusedNs = smallOnly ? 0.0 : FusedSampleLimit(
    MakeScene(head.View(), CameraPreset::MidZoom, 512, 1000).Table, headRange[0], headRange[1]);
  const double trafficNs = smallOnly ? 0.0 : BufferTrafficLimit(1000);
  if (!smallOnly)
  {
  std::printf("\nns per sample, 1 thread: the renderer's worklets one step at a time over the "
              "same tiles, each step less the step it extends\n");
  std::printf("%-36s %8s %8s\n", "step", "large", "middle");
  auto row = [&](const char* name, double Breakdown::*field) {
    std::printf("%-36s %8.2f %8.2f\n", name,
      regimes[0].Steps.*field * 1e9 / regimes[0].Steps.Samples,
      regimes[1].Steps.*field * 1e9 / regimes[1].Steps.Samples);
  };
  row("assessment", &Breakdown::Assess);
  row("lattice search (bounds, ownership)", &Breakdown::Search);
  row("interpolation (values written)", &Breakdown::Interpolate);
  row("finding the runs of samples", &Breakdown::Runs);
  row("transfer-function lookup", &Breakdown::Lookup);
  row("partial composites (exp2, eq. 1)", &Breakdown::Partials);
  row("clearing the tile buffer", &Breakdown::Clear);
  row("final composite", &Breakdown::Final);
  std::printf("%-36s %8.2f %8.2f\n", "sampling and partials, sum",
    stepsSeconds(regimes[0].Steps) * 1e9 / regimes[0].Steps.Samples,
    stepsSeconds(regimes[1].Steps) * 1e9 / regimes[1].Steps.Samples);
  std::printf("%-36s %8.2f %8.2f\n", "the same in the render, 1 thread", 1e9 / regimes[0].Rate[0],
    1e9 / regimes[1].Rate[0]);
  std::printf("per-core limits, 1 thread: the per-sample work fused (value, lookup, exp2, eq. 1; "
              "no buffer, no search) %.2f ns = %.0f M samples/s; the tile buffer's traffic "
              "(write, read, clear) %.2f ns = %.0f M samples/s\n\n",
    fusedNs, 1e3 / fusedNs, trafficNs, 1e3 / trafficNs);
  }

  // Small cells: the head at stride 3 (7.7 M tetrahedra; stride 2 gives 26 M, too many for a
  // benchmark run here) at 256^2 x 100, every cell small (object order).
  const TetMeshData fine = samplingOnly ? TetMeshData() : MriTetrahedra(3);
  double smallNs[2] = { 0, 0 }, smallSamplesPerCell = 0;
  for (int threads = 1; threads <= 2 && !samplingOnly; ++threads)
  {
    const Run r = Best(2, [&] {
      return Render(fine, CameraPreset::MidZoom, 256, 100, HUGE_VAL, threads);
    });
    smallNs[threads - 1] = r.Seconds * 1e9 / double(fine.Connectivity.size() / 4);
    smallSamplesPerCell =
      r.Figure(RankFigures::Samples) / std::max(1.0, r.Figure(RankFigures::SmallCells));
    std::printf("small cells, %d thread(s): %.0f ns per tetrahedron (whole render / all "
                "tetrahedra), %.2f samples per visible cell, %zu tetrahedra\n",
      threads, smallNs[threads - 1], smallSamplesPerCell, fine.Connectivity.size() / 4);
    const double perTet = 1e9 / double(fine.Connectivity.size() / 4);
    std::printf("  ns per tetrahedron by phase: assessment %.1f, sampling %.1f, partial "
                "composites %.1f, compositing %.1f, the rest %.1f\n",
      r.Figure(RankFigures::AssessSeconds) * perTet,
      r.Figure(RankFigures::ObjectOrderSamplingSeconds) * perTet,
      r.Figure(RankFigures::PartialCompositeSeconds) * perTet,
      r.Figure(RankFigures::CompositingSeconds) * perTet,
      (r.Seconds - r.Figure(RankFigures::AssessSeconds) -
        r.Figure(RankFigures::ObjectOrderSamplingSeconds) -
        r.Figure(RankFigures::PartialCompositeSeconds) -
        r.Figure(RankFigures::CompositingSeconds)) * perTet);
  }
  const double speedupLarge = regimes[0].Rate[1] / regimes[0].Rate[0];
  const double speedupMiddle = regimes[1].Rate[1] / regimes[1].Rate[0];
  const double speedupSmall = samplingOnly ? 0.0 : smallNs[0] / smallNs[1];
  std::printf("speed-up from 1 to 2 threads: large cells %.2fx, middle %.2fx, small cells %.2fx\n",
    speedupLarge, speedupMiddle, speedupSmall);

  std::ofstream out(output);
  out << "{\n  \"peak_memory\": {\"tetrahedra\": " << head.Connectivity.size() / 4
      << ", \"size\": 1024, \"samples_per_ray\": 1000, \"peak_rss_mb\": " << peakMB
      << ", \"rss_before_render_mb\": " << beforeMB << ", \"mesh_arrays_mb\": " << meshMB
      << ", \"render_adds_mb\": " << peakMB - beforeMB << ", \"seconds\": " << big.Seconds
      << "},\n";
  for (const Regime& regime : regimes)
  {
    const Breakdown& b = regime.Steps;
    const double ns = 1e9 / b.Samples;
    out << "  \"" << regime.Name << "_cells\": {\"tetrahedra\": "
        << regime.Mesh->Connectivity.size() / 4 << ", \"samples_per_visible_cell\": "
        << regime.SamplesPerCell << ", \"samples_per_second_1_thread\": " << regime.Rate[0]
        << ", \"samples_per_second_2_threads\": " << regime.Rate[1]
        << ", \"per_core_2_threads\": " << regime.Rate[1] / 2
        << ", \"ns_per_sample_1_thread\": {\"assessment\": " << b.Assess * ns
        << ", \"lattice_search\": " << b.Search * ns << ", \"interpolation\": "
        << b.Interpolate * ns << ", \"runs\": " << b.Runs * ns << ", \"lookup\": "
        << b.Lookup * ns << ", \"partial_composites\": " << b.Partials * ns
        << ", \"clear\": " << b.Clear * ns << ", \"final_composite\": " << b.Final * ns
        << "}},\n";
  }
  out << "  \"per_core_limit_ns_per_sample\": {\"fused_sample_work\": " << fusedNs
      << ", \"tile_buffer_traffic\": " << trafficNs << "},\n  \"small_cells\": {"
      << "\"tetrahedra\": " << fine.Connectivity.size() / 4
      << ", \"samples_per_visible_cell\": " << smallSamplesPerCell
      << ", \"ns_per_tetrahedron_1_thread\": " << smallNs[0]
      << ", \"ns_per_tetrahedron_2_threads\": " << smallNs[1] << "},\n  \"speedup_2_threads\": "
      << "{\"large_cells\": " << speedupLarge << ", \"middle_cells\": " << speedupMiddle
      << ", \"small_cells\": " << speedupSmall << "}\n}\n";
  std::printf("wrote %s\n", output.c_str());
  return 0;
}
