#!/usr/bin/python3
# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""make bench-accuracy: what accuracy costs in time.

For the built-in head, fire_ug and the closed-form cube (hvr-reference --case colour-ramp), at
256x256 with a transparent background: hvr-render at each samples-per-ray count against the exact
image, with RMSE, max error and PSNR (8-bit units over the visible pixels, scripts/hvraccuracy.py)
and the render time, and for a few error targets (hvr-render --error) the samples per ray
chosen, the estimated and the measured error and the time with the pilot renders. The exact image is hvr-reference (the transfer function by its definition)
for the head and fire, and the closed form for the cube; the table's share of the error
(hvr-reference --through-table against hvr-reference) and, for the cube, the reference's own
error against the closed form are rows of their own.

The time is TotalSeconds from hvr-render --timings, one process on all cores (the TBB device):
the render itself, without reading the file. It is the median of --repeat runs; "relative" is
that over the time at the default, 1000 samples per ray.

Writes the table to stdout (and as markdown with --markdown), the figures to bench-accuracy.json,
and the plot and the difference images to --images."""

import json
import os
import shlex
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hvraccuracy  # noqa: E402

SAMPLES = [25, 50, 100, 250, 500, 1000, 2000, 5000, 10000, 20000]
DEFAULT_SAMPLES = 1000
# The exact integration mode (issue 10, section 1) is tried with these options. Until hvr-render
# accepts them, its row is skipped and the table says so.
EXACT_MODE = ["--integration", "exact"]
DIFFERENCE_SAMPLES = [100, 1000]
# hvr-render --error: the target, the estimate it chose by, the error measured, and the time of
# the frame and of its pilot renders (worklets/hvr/ErrorEstimate.h).
ERROR_TARGETS = ["1/255", "0.1/255", "0.01/255"]


def run(command, check=True):
    done = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if check and done.returncode != 0:
        raise SystemExit("bench-accuracy: failed (exit %d): %s\n%s"
                         % (done.returncode, " ".join(shlex.quote(c) for c in command),
                            done.stdout))
    return done


def scenes(args, work):
    """name -> (hvr-render scene options, how to make the exact image, its label)."""
    cube = os.path.join(work, "colour-ramp")
    out = run([args.reference, "--case", "colour-ramp", "--write-case", cube]).stdout
    unit = out.split("--unit-distance")[1].split()[0]
    fire = os.path.join(args.data_dir, "fire_ug.vtu")
    return {
        "head": ([], [], "built-in head (1.66 M tetrahedra, --tf middle)"),
        "fire": (["--input", fire, "--array", "t"], ["--input", fire, "--array", "t"],
                 "fire_ug (0.13 M tetrahedra, array t, --tf middle)"),
        "cube": (["--input", cube + ".vtu", "--array", "f", "--tf", cube + ".json",
                  "--unit-distance", unit], ["--case", "colour-ramp"],
                 "closed-form cube (colour-ramp, 3072 tetrahedra)"),
    }


def render(args, scene, samples, raw, png, extra=()):
    """hvr-render once per repeat; returns the median TotalSeconds and wall seconds, or None
    when hvr-render rejects the options (extra)."""
    seconds, walls = [], []
    timings = raw + ".json"
    for _ in range(args.repeat):
        command = [args.render, "--quiet", "--size", args.size, "--background", "0,0,0,0",
                   "--samples-per-ray", str(samples), "--output", png, "--output-raw", raw,
                   "--timings", timings] + list(extra) + scene
        if args.threads:
            command += ["--threads", str(args.threads)]
        start = time.monotonic()
        done = run(command, check=not extra)
        walls.append(time.monotonic() - start)
        if done.returncode != 0:
            return None, done.stdout.strip().splitlines()[-1] if done.stdout.strip() else ""
        with open(timings) as f:
            seconds.append(max(json.load(f)["per_rank"]["TotalSeconds"]))
    return {"seconds": statistics.median(seconds), "wall_seconds": statistics.median(walls)}, ""


def reference_image(args, options, raw, extra=()):
    command = [args.reference, "--size", args.size, "--background", "0,0,0,0",
               "--output-raw", raw] + list(extra) + options
    if args.threads:
        command += ["--threads", str(args.threads)]
    start = time.monotonic()
    out = run(command).stdout.strip()
    return out, time.monotonic() - start


def measure(args, work):
    width, height = (int(v) for v in args.size.split("x"))
    results = {}
    for name, (scene, exact_options, label) in scenes(args, work).items():
        if args.scenes and name not in args.scenes:
            continue
        print("== %s" % label, flush=True)
        entry = {"label": label, "rows": []}
        exact_raw = os.path.join(work, name + "-exact.raw")
        if name == "cube":
            reference_image(args, exact_options + ["--closed-form"], exact_raw)
            integrated_raw = os.path.join(work, name + "-reference.raw")
            out, wall = reference_image(args, exact_options, integrated_raw)
            e = hvraccuracy.errors(hvraccuracy.read_rgba(integrated_raw, width, height),
                                   hvraccuracy.read_rgba(exact_raw, width, height))
            entry["reference_against_closed_form"] = e
            entry["exact"] = "closed form"
        else:
            out, wall = reference_image(args, exact_options, exact_raw)
            entry["exact"] = "hvr-reference"
        entry["reference_log"] = out
        entry["reference_wall_seconds"] = wall
        print("   " + out, flush=True)
        exact = hvraccuracy.read_rgba(exact_raw, width, height)
        table_raw = os.path.join(work, name + "-table.raw")
        out, _ = reference_image(args, exact_options, table_raw, ["--through-table"])
        entry["table_share"] = hvraccuracy.errors(
            hvraccuracy.read_rgba(table_raw, width, height), exact)
        print("   table alone (hvr-reference --through-table): RMSE %.3g, max %.3g"
              % (entry["table_share"]["rmse"], entry["table_share"]["max"]), flush=True)
        entry["error_targets"] = error_targets(args, name, scene, work, exact, width, height)
        if args.error_targets_only:
            results[name] = entry
            continue
        images = {}
        for n in SAMPLES:
            raw = os.path.join(work, "%s-%d.raw" % (name, n))
            timing, _ = render(args, scene, n, raw, os.path.join(work, "%s-%d.png" % (name, n)))
            image = hvraccuracy.read_rgba(raw, width, height)
            if n in DIFFERENCE_SAMPLES:
                images[n] = image
            row = dict(samples_per_ray=n, **timing, **hvraccuracy.errors(image, exact))
            entry["rows"].append(row)
            print("   %5d samples per ray: RMSE %.4g, max %.4g, PSNR %.1f dB, %.3f s"
                  % (n, row["rmse"], row["max"], row["psnr"], row["seconds"]), flush=True)
        default = next(r for r in entry["rows"] if r["samples_per_ray"] == DEFAULT_SAMPLES)
        for r in entry["rows"]:
            r["relative_time"] = r["seconds"] / default["seconds"]

        # EXACT MODE: the row for hvr-render --integration exact (issue 10, section 1). It is
        # measured as soon as hvr-render accepts the option; until then it is skipped, saying so.
        raw = os.path.join(work, "%s-exact-mode.raw" % name)
        timing, message = render(args, scene, DEFAULT_SAMPLES, raw,
                                 os.path.join(work, "%s-exact-mode.png" % name), EXACT_MODE)
        if timing is None:
            entry["exact_mode"] = {"skipped": "hvr-render rejects %s: %s"
                                   % (" ".join(EXACT_MODE), message)}
            print("   exact mode: skipped, %s" % entry["exact_mode"]["skipped"], flush=True)
        else:
            row = dict(**timing, **hvraccuracy.errors(
                hvraccuracy.read_rgba(raw, width, height), exact))
            row["relative_time"] = row["seconds"] / default["seconds"]
            entry["exact_mode"] = row
            print("   exact mode: RMSE %.4g, max %.4g, %.3f s"
                  % (row["rmse"], row["max"], row["seconds"]), flush=True)
        results[name] = entry
        draw_differences(args, name, label, exact, images)
    return results


def error_targets(args, name, scene, work, exact, width, height):
    """A row per ERROR_TARGETS: what hvr-render --error chose and estimated, what it measured."""
    rows = []
    for target in ERROR_TARGETS:
        raw = os.path.join(work, "%s-error.raw" % name)
        timing, _ = render(args, scene, DEFAULT_SAMPLES, raw,
                           os.path.join(work, "%s-error.png" % name), ["--error", target])
        with open(raw + ".json") as f:
            t = json.load(f)
        row = dict(target=target, target_rmse=255.0 * t["error_target"],
                   estimated_rmse=255.0 * t["estimated_error"], integration=t["integration"],
                   samples_per_ray=t["samples_per_ray"], pilots=t["error_estimate_pilots"],
                   pilot_seconds=t["error_estimate_seconds"], **timing,
                   **hvraccuracy.errors(hvraccuracy.read_rgba(raw, width, height), exact))
        rows.append(row)
        print("   --error %s: %s, %s samples per ray, estimated RMSE %.4g, measured %.4g, "
              "frame %.3f s + %d pilots %.3f s"
              % (target, row["integration"], row["samples_per_ray"], row["estimated_rmse"],
                 row["rmse"], row["seconds"], row["pilots"], row["pilot_seconds"]), flush=True)
    return rows


def error_target_table(results):
    lines = ["| scene | --error | chosen | estimated RMSE | measured RMSE | measured / target "
             "| frame (s) | pilots | pilots (s) |", "|---|---|---|---|---|---|---|---|---|"]
    for name, entry in results.items():
        for r in entry.get("error_targets", []):
            chosen = ("exact" if r["integration"] == "exact"
                      else "%d samples per ray" % r["samples_per_ray"])
            lines.append("| %s | %s | %s | %.3g | %.3g | %.2f | %.3f | %d | %.3f |"
                         % (name, r["target"], chosen, r["estimated_rmse"], r["rmse"],
                            r["rmse"] / r["target_rmse"], r["seconds"], r["pilots"],
                            r["pilot_seconds"]))
    return "\n".join(lines)


def draw_differences(args, name, label, exact, images):
    """The exact image beside the per-pixel error (the largest of R, G, B, in 1/255) at the
    difference sample counts, on one logarithmic colour scale from 1e-3 of a step to the largest
    error, so that the small errors show beside the large ones."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.colors
    import matplotlib.pyplot as plt
    import numpy as np

    count = 1 + len(images)
    fig, axes = plt.subplots(1, count, figsize=(3.3 * count, 3.6), constrained_layout=True)
    rgb = np.clip(np.nan_to_num(exact[..., :3]), 0, 1)
    axes[0].imshow(rgb, origin="lower")
    axes[0].set_title("exact", fontsize=10)
    mask = hvraccuracy.visible(exact)
    errors = {}
    for n, image in images.items():
        errors[n] = 255.0 * np.abs(image[..., :3] - exact[..., :3]).max(axis=2)
        errors[n][~mask] = 0.0
    low = 1e-3
    top = max(low * 10, max(float(e.max()) for e in errors.values()))
    norm = matplotlib.colors.LogNorm(vmin=low, vmax=top, clip=True)
    for ax, n in zip(axes[1:], sorted(errors)):
        shown = ax.imshow(np.maximum(errors[n], low), origin="lower", cmap="magma", norm=norm)
        ax.set_title("|error| at %d samples per ray\n(1/255, max %.3g)" % (n, errors[n].max()),
                     fontsize=10)
    fig.colorbar(shown, ax=list(axes[1:]), shrink=0.8)
    for ax in axes:
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle(label, fontsize=11)
    path = os.path.join(args.images, "accuracy-difference-%s.png" % name)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    print("   wrote %s" % path, flush=True)


