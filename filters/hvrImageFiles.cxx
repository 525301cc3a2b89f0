// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#include "hvrImageFiles.h"

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>

#include <cstdio>
#include <fstream>
#include <vector>

namespace hvr
{

std::string StepFileName(const std::string& pattern, long step)
{
  std::vector<char> name(pattern.size() + 32);
  std::snprintf(name.data(), name.size(), pattern.c_str(), static_cast<int>(step));
  return name.data();
}

bool WritePng(vtkImageData* image, const std::string& path)
{
  if (!image || !image->GetPointData()->GetArray("RGBA"))
    return false;
  image->GetPointData()->SetActiveScalars("RGBA");
  const std::string partial = path + ".part.png";
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(partial.c_str());
  writer->SetInputData(image);
  writer->Write();
  if (writer->GetErrorCode() != 0 || std::rename(partial.c_str(), path.c_str()) != 0)
  {
    std::remove(partial.c_str());
    return false;
  }
  return true;
}

bool WriteRawRgba(vtkImageData* image, const std::string& path)
{
  vtkDataArray* rgba = image ? image->GetPointData()->GetArray("RGBAFloat") : nullptr;
  if (!rgba)
    return false;
  const std::string partial = path + ".part";
  {
    std::ofstream raw(partial, std::ios::binary);
    raw.write(static_cast<const char*>(rgba->GetVoidPointer(0)),
      std::streamsize(rgba->GetNumberOfValues() * sizeof(float)));
    if (!raw)
    {
      std::remove(partial.c_str());
      return false;
    }
  }
  return std::rename(partial.c_str(), path.c_str()) == 0;
}

} // namespace hvr
