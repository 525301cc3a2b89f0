#!/usr/bin/python3
# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""make study: the paper's study (its section 5) reproduced with the scale model, and written up.

Every figure comes from a run made here: `hvr-scale` (virtual ranks, one thread a rank, the
exchange and the gather priced by the network model of the paper's machine) for the modelled
rank counts, and `mpiexec -n N hvr-render --threads 1` for the real ones. The script writes the
measurements to study.json and the write-up, tables and plots to docs/study.md and
docs/images/study-*.png. The paper's own figures (its Tables 2 to 8) stand beside ours.

--quick renders a small version of every scene (for the test of the write-up). Each part's
elapsed time is printed, kept in study.json ("elapsed") and given in the write-up.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

MODES = ("object", "image", "hybrid")
SHORT = {"object": "OO", "image": "IO", "hybrid": "HB"}
CAMERAS = ("zoom-out", "mid-zoom", "zoom-in", "inside")
TFS = ("almost-transparent", "light", "middle", "dense", "nearly-opaque")
PHASES = [("AssessSeconds", "assess"), ("ObjectOrderSamplingSeconds", "object-order sampling"),
          ("PartialCompositeSeconds", "partial composites"), ("ExchangeSeconds", "exchange"),
          ("ImageOrderSamplingSeconds", "image-order sampling"),
          ("CompositingSeconds", "compositing"), ("GatherSeconds", "gather")]

# The paper's figures: 256 Edison nodes, 12 threads each, 1024^2, 1000 samples per ray, middle
# transfer function unless the table varies it. Table 2: exchange, sampling, total and load
# imbalance per camera; Tables 3 to 6: totals per data set and camera; Table 7: totals per image
# size at zoom-in; Table 8: totals per transfer function at zoom-in. (OO, HB, IO) order as printed.
PAPER_TABLE2 = {
    "zoom-out": {"exchange": (0.043, 0.043, 0.054), "sampling": (0.179, 0.179, 0.38),
                 "total": (0.23, 0.23, 0.461), "imbalance": (1.31, 1.31, 1.531)},
    "mid-zoom": {"exchange": (0.054, 0.069, 0.097), "sampling": (0.375, 0.44, 0.023),
                 "total": (0.440, 0.521, 0.164), "imbalance": (1.258, 1.167, 1.228)},
    "zoom-in": {"exchange": (0.057, 0.013, 0.013), "sampling": (0.86, 0.089, 0.089),
                "total": (0.927, 0.141, 0.141), "imbalance": (1.44, 1.08, 1.08)},
    "inside": {"exchange": (0.47, 0.18, 0.18), "sampling": (4.65, 0.11, 0.11),
               "total": (5.12, 0.32, 0.32), "imbalance": (2.59, 1.10, 1.10)},
}
PAPER_DATASETS = {  # camera -> data set -> (OO, HB, IO)
    "zoom-out": {"Enzo-1M": (0.23, 0.23, 0.461), "Enzo-10M": (0.257, 0.251, 0.568),
                 "Enzo-80M": (0.275, 0.275, 1.508), "Enzo-1B": (0.777, 0.773, 12.575),
                 "Ice-6M": (0.246, 0.247, 0.487), "Ice-1B": (0.795, 0.792, 12.799)},
    "mid-zoom": {"Enzo-1M": (0.440, 0.521, 0.164), "Enzo-10M": (0.443, 0.457, 0.330),
                 "Enzo-80M": (0.450, 0.425, 1.07), "Enzo-1B": (0.875, 0.888, 9.947),
                 "Ice-6M": (0.530, 0.413, 0.290), "Ice-1B": (1.055, 0.891, 9.610)},
    "zoom-in": {"Enzo-1M": (0.927, 0.141, 0.141), "Enzo-10M": (0.661, 0.457, 0.314),
                "Enzo-80M": (0.529, 0.529, 0.601), "Enzo-1B": (0.921, 0.922, 2.741),
                "Ice-6M": (1.095, 0.300, 0.302), "Ice-1B": (0.940, 0.936, 2.831)},
    "inside": {"Enzo-1M": (5.12, 0.32, 0.32), "Enzo-10M": (6.71, 0.73, 0.75),
               "Enzo-80M": (5.19, 0.98, 1.85), "Enzo-1B": (7.80, 1.27, 2.98),
               "Ice-6M": (6.47, 0.652, 0.651), "Ice-1B": (9.083, 1.301, 3.056)},
}
PAPER_SIZES = {"100x100": (0.017, 0.066, 0.066), "200x200": (0.063, 0.101, 0.101),
               "500x500": (0.091, 0.124, 0.124), "1024x1024": (0.927, 0.141, 0.141)}
PAPER_TFS = {"almost-transparent": (0.885, 0.098, 0.10), "light": (0.915, 0.129, 0.128),
             "middle": (0.927, 0.141, 0.141), "dense": (0.934, 0.151, 0.152),
             "nearly-opaque": (0.938, 0.155, 0.155)}


def plan(quick):
    """The study's scenes: data sets (name -> hvr-scale input options, the paper's data set in
    that role), sizes, rank counts."""
    if quick:
        head = ["--mri-stride", "15"]
        datasets = {"Head-S": (head, "Enzo-1M"), "Head-8S": (head + ["--refine", "1"], "Enzo-10M"),
                    "Fire": (["--input", "FIRE", "--array", "t"], "Ice-6M")}
        return {"datasets": datasets, "base": "Head-S", "size": "64x64", "scaling_size": "32x32",
                "sizes": ["32x32", "64x64"], "samples": "100", "ranks": [1, 8, 64],
                "base_ranks": 64, "real_ranks": [1, 2], "real_size": "64x64", "repeats": 1,
                "scaling_repeats": 1, "dataset_repeats": 1}
    head = ["--mri-stride", "6"]
    fire = ["--input", "FIRE", "--array", "t"]
    datasets = {"Head-1M": (head, "Enzo-1M"), "Head-8M": (head + ["--refine", "1"], "Enzo-10M"),
                "Head-62M": (head + ["--refine", "2"], "Enzo-80M"),
                "Fire-1M": (fire + ["--refine", "1"], "Ice-6M"),
                "Fire-8M": (fire + ["--refine", "2"], None)}
    return {"datasets": datasets, "base": "Head-1M", "size": "1024x1024",
            "scaling_size": "512x512",
            "sizes": ["256x256", "512x512", "1024x1024"], "samples": "1000",
            "ranks": [1, 8, 64, 256, 1024, 3072, 8192], "base_ranks": 3072,
            "real_ranks": [1, 2, 4], "real_size": "512x512", "repeats": 1,
            "scaling_repeats": 2, "dataset_repeats": 2}


class Runner:
    def __init__(self, args, work, repeats):
        self.args, self.work, self.repeats = args, work, repeats
        self.scale = os.path.join(args.build, "bin", "hvr-scale")
        self.render = os.path.join(args.build, "bin", "hvr-render")
        self.fire = os.path.join(args.data_dir, "fire_ug.vtu")
        self.count = 0

    def options(self, dataset_options):
        return [self.fire if o == "FIRE" else o for o in dataset_options]

    def scale_run(self, dataset_options, cameras, ranks, size, samples, tf="middle",
                  tiles="work", repeats=None):
        """hvr-scale over tilings x cameras x ranks x modes; returns its result rows. repeats:
        the renders of each scene it keeps the fastest of (default the plan's)."""
        self.count += 1
        out = os.path.join(self.work, "scale-%d.json" % self.count)
        command = [self.scale] + self.options(dataset_options) + [
            "--cameras", ",".join(cameras), "--ranks", ",".join(str(r) for r in ranks),
            "--size", size, "--samples-per-ray", samples, "--tf", tf,
            "--tiles", tiles, "--repeats", str(repeats or self.repeats), "--timings", out]
        print("  " + " ".join(command[1:]))
        sys.stdout.flush()
        subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
        result = json.load(open(out))
        return result["results"], result["model"]

    def real_run(self, dataset_options, camera, ranks, size, samples, mode):
        """mpiexec -n ranks hvr-render, one thread a rank; returns its timings JSON."""
        self.count += 1
        out = os.path.join(self.work, "real-%d.json" % self.count)
        mpiexec = ["mpiexec", "--oversubscribe"] + (
            ["--allow-run-as-root"] if os.getuid() == 0 else [])
        subprocess.run(mpiexec + ["-n", str(ranks), self.render, "--threads", "1", "--quiet"] +
                       self.options(dataset_options) +
                       ["--camera", camera, "--size", size, "--samples-per-ray", samples,
                        "--mode", mode, "--output", os.path.join(self.work, "real.png"),
                        "--timings", out], check=True)
        return json.load(open(out))


def pick(rows, camera, ranks, mode, tiles="work"):
    """The row of one scene; tiles: work-sized (the default) or equal image tiles."""
    for r in rows:
        if (r["camera"] == camera and r["ranks"] == ranks and r["mode"] == mode
                and r.get("tiles", "work") == tiles):
            return r
    raise KeyError((camera, ranks, mode, tiles))


def seconds(v):
    return "%.3f s" % v if v >= 0.01 else "%.4f s" % v


def renders(repeats):
    """What a time is taken from, for --repeats."""
    return "one render" if repeats == 1 else "the fastest of %d renders" % repeats


def ratio_text(values):
    """hybrid / min(object, image) of (OO, HB, IO)."""
    oo, hb, io = values
    return hb / min(oo, io)


class Sections:
    """The elapsed time of each part of the study, printed as each part ends."""

    def __init__(self):
        self.start = self.last = time.monotonic()
        self.elapsed = {}

    def end(self, name):
        now = time.monotonic()
        self.elapsed[name] = now - self.last
        self.last = now
        print("  (%s: %.0f s)" % (name, self.elapsed[name]))
        sys.stdout.flush()

    def total(self):
        return dict(self.elapsed, total=time.monotonic() - self.start)


def equal_tile_ranks(ranks):
    """The rank counts at which the study compares equal tiles with work-sized ones: 256 and more,
    and the largest (the tables' and the findings' rank counts)."""
    return [r for r in ranks if r >= 256 or r == ranks[-1]]


def source_commit():
    """The commit of the sources the study ran from, or None outside a git checkout."""
    done = subprocess.run(["git", "rev-parse", "--short", "HEAD"], stdout=subprocess.PIPE,
                          stderr=subprocess.DEVNULL, text=True,
                          cwd=os.path.dirname(os.path.abspath(__file__)))
    return done.stdout.strip() if done.returncode == 0 else None


def run(args):
    p = plan(args.quick)
    sections = Sections()
    work = tempfile.mkdtemp()
    runner = Runner(args, work, p["repeats"])
    study = {"plan": {k: v for k, v in p.items() if k != "datasets"},
             "datasets": {name: {"options": o, "paper_role": role}
                          for name, (o, role) in p["datasets"].items()},
             "commit": source_commit()}
    base_options = p["datasets"][p["base"]][0]

    print("scaling: %s at %s, every camera, ranks %s" % (p["base"], p["scaling_size"], p["ranks"]))
    study["scaling"], model = runner.scale_run(base_options, CAMERAS, p["ranks"],
                                               p["scaling_size"], p["samples"],
                                               repeats=p["scaling_repeats"])
    study["model"] = model
    sections.end("scaling")
    print("equal tiles at ranks %s" % equal_tile_ranks(p["ranks"]))
    equal, _ = runner.scale_run(base_options, CAMERAS, equal_tile_ranks(p["ranks"]),
                                p["scaling_size"], p["samples"], tiles="equal",
                                repeats=p["scaling_repeats"])
    study["scaling"] += equal
    sections.end("equal tiles")

    print("data sets at %d ranks" % p["base_ranks"])
    # Frames of a few ms at 3072 ranks: the data-set tables keep the fastest of several renders,
    # so that one render's noise does not decide a ratio near 1.1.
    dataset_repeats = p.get("dataset_repeats", p["repeats"])
    rows, _ = runner.scale_run(base_options, CAMERAS, [p["base_ranks"]], p["size"], p["samples"],
                               repeats=dataset_repeats)
    study["base"] = rows
    study["datasets_rows"] = {}
    for name, (options, role) in p["datasets"].items():
        if name == p["base"]:
            study["datasets_rows"][name] = [r for r in rows if r["ranks"] == p["base_ranks"]]
            continue
        study["datasets_rows"][name], _ = runner.scale_run(
            options, CAMERAS, [p["base_ranks"]], p["size"], p["samples"],
            repeats=dataset_repeats)
        sections.end("data set " + name)

    print("image sizes, zoom-in")
    study["sizes_rows"] = {}
    for size in p["sizes"]:
        if size == p["size"]:
            study["sizes_rows"][size] = [r for r in rows if r["ranks"] == p["base_ranks"]
                                         and r["camera"] == "zoom-in"]
            continue
        study["sizes_rows"][size], _ = runner.scale_run(
            base_options, ["zoom-in"], [p["base_ranks"]], size, p["samples"],
            repeats=dataset_repeats)
    sections.end("image sizes")

    print("transfer functions, zoom-in")
    study["tfs_rows"] = {}
    for tf in TFS:
        if tf == "middle":
            study["tfs_rows"][tf] = [r for r in rows if r["ranks"] == p["base_ranks"]
                                     and r["camera"] == "zoom-in"]
            continue
        study["tfs_rows"][tf], _ = runner.scale_run(
            base_options, ["zoom-in"], [p["base_ranks"]], p["size"], p["samples"], tf)
    sections.end("transfer functions")

    print("real MPI ranks %s at %s, one thread a rank, and the model at the same counts" %
          (p["real_ranks"], p["real_size"]))
    study["real"] = []
    modelled_small, _ = runner.scale_run(base_options, CAMERAS, p["real_ranks"], p["real_size"],
                                         p["samples"])
    for camera in CAMERAS:
        for ranks in p["real_ranks"]:
            for mode in MODES:
                real = runner.real_run(base_options, camera, ranks, p["real_size"],
                                       p["samples"], mode)
                modelled = pick(modelled_small, camera, ranks, mode)
                study["real"].append({
                    "camera": camera, "ranks": ranks, "mode": mode,
                    "real_total": max(real["per_rank"]["TotalSeconds"]),
                    "real_imbalance": real["load_imbalance"]["TotalSeconds"],
                    "modelled_total": modelled["slowest"]["TotalSeconds"],
                    "modelled_imbalance": modelled["load_imbalance"]})
    sections.end("real ranks")
    study["elapsed"] = sections.total()
    return study


def write_plots(study, images, prefix):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    files = []
    ranks = study["plan"]["ranks"]
    for what, key, label in (("time", None, "slowest rank's total (s)"),
                             ("imbalance", "load_imbalance", "load imbalance")):
        fig, axes = plt.subplots(1, 4, figsize=(16, 3.8), sharey=(what == "imbalance"))
        for ax, camera in zip(axes, CAMERAS):
            for mode, style in zip(MODES, ("o-", "s-", "^-")):
                ys = [pick(study["scaling"], camera, n, mode) for n in ranks]
                ys = [r["slowest"]["TotalSeconds"] if key is None else r[key] for r in ys]
                ax.plot(ranks, ys, style, label=SHORT[mode])
            ax.set_xscale("log", base=2)
            ax.set_yscale("log")  # imbalances from 1 to 100 and more share the axes
            ax.set_title(camera)
            ax.set_xlabel("ranks (modelled)")
            ax.grid(True, which="both", alpha=0.3)
        axes[0].set_ylabel(label)
        axes[0].legend()
        fig.tight_layout()
        path = os.path.join(images, "%s-%s.png" % (prefix, what))
        fig.savefig(path, dpi=80)
        plt.close(fig)
        files.append(path)
    return files


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def totals(rows, camera, ranks):
    """(OO, HB, IO) slowest totals, the paper's column order."""
    return tuple(pick(rows, camera, ranks, m)["slowest"]["TotalSeconds"]
                 for m in ("object", "hybrid", "image"))


def write_doc(study, path, images_dir, prefix, command):
    p = study["plan"]
    n = p["base_ranks"]
    base = p["base"]
    plots = write_plots(study, images_dir, prefix)
    rel = [os.path.relpath(f, os.path.dirname(path)) for f in plots]
    model = study["model"]
    out = []
    out.append("# The paper's study, reproduced\n")
    out.append("Generated by `%s` from its own runs; do not edit by hand. Every figure below was "
               "measured by that run on this 2-core machine, in one process with the scale "
               "model (`hvr-scale`, virtual ranks) or with real MPI processes "
               "(`mpiexec -n N hvr-render --threads 1`).\n" % command)
    if study.get("commit"):
        out.append("It ran from the sources at commit `%s`.\n" % study["commit"])
    if "elapsed" in study:
        e = study["elapsed"]
        out.append("The run took %.0f minutes (%s).\n" % (e["total"] / 60, ", ".join(
            "%s %.0f s" % (k, v) for k, v in e.items() if k != "total")))
    out.append("## How the paper's machine is modelled\n")
    out.append("- **Ranks.** A modelled rank is one core: each virtual rank runs every phase on "
               "the real kernels with one thread, as many ranks at once as the machine has cores "
               "(`--concurrent-ranks`), and its compute is the thread CPU time of that phase: "
               "in the rank series %s of each scene, in the camera, data-set and image-size "
               "tables %s, in the transfer-function table %s (but for its middle row, the camera "
               "table's zoom-in) "
               "(`--repeats`: other work on the machine only ever adds time). The paper's 256 "
               "nodes of 12 cores are %d ranks, %d a node (`--ranks-per-node`)." % (
                   renders(p.get("scaling_repeats", p["repeats"])),
                   renders(p.get("dataset_repeats", p["repeats"])), renders(p["repeats"]), n,
                   model["ranks_per_node"]))
    out.append("- **Network.** The exchange is priced from every message the virtual ranks "
               "sent (bytes, source, destination), the gather from each step of its binomial "
               "tree: latency %.2g s a message, "
               "%.3g B/s for one rank's traffic, %.3g B/s through a node's interface, %.3g B/s "
               "between ranks of one node. Source: %s." % (
                   model["latency"], model["link_bandwidth"], model["injection_bandwidth"],
                   model["shared_memory_bandwidth"], model["source"]))
    out.append("- **What it leaves out:** the topology (no link but a node's interface is "
               "shared), receives waiting for their senders, overlap of compute and "
               "communication, memory-bandwidth contention within a node, and the speed of "
               "Edison's cores against this machine's. `make bench-scale` checks the compute "
               "against real MPI ranks at 2 and 4 ranks (identical counts; each rank's phases "
               "within 25 %).")
    out.append("- **The paper ran threads, we run ranks.** Its Section 6.1 used one MPI task a "
               "node with 12 threads; here each core is a rank, so a modelled run has 12 times "
               "the ranks, tiles and messages of the paper's at the same cores.\n")
    out.append("Data sets (the role each plays in the paper's study):\n")
    for name, d in study["datasets"].items():
        tets = pick(study["datasets_rows"][name], "mid-zoom", n, "hybrid")
        out.append("- **%s** (%s): `hvr-scale %s`" % (
            name, d["paper_role"] or "no counterpart", " ".join(
                "fire_ug.vtu" if o == "FIRE" else o for o in d["options"])))
    out.append("\nThe size series refines the same head: each tetrahedron into 8 through its "
               "edge midpoints, the field interpolated linearly (`--refine`, "
               "`examples/hvrRefine.h`), so the image is the same and only the cells shrink. "
               "fire_ug plays the paper's Ice.\n")
    out.append("Scenes: %s pixels, %s samples per ray, the middle transfer function, %d modelled "
               "ranks, contiguous decomposition (each rank reads C/N cells, paper 3.2.1), hybrid "
               "with the threshold chosen for each frame (each choice is in the run's JSON), "
               "unless a table varies one of them.\n" % (
                   p["size"], p["samples"], n))

    # Table 2.
    out.append("## Camera position (the paper's Table 2)\n")
    out.append("The slowest rank's time in each phase, the slowest rank's total and the load "
               "imbalance T_slowest / mean(T), for %s at %d ranks. The paper's figures are for "
               "Enzo-1M on 256 nodes.\n" % (base, n))
    rows = []
    for camera in CAMERAS:
        for mode in ("object", "hybrid", "image"):
            r = pick(study["base"], camera, n, mode)
            s = r["slowest"]
            i = ("object", "hybrid", "image").index(mode)
            paper = PAPER_TABLE2[camera]
            rows.append([camera, SHORT[mode]] + [seconds(s[k]) for k, _ in PHASES] +
                        [seconds(s["TotalSeconds"]), "%.2f" % r["load_imbalance"],
                         seconds(paper["total"][i]), "%.2f" % paper["imbalance"][i]])
    out.append(table(["camera", "mode"] + [label for _, label in PHASES] +
                     ["total", "imbalance", "paper total", "paper imbalance"], rows))

    # Tables 3 to 6.
    out.append("\n## Data set (the paper's Tables 3 to 6)\n")
    out.append("Slowest-rank totals at %d ranks; HB / min(OO, IO) is the hybrid's cost against "
               "the better fixed mode (1 = as fast as the better one).\n" % n)
    for camera in CAMERAS:
        out.append("### %s\n" % camera)
        rows = []
        for name, d in study["datasets"].items():
            ours = totals(study["datasets_rows"][name], camera, n)
            role = d["paper_role"]
            paper = PAPER_DATASETS[camera].get(role) if role else None
            rows.append([name] + [seconds(v) for v in ours] + ["%.2f" % ratio_text(ours)] +
                        ([role] + [seconds(v) for v in paper] + ["%.2f" % ratio_text(paper)]
                         if paper else ["-"] * 5))
        out.append(table(["data set", "OO", "HB", "IO", "HB / min", "paper's", "paper OO",
                          "paper HB", "paper IO", "paper HB / min"], rows) + "\n")

    # Tables 7 and 8.
    out.append("## Image size (the paper's Table 7), zoom-in\n")
    rows = []
    for size in p["sizes"]:
        ours = totals(study["sizes_rows"][size], "zoom-in", n)
        rows.append([size] + [seconds(v) for v in ours] + ["%.2f" % ratio_text(ours)])
    out.append(table(["size", "OO", "HB", "IO", "HB / min"], rows))
    out.append("\nThe paper's, for Enzo-1M: " + "; ".join(
        "%s: %s" % (k, " / ".join(seconds(x) for x in v)) for k, v in PAPER_SIZES.items()) +
        " (OO / HB / IO).\n")
    out.append("## Transfer function (the paper's Table 8), zoom-in\n")
    rows = []
    for tf in TFS:
        ours = totals(study["tfs_rows"][tf], "zoom-in", n)
        paper = PAPER_TFS[tf]
        rows.append([tf] + [seconds(v) for v in ours] + ["%.2f" % ratio_text(ours)] +
                    [seconds(v) for v in paper] + ["%.2f" % ratio_text(paper)])
    out.append(table(["transfer function", "OO", "HB", "IO", "HB / min", "paper OO", "paper HB",
                      "paper IO", "paper HB / min"], rows))

    # Scaling.
    out.append("\n## Rank count (the paper's Section 6.2), modelled\n")
    out.append("%s at %s, every camera, %s modelled ranks: the slowest rank's total, then the "
               "load imbalance.\n" % (base, p["scaling_size"],
                                      ", ".join(str(r) for r in p["ranks"])))
    for f in rel:
        out.append("![%s](%s)\n" % (os.path.basename(f), f))
    rows = []
    for camera in CAMERAS:
        for ranks in p["ranks"]:
            ours = totals(study["scaling"], camera, ranks)
            imb = tuple(pick(study["scaling"], camera, ranks, m)["load_imbalance"]
                        for m in ("object", "hybrid", "image"))
            rows.append([camera, ranks] + [seconds(v) for v in ours] +
                        ["%.2f" % v for v in imb] + ["%.2f" % ratio_text(ours)])
    out.append(table(["camera", "ranks", "OO", "HB", "IO", "OO imbalance", "HB imbalance",
                      "IO imbalance", "HB / min"], rows))

    # Equal tiles against work-sized ones.
    out.append("\n## Image tiles sized by work against equal tiles, modelled\n")
    out.append("The same runs with the paper's equal tiles (`--tiles equal`): the slowest rank's "
               "total and the load imbalance with equal tiles, then with tiles sized by each "
               "frame's estimated work (the default, the table above). \"HB imbalance before "
               "the gather\" leaves out the last phase, which falls mostly on rank 0: it "
               "receives the whole image.\n")
    rows = []
    for camera in CAMERAS:
        for ranks in equal_tile_ranks(p["ranks"]):
            cells = [camera, ranks]
            for m in ("object", "hybrid", "image"):
                e, w = (pick(study["scaling"], camera, ranks, m, t) for t in ("equal", "work"))
                cells += [seconds(e["slowest"]["TotalSeconds"]),
                          seconds(w["slowest"]["TotalSeconds"]),
                          "%.2f" % e["load_imbalance"], "%.2f" % w["load_imbalance"]]
            w = pick(study["scaling"], camera, ranks, "hybrid")
            cells.append("%.2f" % w.get("load_imbalance_before_gather", w["load_imbalance"]))
            rows.append(cells)
    header = ["camera", "ranks"]
    for m in ("OO", "HB", "IO"):
        header += ["%s equal" % m, "%s work" % m, "%s imbalance equal" % m,
                   "%s imbalance work" % m]
    out.append(table(header + ["HB imbalance before the gather"], rows))

    # Real runs.
    out.append("\n## Real MPI ranks beside the model\n")
    out.append("%s at %s, one thread a rank. With more ranks than this machine's 2 cores the "
               "real ranks share cores, and their wall times include time-slicing.\n" % (
                   base, p["real_size"]))
    rows = [[r["camera"], r["ranks"], SHORT[r["mode"]], seconds(r["real_total"]),
             seconds(r["modelled_total"]), "%.2f" % r["real_imbalance"],
             "%.2f" % r["modelled_imbalance"]] for r in study["real"]]
    out.append(table(["camera", "ranks", "mode", "real total", "modelled total",
                      "real imbalance", "modelled imbalance"], rows))

    # Findings, computed.
    out.append("\n## What the runs say\n")
    scenes = []
    for camera in CAMERAS:
        for name in study["datasets"]:
            scenes.append(("%s, %s" % (name, camera), totals(study["datasets_rows"][name],
                                                              camera, n)))
        for ranks in equal_tile_ranks(p["ranks"]):
            scenes.append(("%s at %s, %s, %d ranks" % (base, p["scaling_size"], camera, ranks),
                           totals(study["scaling"], camera, ranks)))
    within = [s for s, v in scenes if ratio_text(v) <= 1.1]
    worst = max(scenes, key=lambda s: ratio_text(s[1]))
    out.append("- The hybrid is within 10 %% of the better fixed mode in %d of %d scenes "
               "(the issue's goal: all). The worst is %s, at %.2f times the better one." % (
                   len(within), len(scenes), worst[0], ratio_text(worst[1])))
    imbalanced = []
    for camera in CAMERAS:
        for ranks in p["ranks"]:
            if ranks < 256:
                continue
            oo = pick(study["scaling"], camera, ranks, "object")["load_imbalance"]
            hb = pick(study["scaling"], camera, ranks, "hybrid")["load_imbalance"]
            if oo >= 2:
                imbalanced.append((camera, ranks, oo, hb))
    if imbalanced:
        good = [x for x in imbalanced if x[3] <= 1.2]
        out.append("- Where object order's load imbalance is 2 or more at 256 ranks and more "
                   "(%d scenes), the hybrid's is at most 1.2 in %d (the issue's goal: all); "
                   "its largest there is %.2f." % (len(imbalanced), len(good),
                                                    max(x[3] for x in imbalanced)))
        before = [pick(study["scaling"], c, n_, "hybrid").get("load_imbalance_before_gather")
                  for c, n_, _, _ in imbalanced]
        if all(b is not None for b in before):
            out.append("- Leaving out the gather (rank 0 receives the whole image), the hybrid's "
                       "imbalance is at most 1.2 in %d of those %d scenes; its largest is %.2f."
                       % (sum(b <= 1.2 for b in before), len(before), max(before)))
    paper_ratios = [ratio_text(v) for c in CAMERAS for v in PAPER_DATASETS[c].values()]
    out.append("- In the paper's Tables 3 to 6 the hybrid is at most %.2f times the better "
               "fixed mode (Enzo-1M at mid-zoom)." % max(paper_ratios))
    out.append("")
    out.append(open(os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                 "study-discussion.md")).read())
    with open(path + ".part", "w") as f:
        f.write("\n".join(out) + "\n")
    os.replace(path + ".part", path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default="build")
    parser.add_argument("--data-dir", default=".cache/data")
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--json", default="study.json")
    parser.add_argument("--doc", default="docs/study.md")
    parser.add_argument("--images", default="docs/images")
    parser.add_argument("--from-json", help="write the doc from an earlier run's JSON")
    parser.add_argument("--commit", help="with --from-json: the commit that run's sources were "
                        "at, where its JSON does not say")
    args = parser.parse_args()
    if args.from_json:
        study = json.load(open(args.from_json))
        study.setdefault("commit", args.commit)
    else:
        study = run(args)
        with open(args.json + ".part", "w") as f:
            json.dump(study, f, indent=1)
        os.replace(args.json + ".part", args.json)
    command = "make study" + (" (quick)" if args.quick else "")
    write_doc(study, args.doc, args.images, "study-quick" if args.quick else "study", command)
    print("wrote %s" % (args.doc if args.from_json else "%s, %s" % (args.json, args.doc)))


if __name__ == "__main__":
    main()
