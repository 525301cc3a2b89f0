# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""GUI smoke test: paraview under Xvfb runs gui_script.py, which loads the plugin and applies the
filter with the array's colour map, the view's camera, and an edit of the opacity function. The
screenshot of the image shown in the view must not be blank, the two renders must differ, and
each must equal hvr-render's with the camera and the transfer function ParaView exported."""

import os

import numpy as np

import hvrtest


def main():
    p = hvrtest.parser(__doc__)
    p.add_argument("--paraview", required=True)
    p.add_argument("--xvfb-run", required=True)
    args = hvrtest.setup(p.parse_args(), clean=True)
    hvrtest.run_gui_script(args, "gui_script.py")
    record = hvrtest.read_timings(os.path.join(args.workdir, "gui.json"))
    if record["renders"] != ["first", "edited"]:
        raise AssertionError("the GUI script did not finish: %s" % record)

    progress = record["progress"]
    print("progress events: %d, from %.2f to %.2f" % (len(progress), min(progress or [0]),
                                                     max(progress or [0])))
    # Two renders: each climbs from 0 to 1 without going back.
    climbs = all(b >= a or b == 0 for a, b in zip(progress, progress[1:]))
    if len(progress) < 3 or max(progress) < 0.99 or not climbs:
        raise AssertionError("the filter did not report progress from 0 to 1: %s" % progress)

    from PIL import Image
    shot = np.asarray(Image.open(os.path.join(args.workdir, "screenshot.png")).convert("RGB"),
                      dtype=float)
    background = np.median(shot.reshape(-1, 3), axis=0)
    differs = float((np.abs(shot - background).max(axis=2) > 30).mean())
    print("screenshot: %.1f%% of pixels differ from the background" % (100 * differs))
    if differs < 0.05:
        raise AssertionError("the screenshot is blank (%.1f%% non-background)" % (100 * differs))

    camera = ",".join("%.17g" % v for v in record["camera"])
    images = {}
    for name in record["renders"]:
        case = dict(input=os.path.join(args.data_dir, "disk_out_ref.ex2"), array="Temp", mode="hybrid", size=(120, 90),
                    samples_per_ray=250, tf=os.path.join(args.workdir, name + ".json"))
        # The filter's unit distance is ParaView's default for the data (its BoundsDomain).
        expected, _ = hvrtest.cli_reference(args, case, name + "_cli", [
            "--camera", camera, "--unit-distance", "%.17g" % record["unit_distance"]])
        images[name] = hvrtest.read_raw(os.path.join(args.workdir, name + ".raw"), case["size"])
        hvrtest.assert_same_image(images[name], expected,
                                  "paraview GUI, %s transfer function" % name)
    change = float(np.abs(images["first"] - images["edited"]).max())
    print("the opacity edit changed the image by up to %.3g" % change)
    if change < 0.01:
        raise AssertionError("editing the opacity function did not change the image")


hvrtest.main(main)
