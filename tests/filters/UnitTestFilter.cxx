// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
// The filter in one process on the real data: modes, devices, structured vs tetrahedra, the
// hexahedron split, the filter against the core renderer, and bad input.

#include "FilterTestSupport.h"
#include "hvrRefine.h"

#include "hvr/Render.h"
#include "hvr/VirtualRanks.h"
#include "hvrTransferFunctionIO.h"

#include <gtest/gtest.h>

#include <vtkCellArray.h>
#include <vtkColorTransferFunction.h>
#include <vtkDataSet.h>
#include <vtkDummyController.h>
#include <vtkExtractCells.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>

#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>

using namespace hvr;
using namespace hvr::test;

namespace
{
const double Infinity = std::numeric_limits<double>::infinity();

vtkSmartPointer<vtkUnstructuredGrid> AsTetrahedra(vtkDataObject* data, const std::string& array = "")
{
  ScalarSelection selection;
  selection.Name = array;
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  grid.TakeReference(NewTetrahedralGrid(data, selection));
  return grid;
}

void ExpectModesAgree(vtkDataObject* data, const std::string& array, int camera)
{
  Settings s;
  s.Array = array;
  s.Camera = camera;
  s.Mode = vtkHybridVolumeRenderer::OBJECT_ORDER;
  const Rendered reference = RunFilter(data, s);
  ASSERT_TRUE(reference.Ok) << reference.Error;
  ASSERT_GT(Total(reference.Rgba), 100.0);
  const double samples = reference.Figure("Samples");
  for (int mode : { vtkHybridVolumeRenderer::IMAGE_ORDER, vtkHybridVolumeRenderer::HYBRID })
    for (double threshold : { 1.0, 8.0, 64.0, Infinity })
    {
      s.Mode = mode;
      s.Threshold = threshold;
      const Rendered r = RunFilter(data, s);
      ASSERT_TRUE(r.Ok) << r.Error;
      EXPECT_LE(MaxDifference(r.Rgba, reference.Rgba), 1e-5)
        << "mode " << mode << " threshold " << threshold;
      EXPECT_EQ(r.Figure("Samples"), samples);
    }
}
} // namespace

TEST(Modes, MriTetrahedraAllModesAndThresholdsAgree)
{
  ExpectModesAgree(AsTetrahedra(MriHead(8)), "", vtkHybridVolumeRenderer::CAMERA_MID_ZOOM);
  ExpectModesAgree(AsTetrahedra(MriHead(8)), "", vtkHybridVolumeRenderer::CAMERA_INSIDE);
}

TEST(Modes, FireRoomAllModesAndThresholdsAgree)
{
  ExpectModesAgree(FireRoom(), "t", vtkHybridVolumeRenderer::CAMERA_MID_ZOOM);
  ExpectModesAgree(FireRoom(), "t", vtkHybridVolumeRenderer::CAMERA_ZOOM_IN);
}

TEST(Devices, TbbAndSerialGiveTheSameImage)
{
  auto fire = FireRoom();
  Settings s;
  s.Array = "t";
  for (double threshold : { 1.0, 64.0, Infinity })
  {
    s.Threshold = threshold;
    s.Device = vtkHybridVolumeRenderer::DEVICE_TBB;
    const Rendered tbb = RunFilter(fire, s);
    s.Device = vtkHybridVolumeRenderer::DEVICE_SERIAL;
    const Rendered serial = RunFilter(fire, s);
    ASSERT_TRUE(tbb.Ok && serial.Ok);
    EXPECT_EQ(MaxDifference(tbb.Rgba, serial.Rgba), 0.0);
  }
}

TEST(Structured, ImageDataAndTheSameGridAsTetrahedraGiveTheSameImage)
{
  auto head = MriHead(8);
  Settings s;
  const Rendered structured = RunFilter(head, s);
  const Rendered tetrahedra = RunFilter(AsTetrahedra(head), s);
  ASSERT_TRUE(structured.Ok && tetrahedra.Ok);
  EXPECT_GT(Total(structured.Rgba), 100.0);
  EXPECT_EQ(MaxDifference(structured.Rgba, tetrahedra.Rgba), 0.0);
}

