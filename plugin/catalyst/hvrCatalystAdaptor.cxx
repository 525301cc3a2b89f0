// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "hvrCatalystAdaptor.h"

#include "vtkHVRCatalystPipeline.h"

#include <vtkCPDataDescription.h>
#include <vtkCPInputDataDescription.h>
#include <vtkCPProcessor.h>
#include <vtkCPPythonPipeline.h>
#include <vtkDataObject.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include <mpi.h>

namespace hvr
{
namespace catalyst
{
namespace
{
vtkSmartPointer<vtkCPProcessor> Processor;
vtkSmartPointer<vtkHVRCatalystPipeline> Cxx;
}

bool Initialize(const Options& options, std::string& error)
{
  error.clear();
  Processor = vtkSmartPointer<vtkCPProcessor>::New();
  if (!Processor->Initialize())
    error = "ParaView Catalyst did not initialize";
  if (error.empty() && options.CxxPipeline)
  {
    Cxx = vtkSmartPointer<vtkHVRCatalystPipeline>::New();
    Cxx->SetOutputEvery(options.OutputEvery);
    Cxx->SetImagePattern(options.ImagePattern.c_str());
    Cxx->SetRawPattern(options.RawPattern.c_str());
    Processor->AddPipeline(Cxx);
  }
  for (const std::string& script : options.PythonScripts)
  {
    if (!error.empty())
      break;
    vtkSmartPointer<vtkCPPythonPipeline> pipeline =
      vtkCPPythonPipeline::CreateAndInitializePipeline(script.c_str());
    if (!pipeline)
      error = "the Catalyst Python script '" + script +
        "' did not load (its Python error is above); check the file and HVR_PLUGIN";
    else
      Processor->AddPipeline(pipeline);
  }
  // A script can fail on one rank only (a file system hiccup); every rank must agree.
  int failed = error.empty() ? 0 : 1, anyFailed = 0;
  MPI_Allreduce(&failed, &anyFailed, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (anyFailed && error.empty())
    error = "a Catalyst pipeline failed to initialize on another rank (its message is there)";
  if (anyFailed)
    Finalize();
  return !anyFailed;
}

vtkHybridVolumeRenderer* CxxRenderer()
{
  return Cxx ? Cxx->GetRenderer() : nullptr;
}

vtkHVRCatalystPipeline* CxxPipeline()
{
  return Cxx;
}

bool Execute(vtkDataObject* piece, double time, long step, bool lastStep)
{
  if (!Processor)
    return false;
  vtkNew<vtkCPDataDescription> description;
  description->AddInput("input");
  description->SetTimeData(time, step);
  description->SetForceOutput(lastStep);
  if (!Processor->RequestDataDescription(description))
    return false;
  description->GetInputDescriptionByName("input")->SetGrid(piece);
  Processor->CoProcess(description);
  return true;
}

void Finalize()
{
  if (Processor)
    Processor->Finalize();
  Cxx = nullptr;
  Processor = nullptr;
}

} // namespace catalyst
} // namespace hvr
