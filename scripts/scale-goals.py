#!/usr/bin/python3
# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""The threshold's goals (issue 8, section 6) from hvr-scale's JSON: for each tiling, camera and
rank count, hybrid's total over min(object order, image order) (goal <= 1.1) and each mode's load
imbalance (goal <= 1.2 at 256 ranks and more where object order's is >= 2), and the same without
the gather (before_gather). With two files, the second's figures beside the first's.

usage: scale-goals.py BEFORE.json [AFTER.json]"""
import json
import sys


def table(path):
    rows = {}
    for r in json.load(open(path))["results"]:
        rows[(r["tiles"], r["camera"], r["ranks"], r["mode"])] = r
    out = {}
    for (tiles, camera, ranks, mode) in rows:
        if mode != "hybrid":
            continue
        get = lambda m: rows.get((tiles, camera, ranks, m))
        o, i, h = get("object"), get("image"), get("hybrid")
        if not (o and i and h):
            continue
        t = lambda r: r["slowest"]["TotalSeconds"]
        out[(tiles, camera, ranks)] = {
            "ratio": t(h) / min(t(o), t(i)),
            "imbalance": [r["load_imbalance"] for r in (o, i, h)],
            "before_gather": [r["load_imbalance_before_gather"] for r in (o, i, h)],
            "threshold": h["threshold"],
        }
    return out


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    tables = [table(p) for p in sys.argv[1:]]
    header = "hyb/min  LI obj  LI img  LI hyb  (before gather: obj img hyb)  threshold"
    print("%-5s %-9s %6s  " % ("tiles", "camera", "ranks") +
          "  |  ".join([header] * len(tables)))
    missed = [0] * len(tables)
    for key in tables[0]:
        cells = []
        for n, t in enumerate(tables):
            v = t.get(key)
            if v is None:
                cells.append("-")
                continue
            goal = v["ratio"] <= 1.1 and (
                key[2] < 256 or v["imbalance"][0] < 2 or v["imbalance"][2] <= 1.2)
            missed[n] += not goal
            cells.append("%6.3f%s %6.2f  %6.2f  %6.2f  (%5.2f %5.2f %5.2f)  %9s" % (
                v["ratio"], " " if goal else "*", *v["imbalance"], *v["before_gather"],
                "inf" if v["threshold"] is None else "%g" % v["threshold"]))
        print("%-5s %-9s %6d  " % key + "  |  ".join(cells))
    print("* misses a goal; scenes missing: " + ", ".join(
        "%d of %d" % (m, len(t)) for m, t in zip(missed, tables)))


if __name__ == "__main__":
    main()
