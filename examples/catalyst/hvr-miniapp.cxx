// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
//
// An in situ mini-app: explicit heat diffusion with a moving source on a tetrahedral mesh of the
// unit cube, decomposed over MPI ranks in layers across y (the view direction of the camera
// presets), and rendered each output step by HVR through the Catalyst adaptor.
//
// The field lives on the N x N x N lattice points; the cube's (N-1)^3 cells are split into six
// tetrahedra each (the Freudenthal split, which matches across shared faces). A rank owns whole
// cell layers (y between two point layers) and the point layers at their base; it updates its
// points with the flux form of the 7-point Laplacian (zero-flux walls), so heat only moves
// between points and the total changes by exactly the source's input, and swaps the point
// layers next to its own with the ranks that own them. Decompositions:
//   slabs        contiguous blocks of layers, one per rank;
//   interleaved  blocks of two cell layers dealt round robin, so every ray along y crosses
//                every rank's domain several times (the paper's Fig. 1 case).
//
// With Catalyst (HVR_MINIAPP_CATALYST) each rank hands its piece (the lattice points, its cells
// and the field, all wrapped without copying) to the adaptor every step; the adaptor's pipelines
// (the C++ one, the Python scripts, or both) render the steps they want. Without it, the mini-app runs the simulation and prints the same
// figures.

#ifndef HVR_MINIAPP_CATALYST
#define HVR_MINIAPP_CATALYST 1
#endif

#if HVR_MINIAPP_CATALYST
#include "hvrCatalystAdaptor.h"
#include "vtkHVRCatalystPipeline.h"
#include "vtkHybridVolumeRenderer.h"
#endif

#include "hvrCommandLine.h"
#include "hvrImageFiles.h"

#include "hvr/ProcessMemory.h"
#include "hvr/Render.h"

#include <vtkCellArray.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkIdTypeArray.h>
#include <vtkMPIController.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPUnstructuredGridWriter.h>

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace
{

namespace commandline = hvr::commandline;

const char* Usage = R"(usage: mpiexec -n P hvr-miniapp [options]

Explicit heat diffusion with a moving source on a tetrahedral mesh of the unit cube, rendered
in situ by HVR through ParaView Catalyst.

  --points N            lattice points per axis (default 32: 178,746 tetrahedra)
  --steps S             time steps (default 40)
  --output-every K      render every K steps, and the last (default 10)
  --decomposition D     slabs | interleaved (default interleaved)
  --pipeline P          cxx | python | both | none (default cxx; none without Catalyst)
  --script FILE         Catalyst Python script (default examples/catalyst/hvr_catalyst.py);
                        it gets --output-every, --size, --samples-per-ray and --mode through
                        HVR_CATALYST_EVERY, _SIZE, _SAMPLES and _MODE unless those are set
  --output PATTERN      C++ pipeline PNG names, printf of the step (default hvr_%06d.png)
  --output-raw PATTERN  C++ pipeline float RGBA names (default none)
  --size WxH            C++ pipeline image size (default 512x512)
  --samples-per-ray N   C++ pipeline depth samples (default 500)
  --mode M              C++ pipeline: object | image | hybrid (default hybrid)
  --early-termination auto|on|off
                        both pipelines' early ray termination (default auto)
  --dump PATTERN        at each output step write the pieces as PATTERN % step + .pvtu
  --help
)";

struct Options
{
  int Points = 32, Steps = 40, OutputEvery = 10, Width = 512, Height = 512, SamplesPerRay = 500;
  std::string Decomposition = "interleaved", Pipeline = HVR_MINIAPP_CATALYST ? "cxx" : "none";
  std::string Script, Output = "hvr_%06d.png";
  std::string OutputRaw, Dump, Mode = "hybrid";
  std::string EarlyTermination = "auto"; ///< auto, on or off: the filter's EarlyRayTermination
  bool Help = false;
};

