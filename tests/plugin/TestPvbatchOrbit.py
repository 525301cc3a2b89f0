# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""The orbit script on 2 ranks: it writes one PNG a frame, the frames differ, and frame 0 (the
mid-zoom preset's camera, computed by the script through vtkCamera) is hvr-render's mid-zoom
picture to within one level of 255."""

import os

import numpy as np

import hvrtest


def main():
    p = hvrtest.parser(__doc__)
    p.add_argument("--pvbatch", required=True)
    args = hvrtest.setup(p.parse_args(), clean=True)
    case = dict(input=os.path.join(args.data_dir, "disk_out_ref.ex2"), array="Temp",
                mode="hybrid", size=(100, 80), samples_per_ray=250, tf="dense")
    env = hvrtest.environment(args)
    frames = 4
    hvrtest.run(hvrtest.mpiexec(args, 2, [args.pvbatch,
                                          os.path.join(args.examples, "pvbatch", "hvr_orbit.py")]) +
                hvrtest.settings_options(case) +
                ["--plugin", args.plugin, "--frames", str(frames),
                 "--output", os.path.join(args.workdir, "orbit_%02d.png")], env)
    hvrtest.cli_reference(args, case, "cli")

    from PIL import Image
    load = lambda name: np.asarray(Image.open(os.path.join(args.workdir, name)), dtype=float)
    images = [load("orbit_%02d.png" % i) for i in range(frames)]
    reference = load("cli.png")
    difference = np.abs(images[0] - reference).max()
    print("frame 0 against hvr-render's mid-zoom: max difference %g of 255" % difference)
    if difference > 1:
        raise AssertionError("frame 0 is not the mid-zoom picture (difference %g)" % difference)
    for i in range(1, frames):
        change = np.abs(images[i] - images[i - 1]).max()
        print("frame %d differs from frame %d by up to %g of 255" % (i, i - 1, change))
        if change < 10:
            raise AssertionError("frame %d did not move" % i)


hvrtest.main(main)
