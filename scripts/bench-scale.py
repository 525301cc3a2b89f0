#!/usr/bin/python3
# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""make bench-scale: the scale model, checked against real MPI runs, then carried to 8192 ranks.

1. The check, where reality exists here: the same scene on 2 and 4 MPI ranks (one thread each,
   `mpiexec -n N hvr-render --threads 1`) and on 2 and 4 virtual ranks (`hvr-scale`). Every
   per-rank count must be identical. Each rank's compute in each phase is the CPU time of the
   one thread it computes on, on both sides (PhaseTimer.h: a process of one thread a rank times
   its thread, not the process, whose other threads, MPI's and TBB's, do no work of the
   rank's), which time-slicing does not inflate when 4 ranks share 2 cores. Both sides render
   each mode as the first render of a new process after reading the input (hvr-scale one mode
   a run, as hvr-render does): the same warm-up. Virtual ranks run as many at once as there are cores
   (hvr-scale --concurrent-ranks), while all real ranks run at once and share the memory
   system: the ratio measured / virtual over all judged phases (geometric mean) is the
   calibration factor of that rank
   count, and each rank's calibrated compute in each phase must be within 25 % of the measured.
   Phases under 50 ms are listed but not judged: a scheduler's time slice is several ms.
   Each side runs --repeats times and keeps, rank by rank and phase by phase, its least time:
   on this shared machine a phase's time varies by tens of per cent from run to run.
2. The model: hvr-scale over the rank counts 1 to 8192, every mode, the four cameras, with the
   compute calibrated by the factor measured at 2 ranks (one rank a core, as the model has it).

Prints the tables and writes bench-scale.json. A benchmark, not a test: it prints figures.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

PHASES = ["AssessSeconds", "ObjectOrderSamplingSeconds", "PartialCompositeSeconds",
          "ImageOrderSamplingSeconds", "CompositingSeconds"]


def least(runs, key):
    """The first run, with runs' least value of every rank and phase under key."""
    first = dict(runs[0])
    first[key] = {phase: [min(run[key][phase][r] for run in runs)
                          for r in range(len(values))]
                  for phase, values in runs[0][key].items()}
    return first


def numbers(values):
    """values as floats; null (an infinite threshold, object order's) stays None."""
    return [None if x is None else float(x) for x in values]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default="build")
    parser.add_argument("--output", default="bench-scale.json")
    parser.add_argument("--size", default="512x512")
    parser.add_argument("--ranks", default="1,8,64,256,1024,3072,8192")
    parser.add_argument("--cameras", default="zoom-out,mid-zoom,zoom-in,inside")
    parser.add_argument("--check-camera", default="mid-zoom")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--check-only", action="store_true",
                        help="only part 1, the model against real MPI ranks")
    args = parser.parse_args()
    mpiexec = ["mpiexec", "--oversubscribe"] + (["--allow-run-as-root"] if os.getuid() == 0 else [])
    render = os.path.join(args.build, "bin", "hvr-render")
    scale = os.path.join(args.build, "bin", "hvr-scale")
    scene = ["--size", args.size, "--camera", args.check_camera, "--decomposition", "contiguous"]
    work = tempfile.mkdtemp()
    result = {"check": [], "model": {}}

    print("1. The model against real MPI ranks (%s, %s, one thread a rank)" %
          (args.check_camera, args.size))
    print("%-5s %-7s %-27s %s" % ("ranks", "mode", "phase", "CPU seconds per rank: MPI / virtual (ratio)"))
    counts_equal = True
    factors = {}
    for ranks in (2, 4):
        rows = []
        for mode in ("object", "image", "hybrid"):
            # Interleaved, virtual then MPI, so that the machine's other load falls on both.
            virtual_runs, mpi_runs = [], []
            for repeat in range(args.repeats):
                virtual_json = os.path.join(work, "virtual-%d.json" % ranks)
                subprocess.run([scale, "--ranks", str(ranks), "--modes", mode,
                                "--timings", virtual_json] + scene,
                               check=True, stdout=subprocess.DEVNULL)
                virtual_runs.append(json.load(open(virtual_json))["results"][0])
                mpi_json = os.path.join(work, "mpi-%d-%s.json" % (ranks, mode))
                subprocess.run(mpiexec + ["-n", str(ranks), render, "--threads", "1", "--quiet",
                                          "--mode", mode, "--output", os.path.join(work, "x.png"),
                                          "--timings", mpi_json] + scene, check=True)
                mpi_runs.append(json.load(open(mpi_json)))
            mpi = least(mpi_runs, "per_rank_cpu_seconds")
            v = least(virtual_runs, "per_rank_cpu_seconds")
            for name, values in v["per_rank_counts"].items():
                if numbers(mpi["per_rank"][name]) != numbers(values):
                    counts_equal = False
                    print("  counts differ: %s MPI %s virtual %s" % (name, mpi["per_rank"][name], values))
            for phase in PHASES:
                rows.append((mode, phase, mpi["per_rank_cpu_seconds"][phase],
                             v["per_rank_cpu_seconds"][phase]))
        judged = [m / s for _, _, measured, modelled in rows
                  for m, s in zip(measured, modelled) if m >= 0.05 and s > 0]
        factor = math.exp(sum(math.log(r) for r in judged) / len(judged)) if judged else 1.0
        factors[ranks] = factor
        worst = 0.0
        for mode, phase, measured, modelled in rows:
            cells = []
            for m, s in zip(measured, modelled):
                if m >= 0.05 and s > 0:
                    error = abs(factor * s / m - 1)
                    worst = max(worst, error)
                    cells.append("%.3f/%.3f (%+.0f %%)" % (m, factor * s, 100 * (factor * s / m - 1)))
                else:
                    cells.append("%.3f/%.3f (not judged)" % (m, factor * s))
            print("%-5d %-7s %-27s %s" % (ranks, mode, phase, "  ".join(cells)))
            result["check"].append({"ranks": ranks, "mode": mode, "phase": phase,
                                    "mpi_cpu_seconds": measured, "virtual_cpu_seconds": modelled,
                                    "calibration_factor": factor})
        print("%d ranks: calibration factor %.3f; largest difference of a judged phase after "
              "calibration %.0f %% (the bar: 25 %%)" % (ranks, factor, 100 * worst))
        result["largest_difference_%d_ranks" % ranks] = worst
    print("every per-rank count identical: %s" % ("yes" if counts_equal else "NO"))
    result["counts_identical"] = counts_equal
    result["calibration_factors"] = factors

    print("\n2. The model, 1 to 8192 ranks")
    for camera in ([] if args.check_only else args.cameras.split(",")):
        out = os.path.join(work, "scale-%s.json" % camera)
        print("camera %s" % camera)
        sys.stdout.flush()
        subprocess.run([scale, "--ranks", args.ranks, "--size", args.size, "--camera", camera,
                        "--compute-factor", "%.4f" % factors[2], "--timings", out], check=True)
        result["model"][camera] = json.load(open(out))
    json.dump(result, open(args.output + ".part", "w"), indent=1)
    os.replace(args.output + ".part", args.output)
    print("wrote %s" % args.output)


if __name__ == "__main__":
    main()