def draw_plot(args, results):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.6), constrained_layout=True)
    for (name, entry), colour in zip(results.items(), ["C0", "C1", "C2"]):
        rows = entry["rows"]
        t = [r["seconds"] for r in rows]
        ax.loglog(t, [r["rmse"] for r in rows], "o-", color=colour, label=name + " RMSE")
        ax.loglog(t, [r["max"] for r in rows], "^--", color=colour, alpha=0.6,
                  label=name + " max")
        for r in rows:
            if r["samples_per_ray"] in (25, 100, 1000, 20000):
                ax.annotate(str(r["samples_per_ray"]), (r["seconds"], r["rmse"]),
                            textcoords="offset points", xytext=(4, -10), fontsize=7,
                            color=colour)
        if "rmse" in entry.get("exact_mode", {}):
            m = entry["exact_mode"]
            ax.loglog([m["seconds"]], [m["rmse"]], "*", color=colour, markersize=12,
                      label=name + " exact mode")
    ax.axhline(1.0, color="grey", lw=0.8, ls=":")
    ax.text(ax.get_xlim()[1], 1.08, "one 8-bit step ", color="grey", fontsize=8, ha="right")
    ax.set_xlabel("render time, TotalSeconds (s), %s, one process" % args.size)
    ax.set_ylabel("error against the exact image (1/255)")
    ax.set_title("Error against time; labels: samples per ray")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=3, loc="lower left")
    path = os.path.join(args.images, "accuracy-error-vs-time.png")
    fig.savefig(path, dpi=90)
    plt.close(fig)
    print("wrote %s" % path)