TEST(Hexahedra, CentroidSplitIsWatertightAndExactForALinearField)
{
  // The same 7^3 grid as image data (six tetrahedra a cell) and as voxels of an unstructured
  // grid (twelve about the centroid): a linear field is reproduced exactly by both, so the
  // images agree and both count the same samples.
  vtkNew<vtkImageData> image;
  image->SetDimensions(8, 8, 8);
  image->SetSpacing(0.25, 0.3, 0.2);
  image->SetOrigin(-1, -1, -0.7);
  vtkNew<vtkFloatArray> field;
  field->SetName("linear");
  for (vtkIdType i = 0; i < image->GetNumberOfPoints(); ++i)
  {
    double p[3];
    image->GetPoint(i, p);
    field->InsertNextValue(float(p[0] + 2 * p[1] + 3 * p[2]));
  }
  image->GetPointData()->SetScalars(field);
  vtkNew<vtkIdList> all;
  for (vtkIdType c = 0; c < image->GetNumberOfCells(); ++c)
    all->InsertNextId(c);
  vtkNew<vtkExtractCells> voxels;
  voxels->SetInputData(image);
  voxels->SetCellList(all);
  voxels->Update();
  ASSERT_EQ(voxels->GetOutput()->GetCellType(0), VTK_VOXEL);
  Settings s;
  s.ConstantOpacity = 0.02; // nothing culled, so every sample inside the box counts
  const Rendered a = RunFilter(image, s);
  const Rendered b = RunFilter(voxels->GetOutput(), s);
  ASSERT_TRUE(a.Ok && b.Ok);
  EXPECT_EQ(a.Figure("Samples"), b.Figure("Samples"));
  EXPECT_LE(MaxDifference(a.Rgba, b.Rgba), 1e-5);
}

TEST(Filter, DummyControllerMatchesTheCoreRenderer)
{
  auto fire = FireRoom();
  Settings s;
  s.Array = "t";
  vtkNew<vtkDummyController> dummy;
  vtkNew<vtkHybridVolumeRenderer> filter;
  filter->SetController(dummy);
  filter->SetInputData(fire);
  filter->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "t");
  filter->SetImageSize(s.Width, s.Height);
  filter->SetSamplesPerRay(s.SamplesPerRay);
  filter->SetOpacityPreset(s.Opacity);
  filter->SetEarlyRayTermination(s.EarlyRayTermination); // the kernels' default: off

  // The same settings through the kernels directly, with the kernels' own preset colours (RGB
  // interpolation; the filter's default is ParaView's diverging Cool to Warm, which the pvbatch
  // test compares with ParaView's).
  TetMeshData mesh;
  ScalarSelection selection;
  selection.Name = "t";
  AppendTetrahedra(fire, selection, mesh);
  double bounds[6];
  mesh.View().Bounds(bounds);
  float range[2];
  mesh.View().ScalarRange(range);
  vtkNew<vtkColorTransferFunction> colors;
  colors->SetColorSpaceToRGB();
  for (const ColorPoint& p : TransferFunction::MakePreset(OpacityPreset::Dense, range[0], range[1]).Colors)
    colors->AddRGBPoint(p.X, p.R, p.G, p.B);
  filter->SetColorTransferFunction(colors);
  filter->Update();
  vtkDataArray* rgba = filter->GetOutput()->GetPointData()->GetArray("RGBAFloat");
  ASSERT_NE(rgba, nullptr);
  const SampleLattice lattice = SampleLattice::Make(
    MakePresetCamera(CameraPreset::MidZoom, bounds), s.Width, s.Height, s.SamplesPerRay, bounds);
  const double diagonal = std::sqrt(std::pow(bounds[1] - bounds[0], 2) +
    std::pow(bounds[3] - bounds[2], 2) + std::pow(bounds[5] - bounds[4], 2));
  const TransferFunctionTable table(
    TransferFunction::MakePreset(OpacityPreset::Dense, range[0], range[1]), range[0], range[1],
    diagonal / 500.0);
  const float background[4] = { 0, 0, 0, 0 }; // the filter's default: transparent
  VirtualRanks one(1);
  std::vector<RankFigures> figures;
  const Image core = Render(
    one, device::Invoker(), { mesh.View() }, lattice, table, 64.0, background, figures);
  std::vector<float> fromFilter(rgba->GetNumberOfValues());
  for (vtkIdType i = 0; i < rgba->GetNumberOfValues(); ++i)
    fromFilter[i] = float(rgba->GetComponent(i / 4, int(i % 4)));
  EXPECT_LE(MaxDifference(fromFilter, core.Rgba), 1e-6);
  EXPECT_GT(Total(core.Rgba), 100.0);
}

