#!/usr/bin/python3
# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""make bench-peers: HVR beside ParaView's own unstructured-grid volume mappers.

For each data set (the built-in head, fire_ug, disk_out_ref and the graded cylinder mesh of
scripts/graded-mesh.py) the same scene is rendered by ParaView 5.11's Projected tetra, Bunyk ray
cast, Z sweep and Resample To Image (pvbatch, scripts/bench_peers_paraview.py) and by hvr-render
(one process, all threads, 1000 samples per ray), and integrated exactly by hvr-reference.

The same scene for all:
- the same tetrahedra: hvr-tetrahedra writes the cells hvr-render renders, and ParaView reads
  them, so that no renderer is measured on a different split of the hexahedra;
- the camera: focal point at the bounds' centre, looking along the scene's direction from the
  0.8 times the distance at which the bounding sphere just fits the 30 degree view angle (as
  hvr-render's mid-zoom camera: the data fills the image);
- ParaView's Cool to Warm colour map over the array's range, and the scene's opacity function
  (value, opacity, midpoint 0.5, sharpness 0), given to hvr-render and hvr-reference as a
  ParaView preset file;
- the unit distance: ParaView's default Scalar Opacity Unit Distance for the grid (the bounds'
  diagonal over the cube root of the number of cells), given to every renderer;
- the opacity convention mapped: Projected tetra, Bunyk ray cast and Z sweep read the opacity
  function as an attenuation coefficient per unit distance, HVR and Resample To Image as the
  opacity of a unit-distance segment; those three are given -ln(1 - opacity), which is the same
  optical model;
- 512x512 pixels over black: ParaView's image is then the premultiplied colour, as hvr-render's
  with a transparent background.

Times: for ParaView the median of --repeat renders after the first (the first, which builds what
the mapper keeps, is reported on its own); for HVR the median of --repeat runs' TotalSeconds (the
frame, without reading the file). Errors: RMSE and max against hvr-reference
(scripts/hvraccuracy.py, 8-bit units over the pixels the exact image shows), of the 8-bit image
every renderer shows, over --reference-pixels pixels drawn at random (the same for all). HVR
also renders at --hvr-samples samples per ray, for its time at the mappers' error. Z sweep is
skipped above --zsweep-limit tetrahedra: it takes 12 to 18 s a render on 0.1 M tetrahedra.

Writes the table to stdout and to --markdown, the figures to bench-peers.json and one strip of
images per data set to --images (peers-<scene>.png)."""

import json
import math
import os
import shlex
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hvraccuracy  # noqa: E402

MAPPERS = ["Projected tetra", "Bunyk ray cast", "Z sweep", "Resample To Image"]
# ParaView's Cool to Warm, on [0, 1], and its colour space.
COOL_TO_WARM = [0.0, 0.231373, 0.298039, 0.752941,
                0.5, 0.865003, 0.865003, 0.865003,
                1.0, 0.705882, 0.0156863, 0.14902]
COLOR_SPACE = "Diverging"
ATTENUATION_PIECES = 32


def scenes(data_dir, graded):
    """name -> label, hvr-tetrahedra input options (None: the file already is tetrahedra), the
    opacity function as (fraction of the range, opacity) pairs, and the view direction."""
    return {
        "head": dict(label="built-in head", input=[], opacity=[(0.0, 0.0), (0.45, 0.0),
                                                               (0.7, 0.15), (1.0, 0.6)],
                     forward=(0.0, -1.0, -0.3)),
        "fire": dict(label="fire_ug", input=["--input", os.path.join(data_dir, "fire_ug.vtu"),
                                             "--array", "t"],
                     opacity=[(0.0, 0.0), (0.3, 0.05), (1.0, 0.5)], forward=(0.3, 1.0, -0.5)),
        "disk": dict(label="disk_out_ref", input=[
            "--input", os.path.join(data_dir, "disk_out_ref.ex2"), "--array", "Temp"],
                     opacity=[(0.0, 0.0), (0.25, 0.05), (1.0, 0.4)], forward=(1.0, 0.6, -0.4)),
        "graded": dict(label="graded cylinder mesh", file=graded,
                       opacity=[(0.0, 0.5), (0.3, 0.1), (0.55, 0.004), (1.0, 0.05)],
                       forward=(0.35, 0.6, -1.0), zoom=1.0),
    }


def run(command, env=None, timeout=None):
    try:
        done = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              text=True, env=env, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None
    if done.returncode != 0:
        raise SystemExit("bench-peers: failed (exit %d): %s\n%s"
                         % (done.returncode, " ".join(shlex.quote(c) for c in command),
                            done.stdout[-4000:]))
    return done.stdout


def grid_figures(path):
    """Bounds, number of cells, the scalar array's name and range of a .vtu."""
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    scalars = grid.GetPointData().GetScalars() or grid.GetPointData().GetArray(0)
    values = numpy_support.vtk_to_numpy(scalars)
    return {"bounds": list(grid.GetBounds()), "cells": grid.GetNumberOfCells(),
            "array": scalars.GetName(), "range": [float(values.min()), float(values.max())]}