def table(results, markdown):
    lines = []
    if markdown:
        lines.append("| scene | samples per ray | RMSE | max | PSNR (dB) | time (s) | relative |")
        lines.append("|---|---|---|---|---|---|---|")
    else:
        lines.append("%-6s %8s %10s %10s %9s %9s %9s" % ("scene", "samples", "RMSE", "max",
                                                        "PSNR dB", "time s", "relative"))
    for name, entry in results.items():
        rows = [(str(r["samples_per_ray"]), r) for r in entry["rows"]]
        rows.append(("table alone", dict(entry["table_share"], seconds=None)))
        if "reference_against_closed_form" in entry:
            rows.append(("hvr-reference",
                         dict(entry["reference_against_closed_form"], seconds=None)))
        m = entry.get("exact_mode", {})
        rows.append(("exact mode", m if "rmse" in m else None))
        for label, r in rows:
            if r is None:
                cells = ["skipped: no --integration exact in hvr-render yet", "", "", "", ""]
            else:
                cells = ["%.3g" % r["rmse"], "%.3g" % r["max"], "%.1f" % r["psnr"],
                         "%.3f" % r["seconds"] if r.get("seconds") is not None else "-",
                         "%.2f" % r["relative_time"] if "relative_time" in r else "-"]
            if markdown:
                lines.append("| %s | %s | %s |" % (name, label, " | ".join(cells)))
            else:
                lines.append("%-6s %8s %s" % (name, label[:8] if label[0].isdigit() else label,
                                               " ".join("%9s" % c for c in cells)))
    return "\n".join(lines)


