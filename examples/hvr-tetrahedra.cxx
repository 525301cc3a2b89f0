// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
// hvr-tetrahedra: writes the tetrahedra hvr-render renders for the same input options as a .vtu,
// so that another renderer (ParaView's volume mappers in make bench-peers) is given exactly the
// same cells and the same piecewise-linear field.

#include "hvrCommandLine.h"
#include "hvrInput.h"
#include "hvrRefine.h"
#include "hvrRenderOptions.h"

#include "hvr/Error.h"

#include <vtkDataObject.h>
#include <vtkNew.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#ifndef HVR_DATA_DIR
#define HVR_DATA_DIR ".cache/data"
#endif

namespace
{

const char* Usage = R"(usage: hvr-tetrahedra --write FILE.vtu [options]

Writes the tetrahedra hvr-render renders for the same --input, --mri-stride, --array and
--refine: hexahedra, wedges, pyramids and structured cells split as hvr-render splits them, the
rendered array as the grid's point (or cell) scalars, under its own name.

  --write FILE.vtu      the grid to write (zlib-compressed, appended binary)
  --input FILE          as hvr-render (default: built-in MRI head)
  --mri-stride S        subsampling of the built-in head (default 5)
  --array NAME          point or cell array to keep (default: the active scalars)
  --refine K            cut every tetrahedron into 8, K times, as hvr-render --refine
  --help
hvr-render's other options are taken and have no effect here.
)";

} // namespace

int main(int argc, char* argv[])
{
  try
  {
    std::string path;
    const hvr::RenderOptions o =
      hvr::ParseRenderOptions(argc, argv, [&](const std::string& a, int& i) {
        if (a != "--write")
          return false;
        path = hvr::commandline::Value(argc, argv, i);
        return true;
      });
    if (o.Help)
    {
      std::fputs(Usage, stdout);
      return 0;
    }
    if (path.empty())
      throw hvr::Error("give the grid to write with --write FILE.vtu");
    const char* dataDir = std::getenv("HVR_DATA_DIR");
    vtkSmartPointer<vtkDataObject> data =
      hvr::ReadInput(o.Input, dataDir ? dataDir : HVR_DATA_DIR, o.Stride, 0, 1);
    vtkSmartPointer<vtkUnstructuredGrid> grid = hvr::RefinedGrid(data, o.Array, o.Refine);
    const std::string partial = path + ".part";
    vtkNew<vtkXMLUnstructuredGridWriter> writer;
    writer->SetFileName(partial.c_str());
    writer->SetInputData(grid);
    writer->SetDataModeToAppended();
    writer->SetCompressorTypeToZLib();
    if (!writer->Write() || std::rename(partial.c_str(), path.c_str()) != 0)
    {
      std::remove(partial.c_str());
      throw hvr::Error("cannot write '" + path + "'; check that its folder exists and is writable");
    }
    if (!o.Quiet)
      std::printf("hvr-tetrahedra: wrote %s: %lld tetrahedra, %lld points\n", path.c_str(),
        static_cast<long long>(grid->GetNumberOfCells()),
        static_cast<long long>(grid->GetNumberOfPoints()));
    return 0;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "hvr-tetrahedra: error: %s\n", e.what());
    return 1;
  }
}