// The count the contiguous split divides by comes from the cell types alone; it must be the
// number the conversion makes, or the shares would not cover the input.
// The filter's default, Auto: where the transfer function cannot make any ray opaque
// (almost-transparent) the frame is the one of Off, bit for bit and sample for sample; where it
// can (nearly-opaque) it is the one of On, within 1e-4 of Off and with fewer samples. The output
// says which it was.
/// Virtual ranks that run at once, each on a thread of its own, give the image and every count
/// of every rank that they give one after another, bitwise: for every decomposition, in object,
/// image and hybrid order (with the threshold chosen for the frame), with tiles by work and
/// equal, with early ray termination and its occlusion culling, and with more ranks at once than
/// cores.
TEST(VirtualRanks, ConcurrentRanksGiveTheSequentialImageAndEveryCount)
{
  auto fire = FireRoom();
  Settings s;
  s.Array = "t";
  s.VirtualRanks = 5;
  int count = 0;
  const char* const* names = vtkHybridVolumeRenderer::TimingMetricNames(count);
  auto expectSame = [&](const std::string& trace) {
    SCOPED_TRACE(trace);
    s.ConcurrentRanks = 1;
    const Rendered sequential = RunFilter(fire, s);
    ASSERT_TRUE(sequential.Ok) << sequential.Error;
    EXPECT_GT(Total(sequential.Rgba), 0.0);
    for (int concurrent : { 2, 3 })
    {
      s.ConcurrentRanks = concurrent;
      const Rendered atOnce = RunFilter(fire, s);
      ASSERT_TRUE(atOnce.Ok) << atOnce.Error;
      EXPECT_EQ(atOnce.Rgba, sequential.Rgba) << concurrent << " at once";
      for (int m = RankFigures::PhaseCount; m < count; ++m)
      {
        EXPECT_EQ(atOnce.PerRank(names[m]), sequential.PerRank(names[m]))
          << names[m] << ", " << concurrent << " at once";
        EXPECT_EQ(int(atOnce.PerRank(names[m]).size()), s.VirtualRanks) << names[m];
      }
    }
  };
  for (int d = vtkHybridVolumeRenderer::DECOMPOSITION_CONTIGUOUS;
       d <= vtkHybridVolumeRenderer::DECOMPOSITION_RANDOM; ++d)
    for (int mode : { vtkHybridVolumeRenderer::OBJECT_ORDER, vtkHybridVolumeRenderer::IMAGE_ORDER,
           vtkHybridVolumeRenderer::HYBRID })
    {
      s.Decomposition = d;
      s.Mode = mode;
      s.Threshold = 0;
      expectSame("decomposition " + std::to_string(d) + ", mode " + std::to_string(mode));
    }
  s.Decomposition = vtkHybridVolumeRenderer::DECOMPOSITION_SPATIAL;
  s.TileSizing = vtkHybridVolumeRenderer::TILES_EQUAL;
  expectSame("equal tiles");
  s.TileSizing = vtkHybridVolumeRenderer::TILES_BY_WORK;
  s.EarlyRayTermination = vtkHybridVolumeRenderer::EARLY_RAY_TERMINATION_ON;
  expectSame("early ray termination");
  // A failing rank is agreed on alike, one rank or several, whichever thread ran it.
  s.EarlyRayTermination = vtkHybridVolumeRenderer::EARLY_RAY_TERMINATION_OFF;
  for (const auto& [failure, message] : std::vector<std::pair<const char*, const char*>>{
         { "3:ImageOrderSampling", "rank 3: failure injected in phase ImageOrderSampling" },
         { "*:Assess", "ranks 0, 1, 2, 3, 4 failed; rank 0: failure injected in phase Assess" } })
    for (int concurrent : { 1, 2 })
    {
      setenv("HVR_TEST_FAIL", failure, 1);
      s.ConcurrentRanks = concurrent;
      const Rendered failed = RunFilter(fire, s);
      unsetenv("HVR_TEST_FAIL");
      EXPECT_FALSE(failed.Ok);
      EXPECT_NE(failed.Error.find(message), std::string::npos) << failed.Error;
    }
}

