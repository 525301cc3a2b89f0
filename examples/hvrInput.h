// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Reading the renderer's inputs and splitting them over ranks (paper 3.2.1): one file read and
// split into C / P cells per rank by a decomposition, or one piece per rank of a multi-piece file.

#include <vtkSmartPointer.h>

#include <string>

class vtkDataObject;

namespace hvr
{

enum class Decomposition
{
  Contiguous, ///< cell ranges [r C / P, (r + 1) C / P)
  RoundRobin, ///< cell i on rank i mod P: domains interleave along every ray
  Spatial,    ///< slabs along the longest axis of the bounds, by cell centroid
  Random      ///< a fixed pseudo-random rank per cell
};

Decomposition ParseDecomposition(const std::string& name);

/// Reads path (.vtu, .vtk, .vti, .nii, .nii.gz, .ex2, .pvtu) or, when empty, the built-in MRI
/// head subsampled by stride, from dataDirectory. A .pvtu gives this rank its own piece; other
/// files are read whole. Throws hvr::Error naming the problem.
vtkSmartPointer<vtkDataObject> ReadInput(const std::string& path, const std::string& dataDirectory,
  int stride, int rank, int ranks);

/// This rank's cells of data as tetrahedra (every rank calls it with the same data).
vtkSmartPointer<vtkDataObject> DecomposeInput(vtkDataObject* data, const std::string& arrayName,
  Decomposition decomposition, int rank, int ranks);

} // namespace hvr