def make_scene(name, spec, figures, args, work):
    """The scene every renderer is given, and the same as hvr-render options."""
    b = figures["bounds"]
    low, high = figures["range"]
    sides = [b[1] - b[0], b[3] - b[2], b[5] - b[4]]
    diagonal = math.sqrt(sum(s * s for s in sides))
    centre = [0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])]
    angle = 30.0
    # As hvr-render's mid-zoom camera: the data fills the image.
    distance = spec.get("zoom", 0.8) * 0.5 * diagonal / math.sin(math.radians(0.5 * angle))
    length = math.sqrt(sum(f * f for f in spec["forward"]))
    forward = [f / length for f in spec["forward"]]
    camera = {"position": [c - distance * f for c, f in zip(centre, forward)],
              "focal_point": centre, "view_up": [0.0, 0.0, 1.0], "view_angle": angle}
    rgb = []
    for i in range(0, len(COOL_TO_WARM), 4):
        rgb += [low + COOL_TO_WARM[i] * (high - low)] + COOL_TO_WARM[i + 1:i + 4]
    points = []
    for fraction, alpha in spec["opacity"]:
        points += [low + fraction * (high - low), alpha, 0.5, 0.0]
    # ParaView's Projected tetra, Bunyk ray cast and Z sweep take the opacity function as an
    # attenuation coefficient: a segment of length d lets exp(-a d / unit) through. HVR, its
    # reference and Resample To Image (vtkVolumeProperty's meaning) let (1 - a)^(d / unit)
    # through. The same optical model for these three mappers is a = -ln(1 - opacity), given
    # at 32 points per segment of the opacity function so that it follows the curve.
    attenuation = []
    pairs = [(points[i], points[i + 1]) for i in range(0, len(points), 4)]
    for (x0, a0), (x1, a1) in zip(pairs[:-1], pairs[1:]):
        for k in range(ATTENUATION_PIECES):
            t = k / ATTENUATION_PIECES
            attenuation += [x0 + t * (x1 - x0), -math.log1p(-(a0 + t * (a1 - a0))), 0.5, 0.0]
    attenuation += [pairs[-1][0], -math.log1p(-pairs[-1][1]), 0.5, 0.0]
    scene = {"name": name, "input": figures["path"], "array": figures["array"],
             "size": [args.width, args.height], "camera": camera, "color_space": COLOR_SPACE,
             "rgb_points": rgb, "opacity_points": points, "attenuation_points": attenuation,
             "unit_distance": diagonal / figures["cells"] ** (1.0 / 3.0),
             "repeat": args.repeat}
    scene_path = os.path.join(work, name + "-scene.json")
    with open(scene_path, "w") as f:
        json.dump(scene, f, indent=1)
    preset = os.path.join(work, name + "-preset.json")
    with open(preset, "w") as f:
        json.dump([{"Name": "bench-peers " + name, "ColorSpace": COLOR_SPACE,
                    "RGBPoints": rgb, "Points": points}], f, indent=1)
    cam = camera["position"] + camera["focal_point"] + camera["view_up"] + [angle]
    options = ["--input", figures["path"], "--array", figures["array"], "--tf", preset,
               "--camera", ",".join("%.17g" % v for v in cam),
               "--unit-distance", "%.17g" % scene["unit_distance"],
               "--size", "%dx%d" % (args.width, args.height), "--background", "0,0,0,0"]
    return scene, scene_path, options


def quantized(image):
    """The 8-bit image a screen shows (and a PNG holds) of a float one."""
    import numpy as np
    return np.round(np.clip(image, 0.0, 1.0) * 255.0) / 255.0


