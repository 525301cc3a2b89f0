#!/usr/bin/python3
# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""make bench-effects: what early ray termination and shading cost and save, in one run.

The built-in head at each --size, in the --integration mode, with the almost-transparent and the
nearly-opaque opacity presets, with every effect off, early ray termination on, and shading on
(--shading on, the light kit, Specular 0.3), renders interleaved so that a neighbour's load falls
on all alike; each figure is the median of --repeats. It prints and writes (--output, JSON):
- TotalSeconds, Samples, EarlyRayTerminationSeconds and ShadingSeconds from hvr-render --timings;
- shading's cost: the time with it on over the time with it off;
- the nearly-opaque render's speed-up over the almost-transparent one, termination on for both,
  and with the default (auto: on for nearly-opaque, off for almost-transparent), the issue's goal;
  auto's choice ("early_ray_termination" in the timings);
- the largest difference termination makes to the image, in float and in 8-bit levels
  (hvraccuracy.read_rgba; the bound is 1e-4 of full scale a channel);
- with --baseline BIN (another build's hvr-render, for instance one without an effect), whether
  that build's image is bit-identical to this one's with every effect off, and the ratio of
  their times: the cost of the effects when they are off.
Not a test: it asserts nothing, it measures."""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hvraccuracy  # noqa: E402

PRESETS = ["almost-transparent", "nearly-opaque"]


# Each variant's hvr-render options ("off": every effect off, as the baseline build renders).
VARIANTS = {"off": ["--early-termination", "off"], "on": ["--early-termination", "on"],
            "auto": ["--early-termination", "auto"],
            "shading": ["--shading", "on", "--specular", "0.3", "--early-termination", "off"],
            "baseline": []}


def render(binary, size, preset, options, work, tag, integration):
    raw = os.path.join(work, tag + ".raw")
    timings = os.path.join(work, tag + ".json")
    command = [binary, "--tf", preset, "--size", "%dx%d" % (size, size), "--quiet",
               "--output", os.path.join(work, tag + ".png"), "--output-raw", raw,
               "--timings", timings, "--integration", integration]
    command += options
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    with open(timings) as f:
        timings = json.load(f)
    figures = timings["per_rank"]
    result = {k: figures[k][0] for k in ("TotalSeconds", "Samples",
                                         "EarlyRayTerminationSeconds", "ShadingSeconds")
              if k in figures}
    result["chosen"] = timings.get("early_ray_termination", "")
    return raw, result


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default="build")
    parser.add_argument("--baseline", help="another build's hvr-render, to compare with off")
    parser.add_argument("--sizes", default="512")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--integration", default="sampled", help="sampled or exact")
    parser.add_argument("--output", default="bench-effects.json")
    args = parser.parse_args()
    binary = os.path.join(args.build, "bin", "hvr-render")
    results = []
    with tempfile.TemporaryDirectory() as work:
        for size in [int(s) for s in args.sizes.split(",")]:
            runs = {}
            images = {}
            variants = [(p, t, binary) for p in PRESETS for t in ("off", "on", "auto", "shading")]
            if args.baseline:
                variants += [(p, "baseline", args.baseline) for p in PRESETS]
            for repeat in range(args.repeats):
                for preset, termination, program in variants:
                    tag = "%d-%s-%s-%d" % (size, preset, termination, repeat)
                    raw, figures = render(program, size, preset, VARIANTS[termination],
                                          work, tag, args.integration)
                    runs.setdefault((preset, termination), []).append(figures)
                    images[(preset, termination)] = hvraccuracy.read_rgba(raw, size, size)
            for preset, termination, _ in variants:
                r = runs[(preset, termination)]
                entry = {"size": size, "integration": args.integration, "preset": preset,
                         "termination": termination,
                         "total_seconds": statistics.median(f["TotalSeconds"] for f in r),
                         "samples": r[0]["Samples"],
                         "termination_seconds": statistics.median(
                             f.get("EarlyRayTerminationSeconds", 0.0) for f in r),
                         "shading_seconds": statistics.median(
                             f.get("ShadingSeconds", 0.0) for f in r),
                         "early_ray_termination": r[0].get("chosen", "")}
                off = images[(preset, "off")]
                image = images[(preset, termination)]
                entry["max_difference_to_off"] = float(np.abs(image - off).max())
                entry["max_difference_to_off_8bit"] = int(np.abs(
                    np.round(np.clip(image, 0, 1) * 255) - np.round(np.clip(off, 0, 1) * 255)).max())
                entry["bit_identical_to_off"] = bool(np.array_equal(image, off))
                results.append(entry)
    print("%5s %-19s %-11s %4s %9s %12s %11s %9s %12s %6s %9s" % (
        "size", "preset", "variant", "ERT", "seconds", "samples", "termination", "shading",
        "max |diff|", "8-bit", "identical"))
    for e in results:
        print("%5d %-19s %-11s %4s %9.3f %12.0f %11.3f %9.3f %12.2e %6d %9s" % (
            e["size"], e["preset"], e["termination"], e["early_ray_termination"],
            e["total_seconds"], e["samples"],
            e["termination_seconds"], e["shading_seconds"], e["max_difference_to_off"],
            e["max_difference_to_off_8bit"], "yes" if e["bit_identical_to_off"] else "no"))
    summary = []
    for size in sorted({e["size"] for e in results}):
        t = {(e["preset"], e["termination"]): e["total_seconds"] for e in results
             if e["size"] == size}
        line = {"size": size,
                "opaque_speedup_over_transparent_auto":
                    t[("almost-transparent", "auto")] / t[("nearly-opaque", "auto")],
                "opaque_speedup_over_transparent_on":
                    t[("almost-transparent", "on")] / t[("nearly-opaque", "on")],
                "opaque_speedup_over_transparent_off":
                    t[("almost-transparent", "off")] / t[("nearly-opaque", "on")],
                "transparent_cost_on_over_off":
                    t[("almost-transparent", "on")] / t[("almost-transparent", "off")],
                "opaque_speedup_on_over_off":
                    t[("nearly-opaque", "off")] / t[("nearly-opaque", "on")],
                "shading_on_over_off": {
                    p: t[(p, "shading")] / t[(p, "off")] for p in PRESETS}}
        if args.baseline:
            line["off_over_baseline"] = {
                p: t[(p, "off")] / t[(p, "baseline")] for p in PRESETS}
        summary.append(line)
        print("%d^2: by default (auto) nearly-opaque is %.2fx faster than almost-transparent"
              % (size, line["opaque_speedup_over_transparent_auto"]))
        print("%d^2: nearly-opaque with termination is %.2fx faster than almost-transparent "
              "with it (%.2fx than without); termination makes nearly-opaque %.2fx faster and "
              "costs almost-transparent %.3fx"
              % (size, line["opaque_speedup_over_transparent_on"],
                 line["opaque_speedup_over_transparent_off"],
                 line["opaque_speedup_on_over_off"], line["transparent_cost_on_over_off"]))
        print("%d^2: shading on / off time: %s" % (size, ", ".join(
            "%s %.3f" % (p, v) for p, v in line["shading_on_over_off"].items())))
        if args.baseline:
            print("%d^2: off / baseline time: %s" % (size, ", ".join(
                "%s %.3f" % (p, v) for p, v in line["off_over_baseline"].items())))
    with open(args.output, "w") as f:
        json.dump({"runs": results, "summary": summary,
                   "command": " ".join(sys.argv)}, f, indent=1)
    print("wrote %s" % args.output)


if __name__ == "__main__":
    main()