/// A filter keeps the tetrahedra of its latest render for the next one of the same input
/// (vtkHybridVolumeRenderer::ReleaseConvertedInput): every render of one filter, through changes
/// of camera, mode, rank count, decomposition and the input's values, gives the image and every
/// count a new filter gives.
TEST(VirtualRanks, KeptTetrahedraGiveTheImageAndCountsOfANewFilter)
{
  auto fire = FireRoom();
  Settings s;
  s.Array = "t";
  s.VirtualRanks = 3;
  s.Decomposition = vtkHybridVolumeRenderer::DECOMPOSITION_CONTIGUOUS;
  s.Threshold = 0;
  int count = 0;
  const char* const* names = vtkHybridVolumeRenderer::TimingMetricNames(count);
  vtkNew<vtkHybridVolumeRenderer> kept;
  std::vector<float> previous;
  auto expectSame = [&](const std::string& trace) {
    SCOPED_TRACE(trace);
    const Rendered again = RunFilter(kept, fire, s);
    const Rendered fresh = RunFilter(fire, s);
    ASSERT_TRUE(again.Ok) << again.Error;
    ASSERT_TRUE(fresh.Ok) << fresh.Error;
    EXPECT_GT(Total(fresh.Rgba), 0.0);
    EXPECT_EQ(again.Rgba, fresh.Rgba);
    for (int m = RankFigures::PhaseCount; m < count; ++m)
      EXPECT_EQ(again.PerRank(names[m]), fresh.PerRank(names[m])) << names[m];
    previous = fresh.Rgba;
  };
  expectSame("first render");
  s.Camera = vtkHybridVolumeRenderer::CAMERA_ZOOM_IN;
  s.Mode = vtkHybridVolumeRenderer::OBJECT_ORDER;
  expectSame("another camera and mode");
  s.VirtualRanks = 5;
  expectSame("more ranks");
  s.Decomposition = vtkHybridVolumeRenderer::DECOMPOSITION_ROUND_ROBIN;
  expectSame("another decomposition");
  // New values in place: the array's modification time is the input's.
  const std::vector<float> before = previous;
  auto* t = vtkDataSet::SafeDownCast(fire)->GetPointData()->GetArray("t");
  double range[2];
  t->GetRange(range);
  for (vtkIdType i = 0; i < t->GetNumberOfTuples(); ++i)
    t->SetTuple1(i, range[0] + range[1] - t->GetTuple1(i));
  t->Modified();
  expectSame("new values");
  EXPECT_GT(MaxDifference(previous, before), 0.01) << "the new values change the image";
  s.VirtualRanks = 0;
  s.Decomposition = vtkHybridVolumeRenderer::DECOMPOSITION_PIECES;
  expectSame("one rank");
  kept->ReleaseConvertedInput();
  expectSame("released");
}