def measure_hvr(args, options, work, name):
    raw = os.path.join(work, name + "-hvr.raw")
    timings = os.path.join(work, name + "-hvr.json")
    seconds, walls = [], []
    for _ in range(args.repeat):
        start = time.monotonic()
        run([args.render, "--quiet", "--output", os.path.join(work, name + "-hvr.png"),
             "--output-raw", raw, "--timings", timings] + options)
        walls.append(time.monotonic() - start)
        with open(timings) as f:
            data = json.load(f)
        seconds.append(max(data["per_rank"]["TotalSeconds"]))
    return raw, {"seconds": statistics.median(seconds), "all_seconds": seconds,
                 "wall_seconds": statistics.median(walls),
                 "samples": sum(data["per_rank"]["Samples"]),
                 "threshold": data["threshold"]}


def measure_paraview(args, scene_path, mapper, work, name):
    prefix = os.path.join(work, "%s-%s" % (name, mapper.replace(" ", "-")))
    env = dict(os.environ)
    env["LD_PRELOAD"] = ":".join(p for p in (env.get("LD_PRELOAD", ""), args.xmlfix) if p)
    start = time.monotonic()
    out = run([args.pvbatch, args.paraview_script, scene_path, mapper, prefix], env=env,
              timeout=args.timeout)
    wall = time.monotonic() - start
    if out is None:
        return None, {"skipped": "pvbatch took more than %d s" % args.timeout}
    with open(prefix + ".json") as f:
        data = json.load(f)
    return prefix + ".raw", {"seconds": statistics.median(data["seconds"]),
                             "all_seconds": data["seconds"],
                             "first_seconds": data["first_seconds"], "wall_seconds": wall}


def measure(args, work):
    results = {}
    for name, spec in scenes(args.data_dir, args.graded).items():
        if args.scenes and name not in args.scenes:
            continue
        print("== %s" % spec["label"], flush=True)
        if "file" in spec:
            path = spec["file"]
        else:
            path = os.path.join(work, name + ".vtu")
            run([args.tetrahedra, "--quiet", "--write", path] + spec["input"])
        figures = grid_figures(path)
        figures["path"] = path
        scene, scene_path, options = make_scene(name, spec, figures, args, work)
        entry = {"label": spec["label"], "tetrahedra": figures["cells"],
                 "array": figures["array"], "range": figures["range"],
                 "unit_distance": scene["unit_distance"], "camera": scene["camera"],
                 "opacity_points": scene["opacity_points"], "renderers": {}}
        print("   %d tetrahedra, array %s, unit distance %.4g"
              % (figures["cells"], figures["array"], scene["unit_distance"]), flush=True)

        exact_raw = os.path.join(work, name + "-exact.raw")
        start = time.monotonic()
        entry["reference_log"] = run([args.reference, "--output-raw", exact_raw, "--pixels",
                                      str(args.reference_pixels)] + options).strip()
        entry["reference_wall_seconds"] = time.monotonic() - start
        exact = hvraccuracy.read_rgba(exact_raw, args.width, args.height)
        images = {}
        entry["load_average_before"] = os.getloadavg()[0]

        def score(label, raw, timing):
            image = quantized(hvraccuracy.read_rgba(raw, args.width, args.height))
            timing.update(hvraccuracy.errors(image, exact))
            images[label] = image
            entry["renderers"][label] = timing
            print("   %-18s %7.3f s   RMSE %6.3f   max %6.1f" % (label, timing["seconds"],
                                                                 timing["rmse"], timing["max"]),
                  flush=True)

        raw, timing = measure_hvr(args, options, work, name)
        score("HVR", raw, timing)
        sweep = []
        for samples in args.hvr_samples:
            raw, timing = measure_hvr(args, options + ["--samples-per-ray", str(samples)],
                                      work, name)
            timing.update(hvraccuracy.errors(
                quantized(hvraccuracy.read_rgba(raw, args.width, args.height)), exact))
            timing["samples_per_ray"] = samples
            sweep.append(timing)
            print("   HVR at %5d samples per ray: %7.3f s   RMSE %6.3f" % (
                samples, timing["seconds"], timing["rmse"]), flush=True)
        entry["hvr_samples_sweep"] = sweep
        for mapper in args.mappers:
            if mapper == "Z sweep" and figures["cells"] > args.zsweep_limit:
                entry["renderers"][mapper] = {
                    "skipped": "above %d tetrahedra" % args.zsweep_limit}
                print("   %-18s skipped: above %d tetrahedra" % (mapper, args.zsweep_limit),
                      flush=True)
                continue
            raw, timing = measure_paraview(args, scene_path, mapper, work, name)
            if raw is None:
                entry["renderers"][mapper] = timing
                print("   %-18s skipped: %s" % (mapper, timing["skipped"]), flush=True)
                continue
            score(mapper, raw, timing)
        entry["load_average_after"] = os.getloadavg()[0]
        hvr = entry["renderers"]["HVR"]["seconds"]
        for label, timing in entry["renderers"].items():
            if "seconds" in timing:
                timing["hvr_speedup"] = timing["seconds"] / hvr
        # HVR at the same or lower error: the fastest of its sample counts whose error stays
        # below the most accurate ParaView mapper's.
        best = min(t["rmse"] for label, t in entry["renderers"].items()
                   if label != "HVR" and "rmse" in t)
        below = [t for t in sweep + [entry["renderers"]["HVR"]] if t["rmse"] < best]
        if below:
            matched = dict(min(below, key=lambda t: t["seconds"]))
            matched.setdefault("samples_per_ray", 1000)
            matched["below_rmse"] = best
            entry["hvr_matched"] = matched
            for label, timing in entry["renderers"].items():
                if "seconds" in timing and label != "HVR":
                    timing["matched_speedup"] = timing["seconds"] / matched["seconds"]
            print("   HVR below the best mapper's RMSE %.2f: %d samples per ray, %.3f s"
                  % (best, matched["samples_per_ray"], matched["seconds"]), flush=True)
        results[name] = entry
        draw_strip(args, name, entry, images)
    return results