Options Parse(int argc, char** argv)
{
  Options o;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    auto value = [&] { return commandline::Value(argc, argv, i); };
    if (a == "--help")
      o.Help = true;
    else if (a == "--points")
      o.Points = commandline::Integer(value(), a, 3);
    else if (a == "--steps")
      o.Steps = commandline::Integer(value(), a, 1);
    else if (a == "--output-every")
      o.OutputEvery = commandline::Integer(value(), a, 1);
    else if (a == "--samples-per-ray")
      o.SamplesPerRay = commandline::Integer(value(), a, 1);
    else if (a == "--decomposition")
      o.Decomposition = value();
    else if (a == "--pipeline")
      o.Pipeline = value();
    else if (a == "--script")
      o.Script = value();
    else if (a == "--output")
      o.Output = value();
    else if (a == "--output-raw")
      o.OutputRaw = value();
    else if (a == "--dump")
      o.Dump = value();
    else if (a == "--mode")
      o.Mode = value();
    else if (a == "--early-termination")
    {
      o.EarlyTermination = value();
      if (o.EarlyTermination != "auto" && o.EarlyTermination != "on" &&
        o.EarlyTermination != "off")
        throw std::runtime_error(a + " takes auto, on or off, not '" + o.EarlyTermination + "'");
    }
    else if (a == "--size")
      commandline::Size(value(), a, o.Width, o.Height);
    else
      throw std::runtime_error("unknown option '" + a + "' (see --help)");
  }
  if (o.Decomposition != "slabs" && o.Decomposition != "interleaved")
    throw std::runtime_error("--decomposition takes slabs or interleaved, not '" +
      o.Decomposition + "'");
  if (o.Pipeline != "cxx" && o.Pipeline != "python" && o.Pipeline != "both" &&
    o.Pipeline != "none")
    throw std::runtime_error("--pipeline takes cxx, python, both or none, not '" + o.Pipeline +
      "'");
  hvr::ParseRenderMode(o.Mode); // throws, naming the modes, on anything else
  // The per-step file name patterns: throws on a field other than one integer.
  for (const std::string* pattern : { &o.Output, &o.OutputRaw, &o.Dump })
    hvr::StepFileName(*pattern, 0);
#if !HVR_MINIAPP_CATALYST
  if (o.Pipeline != "none")
    throw std::runtime_error("this hvr-miniapp is built without Catalyst; use --pipeline none");
#endif
  return o;
}

/// The simulation: the lattice, this rank's layers, the field and its update.
class HeatDiffusion
{
public:
  HeatDiffusion(int n, const std::string& decomposition, int rank, int ranks)
    : N(n)
    , Rank(rank)
  {
    // Owner of each cell layer (0 .. N-2); point layer j belongs with cell layer min(j, N-2).
    for (int j = 0; j < n - 1; ++j)
      this->CellLayerOwner.push_back(decomposition == "slabs"
          ? int(static_cast<long>(j) * ranks / (n - 1))
          : (j / 2) % ranks);
    const std::size_t points = std::size_t(n) * n * n;
    this->Coordinates.resize(3 * points);
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (int i = 0; i < n; ++i)
        {
          const std::size_t p = this->Index(i, j, k);
          this->Coordinates[3 * p] = this->Spacing() * i;
          this->Coordinates[3 * p + 1] = this->Spacing() * j;
          this->Coordinates[3 * p + 2] = this->Spacing() * k;
        }
    // Initially a warm blob off the centre, which the diffusion spreads.
    this->Field.assign(points, 0.0);
    for (std::size_t p = 0; p < points; ++p)
    {
      const double* x = &this->Coordinates[3 * p];
      const double r2 = (x[0] - 0.4) * (x[0] - 0.4) + (x[1] - 0.5) * (x[1] - 0.5) +
        (x[2] - 0.45) * (x[2] - 0.45);
      this->Field[p] = 6.0 * std::exp(-r2 / (2 * 0.18 * 0.18));
    }
    this->Next = this->Field;
    this->BuildCells();
    this->PlanHaloExchange();
  }

  double Spacing() const { return 1.0 / (this->N - 1); }
  std::size_t Index(int i, int j, int k) const
  {
    // y outermost, so a point layer is contiguous and goes in one message.
    return std::size_t(i) + std::size_t(this->N) * (std::size_t(k) + std::size_t(this->N) * j);
  }
  int PointLayerOwner(int j) const { return this->CellLayerOwner[std::min(j, this->N - 2)]; }

  /// The heat source at time t: a Gaussian circling the cube's centre in the x-z plane.
  double Source(double x, double y, double z, double t) const
  {
    const double cx = 0.5 + 0.25 * std::cos(t), cz = 0.5 + 0.25 * std::sin(t), cy = 0.5;
    const double r2 = (x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz);
    return 40.0 * std::exp(-r2 / (2 * 0.1 * 0.1));
  }