TEST(EarlyRayTermination, FilterAutoRendersAsOffOrAsOnFromTheTransferFunction)
{
  using F = vtkHybridVolumeRenderer;
  vtkNew<F> fresh;
  EXPECT_EQ(fresh->GetEarlyRayTermination(), F::EARLY_RAY_TERMINATION_AUTO);
  const auto head = AsTetrahedra(MriHead(8));
  const int almostTransparent = 0, nearlyOpaque = 4;
  for (int preset : { almostTransparent, nearlyOpaque })
  {
    Settings s;
    s.Opacity = preset;
    std::map<int, Rendered> r;
    for (int mode : { F::EARLY_RAY_TERMINATION_OFF, F::EARLY_RAY_TERMINATION_ON,
           F::EARLY_RAY_TERMINATION_AUTO })
    {
      s.EarlyRayTermination = mode;
      r[mode] = RunFilter(head, s);
      ASSERT_TRUE(r[mode].Ok) << r[mode].Error;
    }
    const Rendered& off = r[F::EARLY_RAY_TERMINATION_OFF];
    const Rendered& on = r[F::EARLY_RAY_TERMINATION_ON];
    const Rendered& automatic = r[F::EARLY_RAY_TERMINATION_AUTO];
    EXPECT_EQ(off.Figure("EarlyRayTerminationUsed"), 0.0);
    EXPECT_EQ(on.Figure("EarlyRayTerminationUsed"), 1.0);
    const Rendered& same = preset == nearlyOpaque ? on : off;
    EXPECT_EQ(automatic.Figure("EarlyRayTerminationUsed"), preset == nearlyOpaque ? 1.0 : 0.0)
      << "preset " << preset;
    EXPECT_EQ(MaxDifference(automatic.Rgba, same.Rgba), 0.0) << "preset " << preset;
    EXPECT_EQ(automatic.Figure("Samples"), same.Figure("Samples")) << "preset " << preset;
    if (preset == nearlyOpaque)
    {
      EXPECT_LE(MaxDifference(on.Rgba, off.Rgba), 1e-4 + 1e-6);
      EXPECT_LT(on.Figure("Samples"), off.Figure("Samples"));
    }
  }
}

TEST(Conversion, CountFromCellTypesEqualsTheConvertedTetrahedra)
{
  const std::string dir = DataDirectory();
  const std::vector<std::pair<vtkSmartPointer<vtkDataObject>, std::string>> inputs = {
    { FireRoom(), "t" }, { MriHead(10), "" },
    { ReadInput(dir + "/disk_out_ref.ex2", dir, 1, 0, 1), "Temp" } };
  for (const auto& input : inputs)
  {
    ScalarSelection selection;
    selection.Name = input.second;
    TetMeshData mesh;
    AppendTetrahedra(input.first, selection, mesh);
    EXPECT_EQ(CountTetrahedra(input.first), mesh.Connectivity.size() / 4) << input.second;
    EXPECT_GT(mesh.Connectivity.size(), 0u);
  }
}

// Refinement keeps the piecewise-linear field: every lattice sample lies in exactly one child and
// interpolates the same value there, so the image and the sample count are the parent mesh's.
TEST(Refinement, EightChildrenRenderTheSameFieldWithTheSameSamples)
{
  auto head = MriHead(12);
  Settings s;
  s.Threshold = 16;
  for (int camera : { vtkHybridVolumeRenderer::CAMERA_MID_ZOOM, vtkHybridVolumeRenderer::CAMERA_INSIDE })
  {
    s.Camera = camera;
    const Rendered parent = RunFilter(head, s);
    const Rendered children = RunFilter(RefinedGrid(head, "", 1), s);
    ASSERT_TRUE(parent.Ok && children.Ok) << parent.Error << children.Error;
    EXPECT_EQ(children.Figure("SmallCells") + children.Figure("LargeCells") +
        children.Figure("CulledCells"),
      8 * (parent.Figure("SmallCells") + parent.Figure("LargeCells") + parent.Figure("CulledCells")));
    EXPECT_EQ(children.Figure("Samples"), parent.Figure("Samples"));
    EXPECT_GT(parent.Figure("Samples"), 0.0);
    EXPECT_LE(MaxDifference(children.Rgba, parent.Rgba), 1e-5);
  }
}

