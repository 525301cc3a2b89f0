#!/usr/bin/python3
# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""The study's quick mode runs end to end (hvr-scale, real mpiexec runs, plots), and every number
in its write-up's tables is one it measured: each table cell is checked against the run's JSON,
and each hybrid / min(object, image) ratio against the three totals it is made of."""
import argparse
import importlib.util
import json
import os
import subprocess
import sys


def tables(markdown):
    """{heading: [rows]} of the markdown's tables, rows as lists of cells."""
    found, heading, rows = {}, None, None
    for line in markdown.splitlines():
        if line.startswith("#"):
            heading = line.lstrip("#").strip()
            rows = None
        elif line.startswith("|"):
            cells = [c.strip() for c in line.strip("|").split("|")]
            if rows is None:
                rows = found.setdefault(heading, [])
            elif not set("".join(cells)) <= set("-"):
                rows.append(cells)
        else:
            rows = None
    return found


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", required=True)
    parser.add_argument("--data-dir", required=True)
    parser.add_argument("--script", required=True)
    parser.add_argument("--workdir", required=True)
    args = parser.parse_args()
    os.makedirs(args.workdir, exist_ok=True)
    spec = importlib.util.spec_from_file_location("study", args.script)
    study_module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(study_module)
    doc = os.path.join(args.workdir, "study.md")
    data = os.path.join(args.workdir, "study.json")
    subprocess.run([sys.executable, args.script, "--quick", "--build", args.build, "--data-dir",
                    args.data_dir, "--json", data, "--doc", doc, "--images", args.workdir],
                   check=True, timeout=600)
    study = json.load(open(data))
    found = tables(open(doc).read())
    seconds, pick = study_module.seconds, study_module.pick
    n = study["plan"]["base_ranks"]
    checked = 0

    # Table 2: every phase, the total and the imbalance of every camera and mode.
    rows = found["Camera position (the paper's Table 2)"]
    assert len(rows) == 12, rows
    names = [k for k, _ in study_module.PHASES] + ["TotalSeconds"]
    for row in rows:
        camera, mode = row[0], {"OO": "object", "HB": "hybrid", "IO": "image"}[row[1]]
        r = pick(study["base"], camera, n, mode)
        for cell, name in zip(row[2:2 + len(names)], names):
            assert cell == seconds(r["slowest"][name]), (row, name)
            checked += 1
        assert row[2 + len(names)] == "%.2f" % r["load_imbalance"], row
        checked += 1

    # Tables 3 to 6: the totals and their ratio.
    for camera in study_module.CAMERAS:
        rows = found[camera]
        assert len(rows) == len(study["datasets"]), (camera, rows)
        for row in rows:
            results = study["datasets_rows"][row[0]]
            values = [pick(results, camera, n, m)["slowest"]["TotalSeconds"]
                      for m in ("object", "hybrid", "image")]
            assert row[1:4] == [seconds(v) for v in values], row
            assert row[4] == "%.2f" % (values[1] / min(values[0], values[2])), row
            checked += 4

    # The scaling table: every camera and rank count.
    rows = found["Rank count (the paper's Section 6.2), modelled"]
    assert len(rows) == 4 * len(study["plan"]["ranks"]), rows
    for row in rows:
        camera, ranks = row[0], int(row[1])
        values = [pick(study["scaling"], camera, ranks, m)["slowest"]["TotalSeconds"]
                  for m in ("object", "hybrid", "image")]
        assert row[2:5] == [seconds(v) for v in values], row
        checked += 3

    # Equal tiles against work-sized ones: each total and imbalance as measured.
    rows = found["Image tiles sized by work against equal tiles, modelled"]
    assert len(rows) > 0, rows
    for row in rows:
        camera, ranks = row[0], int(row[1])
        for i, m in enumerate(("object", "hybrid", "image")):
            e, w = (pick(study["scaling"], camera, ranks, m, t) for t in ("equal", "work"))
            assert row[2 + 4 * i:6 + 4 * i] == [
                seconds(e["slowest"]["TotalSeconds"]), seconds(w["slowest"]["TotalSeconds"]),
                "%.2f" % e["load_imbalance"], "%.2f" % w["load_imbalance"]], row
            checked += 4

    # The real runs: each one's total as measured.
    rows = found["Real MPI ranks beside the model"]
    assert len(rows) == len(study["real"]) > 0, rows
    for row, real in zip(rows, study["real"]):
        assert row[3] == seconds(real["real_total"]) and row[4] == seconds(real["modelled_total"])
        checked += 2

    # The plots exist and are PNGs.
    for what in ("time", "imbalance"):
        with open(os.path.join(args.workdir, "study-quick-%s.png" % what), "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    print("every one of %d table cells holds the value the run measured" % checked)


if __name__ == "__main__":
    main()