  /// One explicit step; returns the heat the source put into this rank's points.
  double Step(double t, double dt)
  {
    // alpha = kappa dt / h^2, below the explicit limit 1/6.
    const double alpha = 0.15;
    const int n = this->N;
    double added = 0;
    for (int j = 0; j < n; ++j)
    {
      if (this->PointLayerOwner(j) != this->Rank)
        continue;
      for (int k = 0; k < n; ++k)
        for (int i = 0; i < n; ++i)
        {
          const std::size_t p = this->Index(i, j, k);
          const double u = this->Field[p];
          // Flux form: each pair of neighbours exchanges alpha (u_q - u_p), so the sum over all
          // points of the change is exactly zero.
          double flux = 0;
          if (i > 0)
            flux += this->Field[this->Index(i - 1, j, k)] - u;
          if (i < n - 1)
            flux += this->Field[this->Index(i + 1, j, k)] - u;
          if (k > 0)
            flux += this->Field[this->Index(i, j, k - 1)] - u;
          if (k < n - 1)
            flux += this->Field[this->Index(i, j, k + 1)] - u;
          if (j > 0)
            flux += this->Field[this->Index(i, j - 1, k)] - u;
          if (j < n - 1)
            flux += this->Field[this->Index(i, j + 1, k)] - u;
          const double source =
            dt * this->Source(this->Coordinates[3 * p], this->Coordinates[3 * p + 1],
                   this->Coordinates[3 * p + 2], t);
          this->Next[p] = u + alpha * flux + source;
          added += source;
        }
    }
    // The field's storage stays where VTK wraps it: copy the new values over, not swap buffers.
    for (int j = 0; j < n; ++j)
      if (this->PointLayerOwner(j) == this->Rank)
        std::copy(this->Next.begin() + this->Index(0, j, 0),
          this->Next.begin() + this->Index(0, j, 0) + std::size_t(n) * n,
          this->Field.begin() + this->Index(0, j, 0));
    this->ExchangeHalos();
    return added;
  }

  /// The total heat of this rank's points.
  double Heat() const
  {
    double heat = 0;
    this->ForOwnedPoints([&](std::size_t p) { heat += this->Field[p]; });
    return heat;
  }

  double MaximumValue() const
  {
    double maximum = 0;
    this->ForOwnedPoints([&](std::size_t p) { maximum = std::max(maximum, this->Field[p]); });
    return maximum;
  }

  /// This rank's piece for the renderer: the lattice points, this rank's tetrahedra and the
  /// field, all on the simulation's own arrays (nothing copied).
  vtkNew<vtkUnstructuredGrid> Piece;

private:
  template <typename Function>
  void ForOwnedPoints(Function f) const
  {
    const std::size_t layer = std::size_t(this->N) * this->N;
    for (int j = 0; j < this->N; ++j)
      if (this->PointLayerOwner(j) == this->Rank)
        for (std::size_t p = this->Index(0, j, 0); p < this->Index(0, j, 0) + layer; ++p)
          f(p);
  }

  void BuildCells()
  {
    const int n = this->N;
    // The Freudenthal split of the cube [0,1]^3 into six tetrahedra sharing the diagonal from
    // corner 0 to corner 7: one for each order of the axes.
    static const int orders[6][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 },
      { 2, 0, 1 }, { 2, 1, 0 } };
    for (int j = 0; j < n - 1; ++j)
    {
      if (this->CellLayerOwner[j] != this->Rank)
        continue;
      for (int k = 0; k < n - 1; ++k)
        for (int i = 0; i < n - 1; ++i)
          for (const auto& order : orders)
          {
            int corner[3] = { i, j, k };
            this->Offsets.push_back(vtkIdType(this->Connectivity.size()));
            this->Connectivity.push_back(vtkIdType(this->Index(corner[0], corner[1], corner[2])));
            for (int a : order)
            {
              ++corner[a];
              this->Connectivity.push_back(
                vtkIdType(this->Index(corner[0], corner[1], corner[2])));
            }
          }
    }
    this->Offsets.push_back(vtkIdType(this->Connectivity.size()));

