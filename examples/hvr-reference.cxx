// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
// hvr-reference: the exact image of the scene hvr-render renders, by an independent integrator
// in double precision (hvrReference.h), for measuring the renderer's error.

#include "hvrAccuracyCase.h"
#include "hvrCommandLine.h"
#include "hvrDataSetToTetrahedra.h"
#include "hvrImageFiles.h"
#include "hvrInput.h"
#include "hvrReference.h"
#include "hvrRenderOptions.h"
#include "hvrTransferFunctionIO.h"

#include "hvr/Error.h"
#include "hvr/SampleLattice.h"

#include <vtkCellArray.h>
#include <vtkColorTransferFunction.h>
#include <vtkDataObject.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#ifndef HVR_DATA_DIR
#define HVR_DATA_DIR ".cache/data"
#endif

namespace
{

const char* Usage = R"(usage: hvr-reference [options]

Integrates the emission-absorption model along every pixel's ray of the scene hvr-render renders
(the same options mean the same scene), in double precision and without sampling: the scalar is
linear in each tetrahedron, each ray segment is split at the transfer function's breakpoints and
integrated to about 1e-10. It is the reference `make bench-accuracy` measures hvr-render against.

  --input FILE          as hvr-render (default: built-in MRI head)
  --mri-stride S        subsampling of the built-in head (default 5)
  --array NAME          point or cell array to render (default: the active scalars)
  --size WxH            image size (default 512x512)
  --camera C            zoom-out | mid-zoom | zoom-in | inside (default mid-zoom), or
                        px,py,pz,fx,fy,fz,ux,uy,uz[,angle]
  --tf T                almost-transparent | light | middle | dense | nearly-opaque
                        (default middle), or a ParaView colour-map preset JSON file
  --unit-distance D     opacity unit distance (default: bounds diagonal / 500)
  --background r,g,b,a  (default 0,0,0,1)
  --through-table       integrate the transfer function as hvr-render's 1024-entry table gives
                        it (colour and log2(1 - opacity) linear between entries), not as its
                        control points define it: the difference is the table's error
  --pixels N            integrate only N pixels, chosen at random with a fixed seed (the same N
                        and size give the same pixels); the others are NaN in --output-raw
  --threads N           threads (default: all cores)
  --case NAME           render a closed-form case instead of --input: the unit cube of
                        tetrahedra with f = x + 2y + 3z and its own transfer function and unit
                        distance; NAME is constant, colour-ramp or opacity-ramp
  --closed-form         with --case: write the closed-form image instead of integrating
  --write-case PREFIX   with --case: write PREFIX.vtu and PREFIX.json (the transfer function as a
                        ParaView preset) for hvr-render, and print the unit distance to give it
  --output FILE.png     the image (default: none)
  --output-raw FILE     the float RGBA image as raw little-endian floats, rows bottom up
  --quiet               no summary line
  --help
hvr-render's other options are taken and have no effect here: the integral needs no samples per
ray, mode, threshold, decomposition or device.
)";

/// The scene options hvr-render takes (the same scene), and the reference's own.
struct Options : hvr::RenderOptions
{
  std::string Case, WriteCase;
  long Pixels = 0;
  bool ThroughTable = false, ClosedForm = false;
};

Options Parse(int argc, char* argv[])
{
  Options o;
  static_cast<hvr::RenderOptions&>(o) =
    hvr::ParseRenderOptions(argc, argv, [&](const std::string& a, int& i) {
      auto value = [&] { return hvr::commandline::Value(argc, argv, i); };
      if (a == "--through-table")
        o.ThroughTable = true;
      else if (a == "--pixels")
        o.Pixels = hvr::commandline::Integer(value(), a, 1);
      else if (a == "--case")
        o.Case = value();
      else if (a == "--closed-form")
        o.ClosedForm = true;
      else if (a == "--write-case")
        o.WriteCase = value();
      else
        return false;
      return true;
    });
  // The reference writes a picture only when asked for one.
  if (std::find(argv + 1, argv + argc, std::string("--output")) == argv + argc)
    o.Output.clear();
  if ((o.ClosedForm || !o.WriteCase.empty()) && o.Case.empty())
    throw hvr::Error("--closed-form and --write-case need --case");
  if (o.UnitDistance < 0)
    throw hvr::Error("--unit-distance must be positive (or 0 for automatic)");
  if (o.Shading)
    throw hvr::Error("hvr-reference integrates the unshaded volume only: drop --shading (the "
                     "renderer's own exact mode, --integration exact, shades)");
  return o;
}

