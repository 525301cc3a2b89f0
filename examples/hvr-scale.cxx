// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
// hvr-scale: the scale model (make bench-scale). Renders a scene as N virtual ranks in this one
// process, for each rank count and each mode, on the real kernels with one thread a rank, and
// prices what the ranks send each other with a stated network model (hvrScaleModel.h). Prints
// the slowest rank's time in each phase, the total and the load imbalance, and writes them as
// JSON. A benchmark, not a test: it asserts nothing.

#include "hvrCommandLine.h"
#include "hvrRenderOptions.h"
#include "hvrScaleModel.h"
#include "vtkHybridVolumeRenderer.h"

#include "hvr/CostFit.h"
#include "hvr/Error.h"
#include "hvr/ProcessMemory.h"
#include "hvr/Render.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkNew.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

namespace
{

const char* Usage = R"(usage: hvr-scale [options]

The scale model: renders the scene as N virtual ranks in this one process, one thread a rank,
for every rank count and mode, and prices the exchange and the gather with a network model of
the paper's machine (the Cray XC30 Edison and its Aries network; the source is printed).

  --ranks N,N,...       rank counts (default 1,8,64,256,1024,3072,8192)
  --modes M,M,...       object, image, hybrid (default all three)
  --cameras C,C,...     camera presets, each rendered in turn (default: --camera's)
  --tiles T,T,...       work, equal: the image tiles, each in turn (default work)
  --ranks-per-node R    ranks sharing one node and its network interface (default 12): the
                        virtual ranks' nodes, for the exchange through the nodes and the model
  --exchange E          auto, direct, per-node (default auto): the exchange from rank to rank,
                        or through the nodes (within the node, between nodes, within the node)
  --latency S           seconds a message (default 1.3e-6)
  --link-bandwidth B    bytes/s of one rank's messages between nodes (default 10e9)
  --injection-bandwidth B  bytes/s through one node's interface (default 10e9)
  --shared-memory-bandwidth B  bytes/s between ranks of one node (default 5e9)
  --compute-factor F    multiplies each rank's measured compute: real ranks that run at once
                        share a node's memory system, a virtual rank runs alone (default 1;
                        make bench-scale measures it against real MPI ranks)
  --concurrent-ranks C  virtual ranks that run at once, each on one thread of its own (default:
                        the machine's cores); the same images and counts for any C. A rank's
                        compute is its thread's CPU time (CLOCK_THREAD_CPUTIME_ID), which ranks
                        running at once on other cores do not add to
  --repeats R           renders each case R times and keeps, for each rank and phase, its
                        fastest time (default 1): a shared machine only ever adds time, and
                        the counts must come out the same every time
  --timings FILE.json   where the results go (default hvr-scale.json)
  --fit-costs FILE.json  also fits the threshold model's costs (hvr::ThresholdCosts) to every
                        rank of every render, pooled, and to each camera's alone (their range
                        is the spread), prints them and writes them to FILE.json
and the scene, as hvr-render takes it: --input, --mri-stride, --refine, --array, --camera, --tf,
--unit-distance, --size, --samples-per-ray, --threshold, --decomposition (default contiguous:
each rank reads C/N cells, as in the paper's section 3.2.1).
)";

struct ScaleOptions
{
  std::vector<int> Ranks = { 1, 8, 64, 256, 1024, 3072, 8192 };
  std::vector<std::string> Modes = { "object", "image", "hybrid" };
  std::vector<std::string> Cameras; ///< empty: the one of the render options
  std::vector<std::string> Tiles;   ///< tile sizings (hvr::ParseTileSizing)
  int Repeats = 1;
  std::string FitCosts; ///< where the fitted costs go; empty: no fit
  hvr::NetworkModel Model = hvr::NetworkModel::Edison();
};

std::vector<std::string> Words(const std::string& text)
{
  std::vector<std::string> words;
  std::stringstream in(text);
  std::string word;
  while (std::getline(in, word, ','))
    words.push_back(word);
  return words;
}

double PeakResidentMegabytes()
{
  return hvr::PeakResidentBytes() / 1048576.0;
}

struct ErrorCatcher
{
  std::string Message;
  static void Callback(vtkObject*, unsigned long, void* self, void* data)
  {
    if (data && static_cast<ErrorCatcher*>(self)->Message.empty())
      static_cast<ErrorCatcher*>(self)->Message = static_cast<const char*>(data);
  }
};

/// Every rank's figures, back from the filter's field data.
std::vector<hvr::RankFigures> Figures(vtkFieldData* fields)
{
  using F = hvr::RankFigures;
  auto array = [fields](const std::string& name) {
    auto* a = vtkDoubleArray::SafeDownCast(fields->GetArray(name.c_str()));
    if (!a)
      throw hvr::Error("the render gave no figure " + name);
    return a;
  };
  std::vector<F> figures(array(F::Names[0])->GetNumberOfValues());
  for (std::size_t r = 0; r < figures.size(); ++r)
  {
    for (int m = 0; m < F::Count; ++m)
      figures[r].Values[m] = array(F::Names[m])->GetValue(vtkIdType(r));
    for (int m = 0; m < F::PhaseCount; ++m)
      figures[r].CpuSeconds[m] = array(F::CpuSecondsName(m))->GetValue(vtkIdType(r));
    for (F::Metric m : { F::ExchangeSeconds, F::GatherSeconds })
      figures[r].TransferSeconds[m] = array(F::TransferSecondsName(m))->GetValue(vtkIdType(r));
  }
  return figures;
}

std::string Quoted(const std::string& text)
{
  std::string out = "\"";
  for (char c : text)
    out += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return out + "\"";
}

/// Times to 6 digits; counts, whole numbers, exactly.
std::string Json(double v)
{
  if (!std::isfinite(v))
    return "null"; // an infinite threshold: object order
  char text[64];
  std::snprintf(text, sizeof text, v == std::floor(v) && std::fabs(v) < 9e15 ? "%.0f" : "%.6g", v);
  return text;
}

/// Folds one repeat's figures into best: for each rank and phase the repeat with the least CPU
/// time (its wall, CPU and transfer times together). The counts must be the same in every repeat.
void KeepFastest(const std::vector<hvr::RankFigures>& repeat, std::vector<hvr::RankFigures>& best)
{
  using F = hvr::RankFigures;
  if (best.empty())
  {
    best = repeat;
    return;
  }
  for (std::size_t r = 0; r < best.size(); ++r)
  {
    for (int m = F::PhaseCount; m < F::Count; ++m)
      if (repeat[r].Values[m] != best[r].Values[m])
        throw hvr::Error(std::string("rank ") + std::to_string(r) + "'s " + F::Names[m] +
          " differs between two renders of the same scene (" + Json(best[r].Values[m]) +
          " and " + Json(repeat[r].Values[m]) + "): the render is not deterministic");
    for (int p = 0; p < F::TotalSeconds; ++p)
      if (repeat[r].CpuSeconds[p] < best[r].CpuSeconds[p])
      {
        best[r].Values[p] = repeat[r].Values[p];
        best[r].CpuSeconds[p] = repeat[r].CpuSeconds[p];
        best[r].TransferSeconds[p] = repeat[r].TransferSeconds[p];
      }
    // The total is the sum of the phases kept.
    best[r].Values[F::TotalSeconds] = best[r].CpuSeconds[F::TotalSeconds] = 0;
    for (int p = 0; p < F::TotalSeconds; ++p)
    {
      best[r].Values[F::TotalSeconds] += best[r].Values[p];
      best[r].CpuSeconds[F::TotalSeconds] += best[r].CpuSeconds[p];
    }
  }
}

/// --fit-costs: fits the costs to all the observations and to each camera's, prints them with
/// the range of the cameras' fits, and writes them as JSON.
int WriteFittedCosts(const std::string& path, const std::vector<hvr::RankFigures>& all,
  const std::vector<std::vector<hvr::RankFigures>>& byCamera,
  const std::vector<std::string>& cameras)
{
  const hvr::CostFit fit = hvr::FitThresholdCosts(all);
  std::vector<hvr::CostFit> each;
  for (const auto& observations : byCamera)
    each.push_back(hvr::FitThresholdCosts(observations));
  using K = hvr::ThresholdCosts;
  const std::pair<const char*, double K::*> costs[] = {
    { "PerEstimatedSample", &K::PerEstimatedSample }, { "PerSmallCell", &K::PerSmallCell },
    { "PerPartialComposite", &K::PerPartialComposite }, { "PerCellRecord", &K::PerCellRecord },
    { "PerReceivedCell", &K::PerReceivedCell },
    { "PerCompositedPartial", &K::PerCompositedPartial }, { "PerTilePixel", &K::PerTilePixel },
    { "PerGatheredPixel", &K::PerGatheredPixel } };
  std::string json = "{\n  \"observations\": " + std::to_string(all.size()) +
    ", \"cameras\": [";
  for (std::size_t c = 0; c < cameras.size(); ++c)
    json += (c ? ", " : "") + Quoted(cameras[c]);
  json += "],\n  \"partials_per_footprint_pixel\": " + Json(fit.PartialsPerFootprintPixel) +
    ",\n  \"costs\": {";
  std::printf("\nthe threshold model's costs, fitted to %zu ranks' CPU times (one thread a rank)\n"
              "%-22s %12s %12s %12s  (ns; the range: each camera's own fit)\n",
    all.size(), "cost", "fitted", "lowest", "highest");
  bool first = true;
  for (const auto& [name, member] : costs)
  {
    double low = HUGE_VAL, high = -HUGE_VAL;
    for (const hvr::CostFit& e : each)
    {
      low = std::min(low, e.Costs.*member);
      high = std::max(high, e.Costs.*member);
    }
    std::printf("%-22s %12.3f %12.3f %12.3f\n", name, 1e9 * (fit.Costs.*member), 1e9 * low,
      1e9 * high);
    json += std::string(first ? "" : ",") + "\n    " + Quoted(name) +
      ": {\"seconds\": " + Json(fit.Costs.*member) + ", \"lowest\": " + Json(low) +
      ", \"highest\": " + Json(high) + "}";
    first = false;
  }
  json += "\n  },\n  \"groups\": [";
  for (std::size_t g = 0; g < fit.Groups.size(); ++g)
  {
    const hvr::PhaseGroupFit& group = fit.Groups[g];
    std::printf("%s (relative residual %.3f):", group.Group.c_str(), group.RelativeResidual);
    json += std::string(g ? "," : "") + "\n    {\"group\": " + Quoted(group.Group) +
      ", \"relative_residual\": " + Json(group.RelativeResidual) + ", \"coefficients\": {";
    for (std::size_t i = 0; i < group.Counts.size(); ++i)
    {
      std::printf(" %s %.3g ns", group.Counts[i].c_str(), 1e9 * group.Coefficients[i]);
      json += std::string(i ? ", " : "") + Quoted(group.Counts[i]) + ": " +
        Json(group.Coefficients[i]);
    }
    std::printf("\n");
    json += "}}";
  }
  json += "\n  ]\n}\n";
  std::ofstream out(path + ".part");
  out << json;
  out.close();
  if (!out || std::rename((path + ".part").c_str(), path.c_str()) != 0)
  {
    std::fprintf(stderr, "hvr-scale: error: cannot write '%s'\n", path.c_str());
    return 1;
  }
  std::printf("wrote %s\n", path.c_str());
  return 0;
}

} // namespace