TEST(TransferFunction, ParaViewPresetJsonIsReadAndStretched)
{
  const std::string path = "hvr-test-preset.json";
  {
    std::ofstream out(path);
    out << R"([{"Name": "TwoTone", "ColorSpace": "RGB",
      "RGBPoints": [0.0, 1.0, 0.0, 0.0, 10.0, 0.0, 0.0, 1.0],
      "Points": [0.0, 0.0, 0.5, 0.0, 10.0, 0.8, 0.5, 0.0]}])";
  }
  vtkNew<vtkColorTransferFunction> colors;
  vtkNew<vtkPiecewiseFunction> opacity;
  ASSERT_TRUE(ReadColorMapPreset(path, "", 100.0, 200.0, colors, opacity));
  double rgb[3];
  colors->GetColor(150.0, rgb);
  EXPECT_NEAR(rgb[0], 0.5, 1e-9);
  EXPECT_NEAR(rgb[2], 0.5, 1e-9);
  EXPECT_NEAR(opacity->GetValue(200.0), 0.8, 1e-9);
  EXPECT_NEAR(opacity->GetValue(125.0), 0.2, 1e-9);
  std::remove(path.c_str());
}

TEST(BadInput, ErrorsNameTheProblem)
{
  auto errorOf = [](vtkDataObject* data, const std::string& array = "") {
    Settings s;
    s.Array = array;
    const Rendered r = RunFilter(data, s);
    EXPECT_FALSE(r.Ok);
    return r.Error;
  };
  auto has = [](const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
  };
  // A quadratic tetrahedron.
  vtkNew<vtkUnstructuredGrid> quadratic;
  vtkNew<vtkPoints> points;
  for (int i = 0; i < 10; ++i)
    points->InsertNextPoint(i % 2, (i / 2) % 2, i / 4);
  quadratic->SetPoints(points);
  vtkIdType ids[10] = { 0, 1, 2, 3, 4, 5, 6, 7, 8, 9 };
  quadratic->InsertNextCell(VTK_QUADRATIC_TETRA, 10, ids);
  vtkNew<vtkFloatArray> values;
  values->SetName("v");
  values->SetNumberOfValues(10);
  values->Fill(1.0);
  quadratic->GetPointData()->SetScalars(values);
  EXPECT_TRUE(has(errorOf(quadratic), "vtkQuadraticTetra"));

  // A polyhedron.
  vtkNew<vtkUnstructuredGrid> polyhedron;
  polyhedron->SetPoints(points);
  vtkIdType faces[] = { 4, 3, 0, 1, 2, 3, 0, 1, 3, 3, 0, 2, 3, 3, 1, 2, 3 };
  vtkIdType four[4] = { 0, 1, 2, 3 };
  polyhedron->InsertNextCell(VTK_POLYHEDRON, 4, four, 4, faces);
  polyhedron->GetPointData()->SetScalars(values);
  EXPECT_TRUE(has(errorOf(polyhedron), "vtkPolyhedron"));

  // No scalar, a missing array, a vector array, NaN and Inf.
  auto fire = FireRoom();
  auto bare = vtkSmartPointer<vtkUnstructuredGrid>::New();
  bare->DeepCopy(fire);
  while (bare->GetPointData()->GetNumberOfArrays() > 0)
    bare->GetPointData()->RemoveArray(0);
  EXPECT_TRUE(has(errorOf(bare), "no scalar array"));
  EXPECT_TRUE(has(errorOf(fire, "pressure"), "no point or cell array named 'pressure'"));
  EXPECT_TRUE(has(errorOf(fire, "uvw"), "'uvw' has 3 components"));
  auto poisoned = vtkSmartPointer<vtkUnstructuredGrid>::New();
  poisoned->DeepCopy(fire);
  poisoned->GetPointData()->GetArray("t")->SetTuple1(17, std::nan(""));
  EXPECT_TRUE(has(errorOf(poisoned, "t"), "holds NaN at point 17"));
  poisoned->GetPointData()->GetArray("t")->SetTuple1(17, HUGE_VAL);
  EXPECT_TRUE(has(errorOf(poisoned, "t"), "holds Inf at point 17"));

  // A flat image.
  vtkNew<vtkImageData> flat;
  flat->SetDimensions(4, 4, 1);
  flat->AllocateScalars(VTK_FLOAT, 1);
  flat->GetPointData()->GetScalars()->Fill(0.5); // allocated, not set: it might hold NaN
  EXPECT_TRUE(has(errorOf(flat), "not 3-D")) << errorOf(flat);
}