def draw_strip(args, name, entry, images):
    """HVR's image and each mapper's side by side, with time and error."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    labels = ["HVR"] + list(args.mappers)
    fig, axes = plt.subplots(1, len(labels), figsize=(2.6 * len(labels), 3.0))
    for ax, label in zip(axes, labels):
        ax.set_xticks([])
        ax.set_yticks([])
        if label not in images:
            ax.set_facecolor("black")
            ax.set_title("%s\n%s" % (label, entry["renderers"][label]["skipped"]), fontsize=8)
            continue
        ax.imshow(np.clip(np.nan_to_num(images[label][..., :3]), 0, 1), origin="lower")
        r = entry["renderers"][label]
        ax.set_title("%s: %.2f s\nRMSE %.2f / 255" % (label, r["seconds"], r["rmse"]),
                     fontsize=8)
    fig.suptitle("%s, %.2f M tetrahedra, %dx%d" % (entry["label"], entry["tetrahedra"] / 1e6,
                                                 args.width, args.height), fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 0.9))
    path = os.path.join(args.images, "peers-%s.png" % name)
    fig.savefig(path, dpi=100, facecolor="white")
    plt.close(fig)
    print("   wrote %s" % path, flush=True)


def table(results, mappers, markdown):
    """One row a scene: each renderer's time and RMSE; HVR at 1000 samples per ray and at the
    fewest samples whose RMSE is below every mapper's; each mapper's time over HVR's."""
    columns = ["HVR", "HVR, below the mappers' error"] + list(mappers)
    rows = []
    for name, entry in results.items():
        cells = []
        matched = entry.get("hvr_matched")
        for c in columns:
            r = matched if c.startswith("HVR,") else entry["renderers"].get(c)
            if r is None:
                cells.append("-")
            elif "skipped" in r:
                cells.append("skipped (%s)" % r["skipped"])
            elif c.startswith("HVR"):
                cells.append("%.2f s, RMSE %.2f%s" % (
                    r["seconds"], r["rmse"],
                    " (%d samples per ray)" % r["samples_per_ray"] if c != "HVR" else ""))
            else:
                cells.append("%.2f s (%.1f×%s), RMSE %.2f" % (
                    r["seconds"], r["hvr_speedup"],
                    ", %.1f×" % r["matched_speedup"] if "matched_speedup" in r else "",
                    r["rmse"]))
        rows.append((name, entry, cells))
    lines = []
    if markdown:
        lines.append("| scene | tetrahedra | " + " | ".join(columns) + " |")
        lines.append("|---|---|" + "---|" * len(columns))
        for name, entry, cells in rows:
            lines.append("| %s | %.2f M | %s |" % (entry["label"], entry["tetrahedra"] / 1e6,
                                                   " | ".join(cells)))
    else:
        for name, entry, cells in rows:
            lines.append("%s, %d tetrahedra" % (entry["label"], entry["tetrahedra"]))
            for c, cell in zip(columns, cells):
                lines.append("   %-32s %s" % (c, cell))
    return "\n".join(lines)