bool EndsWith(const std::string& s, const std::string& suffix)
{
  return s.size() >= suffix.size() &&
    s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// The case's mesh as a .vtu of tetrahedra with the point array "f", and its transfer function
/// as a ParaView preset (RGB space, linear opacity: midpoint 0.5, sharpness 0).
void WriteCase(const hvr::accuracy::ClosedFormCase& c, const std::string& prefix)
{
  vtkNew<vtkUnstructuredGrid> grid;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  const hvr::TetMesh mesh = c.Mesh.View();
  for (std::size_t p = 0; p < mesh.NumberOfPoints; ++p)
    points->InsertNextPoint(mesh.Points + 3 * p);
  grid->SetPoints(points);
  for (std::size_t t = 0; t < mesh.NumberOfTets; ++t)
  {
    vtkIdType ids[4];
    for (int i = 0; i < 4; ++i)
      ids[i] = vtkIdType(mesh.Connectivity[4 * t + i]);
    grid->InsertNextCell(VTK_TETRA, 4, ids);
  }
  vtkNew<vtkFloatArray> f;
  f->SetName("f");
  for (std::size_t p = 0; p < mesh.NumberOfPoints; ++p)
    f->InsertNextValue(mesh.Scalars[p]);
  grid->GetPointData()->SetScalars(f);
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetInputData(grid);
  writer->SetFileName((prefix + ".vtu").c_str());
  writer->SetDataModeToAscii(); // small, and free of the expat reparse problem (README)
  if (!writer->Write())
    throw hvr::Error("cannot write '" + prefix + ".vtu'");

  std::ofstream json(prefix + ".json");
  json.precision(17);
  json << "[\n  {\n    \"Name\": \"hvr closed-form case\",\n    \"ColorSpace\": \"RGB\",\n"
       << "    \"RGBPoints\": [";
  for (std::size_t i = 0; i < c.Function.Colors.size(); ++i)
  {
    const hvr::ColorPoint& p = c.Function.Colors[i];
    json << (i ? ", " : "") << p.X << ", " << p.R << ", " << p.G << ", " << p.B;
  }
  json << "],\n    \"Points\": [";
  for (std::size_t i = 0; i < c.Function.Opacities.size(); ++i)
  {
    const hvr::OpacityPoint& p = c.Function.Opacities[i];
    json << (i ? ", " : "") << p.X << ", " << p.A << ", 0.5, 0.0";
  }
  json << "]\n  }\n]\n";
  if (!json)
    throw hvr::Error("cannot write '" + prefix + ".json'");
}

void Bounds(const hvr::TetMesh& mesh, double bounds[6])
{
  for (int a = 0; a < 3; ++a)
  {
    bounds[2 * a] = std::numeric_limits<double>::max();
    bounds[2 * a + 1] = -std::numeric_limits<double>::max();
  }
  for (std::size_t i = 0; i < 4 * mesh.NumberOfTets; ++i)
    for (int a = 0; a < 3; ++a)
    {
      const double v = mesh.Points[3 * mesh.Connectivity[i] + a];
      bounds[2 * a] = std::min(bounds[2 * a], v);
      bounds[2 * a + 1] = std::max(bounds[2 * a + 1], v);
    }
}

void ScalarRange(const hvr::TetMesh& mesh, double range[2])
{
  // Over what the tetrahedra use, in float as the renderer's range is.
  float low = std::numeric_limits<float>::max(), high = -low;
  const std::size_t n = mesh.CellScalars ? mesh.NumberOfTets : 4 * mesh.NumberOfTets;
  for (std::size_t i = 0; i < n; ++i)
  {
    const float s = mesh.Scalars[mesh.CellScalars ? i : mesh.Connectivity[i]];
    low = std::min(low, s);
    high = std::max(high, s);
  }
  range[0] = low;
  range[1] = high;
}

bool WriteImage(const std::vector<double>& rgba, int width, int height, const Options& o)
{
  vtkNew<vtkImageData> image;
  image->SetExtent(0, width - 1, 0, height - 1, 0, 0);
  const vtkIdType pixels = vtkIdType(width) * height;
  vtkNew<vtkUnsignedCharArray> bytes;
  bytes->SetName("RGBA");
  bytes->SetNumberOfComponents(4);
  bytes->SetNumberOfTuples(pixels);
  vtkNew<vtkFloatArray> floats;
  floats->SetName("RGBAFloat");
  floats->SetNumberOfComponents(4);
  floats->SetNumberOfTuples(pixels);
  for (vtkIdType i = 0; i < 4 * pixels; ++i)
  {
    floats->SetValue(i, float(rgba[i]));
    const double v = std::isnan(rgba[i]) ? 0.0 : std::min(1.0, std::max(0.0, rgba[i]));
    bytes->SetValue(i, static_cast<unsigned char>(v * 255.0 + 0.5));
  }
  image->GetPointData()->SetScalars(bytes);
  image->GetPointData()->AddArray(floats);
  bool ok = true;
  if (!o.Output.empty() && !hvr::WritePng(image, o.Output))
  {
    std::fprintf(stderr, "hvr-reference: error: cannot write '%s'\n", o.Output.c_str());
    ok = false;
  }
  if (!o.OutputRaw.empty() && !hvr::WriteRawRgba(image, o.OutputRaw))
  {
    std::fprintf(stderr, "hvr-reference: error: cannot write '%s'\n", o.OutputRaw.c_str());
    ok = false;
  }
  return ok;
}

int Run(const Options& o)
{
  hvr::TetMeshData data;
  hvr::TransferFunction function;
  hvr::accuracy::ClosedFormCase closedForm;
  double unit = o.UnitDistance;
  if (!o.Case.empty())
  {
    closedForm = hvr::accuracy::ClosedFormCase::Make(o.Case);
    if (!o.WriteCase.empty())
    {
      WriteCase(closedForm, o.WriteCase);
      std::printf("wrote %s.vtu and %s.json; render with --array f --unit-distance %.17g\n",
        o.WriteCase.c_str(), o.WriteCase.c_str(), closedForm.UnitDistance);
      if (o.Output.empty() && o.OutputRaw.empty())
        return 0;
    }
    data = closedForm.Mesh;
    function = closedForm.Function;
    if (!(unit > 0))
      unit = closedForm.UnitDistance;
  }
  else
  {
    const char* directory = std::getenv("HVR_DATA_DIR");
    vtkSmartPointer<vtkDataObject> input =
      hvr::ReadInput(o.Input, directory ? directory : HVR_DATA_DIR, o.Stride, 0, 1);
    // The tetrahedra hvr-render renders on one rank: the decomposition's grid, then the filter's
    // conversion of it.
    input = hvr::DecomposeInput(input, o.Array, hvr::Decomposition::Contiguous, 0, 1);
    hvr::ScalarSelection selection;
    selection.Name = o.Array;
    hvr::AppendTetrahedra(input, selection, data);
  }
  const hvr::TetMesh mesh = data.View();
  if (mesh.NumberOfTets == 0)
    throw hvr::Error("the input has no cells to render");
  double bounds[6], range[2];
  Bounds(mesh, bounds);
  ScalarRange(mesh, range);
  if (o.Case.empty())
  {
    // The transfer function as the filter builds it (vtkHybridVolumeRenderer::RequestData).
    vtkNew<vtkColorTransferFunction> colours;
    vtkNew<vtkPiecewiseFunction> opacity;
    const std::string& tf = o.TransferFunction;
    if (EndsWith(tf, ".json"))
    {
      const bool hasOpacity =
        hvr::ReadColorMapPreset(tf, "", range[0], range[1], colours, opacity);
      function = hvr::SampleVtkTransferFunction(colours, hasOpacity ? opacity.Get() : nullptr,
        hvr::OpacityPreset::Middle, range[0], range[1]);
    }
    else
      function = hvr::SampleVtkTransferFunction(
        nullptr, nullptr, hvr::ParseOpacityPreset(tf), range[0], range[1]);
    if (!(unit > 0))
    {
      const double diagonal = std::sqrt((bounds[1] - bounds[0]) * (bounds[1] - bounds[0]) +
        (bounds[3] - bounds[2]) * (bounds[3] - bounds[2]) +
        (bounds[5] - bounds[4]) * (bounds[5] - bounds[4]));
      unit = diagonal > 0 ? diagonal / 500.0 : 1.0;
    }
  }

  hvr::Camera camera;
  if (o.Camera.find(',') != std::string::npos)
  {
    const auto v = hvr::commandline::Numbers(o.Camera, "--camera");
    if (v.size() != 9 && v.size() != 10)
      throw hvr::Error("--camera takes a preset or px,py,pz,fx,fy,fz,ux,uy,uz[,angle]");
    camera.Position = { v[0], v[1], v[2] };
    camera.FocalPoint = { v[3], v[4], v[5] };
    camera.ViewUp = { v[6], v[7], v[8] };
    if (v.size() == 10)
      camera.ViewAngle = v[9];
  }
  else
    camera = hvr::MakePresetCamera(hvr::ParseCameraPreset(o.Camera), bounds);
  const hvr::reference::View view =
    hvr::reference::View::Make(camera, o.Width, o.Height, bounds);

  hvr::reference::Options options;
  std::copy(o.Background, o.Background + 4, options.Background);
  options.Threads = o.Threads;
  if (o.Pixels > 0)
    options.Pixels = hvr::reference::RandomPixels(o.Width, o.Height, std::size_t(o.Pixels));
  std::vector<double> image;
  if (o.ClosedForm)
  {
    image = closedForm.Image(view, options.Background, options.Pixels);
    if (!o.Quiet)
      std::printf("hvr-reference: closed form of case %s, %dx%d\n", o.Case.c_str(), o.Width,
        o.Height);
  }
  else
  {
    const hvr::reference::OpticalModel model(function, range[0], range[1], unit, o.ThroughTable);
    hvr::reference::Figures figures;
    image = hvr::reference::Render(mesh, view, model, options, &figures);
    if (!o.Quiet)
      std::printf("hvr-reference: %dx%d, %zu pixels, %zu of %zu tetrahedra in view and not "
                  "transparent, %zu tetrahedron-pixel pairs, %zu segments, unit distance "
                  "%.17g, %.3f s%s\n",
        o.Width, o.Height,
        options.Pixels.empty() ? std::size_t(o.Width) * o.Height : options.Pixels.size(),
        figures.Tetrahedra, mesh.NumberOfTets, figures.TetPixelPairs, figures.Segments, unit,
        figures.Seconds, o.ThroughTable ? ", through the table" : "");
  }
  return WriteImage(image, o.Width, o.Height, o) ? 0 : 1;
}

} // namespace

int main(int argc, char* argv[])
{
  try
  {
    const Options options = Parse(argc, argv);
    if (options.Help)
    {
      std::fputs(Usage, stdout);
      return 0;
    }
    return Run(options);
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "hvr-reference: error: %s\n", e.what());
    return 1;
  }
}