def main():
    root = hvraccuracy.SOURCE_ROOT
    p = hvraccuracy.benchmark_parser(__doc__)
    p.add_argument("--data-dir", help="default: HVR_DATA_DIR of the build's CMakeCache.txt")
    p.add_argument("--size", default="256x256")
    p.add_argument("--threads", type=int, default=0, help="0: all cores")
    p.add_argument("--repeat", type=int, default=3, help="renders per point, median time")
    p.add_argument("--scenes", nargs="*", help="head, fire, cube (default: all)")
    p.add_argument("--output", default="bench-accuracy.json")
    p.add_argument("--images", default=os.path.join(root, "docs", "images"))
    p.add_argument("--markdown", action="store_true", help="also print the table as markdown")
    p.add_argument("--error-targets-only", action="store_true",
                   help="only the error-target rows (no sample sweep, plot or images)")
    args = p.parse_args()
    if not args.data_dir:
        args.data_dir = hvraccuracy.build_data_dir(args.build)
    args.render = os.path.join(args.build, "bin", "hvr-render")
    args.reference = os.path.join(args.build, "bin", "hvr-reference")
    os.makedirs(args.images, exist_ok=True)
    start = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="hvr-bench-accuracy-") as work:
        results = measure(args, work)
    if not args.error_targets_only:
        draw_plot(args, results)
        print()
        print(table(results, markdown=False))
    print()
    print(error_target_table(results))
    if args.markdown and not args.error_targets_only:
        print()
        print(table(results, markdown=True))
    with open(args.output + ".part", "w") as f:
        json.dump({"date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
                   "size": args.size, "threads": args.threads, "repeat": args.repeat,
                   "time": "TotalSeconds of hvr-render --timings, one process, median of repeat",
                   "error_units": "1/255, RGB of pixels whose exact alpha > 1e-3",
                   "scenes": results}, f, indent=1)
    os.replace(args.output + ".part", args.output)
    print("\nwrote %s in %.0f s" % (args.output, time.monotonic() - start))


if __name__ == "__main__":
    main()
