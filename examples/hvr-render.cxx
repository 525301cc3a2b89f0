// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
// hvr-render: the command-line renderer. Under mpiexec every rank takes part.

#include "hvrCommandLine.h"
#include "hvrExchange.h"
#include "hvrRenderOptions.h"
#include "hvrImageFiles.h"
#include "hvrInput.h"
#include "vtkHybridVolumeRenderer.h"

#include "hvr/Error.h"
#include "hvr/PhaseTimer.h"
#include "hvr/Render.h"
#include "hvr/SampleLattice.h"
#include "hvr/TransferFunction.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkMPIController.h>
#include <vtkNew.h>
#include <vtkPointData.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <unistd.h>

#ifndef HVR_DATA_DIR
#define HVR_DATA_DIR ".cache/data"
#endif

namespace
{

const char* Usage = R"(usage: [mpiexec -n N] hvr-render [options]

Volume renders an unstructured (or structured) grid with the hybrid of object order and image
order ray casting. With no --input it renders the built-in MRI head as tetrahedra.

  --input FILE          .vtu .pvtu .vtk .vti .nii .nii.gz .ex2 (default: built-in MRI head)
  --mri-stride S        subsampling of the built-in head (default 5: 1.6 M tetrahedra)
  --refine K            cut every tetrahedron into 8 through its edge midpoints, K times (the
                        same field on 8^K times the cells; each rank refines the whole input)
  --array NAME          point or cell array to render (default: the active scalars)
  --mode M              object | image | hybrid (default hybrid)
  --threshold T         small-cell threshold for hybrid, in estimated samples, or auto
                        (default auto: chosen for each frame by a cost model of each rank's
                        object-order work and each tile's image-order work)
  --samples-per-ray N   depth samples per ray (default 1000): more, less error, more time
  --integration I       sampled | exact (default sampled). exact integrates the light through
                        every tetrahedron a ray crosses exactly: no sampling error, whatever
                        --samples-per-ray says (docs/accuracy.md compares error and time)
  --error E             ask for an accuracy instead of a sample count: the root-mean-square
                        error of the image's colours over the visible pixels, as a fraction of
                        full intensity, for example 1/255 (one 8-bit step) or 0.004. Each frame
                        first renders a few small pilot images to estimate how the
                        error falls with the samples per ray, then takes the fewest samples
                        that meet E (or integrates exactly, where that is estimated faster or E
                        is below 0.02/255); --samples-per-ray is then not used. The pilots add
                        to the time; --timings gives the estimate, the samples chosen and the
                        pilots' time (docs/accuracy.md)
  --early-termination auto|on|off
                        early ray termination (default auto): a ray stops once it is opaque
                        (opacity past 1 - 1e-4), so opaque data renders faster; the image
                        changes by at most 1e-4 of full scale (under 1/255). auto turns it on
                        when the transfer function is opaque enough for some ray to get there
                        within the data, and off otherwise (then the image and the time are
                        those of off); --timings says which ("early_ray_termination"). The
                        time it takes is EarlyRayTerminationSeconds in the table
  --shading on|off      gradient-based Blinn-Phong shading (default off), as ParaView's
                        Shade: each cell is lit by the direction of its scalar gradient, so
                        surfaces inside the volume show their shape. The time it takes is
                        ShadingSeconds in the table
  --lights L            kit | headlight (default kit): ParaView's default light kit, or one
                        white light at the eye
  --ambient A, --diffuse D, --specular S, --specular-power P
                        the lighting coefficients, as ParaView's (defaults 0, 1, 0, 100):
                        colour x (A + D x diffuse light) + S x highlight^P
  --size WxH            image size (default 512x512)
  --camera C            zoom-out | mid-zoom | zoom-in | inside (default mid-zoom), or
                        px,py,pz,fx,fy,fz,ux,uy,uz[,angle]
  --tf T                almost-transparent | light | middle | dense | nearly-opaque
                        (default middle), or a ParaView colour-map preset JSON file
  --unit-distance D     opacity unit distance (default: bounds diagonal / 500)
  --background r,g,b,a  (default 0,0,0,1)
  --device D            tbb | serial (default tbb)
  --threads N           threads of the tbb device (default: all cores)
  --decomposition D     contiguous | round-robin | spatial | random (default contiguous):
                        how one file's tetrahedra are split over the ranks; each rank
                        converts only its share (a .pvtu under mpiexec: one piece a rank)
  --tiles T             work | equal (default work): image tiles of about equal estimated
                        work, chosen for each frame, or equal rectangles (the same image)
  --virtual-ranks N     render as N ranks in this one process (up to 8192): the same phases,
                        exchange, counts and per-rank timings as N MPI ranks
  --exchange E          auto | direct | per-node (default auto): the exchange from rank to
                        rank, or through the nodes (within the node, between nodes, within
                        the node) where that saves more message latency than its copies cost
  --ranks-per-node R    consecutive ranks sharing a node (default: the MPI ranks' shared-
                        memory nodes; 12 for virtual ranks); lets one machine act as nodes
  --concurrent-ranks C   virtual ranks that run at once, each on one thread (default 1: one
                        after another on --threads threads); the same image and counts; the
                        per-rank CPU times are then each rank's thread CPU time
  --output FILE.png     the image (default hvr.png)
  --output-raw FILE     the float RGBA image as raw little-endian floats, rows bottom up
  --timings FILE.json   per-rank, per-phase times and counts, and load imbalance
  --memory-limit MB     memory a rank may use for the image, tiles and partial composites;
                        a render estimated above it fails before allocating
                        (default 0: the memory available on the machine)
  --quiet               no table
  --help
)";

/// Prints the table unless quiet, and writes the timings JSON when asked: false (and no file
/// left) when it cannot be written whole.
bool WriteTimings(vtkFieldData* fields, const hvr::RenderOptions& o)
{
  using F = hvr::RankFigures;
  auto array = [fields](const std::string& name) {
    return vtkDoubleArray::SafeDownCast(fields->GetArray(name.c_str()));
  };
  const int ranks = int(array(F::Names[0])->GetNumberOfValues());
  // Times with four decimals; counts, which are whole numbers, exactly.
  auto number = [](double v, bool time) {
    if (!std::isfinite(v))
      return std::string("null"); // an infinite threshold: object order
    char text[64];
    if (time)
      std::snprintf(text, sizeof text, "%.6g", v);
    else
      std::snprintf(text, sizeof text, "%.0f", v);
    return std::string(text);
  };
  if (!o.Quiet)
  {
    std::printf("%-28s", "metric \\ rank");
    const int shown = std::min(ranks, 16);
    for (int r = 0; r < shown; ++r)
      std::printf(" %12d", r);
    std::printf(" %12s\n", ranks > shown ? "imbalance (all ranks)" : "imbalance");
    for (int m = 0; m < F::Count; ++m)
    {
      std::printf("%-28s", F::Names[m]);
      for (int r = 0; r < shown; ++r)
        std::printf(m < F::PhaseCount ? " %12.4f" : " %12.0f", array(F::Names[m])->GetValue(r));
      if (m < F::PhaseCount)
        std::printf(" %12.3f", array(F::LoadImbalanceName(m))->GetValue(0));
      std::printf("\n");
    }
  }
  // The frame's accuracy figures, null without an error target: as fractions of full intensity.
  const bool target = array("ErrorTarget")->GetValue(0) > 0;
  auto accuracy = [&](const char* name, bool needsTarget) {
    const double v = array(name)->GetValue(0);
    if ((needsTarget && !target) || !std::isfinite(v))
      return std::string("null");
    char text[64];
    std::snprintf(text, sizeof text, "%.9g", v);
    return std::string(text);
  };
  if (!o.Quiet && target)
    std::printf("error target %.4g: %s, estimated error %.4g (%.4g of 1/255), pilots %.0f in "
                "%.3f s\n",
      array("ErrorTarget")->GetValue(0),
      array("IntegrationModeUsed")->GetValue(0) == 1
        ? "exact integration"
        : (std::to_string(int(array("SamplesPerRayUsed")->GetValue(0))) + " samples per ray")
            .c_str(),
      array("EstimatedError")->GetValue(0), 255 * array("EstimatedError")->GetValue(0),
      array("ErrorEstimatePilots")->GetValue(0), array("ErrorEstimateSeconds")->GetValue(0));
  if (o.Timings.empty())
    return true;
  const std::string partial = o.Timings + ".part";
  bool written = false;
  {
    std::ofstream out(partial);
    if (!out)
      return false;
    auto list = [&](const std::string& name, bool time) {
      vtkDoubleArray* a = array(name);
      std::string text = "[";
      for (vtkIdType r = 0; r < a->GetNumberOfValues(); ++r)
        text += (r ? ", " : "") + number(a->GetValue(r), time);
      return text + "]";
    };
    out << "{\n  \"ranks\": " << ranks << ",\n  \"virtual_ranks\": "
        << (o.VirtualRanks > 0 ? "true" : "false") << ",\n  \"mode\": \"" << o.Mode
        << "\",\n  \"tiles\": \"" << o.Tiles << "\",\n  \"decomposition\": \""
        << o.Decomposition << "\",\n  \"threshold\": "
        << number(array(F::Names[F::SmallCellThreshold])->GetValue(0), false)
        << ",\n  \"size\": [" << o.Width << ", " << o.Height
        << "],\n  \"samples_per_ray\": "
        << number(array("SamplesPerRayUsed")->GetValue(0), false) << ",\n  \"integration\": \""
        << (array("IntegrationModeUsed")->GetValue(0) == 1 ? "exact" : "sampled")
        << "\",\n  \"early_ray_termination\": \""
        << (array("EarlyRayTerminationUsed")->GetValue(0) == 1 ? "on" : "off")
        << "\",\n  \"error_target\": " << accuracy("ErrorTarget", true)
        << ",\n  \"estimated_error\": " << accuracy("EstimatedError", false)
        << ",\n  \"error_estimate_seconds\": " << accuracy("ErrorEstimateSeconds", true)
        << ",\n  \"error_estimate_pilots\": " << accuracy("ErrorEstimatePilots", true)
        << ",\n  \"camera\": \"" << o.Camera
        << "\",\n  \"per_rank\": {\n";
    for (int m = 0; m < F::Count; ++m)
      out << "    \"" << F::Names[m] << "\": " << list(F::Names[m], m < F::PhaseCount)
          << (m + 1 < F::Count ? "," : "") << "\n";
    out << "  },\n  \"per_rank_cpu_seconds\": {\n";
    for (int m = 0; m < F::PhaseCount; ++m)
      out << "    \"" << F::Names[m] << "\": " << list(F::CpuSecondsName(m), true)
          << (m + 1 < F::PhaseCount ? "," : "") << "\n";
    out << "  },\n  \"peak_resident_bytes\": " << list("PeakResidentBytes", false)
        << ",\n  \"load_imbalance\": {\n";
    for (int m = 0; m < F::PhaseCount; ++m)
      out << "    \"" << F::Names[m] << "\": " << array(F::LoadImbalanceName(m))->GetValue(0)
          << (m + 1 < F::PhaseCount ? "," : "") << "\n";
    out << "  }\n}\n";
    out.close();
    written = bool(out);
  }
  if (!written || std::rename(partial.c_str(), o.Timings.c_str()) != 0)
  {
    std::remove(partial.c_str());
    return false;
  }
  return true;
}

/// The one error every rank reports after a step: "" when no rank failed; the message itself
/// when every rank failed with the same one (the filter agrees on its errors itself); else the
/// lowest failing rank's, naming the failing ranks (Ranks::AgreeOnError).
std::string AgreedError(hvr::Ranks& ranks, const std::string& local)
{
  const std::uint64_t hash = std::hash<std::string>{}(local);
  std::vector<double> low = { double(hash & 0xffffffffu), double(hash >> 32),
    local.empty() ? 0.0 : 1.0 };
  std::vector<double> high = low;
  ranks.AllReduce(low, 3, hvr::Reduction::Minimum);
  ranks.AllReduce(high, 3, hvr::Reduction::Maximum);
  if (high[2] == 0)
    return std::string();
  if (low[2] == 1 && low[0] == high[0] && low[1] == high[1])
    return local;
  return ranks.AgreeOnError({ local });
}

/// "" when this rank was given the same command line as rank 0, else what differs: the ranks
/// of one render must agree on every option, or their collectives would not match (an MPMD job
/// can give them different ones).
std::string DifferenceFromRankZero(vtkMultiProcessController* controller, int argc, char* argv[])
{
  std::string mine;
  for (int i = 1; i < argc; ++i)
    mine += std::string(argv[i]) + '\n';
  vtkIdType length = vtkIdType(mine.size());
  controller->Broadcast(&length, 1, 0);
  std::string first = mine;
  first.resize(std::size_t(length));
  if (length > 0)
    controller->Broadcast(&first[0], length, 0);
  if (first == mine)
    return std::string();
  std::replace(first.begin(), first.end(), '\n', ' ');
  std::replace(mine.begin(), mine.end(), '\n', ' ');
  return "this rank's options (" + mine + ") differ from rank 0's (" + first +
    "); give every rank the same options";
}

void Progress(vtkObject* caller, unsigned long, void*, void*)
{
  const double f = static_cast<vtkAlgorithm*>(caller)->GetProgress();
  const int width = 40, filled = int(f * width + 0.5);
  std::fprintf(stderr, "\r[%s%s] %3d%%", std::string(filled, '#').c_str(),
    std::string(width - filled, ' ').c_str(), int(100 * f + 0.5));
  if (f >= 1.0)
    std::fprintf(stderr, "\n");
}

} // namespace

