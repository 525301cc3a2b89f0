# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""hvr-render against an independent exact image, as real processes: the error must fall as the
samples per ray grow, and at 20000 samples per ray it must be within a bound. (--scene options
checks instead that hvr-reference takes hvr-render's scene options, see check_options.)

  --scene fire   fire_ug.vtu (array t), 64x48, against hvr-reference --through-table: the same
                 transfer-function table as the renderer, so what is left is the sampling.
  --scene cube   the closed-form case colour-ramp (hvr-reference --write-case), 64x48, against
                 its closed form (hvr-reference --closed-form).

The bound. Measured at 64x48 (docs/accuracy.md has the 256x256 sweep), the RMSE in units of
1/255 falls as 1/N: fire 1.15, 0.105, 0.0099 and the cube 0.35, 0.031, 0.0029 at N = 100, 1000,
10000. From N = 1000, 1/N predicts 0.0053 (fire) and 0.0016 (cube) at N = 20000, and the
renderer's float32 accumulation adds a floor near 0.004 (fire at N = 50000: 0.0043); fire
measures 0.006 at 20000. The bound 0.02 leaves a factor 3 over that, and lies far below what a
wrong convention costs: an opacity unit distance off by 1% alone gives 0.43 on fire. Each decade
of N must cut the error by at least 4 (1/N gives 10).

With --integration exact the renderer integrates each cell exactly (hvr-render --integration
exact), so its error is its float32 rounding alone, whatever the samples per ray: it renders at 10
and at 1000 samples per ray, and each must be within EXACT_BOUND of the exact image. Measured at
64x48: fire RMSE 2.3e-5, max 1.2e-4 and the cube RMSE 4.5e-6, max 2.3e-5 (units of 1/255), the
same at both counts, against 0.0099 and 0.0029 for the sampled mode's 10000 samples per ray. The
bound, RMSE 1e-3 and max 1e-2, leaves a factor 40 over either and lies 100 times below the
sampled mode's RMSE at its default of 1000 samples per ray."""

import argparse
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "scripts"))
import hvraccuracy  # noqa: E402

WIDTH, HEIGHT = 64, 48
SAMPLES = [100, 1000, 10000, 20000]
BOUND_AT_20000 = 0.02
DECADE_FACTOR = 4.0
EXACT_SAMPLES = [10, 1000]
EXACT_BOUND = {"rmse": 1e-3, "max": 1e-2}
# The reference integrates every ray to its end: these checks measure the integration's error, so
# the renders run to the end too (early ray termination, on by default where a ray can become
# opaque, may add up to 1e-4 = 0.0255/255 of its own, which ctest -R EarlyRayTermination bounds).
NO_TERMINATION = ["--early-termination", "off"]


def run(command):
    print("+ " + " ".join(command), flush=True)
    done = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=300)
    if done.returncode != 0:
        raise AssertionError("exit %d: %s\n%s" % (done.returncode, " ".join(command), done.stdout))
    return done.stdout


def options(help_text):
    """The options a --help text documents, with the text that follows each on its line."""
    found = {}
    for line in help_text.splitlines():
        words = line.split()
        if words and words[0].startswith("--"):
            found[words[0]] = " ".join(words[1:])
    return found


def check_options(args):
    """--scene options: hvr-reference takes every scene option of hvr-render under the same
    name, with the same value syntax (the word after the name), so one command line describes one
    scene to both."""
    render = options(run([args.hvr_render, "--help"]))
    reference = options(run([args.hvr_reference, "--help"]))
    scene = ["--input", "--mri-stride", "--array", "--size", "--camera", "--tf", "--unit-distance",
             "--background", "--threads", "--output", "--output-raw"]
    failures = []
    for name in scene:
        if name not in render:
            failures.append("hvr-render --help has no %s" % name)
        elif name not in reference:
            failures.append("hvr-reference --help has no %s" % name)
        elif render[name].split()[:1] != reference[name].split()[:1]:
            failures.append("%s takes '%s' in hvr-render but '%s' in hvr-reference"
                            % (name, render[name].split()[:1], reference[name].split()[:1]))
    if failures:
        raise AssertionError("; ".join(failures))
    print("ok: %d scene options alike" % len(scene))