    vtkNew<vtkDoubleArray> coordinates;
    coordinates->SetNumberOfComponents(3);
    coordinates->SetArray(this->Coordinates.data(), vtkIdType(this->Coordinates.size()), 1);
    vtkNew<vtkPoints> points;
    points->SetData(coordinates);
    vtkNew<vtkIdTypeArray> offsets, connectivity;
    offsets->SetArray(this->Offsets.data(), vtkIdType(this->Offsets.size()), 1);
    connectivity->SetArray(this->Connectivity.data(), vtkIdType(this->Connectivity.size()), 1);
    vtkNew<vtkCellArray> cells;
    cells->SetData(offsets, connectivity);
    vtkNew<vtkDoubleArray> field;
    field->SetName("temperature");
    field->SetArray(this->Field.data(), vtkIdType(this->Field.size()), 1);
    this->Piece->SetPoints(points);
    this->Piece->SetCells(VTK_TETRA, cells);
    this->Piece->GetPointData()->SetScalars(field);
  }

  void PlanHaloExchange()
  {
    const int n = this->N;
    std::set<std::pair<int, int>> sends; // (rank, layer)
    for (int j = 0; j < n; ++j)
    {
      const int owner = this->PointLayerOwner(j);
      for (int neighbour : { j - 1, j + 1 })
      {
        if (neighbour < 0 || neighbour >= n)
          continue;
        const int other = this->PointLayerOwner(neighbour);
        if (owner == this->Rank && other != this->Rank)
          sends.insert({ other, j });
        if (owner != this->Rank && other == this->Rank)
          this->Receives.insert({ owner, j });
      }
    }
    this->Sends.assign(sends.begin(), sends.end());
  }

  void ExchangeHalos()
  {
    const int layer = this->N * this->N;
    std::vector<MPI_Request> requests;
    for (const auto& r : this->Receives)
    {
      requests.emplace_back();
      MPI_Irecv(this->Field.data() + this->Index(0, r.second, 0), layer, MPI_DOUBLE, r.first,
        r.second, MPI_COMM_WORLD, &requests.back());
    }
    for (const auto& s : this->Sends)
    {
      requests.emplace_back();
      MPI_Isend(this->Field.data() + this->Index(0, s.second, 0), layer, MPI_DOUBLE, s.first,
        s.second, MPI_COMM_WORLD, &requests.back());
    }
    MPI_Waitall(int(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
  }

  const int N;
  const int Rank;
  std::vector<int> CellLayerOwner;
  std::vector<double> Coordinates, Field, Next;
  std::vector<vtkIdType> Offsets, Connectivity;
  std::vector<std::pair<int, int>> Sends;
  std::set<std::pair<int, int>> Receives;
};


/// The mini-app called MPI_Init, so it calls MPI_Finalize (Catalyst's finalization leaves the
/// controller believing MPI is not its to finalize).
int Finish(vtkMPIController* controller, int status)
{
  controller->Finalize(1);
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized)
    MPI_Finalize();
  return status;
}

} // namespace

