#!/usr/bin/python3
# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""make bench-slopes: how hvr-render's time grows with the work, as fitted log-log slopes.

Three series, each varying one thing from the base scene (the built-in head at --mri-stride 6,
0.97 M tetrahedra, 512x512, 1000 samples per ray, mid-zoom, --tf middle; one process, all
threads):
- tetrahedra: the study's size series, --refine 0, 1, 2 (0.97 M, 7.8 M, 62 M tetrahedra, the
  same field on 8 and 64 times the cells);
- pixels: 256^2, 512^2, 1024^2, 2048^2;
- samples per ray: 100, 300, 1000, 3000, 10000.

The time of a point is the median of --repeat runs' TotalSeconds (the frame, without reading
or refining the input); a point whose first run takes more than --long-seconds is run once. The slope is the
least-squares fit of log(time) against log(work): 1 is linear, 0 is a cost that does not grow.
Peak resident memory comes from the timings; --max-refine bounds the largest mesh (62 M
tetrahedra need about 7 GB).

Writes the table to stdout, the figures to bench-slopes.json."""

import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hvraccuracy  # noqa: E402

BASE = ["--mri-stride", "6", "--camera", "mid-zoom", "--tf", "middle"]


def run_point(args, extra, repeat, work):
    timings = os.path.join(work, "timings.json")
    seconds, walls = [], []
    for _ in range(repeat):
        if seconds and seconds[0] > args.long_seconds:
            break  # one run of a long point is enough: its spread is small beside its time
        command = [args.render, "--quiet", "--output", os.path.join(work, "image.png"),
                   "--timings", timings] + BASE + extra
        start = time.monotonic()
        done = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              text=True)
        walls.append(time.monotonic() - start)
        if done.returncode != 0:
            raise SystemExit("bench-slopes: failed: %s\n%s" % (" ".join(command), done.stdout))
        with open(timings) as f:
            data = json.load(f)
        seconds.append(max(data["per_rank"]["TotalSeconds"]))
    per_rank = data["per_rank"]
    return {"seconds": statistics.median(seconds), "all_seconds": seconds,
            "wall_seconds": statistics.median(walls),
            "samples": sum(per_rank["Samples"]),
            "cells": sum(per_rank["SmallCells"]) + sum(per_rank["LargeCells"]) +
            sum(per_rank["CulledCells"]),
            "peak_resident_bytes": max(data["peak_resident_bytes"]),
            "load_average": os.getloadavg()[0]}


def slope(xs, ys):
    """The least-squares slope of log y against log x."""
    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    mx, my = statistics.mean(lx), statistics.mean(ly)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sum((a - mx) ** 2 for a in lx)


def main():
    p = hvraccuracy.benchmark_parser(__doc__)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--max-refine", type=int, default=2)
    p.add_argument("--long-seconds", type=float, default=20.0,
                   help="a point whose first run takes longer is not repeated")
    p.add_argument("--output", default="bench-slopes.json")
    args = p.parse_args()
    args.render = os.path.join(args.build, "bin", "hvr-render")
    series = {
        "tetrahedra": [(["--refine", str(k)], None) for k in range(args.max_refine + 1)],
        "pixels": [(["--size", "%dx%d" % (n, n)], n * n) for n in (256, 512, 1024, 2048)],
        "samples per ray": [(["--samples-per-ray", str(n)], n)
                            for n in (100, 300, 1000, 3000, 10000)],
    }
    start = time.monotonic()
    results = {}
    with tempfile.TemporaryDirectory(prefix="hvr-bench-slopes-") as work:
        for name, points in series.items():
            rows = []
            for extra, work_measure in points:
                row = run_point(args, extra, args.repeat, work)
                row["options"] = extra
                row["work"] = work_measure if work_measure is not None else row["cells"]
                rows.append(row)
                print("%-16s %-22s work %12d   %8.3f s   %10d samples   peak %.2f GB"
                      % (name, " ".join(extra), row["work"], row["seconds"], row["samples"],
                         row["peak_resident_bytes"] / 1e9), flush=True)
            fitted = slope([r["work"] for r in rows], [r["seconds"] for r in rows])
            results[name] = {"rows": rows, "slope": fitted}
            print("%-16s slope %.2f" % (name, fitted), flush=True)
    elapsed = time.monotonic() - start
    print()
    for name, entry in results.items():
        print("%-16s log-log slope of time: %.2f" % (name, entry["slope"]))
    with open(args.output + ".part", "w") as f:
        json.dump({"date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
                   "base": BASE, "repeat": args.repeat, "seconds_taken": elapsed,
                   "time": "TotalSeconds of hvr-render --timings, one process, all threads, "
                           "median of repeat",
                   "series": results}, f, indent=1)
    os.replace(args.output + ".part", args.output)
    print("\nwrote %s in %.0f s" % (args.output, elapsed))
    return 0


if __name__ == "__main__":
    sys.exit(main())
