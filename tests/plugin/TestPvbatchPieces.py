# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""Image data as pieces, as a parallel pipeline gives it: ParaView's Wavelet source on 1, 2 and 3
pvbatch ranks, each rank rendering the piece its source made, with no redistribution. The
images equal the one-rank image, and the ranks' tetrahedra and samples add up to its counts
(every cell in exactly one piece, every sample counted once)."""

import json
import os

import hvrtest

SCRIPT = r'''
import json, sys
from paraview.simple import *
LoadPlugin(sys.argv[1], remote=True, ns=globals())
import hvr_paraview
renderer = HybridVolumeRenderer(Input=Wavelet())
renderer.Scalars = ["POINTS", "RTData"]
renderer.SamplesPerRay = 250
renderer.ImageSize = [120, 90]
image = hvr_paraview.FetchImage(renderer)
hvr_paraview.SaveRaw(image, sys.argv[2])
per_rank = hvr_paraview.TimingTable(image)["per_rank"]
json.dump({k: per_rank[k] for k in ("Samples", "SmallCells", "LargeCells", "CulledCells")},
          open(sys.argv[3], "w"))
'''


def main():
    p = hvrtest.parser(__doc__)
    p.add_argument("--pvbatch", required=True)
    args = hvrtest.setup(p.parse_args())
    script = hvrtest.write_script(args, "wavelet.py", SCRIPT)
    images, counts = {}, {}
    for ranks in (1, 2, 3):
        raw = os.path.join(args.workdir, "wavelet%d.raw" % ranks)
        figures = os.path.join(args.workdir, "wavelet%d.json" % ranks)
        hvrtest.run(hvrtest.mpiexec(args, ranks, [args.pvbatch, script, args.plugin, raw,
                                                   figures]), hvrtest.environment(args))
        images[ranks] = hvrtest.read_raw(raw, (120, 90))
        counts[ranks] = {k: sum(v) for k, v in json.load(open(figures)).items()}
    for ranks in (2, 3):
        what = "Wavelet pieces on %d ranks" % ranks
        hvrtest.assert_same_image(images[ranks], images[1], what)
        cells = [counts[r]["SmallCells"] + counts[r]["LargeCells"] + counts[r]["CulledCells"]
                 for r in (1, ranks)]
        print("%s: %d tetrahedra and %d samples summed, %d and %d on one rank" % (
            what, cells[1], counts[ranks]["Samples"], cells[0], counts[1]["Samples"]), flush=True)
        if cells[1] != cells[0] or counts[ranks]["Samples"] != counts[1]["Samples"]:
            raise AssertionError("%s: the pieces' cells or samples do not add up" % what)


if __name__ == "__main__":
    hvrtest.main(main)