def check_exact(args, scene, size, exact):
    """--integration exact: within EXACT_BOUND of the exact image at every sample count."""
    failures = []
    for n in EXACT_SAMPLES:
        image = os.path.join(args.workdir, "exact-%d.raw" % n)
        run([args.hvr_render, "--quiet", "--output", os.path.join(args.workdir, "exact.png"),
             "--output-raw", image, "--samples-per-ray", str(n), "--integration", "exact"]
            + NO_TERMINATION + scene + size)
        e = hvraccuracy.errors(hvraccuracy.read_rgba(image, WIDTH, HEIGHT), exact)
        print("%s, exact mode at %5d samples per ray: RMSE %.3g, max %.3g (1/255)"
              % (args.scene, n, e["rmse"], e["max"]), flush=True)
        for measure, bound in EXACT_BOUND.items():
            if not e[measure] <= bound:
                failures.append("exact mode at %d samples per ray: %s %.4g above %g"
                                % (n, measure, e[measure], bound))
    if failures:
        raise AssertionError("; ".join(failures))
    print("ok")


def parser(description, scenes):
    """The options the accuracy tests share: the two programs, the data and work folders and the
    scene."""
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--hvr-render", required=True)
    p.add_argument("--hvr-reference", required=True)
    p.add_argument("--data-dir", required=True)
    p.add_argument("--workdir", required=True)
    p.add_argument("--scene", choices=scenes, required=True)
    return p


def cube_scene(args):
    """Writes the closed-form case colour-ramp to the work folder; hvr-render's options for it."""
    prefix = os.path.join(args.workdir, "colour-ramp")
    out = run([args.hvr_reference, "--case", "colour-ramp", "--write-case", prefix])
    unit = out.split("--unit-distance")[1].split()[0]
    return ["--input", prefix + ".vtu", "--array", "f", "--tf", prefix + ".json",
            "--unit-distance", unit]


def main():
    p = parser(__doc__, ["fire", "cube", "options"])
    p.add_argument("--integration", choices=["sampled", "exact"], default="sampled")
    args = p.parse_args()
    os.makedirs(args.workdir, exist_ok=True)
    if args.scene == "options":
        check_options(args)
        return
    size = ["--size", "%dx%d" % (WIDTH, HEIGHT), "--background", "0,0,0,0"]
    reference = os.path.join(args.workdir, "reference.raw")
    if args.scene == "fire":
        scene = ["--input", os.path.join(args.data_dir, "fire_ug.vtu"), "--array", "t"]
        run([args.hvr_reference] + scene + size + ["--through-table", "--output-raw", reference])
    else:
        scene = cube_scene(args)
        run([args.hvr_reference, "--case", "colour-ramp", "--closed-form"] + size +
            ["--output-raw", reference])
    exact = hvraccuracy.read_rgba(reference, WIDTH, HEIGHT)
    visible = int(hvraccuracy.visible(exact).sum())
    assert visible > WIDTH * HEIGHT // 10, "the exact image has only %d visible pixels" % visible

    if args.integration == "exact":
        check_exact(args, scene, size, exact)
        return
    rmse = {}
    for n in SAMPLES:
        image = os.path.join(args.workdir, "render-%d.raw" % n)
        run([args.hvr_render, "--quiet", "--output", os.path.join(args.workdir, "render.png"),
             "--output-raw", image, "--samples-per-ray", str(n)] + NO_TERMINATION + scene + size)
        e = hvraccuracy.errors(hvraccuracy.read_rgba(image, WIDTH, HEIGHT), exact)
        rmse[n] = e["rmse"]
        print("%s, %5d samples per ray: RMSE %.4g, max %.4g (1/255), %d visible pixels"
              % (args.scene, n, e["rmse"], e["max"], e["visible_pixels"]), flush=True)

    failures = []
    for coarse, fine in [(100, 1000), (1000, 10000)]:
        if not rmse[coarse] > DECADE_FACTOR * rmse[fine]:
            failures.append("RMSE at %d (%.4g) is not %g x RMSE at %d (%.4g)"
                            % (coarse, rmse[coarse], DECADE_FACTOR, fine, rmse[fine]))
    if not rmse[10000] > rmse[20000] * 0.999:
        failures.append("RMSE at 20000 (%.4g) exceeds RMSE at 10000 (%.4g)"
                        % (rmse[20000], rmse[10000]))
    if not rmse[20000] <= BOUND_AT_20000:
        failures.append("RMSE at 20000 is %.4g, above the bound %g" % (rmse[20000], BOUND_AT_20000))
    if failures:
        raise AssertionError("; ".join(failures))
    print("ok")


if __name__ == "__main__":
    main()
