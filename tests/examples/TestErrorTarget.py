# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""hvr-render --error E against an independent exact image: the samples per ray a frame chooses
for an error target must give at most that error, and not far less.

For the scene (head: the built-in head, --tf middle; fire: fire_ug.vtu, array t; cube: the
closed-form case colour-ramp), at 128x128 with a transparent background, for each target E in
TARGETS (1/255 and 0.1/255: one 8-bit step and a tenth of one), the RMSE over the R, G and B of
the visible pixels (scripts/hvraccuracy.py) against the exact image (hvr-reference for the head
and fire, the closed form for the cube) must be
  - at most E: the estimate (worklets/hvr/ErrorEstimate.h) does what the target asks, and
  - at least E / 10: the choice follows the estimate rather than taking many samples anyway.
The frame's timings JSON must give the estimate it chose by, at most E, and the sampled mode.
A target of 0.01/255, below the sampled mode's rounding floor, must switch to the exact mode and
then also hold (only on the cube, whose exact render is fast).

Measured (docs/accuracy.md gives the command): RMSE / E between 0.15 and 0.95 on every scene."""

import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "scripts"))
import hvraccuracy  # noqa: E402
from TestAccuracy import cube_scene, parser, run  # noqa: E402

WIDTH, HEIGHT = 128, 128
TARGETS = ["1/255", "0.1/255"]
EXACT_TARGET = "0.01/255"
FAR_BELOW = 10.0


def value(fraction):
    top, bottom = fraction.split("/")
    return float(top) / float(bottom)


def main():
    args = parser(__doc__, ["head", "fire", "cube"]).parse_args()
    os.makedirs(args.workdir, exist_ok=True)
    size = ["--size", "%dx%d" % (WIDTH, HEIGHT), "--background", "0,0,0,0"]
    reference = os.path.join(args.workdir, "reference.raw")
    targets = list(TARGETS)
    if args.scene == "cube":
        scene = cube_scene(args)
        run([args.hvr_reference, "--case", "colour-ramp", "--closed-form"] + size +
            ["--output-raw", reference])
        targets.append(EXACT_TARGET)
    else:
        scene = [] if args.scene == "head" else [
            "--input", os.path.join(args.data_dir, "fire_ug.vtu"), "--array", "t"]
        run([args.hvr_reference] + scene + size + ["--output-raw", reference])
    exact = hvraccuracy.read_rgba(reference, WIDTH, HEIGHT)

    failures = []
    for target in targets:
        image = os.path.join(args.workdir, "render.raw")
        timings = os.path.join(args.workdir, "timings.json")
        run([args.hvr_render, "--quiet", "--output", os.path.join(args.workdir, "render.png"),
             "--output-raw", image, "--timings", timings, "--error", target] + scene + size)
        with open(timings) as f:
            t = json.load(f)
        rmse = hvraccuracy.errors(hvraccuracy.read_rgba(image, WIDTH, HEIGHT), exact)["rmse"]
        e = value(target) * 255.0  # in units of 1/255, as hvraccuracy's
        estimated = t["estimated_error"] * 255.0
        print("%s, --error %s: %s, %s samples per ray, estimated %.4g, measured %.4g (1/255), "
              "measured / target %.3g, %d pilots in %.3f s"
              % (args.scene, target, t["integration"], t["samples_per_ray"], estimated, rmse,
                 rmse / e, t["error_estimate_pilots"], t["error_estimate_seconds"]), flush=True)
        what = "%s at --error %s" % (args.scene, target)
        if not rmse <= e:
            failures.append("%s: measured RMSE %.4g above the target %.4g" % (what, rmse, e))
        if not abs(t["error_target"] * 255.0 - e) <= 1e-5 * e:
            failures.append("%s: the timings give the target %r" % (what, t["error_target"]))
        if target == EXACT_TARGET:
            if t["integration"] != "exact":
                failures.append("%s: %s integration, not exact" % (what, t["integration"]))
            continue
        if t["integration"] != "sampled":
            failures.append("%s: %s integration, not sampled" % (what, t["integration"]))
        if not rmse >= e / FAR_BELOW:
            failures.append("%s: measured RMSE %.4g is more than %g times below the target"
                            % (what, rmse, FAR_BELOW))
        if not 0 < estimated <= e:
            failures.append("%s: estimated error %.4g not in (0, target]" % (what, estimated))
    if failures:
        raise AssertionError("; ".join(failures))
    print("ok")


if __name__ == "__main__":
    main()
