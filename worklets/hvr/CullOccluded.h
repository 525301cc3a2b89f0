// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Occlusion culling for early ray termination: a coarse front-to-back pass over one rank's own
// assessed cells that culls those hidden behind an opaque front of its own cells, before they
// are classed small or large, listed, binned, exchanged and sampled.
//
// The bound. Along the ray of a pixel, a tetrahedron owns every lattice sample strictly inside
// it (every barycentric coordinate above SampleCells' largest tolerance: Owns says yes without
// its exact path), and the sample's scalar lies in the cell's scalar range [low, high]. Its
// factor in the transmittance, 2^(ratio x log2(1 - a)) with ratio = Step |D| / UnitDistance
// (BuildPartialComposites.h), is then at most 2^(ratio x L), L the least opaque table entry that
// [low, high] touches (with one entry of margin each side against rounding). The pass visits the
// cells front to back by their nearest depth and sums, for each pixel, n x ratio x L over the
// cells already seen, n the samples strictly inside each; once the sum falls below
// log2(TerminationTransmittance), the pixel is opaque from just behind the deepest sample counted:
// every later cell whose samples all lie behind that depth on every pixel of its footprint is
// culled. The transmittance over every rank's cells in front of that depth is at most this
// rank's there, below 1e-4, whatever the mode: the samples culled lie where early ray termination
// could stop the ray, and the image changes by at most TerminationTransmittance a channel (the
// termination's own bound, SampleCells.cxx). Each rank culls on its own cells, so the pass needs no
// other rank, and the cells it keeps are the same in object, image and hybrid order.
//
// The work. The pass is the cheap half of sampling a cell: the ray interval of each pixel of the
// footprint that still runs, no sample and no lookup; a hidden cell costs a look at its
// footprint's pixels. The image is cut into bands of rows sampled in parallel, each band walking
// its cells front to back, so the result is the same on every device and thread count.

#include "AssessCells.h"
#include "SampleLattice.h"
#include "TetMesh.h"
#include "TransferFunction.h"
#include "device/Device.h"

#include <cstdint>

namespace hvr
{

/// Marks the cells of the assessment that are hidden behind the opaque front of the mesh's own
/// cells as culled (and updates its counts); returns how many. The assessment must hold the
/// nearest depths (AssessAllCells with nearestDepths) of the sampled integration mode's lattice.
std::uint64_t CullOccludedCells(const device::Invoker& invoker, const TetMesh& mesh,
  const SampleLattice& lattice, const TransferFunctionTable& table, CellAssessment& assessment);

} // namespace hvr