int main(int argc, char* argv[])
{
  vtkNew<vtkMPIController> controller;
  controller->Initialize(&argc, &argv);
  vtkMultiProcessController::SetGlobalController(controller);
  const int rank = controller->GetLocalProcessId(), ranks = controller->GetNumberOfProcesses();
  int status = 0;
  {
    // Every step that can fail on one rank ends in an agreement, so every rank reports the same
    // error and none is left waiting in a collective.
    hvr::DirectSend agreement(controller);
    hvr::RenderOptions options;
    vtkNew<vtkHybridVolumeRenderer> filter;
    std::string error = hvr::MessageOfFailure("Read", [&] {
      options = hvr::ParseRenderOptions(argc, argv);
      if (options.Help)
        return;
      hvr::Configure(filter, options);
      if (options.VirtualRanks > 0 && ranks > 1)
        throw hvr::Error("--virtual-ranks runs N ranks in one process; run it without mpiexec");
      hvr::InjectedFailure("Read", rank);
      hvr::SetInput(filter, options, rank, ranks);
    });
    error = AgreedError(agreement, error);
    if (error.empty())
      error = AgreedError(agreement, DifferenceFromRankZero(controller, argc, argv));
    if (error.empty() && options.Help && rank == 0)
      std::fputs(Usage, stdout);
    if (!options.Help && error.empty())
    {
      const hvr::ErrorObserver errors(filter);
      vtkNew<vtkCallbackCommand> onProgress;
      onProgress->SetCallback(&Progress);
      if (rank == 0 && isatty(2))
        filter->AddObserver(vtkCommand::ProgressEvent, onProgress);
      if (!filter->GetExecutive()->Update())
        error = "rendering " + (options.Input.empty() ? "the built-in head" : "'" + options.Input + "'") +
          " failed: " + (errors.GetMessage().empty() ? "no reason given" : errors.GetMessage());
      error = AgreedError(agreement, error);
    }
    if (!options.Help && error.empty())
    {
      // Rank 0 writes every output whole or not at all; a failed write, on rank 0 or a failure
      // on any other rank meanwhile, removes what this run wrote and fails the job everywhere.
      std::vector<std::string> written;
      error = hvr::MessageOfFailure("Write", [&] {
        hvr::InjectedFailure("Write", rank);
        if (rank != 0)
          return;
        vtkImageData* image = filter->GetOutput();
        auto write = [&](bool done, const std::string& path) {
          if (!done)
            throw hvr::Error("cannot write '" + path + "'; check that its folder exists and is "
                             "writable");
          written.push_back(path);
        };
        write(hvr::WritePng(image, options.Output), options.Output);
        if (!options.OutputRaw.empty())
          write(hvr::WriteRawRgba(image, options.OutputRaw), options.OutputRaw);
        if (!options.Timings.empty() || !options.Quiet)
          write(WriteTimings(image->GetFieldData(), options), options.Timings);
      });
      error = AgreedError(agreement, error);
      if (!error.empty())
        for (const std::string& path : written)
          if (!path.empty())
            std::remove(path.c_str());
    }
    if (!error.empty())
    {
      std::fprintf(stderr, "hvr-render: error: %s\n", error.c_str());
      status = 1;
    }
  }
  controller->Finalize();
  return status;
}
