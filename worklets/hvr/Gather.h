// SPDX-FileCopyrightText: HVR developers
// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Collecting the final image (paper 3.4.3): the composited tiles reach rank 0 (up a binomial
// tree, Ranks.h's GatherTreeSpan), which places each tile at its rank's rectangle of the image.

#include "Image.h"
#include "ImageTiling.h"
#include "Ranks.h"

#include <vector>

namespace hvr
{

/// tiles[local]: local rank's tile, 4 floats a pixel. Returns the whole image on rank 0 and an
/// empty one elsewhere. Frees the tiles.
Image GatherImage(Ranks& ranks, const ImageTiling& tiling, std::vector<std::vector<float>>& tiles);

} // namespace hvr