int main(int argc, char** argv)
{
  MPI_Init(&argc, &argv);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  vtkNew<vtkMPIController> controller;
  controller->Initialize(&argc, &argv, 1);
  vtkMultiProcessController::SetGlobalController(controller);

  Options options;
  try
  {
    options = Parse(argc, argv);
  }
  catch (const std::exception& e)
  {
    // Every rank parses the same arguments, so all stop here together.
    if (rank == 0)
      std::fprintf(stderr, "hvr-miniapp: error: %s\n", e.what());
    return Finish(controller, 1);
  }
  if (options.Help)
  {
    if (rank == 0)
      std::fputs(Usage, stdout);
    return Finish(controller, 0);
  }

  HeatDiffusion simulation(options.Points, options.Decomposition, rank, ranks);

#if HVR_MINIAPP_CATALYST
  const bool catalyst = options.Pipeline != "none";
  if (catalyst)
  {
    hvr::catalyst::Options adaptor;
    adaptor.CxxPipeline = options.Pipeline == "cxx" || options.Pipeline == "both";
    adaptor.OutputEvery = options.OutputEvery;
    adaptor.ImagePattern = options.Output;
    adaptor.RawPattern = options.OutputRaw;
    if (options.Pipeline == "python" || options.Pipeline == "both")
    {
      adaptor.PythonScripts.push_back(
        options.Script.empty() ? std::string(HVR_MINIAPP_SCRIPT) : options.Script);
      // The script takes its settings from the environment; give it this run's, unless the
      // user set them.
      setenv("HVR_CATALYST_EVERY", std::to_string(options.OutputEvery).c_str(), 0);
      setenv("HVR_CATALYST_SIZE",
        (std::to_string(options.Width) + "x" + std::to_string(options.Height)).c_str(), 0);
      setenv("HVR_CATALYST_SAMPLES", std::to_string(options.SamplesPerRay).c_str(), 0);
      // The labels of the plugin's Mode enumeration, in hvr::RenderMode's order.
      const char* const labels[] = { "Object order", "Image order", "Hybrid" };
      setenv("HVR_CATALYST_MODE", labels[int(hvr::ParseRenderMode(options.Mode))], 0);
      const std::string& termination = options.EarlyTermination;
      setenv("HVR_CATALYST_EARLY_TERMINATION",
        termination == "auto" ? "Auto" : (termination == "on" ? "On" : "Off"), 0);
    }
    std::string error;
    if (!hvr::catalyst::Initialize(adaptor, error))
    {
      if (rank == 0)
        std::fprintf(stderr, "hvr-miniapp: error: %s\n", error.c_str());
      return Finish(controller, 1);
    }
    if (vtkHybridVolumeRenderer* renderer = hvr::catalyst::CxxRenderer())
    {
      renderer->SetImageSize(options.Width, options.Height);
      renderer->SetSamplesPerRay(options.SamplesPerRay);
      renderer->SetMode(int(hvr::ParseRenderMode(options.Mode)));
      using R = vtkHybridVolumeRenderer;
      renderer->SetEarlyRayTermination(options.EarlyTermination == "auto"
          ? R::EARLY_RAY_TERMINATION_AUTO
          : (options.EarlyTermination == "on" ? R::EARLY_RAY_TERMINATION_ON
                                              : R::EARLY_RAY_TERMINATION_OFF));
      renderer->SetInputArrayToProcess(
        0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "temperature");
    }
  }
#endif

  const double dt = 0.05;
  // input: the initial heat plus all the source has put in since; with zero-flux walls the
  // total heat must equal it.
  double total = 0, input = 0, initial = simulation.Heat();
  MPI_Allreduce(&initial, &input, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  int status = 0;
  for (int step = 1; step <= options.Steps && status == 0; ++step)
  {
    const double t = step * dt;
    double added = simulation.Step(t, dt), addedAll = 0;
    MPI_Allreduce(&added, &addedAll, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    input += addedAll;
    // The adaptor is offered every step; its pipelines say which steps they render (every
    // --output-every steps, and the last, which the adaptor forces).
    bool rendered = false;
    double seconds = 0;
#if HVR_MINIAPP_CATALYST
    if (catalyst)
    {
      simulation.Piece->GetPointData()->GetScalars()->Modified(); // the values changed in place
      simulation.Piece->Modified();
      rendered = hvr::catalyst::Execute(simulation.Piece, t, step, step == options.Steps);
      if (rendered && hvr::catalyst::CxxPipeline())
        seconds = hvr::catalyst::CxxPipeline()->GetLastRenderSeconds();
    }
#endif
    const bool output = step % options.OutputEvery == 0 || step == options.Steps;
    if (!output)
      continue;
    double heat = simulation.Heat(), maximum = simulation.MaximumValue(), maximumAll = 0;
    MPI_Allreduce(&heat, &total, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    MPI_Allreduce(&maximum, &maximumAll, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    if (!options.Dump.empty())
    {
      vtkNew<vtkXMLPUnstructuredGridWriter> writer;
      writer->SetController(controller);
      writer->SetInputData(simulation.Piece);
      writer->SetFileName((hvr::StepFileName(options.Dump, step) + ".pvtu").c_str());
      writer->SetNumberOfPieces(ranks);
      writer->SetStartPiece(rank);
      writer->SetEndPiece(rank);
      if (!writer->Write())
        status = 1;
    }
    // The largest resident memory of any rank now (VmRSS), for the long-run check of
    // scripts/bench-insitu.py: a render every few steps must not grow it.
    double resident = hvr::ResidentBytes() / 1024.0, residentAll = 0;
    MPI_Allreduce(&resident, &residentAll, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    if (rank == 0)
      std::printf("step %d t %.17g heat %.17g input %.17g max %.17g rendered %s %.4f s "
                  "rss %.0f kB\n",
        step, t, total, input, maximumAll, rendered ? "yes" : "no", seconds, residentAll);
    std::fflush(stdout);
  }

#if HVR_MINIAPP_CATALYST
  if (catalyst)
    hvr::catalyst::Finalize();
#endif
  return Finish(controller, status);
}