def main():
    root = hvraccuracy.SOURCE_ROOT
    p = hvraccuracy.benchmark_parser(__doc__)
    p.add_argument("--data-dir", help="default: HVR_DATA_DIR of the build's CMakeCache.txt")
    p.add_argument("--graded", help="the graded mesh (default: graded-cylinder.vtu in the data "
                   "folder, made by scripts/graded-mesh.py)")
    p.add_argument("--size", default="512x512")
    p.add_argument("--repeat", type=int, default=3, help="timed renders, median")
    p.add_argument("--scenes", nargs="*", help="head, fire, disk, graded (default: all)")
    p.add_argument("--mappers", nargs="*", default=MAPPERS)
    p.add_argument("--zsweep-limit", type=int, default=150000,
                   help="Z sweep is skipped above this many tetrahedra")
    p.add_argument("--hvr-samples", type=int, nargs="*", default=[500, 250, 100],
                   help="HVR's other samples per ray, for its time at a given error")
    p.add_argument("--reference-pixels", type=int, default=32768,
                   help="pixels hvr-reference integrates, at random (the errors are over them)")
    p.add_argument("--timeout", type=int, default=600, help="seconds a pvbatch run may take")
    p.add_argument("--pvbatch", default=shutil.which("pvbatch") or "pvbatch")
    p.add_argument("--output", default="bench-peers.json")
    p.add_argument("--markdown", help="also write the table as markdown to this file")
    p.add_argument("--images", default=os.path.join(root, "docs", "images"))
    p.add_argument("--work", help="keep the images and grids in this folder (default: a "
                   "temporary one, removed)")
    args = p.parse_args()
    if "DISPLAY" not in os.environ:
        # pvbatch's render view needs an X display: run under a virtual one.
        xvfb = shutil.which("xvfb-run")
        if not xvfb:
            raise SystemExit("bench-peers: no DISPLAY and no xvfb-run; install xvfb "
                             "(scripts/install-deps.sh)")
        os.execv(xvfb, [xvfb, "-a", "-s", "-screen 0 1280x1024x24", sys.executable,
                        os.path.abspath(__file__)] + sys.argv[1:])
    args.width, args.height = (int(v) for v in args.size.split("x"))
    if not args.data_dir:
        args.data_dir = hvraccuracy.build_data_dir(args.build)
    if not args.graded:
        args.graded = os.path.join(args.data_dir, "graded-cylinder.vtu")
    bin_dir = os.path.join(args.build, "bin")
    args.render = os.path.join(bin_dir, "hvr-render")
    args.reference = os.path.join(bin_dir, "hvr-reference")
    args.tetrahedra = os.path.join(bin_dir, "hvr-tetrahedra")
    args.xmlfix = os.path.join(args.build, "lib", "libhvrXMLReparseFix.so")
    args.paraview_script = os.path.join(root, "scripts", "bench_peers_paraview.py")
    os.makedirs(args.images, exist_ok=True)
    start = time.monotonic()
    if args.work:
        os.makedirs(args.work, exist_ok=True)
        results = measure(args, args.work)
    else:
        with tempfile.TemporaryDirectory(prefix="hvr-bench-peers-") as work:
            results = measure(args, work)
    elapsed = time.monotonic() - start
    print()
    print(table(results, args.mappers, markdown=False))
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write(table(results, args.mappers, markdown=True) + "\n")
    with open(args.output + ".part", "w") as f:
        json.dump({"date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
                   "size": args.size, "repeat": args.repeat, "seconds_taken": elapsed,
                   "time": "ParaView: median of repeat renders after the first (pvbatch 5.11); "
                           "HVR: median of repeat runs' TotalSeconds (hvr-render, one process, "
                           "all threads, 1000 samples per ray)",
                   "error_units": "1/255, RGB of the 8-bit images, pixels whose exact alpha "
                                  "> 1e-3, against hvr-reference",
                   "scenes": results}, f, indent=1)
    os.replace(args.output + ".part", args.output)
    print("\nwrote %s in %.0f s" % (args.output, elapsed))


if __name__ == "__main__":
    main()