int main(int argc, char* argv[])
{
  using F = hvr::RankFigures;
  ScaleOptions scale;
  hvr::RenderOptions options;
  try
  {
    options = hvr::ParseRenderOptions(argc, argv, [&](const std::string& a, int& i) {
      auto value = [&] { return hvr::commandline::Value(argc, argv, i); };
      auto positive = [&](const std::string& text) {
        const double v = hvr::commandline::Numbers(text, a).at(0);
        if (!(v > 0))
          throw hvr::Error(a + " must be positive, not '" + text + "'");
        return v;
      };
      if (a == "--ranks")
      {
        scale.Ranks.clear();
        for (const std::string& w : Words(value()))
          scale.Ranks.push_back(hvr::commandline::Integer(w, a, 1));
      }
      else if (a == "--modes")
      {
        scale.Modes = Words(value());
        for (const std::string& m : scale.Modes)
          hvr::ParseRenderMode(m);
      }
      else if (a == "--cameras")
      {
        scale.Cameras = Words(value());
        for (const std::string& c : scale.Cameras)
          hvr::ParseCameraPreset(c);
      }
      else if (a == "--fit-costs")
        scale.FitCosts = value();
      else if (a == "--repeats")
        scale.Repeats = hvr::commandline::Integer(value(), a, 1);
      else if (a == "--latency")
        scale.Model.Latency = positive(value());
      else if (a == "--link-bandwidth")
        scale.Model.LinkBandwidth = positive(value());
      else if (a == "--injection-bandwidth")
        scale.Model.InjectionBandwidth = positive(value());
      else if (a == "--shared-memory-bandwidth")
        scale.Model.SharedMemoryBandwidth = positive(value());
      else if (a == "--compute-factor")
        scale.Model.ComputeFactor = positive(value());
      else
        return false;
      return true;
    });
    if (options.Help)
    {
      std::fputs(Usage, stdout);
      return 0;
    }
    if (options.Timings.empty())
      options.Timings = "hvr-scale.json";
    // The virtual ranks' nodes are the model's.
    if (options.RanksPerNode > 0)
      scale.Model.RanksPerNode = options.RanksPerNode;
    options.RanksPerNode = scale.Model.RanksPerNode;
    scale.Tiles = Words(options.Tiles);
    for (const std::string& t : scale.Tiles)
      hvr::ParseTileSizing(t.c_str());
    if (scale.Tiles.empty())
      throw hvr::Error("--tiles needs at least one of work, equal");
    options.Tiles = scale.Tiles[0];
    options.Threads = 1; // one thread a virtual rank: one core of a node
    if (options.ConcurrentRanks == 0)
      options.ConcurrentRanks = int(std::max(1u, std::thread::hardware_concurrency()));
    options.Quiet = true;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "hvr-scale: error: %s\n", e.what());
    return 1;
  }

  vtkNew<vtkHybridVolumeRenderer> filter;
  ErrorCatcher catcher;
  vtkNew<vtkCallbackCommand> onError;
  onError->SetCallback(&ErrorCatcher::Callback);
  onError->SetClientData(&catcher);
  filter->AddObserver(vtkCommand::ErrorEvent, onError);
  std::string rows;
  // Every rank of every render, for --fit-costs: all of them, and each camera's.
  std::vector<F> observed;
  std::vector<std::vector<F>> observedByCamera;
  try
  {
    hvr::Configure(filter, options);
    hvr::SetInput(filter, options, 0, 1);
    std::printf("model: %s\n", scale.Model.Source.c_str());
    if (scale.Cameras.empty())
      scale.Cameras.push_back(options.Camera);
    std::printf("%-5s %-9s %7s %-7s %9s %9s %9s %9s %9s %9s %9s %10s %9s %9s %8s\n", "tiles",
      "camera", "ranks", "mode", "total", "assess", "object", "partials", "exchange", "image",
      "composite", "gather", "imbalance", "MB sent", "peak MB");
    observedByCamera.resize(scale.Cameras.size());
    for (const std::string& tiles : scale.Tiles)
    for (std::size_t cameraIndex = 0; cameraIndex < scale.Cameras.size(); ++cameraIndex)
      for (int ranks : scale.Ranks)
        for (const std::string& mode : scale.Modes)
      {
        const std::string& camera = scale.Cameras[cameraIndex];
        filter->SetTileSizing(int(hvr::ParseTileSizing(tiles.c_str())));
        if (camera.find(',') == std::string::npos)
          filter->SetCameraMode(
            vtkHybridVolumeRenderer::CAMERA_ZOOM_OUT + int(hvr::ParseCameraPreset(camera)));
        filter->SetVirtualRanks(ranks);
        filter->SetMode(int(hvr::ParseRenderMode(mode)));
        const auto start = std::chrono::steady_clock::now();
        std::vector<F> figures;
        for (int repeat = 0; repeat < scale.Repeats; ++repeat)
        {
          filter->Modified();
          if (!filter->GetExecutive()->Update())
            throw hvr::Error(catcher.Message.empty() ? "rendering failed" : catcher.Message);
          KeepFastest(Figures(filter->GetOutput()->GetFieldData()), figures);
        }
        const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (!scale.FitCosts.empty())
        {
          observed.insert(observed.end(), figures.begin(), figures.end());
          observedByCamera[cameraIndex].insert(
            observedByCamera[cameraIndex].end(), figures.begin(), figures.end());
        }
        // The gather moves each rank's tile, 4 floats a pixel.
        std::vector<double> tileBytes(ranks);
        for (int r = 0; r < ranks; ++r)
          tileBytes[r] = 16.0 * figures[r].Values[F::TilePixels];
        const std::vector<hvr::ModelledRank> modelled =
          hvr::ModelRanks(figures, filter->GetVirtualRankMessages(), tileBytes, scale.Model);
        std::vector<double> slowest(F::PhaseCount, 0.0);
        double sum = 0, bytes = 0, slowestBeforeGather = 0, sumBeforeGather = 0;
        int slowestRank = 0;
        for (int r = 0; r < ranks; ++r)
        {
          if (modelled[r].Phases[F::TotalSeconds] > modelled[slowestRank].Phases[F::TotalSeconds])
            slowestRank = r;
          for (int p = 0; p < F::PhaseCount; ++p)
            slowest[p] = std::max(slowest[p], modelled[r].Phases[p]);
          sum += modelled[r].Phases[F::TotalSeconds];
          bytes += figures[r].Values[F::BytesSent];
          const double before =
            modelled[r].Phases[F::TotalSeconds] - modelled[r].Phases[F::GatherSeconds];
          slowestBeforeGather = std::max(slowestBeforeGather, before);
          sumBeforeGather += before;
        }
        const double imbalance = sum > 0 ? slowest[F::TotalSeconds] / (sum / ranks) : 1.0;
        // The same without the gather, which falls mostly on rank 0 (it receives the whole
        // image): how much of the imbalance the tiles could have balanced.
        const double imbalanceBeforeGather =
          sumBeforeGather > 0 ? slowestBeforeGather / (sumBeforeGather / ranks) : 1.0;
        const double peak = PeakResidentMegabytes();
        std::printf("%-5s %-9s %7d %-7s %9.4f %9.4f %9.4f %9.4f %9.4f %9.4f %9.4f %10.5f %9.3f %9.1f %8.0f\n",
          tiles.c_str(), camera.c_str(), ranks, mode.c_str(), slowest[F::TotalSeconds], slowest[F::AssessSeconds],
          slowest[F::ObjectOrderSamplingSeconds], slowest[F::PartialCompositeSeconds],
          slowest[F::ExchangeSeconds], slowest[F::ImageOrderSamplingSeconds],
          slowest[F::CompositingSeconds], slowest[F::GatherSeconds], imbalance, bytes / 1e6,
          peak);
        std::fflush(stdout);
        std::string row = "    {\"tiles\": " + Quoted(tiles) + ", \"camera\": " + Quoted(camera) +
          ", \"ranks\": " + std::to_string(ranks) + ", \"mode\": \"" + mode +
          "\", \"seconds_to_run\": " + Json(wall) + ", \"peak_resident_mb\": " + Json(peak) +
          ", \"load_imbalance\": " + Json(imbalance) +
          ", \"load_imbalance_before_gather\": " + Json(imbalanceBeforeGather) +
          ", \"bytes_sent\": " + Json(bytes) +
          ", \"threshold\": " + Json(figures[0].Values[F::SmallCellThreshold]) +
          ",\n     \"slowest\": {";
        for (int p = 0; p < F::PhaseCount; ++p)
          row += std::string(p ? ", " : "") + "\"" + F::Names[p] + "\": " + Json(slowest[p]);
        // The slowest rank's phases beside the mean's: where the imbalance comes from.
        row += "},\n     \"slowest_rank\": " + std::to_string(slowestRank) +
          ", \"slowest_rank_phases\": {";
        for (int p = 0; p < F::PhaseCount; ++p)
          row += std::string(p ? ", " : "") + "\"" + F::Names[p] + "\": " +
            Json(modelled[slowestRank].Phases[p]);
        row += "}, \"slowest_rank_network\": {\"exchange\": " +
          Json(modelled[slowestRank].ExchangeNetwork) + ", \"gather\": " +
          Json(modelled[slowestRank].GatherNetwork) + ", \"messages_sent\": " +
          Json(figures[slowestRank].Values[F::MessagesSent]) + ", \"messages_received\": " +
          Json(figures[slowestRank].Values[F::MessagesReceived]) + ", \"bytes_sent\": " +
          Json(figures[slowestRank].Values[F::BytesSent]) + "}";
        row += ", \"mean_phases\": {";
        for (int p = 0; p < F::PhaseCount; ++p)
        {
          double mean = 0;
          for (int r = 0; r < ranks; ++r)
            mean += modelled[r].Phases[p] / ranks;
          row += std::string(p ? ", " : "") + "\"" + F::Names[p] + "\": " + Json(mean);
        }
        row += "}";
        // Every rank's modelled and measured compute, where there are few enough to list.
        if (ranks <= 16)
        {
          row += ",\n     \"per_rank_modelled\": {";
          for (int p = 0; p < F::PhaseCount; ++p)
          {
            row += std::string(p ? ", " : "") + "\"" + F::Names[p] + "\": [";
            for (int r = 0; r < ranks; ++r)
              row += (r ? ", " : "") + Json(modelled[r].Phases[p]);
            row += "]";
          }
          row += "},\n     \"per_rank_cpu_seconds\": {";
          for (int p = 0; p < F::PhaseCount; ++p)
          {
            row += std::string(p ? ", " : "") + "\"" + F::Names[p] + "\": [";
            for (int r = 0; r < ranks; ++r)
              row += (r ? ", " : "") + Json(figures[r].CpuSeconds[p]);
            row += "]";
          }
          row += "},\n     \"per_rank_counts\": {";
          for (int m = F::PhaseCount; m < F::Count; ++m)
          {
            row += std::string(m > F::PhaseCount ? ", " : "") + "\"" + F::Names[m] + "\": [";
            for (int r = 0; r < ranks; ++r)
              row += (r ? ", " : "") + Json(figures[r].Values[m]);
            row += "]";
          }
          row += "}";
        }
        rows += (rows.empty() ? "" : ",\n") + row + "}";
      }
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "hvr-scale: error: %s\n", e.what());
    return 1;
  }
  const hvr::NetworkModel& m = scale.Model;
  const std::string partial = options.Timings + ".part";
  {
    std::ofstream out(partial);
    out << "{\n  \"model\": {\"latency\": " << Json(m.Latency)
        << ", \"link_bandwidth\": " << Json(m.LinkBandwidth)
        << ", \"injection_bandwidth\": " << Json(m.InjectionBandwidth)
        << ", \"shared_memory_bandwidth\": " << Json(m.SharedMemoryBandwidth)
        << ", \"compute_factor\": " << Json(m.ComputeFactor)
        << ", \"ranks_per_node\": " << m.RanksPerNode << ", \"exchange\": " << Quoted(options.Exchange)
        << ",\n    \"source\": " << Quoted(m.Source)
        << "},\n  \"scene\": {\"input\": "
        << Quoted(options.Input.empty() ? "built-in head" : options.Input)
        << ", \"mri_stride\": " << options.Stride << ", \"camera\": \"" << options.Camera
        << "\", \"tf\": \"" << options.TransferFunction << "\", \"size\": [" << options.Width
        << ", " << options.Height << "], \"samples_per_ray\": " << options.SamplesPerRay
        << ", \"decomposition\": \"" << options.Decomposition
        << "\", \"threads_per_rank\": 1},\n  \"results\": [\n"
        << rows << "\n  ]\n}\n";
    if (!out)
    {
      std::fprintf(stderr, "hvr-scale: error: cannot write '%s'\n", options.Timings.c_str());
      return 1;
    }
  }
  if (std::rename(partial.c_str(), options.Timings.c_str()) != 0)
  {
    std::fprintf(stderr, "hvr-scale: error: cannot write '%s'\n", options.Timings.c_str());
    std::remove(partial.c_str());
    return 1;
  }
  std::printf("wrote %s\n", options.Timings.c_str());
  if (!scale.FitCosts.empty())
    return WriteFittedCosts(scale.FitCosts, observed, observedByCamera, scale.Cameras);
  return 0;
}
