# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""The robustness suite: every bad input, out-of-range option, unwritable output and rank's
failure ends in one clear error, with exit status != 0, the same message from every rank, no
output left behind, and no hang (every run has a timeout that fails the case).

Inputs are generated into the work folder (tests/robustness/hvrinputs.py). Each group of cases is
one ctest; each writes its rows (case -> what it gives now) to --results, from which
scripts/reliability-doc.py makes docs/reliability.md."""

import argparse
import copy
import json
import math
import os
import re
import shlex
import shutil
import signal
import struct
import subprocess
import sys

sys.dont_write_bytecode = True  # nothing written into the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hvrinputs  # noqa: E402

TIMEOUT = 60  # seconds; a run that takes longer has hung
SCENE = ["--size", "48x48", "--samples-per-ray", "40", "--quiet"]
PHASES = ["Read", "Convert", "Validate", "Budget", "Assess", "ObjectOrderSampling", "Exchange",
          "ImageOrderSampling", "Compositing", "Gather", "Write"]


class Case:
    """One run: inputs made by setup(folder) -> {name: description}, hvr-render's arguments
    (a list for every rank, or one list per rank for an MPMD job), what it must give."""

    def __init__(self, name, setup, args, message, ranks=1, mpmd=None, env=None, succeeds=False,
                 program="hvr-render", outputs=True, what=""):
        self.name, self.setup, self.args, self.message = name, setup, args, message
        self.ranks, self.mpmd, self.env, self.succeeds = ranks, mpmd, env or {}, succeeds
        self.program, self.outputs, self.what = program, outputs, what


def good(folder, name="good.vtk"):
    hvrinputs.write_vtk(os.path.join(folder, name), hvrinputs.grid())
    return name


def corrupted(change, writer="vtk"):
    """A setup writing the good grid with change(grid) applied, as in.vtk (or in.vtu)."""
    def setup(folder):
        g = copy.deepcopy(hvrinputs.grid())
        change(g)
        name = "in." + writer
        (hvrinputs.write_vtk if writer == "vtk" else hvrinputs.write_vtu)(
            os.path.join(folder, name), g)
        return name
    return setup


def set_id(cell, slot, value):
    return lambda g: g["cells"][cell][1].__setitem__(slot, value)


def input_cases():
    hexa, tet, tri = hvrinputs.HEXAHEDRON, hvrinputs.TETRA, hvrinputs.TRIANGLE
    return [
        Case("connectivity id at or above the point count", corrupted(set_id(0, 3, 99)),
             ["--input", "in.vtk"], "cell 0 refers to point id 99, but the grid has 27 points"),
        Case("negative connectivity id", corrupted(set_id(5, 2, -1)),
             ["--input", "in.vtk"], "cell 5 refers to point id -1"),
        Case("hexahedron with 4 point ids",
             corrupted(lambda g: g["cells"].__setitem__(1, (hexa, [0, 1, 4, 3]))),
             ["--input", "in.vtk"], "cell 1 is a vtkHexahedron with 4 point ids, where a "
             "vtkHexahedron has 8"),
        Case("tetrahedron with 2 point ids",
             corrupted(lambda g: g["cells"].__setitem__(2, (tet, [0, 1]))),
             ["--input", "in.vtk"], "cell 2 is a vtkTetra with 2 point ids"),
        Case("cell type HVR cannot take (triangle)",
             corrupted(lambda g: g["cells"].__setitem__(0, (tri, [0, 1, 4]))),
             ["--input", "in.vtk"], "cell 0 is a vtkTriangle, which HVR cannot volume render"),
        Case("NaN scalar", corrupted(lambda g: g["scalars"].__setitem__(7, math.nan), "vtu"),
             ["--input", "in.vtu"], "array 's' holds NaN at point 7"),
        Case("finite scalar beyond float (1e39)",
             corrupted(lambda g: g["scalars"].__setitem__(4, 1e39)),
             ["--input", "in.vtk"], "array 's' holds 1e+39 at point 4, beyond the single "
             "precision"),
        Case("point with a NaN coordinate",
             corrupted(lambda g: g["points"].__setitem__(6, (0.5, math.nan, 0.0)), "vtu"),
             ["--input", "in.vtu"], "point 6 has coordinates that are not finite"),
        Case("array missing", corrupted(lambda g: None), ["--input", "in.vtk", "--array", "t"],
             "no point or cell array named 't'; the data has: s"),
        Case("no array at all", corrupted(lambda g: g.__setitem__("name", "")),
             ["--input", "in.vtk"], "the data has no scalar array to render"),
        Case("truncated .vtu", truncated, ["--input", "in.vtu"],
             "reading 'in.vtu' failed: Error parsing input file"),
        Case("garbage .vtu", garbage, ["--input", "in.vtu"],
             "reading 'in.vtu' failed: Error parsing input file"),
        Case(".pvtu whose piece file is missing", missing_piece, ["--input", "in.pvtu"],
             "reading 'in.pvtu' failed: File for piece 1 cannot be read"),
        Case(".pvtu piece that lacks the array", piece_without_array, ["--input", "in.pvtu"],
             "reading 'in.pvtu' failed: Piece point data array s not found"),
        Case(".vtk declaring 4e9 points", declares_too_many, ["--input", "in.vtk"],
             "its header declares POINTS 4000000000, more than its"),
        Case("input file missing", lambda d: "", ["--input", "nothing.vtu"],
             "cannot read 'nothing.vtu'; check the path"),
        Case("constant field (warned, rendered)",
             corrupted(lambda g: g.__setitem__("scalars", [2.5] * len(g["scalars"]))),
             ["--input", "in.vtk"], "the scalar field is constant (2.5)", succeeds=True),
    ]


def truncated(folder):
    text = hvrinputs.vtu_text(hvrinputs.grid())
    with open(os.path.join(folder, "in.vtu"), "w") as f:
        f.write(text[:len(text) // 2])
    return "in.vtu"


def garbage(folder):
    with open(os.path.join(folder, "in.vtu"), "wb") as f:
        f.write(b"\x00\x01 this is not a VTK file \xff\xfe" * 20)
    return "in.vtu"


def missing_piece(folder):
    pieces = hvrinputs.write_pvtu(os.path.join(folder, "in.pvtu"),
                                  hvrinputs.halves(hvrinputs.grid()))
    os.remove(pieces[1])
    return "in.pvtu"


def piece_without_array(folder):
    pieces = hvrinputs.halves(hvrinputs.grid())
    pieces[1]["name"] = ""
    hvrinputs.write_pvtu(os.path.join(folder, "in.pvtu"), pieces)
    return "in.pvtu"


def bad_piece(folder):
    pieces = copy.deepcopy(hvrinputs.halves(hvrinputs.grid()))
    pieces[1]["cells"][3][1][0] = 1000
    hvrinputs.write_pvtu(os.path.join(folder, "in.pvtu"), pieces)
    return "in.pvtu"


def declares_too_many(folder):
    hvrinputs.write_vtk(os.path.join(folder, "in.vtk"), hvrinputs.grid(),
                        declared_points=4000000000)
    return "in.vtk"


def option_cases():
    base = ["--input", "good.vtk"]
    return [
        Case("samples per ray above the cap (100001)", good,
             base + ["--samples-per-ray", "100001"], "samples per ray is 100001; it must be "
             "from 1 to 100000"),
        Case("view angle above 179", good, base + ["--camera", "0,0,3,0,0,0,0,1,0,200"],
             "camera view angle is 200"),
        Case("view angle below 0.01", good, base + ["--camera", "0,0,3,0,0,0,0,1,0,0.001"],
             "camera view angle is 0.001"),
        Case("NaN camera", good, base + ["--camera", "nan,0,3,0,0,0,0,1,0"],
             "the camera's position, focal point or view up is not finite"),
        Case("Inf camera", good, base + ["--camera", "0,0,inf,0,0,0,0,1,0"],
             "the camera's position, focal point or view up is not finite"),
        Case("unit distance absurdly small (1e-300)", good, base + ["--unit-distance", "1e-300"],
             "the opacity unit distance 1e-300 is too small for the sample step"),
        Case("negative unit distance", good, base + ["--unit-distance", "-1"],
             "--unit-distance must be positive"),
        Case("image side above the cap (1073741824x1)", good,
             base + ["--size", "1073741824x1", "--samples-per-ray", "1"],
             "image size 1073741824x1 is above the largest side HVR renders, 65536"),
        Case("image above the memory limit", good,
             base + ["--size", "20000x20000", "--samples-per-ray", "1", "--memory-limit", "100"],
             "a 20000x20000 image needs about 32043 MB on rank 0 for its image and tiles, more "
             "than the memory limit (100 MB)"),
        Case("cells above what the memory limit leaves after the image", good,
             base + ["--size", "512x512", "--mode", "object", "--memory-limit", "23"],
             "rank 0's partial composites and large cells need about"),
        Case("error target of 1 or more", good, base + ["--error", "2/1"],
             "--error takes the RMSE a frame may have in colour units, above 0 and below 1"),
        Case("error target not a number", good, base + ["--error", "1/x"],
             "--error takes a number or a fraction, for example 0.004 or 1/255, not '1/x'"),
        Case("error target with exact integration", good,
             base + ["--error", "1/255", "--integration", "exact"],
             "--integration exact has no sampling error; give one of them"),
        Case("unknown option", good, base + ["--sampels-per-ray", "10"],
             "unknown option '--sampels-per-ray'"),
    ]


def output_cases(args):
    base = ["--input", "good.vtk"]
    cases = [
        Case("timings into a missing folder", good, base + ["--timings", "no/such/dir/t.json"],
             "cannot write 'no/such/dir/t.json'", outputs=False),
        Case("raw output naming a folder", folder_too(good), base + ["--output-raw", "folder"],
             "cannot write 'folder'", outputs=False),
        Case("timings naming a folder", folder_too(good), base + ["--timings", "folder"],
             "cannot write 'folder'", outputs=False),
        Case("PNG into a missing folder", good, base + ["--output", "no/such/dir/o.png"],
             "cannot write 'no/such/dir/o.png'", outputs=False),
    ]
    if args.hvr_miniapp:
        for pattern in ("img_%s.png", "img_%x_%x.png", "img_%d_%d.png"):
            cases.append(Case("hvr-miniapp --output %s" % pattern, lambda d: "",
                              ["--pipeline", "none", "--steps", "1", "--output", pattern],
                              "may hold one integer field for the step", program="hvr-miniapp",
                              outputs=False))
    return cases


def folder_too(setup):
    def made(folder):
        os.mkdir(os.path.join(folder, "folder"))
        return setup(folder)
    return made


def rank_cases():
    base = ["--input", "good.vtk", "--decomposition", "round-robin"]
    cases = [
        Case("input readable on rank 0 only (MPMD)", good, None,
             "rank 1: cannot read 'missing.vtk'; check the path", ranks=2,
             mpmd=[base, ["--input", "missing.vtk", "--decomposition", "round-robin"]]),
        Case("input unreadable on rank 0 only (MPMD)", good, None,
             "rank 0: cannot read 'missing.vtk'; check the path", ranks=2,
             mpmd=[["--input", "missing.vtk", "--decomposition", "round-robin"], base]),
        Case("different options on different ranks (MPMD)", good, None,
             "rank 1: this rank's options", ranks=2,
             mpmd=[base + ["--size", "48x48"], base + ["--size", "64x64"]]),
        Case("bad cell in one rank's piece of a .pvtu", bad_piece, ["--input", "in.pvtu"],
             "rank 1: cell 3 refers to point id 1000", ranks=2),
        Case("bad cell in a file every rank reads (3 ranks)", corrupted(set_id(7, 0, 1000)),
             ["--input", "in.vtk", "--decomposition", "contiguous"],
             "ranks 0, 1, 2 failed; rank 0: cell 7 refers to point id 1000", ranks=3),
        Case("out of memory while reading on one rank", good, base,
             "rank 1: out of memory in phase Read", ranks=2,
             env={"HVR_TEST_FAIL": "1:Read:bad_alloc"}),
        Case("out of memory in the exchange on one rank", good, base,
             "rank 2: out of memory in phase Exchange", ranks=3,
             env={"HVR_TEST_FAIL": "2:Exchange:bad_alloc"}),
        Case("every rank fails converting", good, base,
             "ranks 0, 1, 2, 3 failed; rank 0: failure injected in phase Convert", ranks=4,
             env={"HVR_TEST_FAIL": "*:Convert"}),
    ]
    for i, phase in enumerate(PHASES):
        ranks = 2 + i % 3
        failing = ranks - 1 - i % 2
        cases.append(Case("failure in phase %s on rank %d of %d" % (phase, failing, ranks), good,
                          base, "rank %d: failure injected in phase %s (HVR_TEST_FAIL)"
                          % (failing, phase), ranks=ranks,
                          env={"HVR_TEST_FAIL": "%d:%s" % (failing, phase)}))
    return cases


def read_raw(path):
    with open(path, "rb") as f:
        data = f.read()
    return struct.unpack("<%df" % (len(data) // 4), data)


def numeric_cases():
    """Fields far from zero: the same field offset by 1e7 and 1e8 renders the same image as the
    field itself (the presets follow the range), to float precision."""
    def offset(by):
        return corrupted(lambda g: g.__setitem__("scalars", [v / 3 + by for v in g["scalars"]]))
    return [Case("0..1 field offset by %g" % by, offset(by), ["--input", "in.vtk"],
                 "", succeeds=True, what=by) for by in (0.0, 1e7, 1e8)]


def run(command, env, folder):
    """Runs command in its own session so that a hang can be killed with every rank it
    started; returns (exit status, output), status None for a hang."""
    print("+ " + " ".join(shlex.quote(c) for c in command), flush=True)
    process = subprocess.Popen(command, env=env, cwd=folder, stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True, start_new_session=True)
    try:
        out, _ = process.communicate(timeout=TIMEOUT)
        return process.returncode, out
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        out, _ = process.communicate()
        return None, out


def environment(extra):
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("OMPI_", "PMIX_", "PRTE_", "OPAL_", "HVR_TEST_FAIL"))}
    env["OMPI_MCA_rmaps_base_oversubscribe"] = "1"
    if os.getuid() == 0:
        env["OMPI_ALLOW_RUN_AS_ROOT"] = "1"
        env["OMPI_ALLOW_RUN_AS_ROOT_CONFIRM"] = "1"
    env.update(extra)
    return env


def check(case, args, folder):
    """Runs one case; returns (row for the table, list of failures)."""
    os.makedirs(folder)
    case.setup(folder)
    inputs = set(os.listdir(folder))
    program = args.hvr_miniapp if case.program == "hvr-miniapp" else args.hvr_render
    outputs = ["--output", "out.png", "--output-raw", "out.raw", "--timings", "out.json"] \
        if case.outputs else []
    extra = SCENE if case.program == "hvr-render" else []

    def line(a):
        given = [x for x in a if x in ("--output", "--output-raw", "--timings")]
        return [program] + extra + a + ([] if given else outputs)
    mpiexec = shlex.split(args.mpiexec)
    if case.mpmd:
        command = mpiexec + ["-x", "HVR_TEST_FAIL"] if "HVR_TEST_FAIL" in case.env else mpiexec
        for i, a in enumerate(case.mpmd):
            command += (["-n", "1"] + line(a) + ([":"] if i + 1 < len(case.mpmd) else []))
    elif case.ranks > 1:
        command = mpiexec + ["-n", str(case.ranks)] + \
            (["-x", "HVR_TEST_FAIL"] if "HVR_TEST_FAIL" in case.env else []) + line(case.args)
    else:
        command = line(case.args)
    status, out = run(command, environment(case.env), folder)
    name = case.program
    errors = [l for l in out.splitlines() if l.startswith(name + ": error: ")]
    failures = []
    if status is None:
        failures.append("hung (no exit within %d s)" % TIMEOUT)
    elif case.succeeds:
        if status != 0:
            failures.append("exit %d where it must succeed" % status)
        if case.message and case.message not in out:
            failures.append("no '%s' in the output" % case.message)
    else:
        if status == 0:
            failures.append("exit 0 where it must fail")
        if len(errors) != case.ranks:
            failures.append("%d error lines from %d ranks" % (len(errors), case.ranks))
        if len(set(errors)) > 1:
            failures.append("the ranks' messages differ")
        if not errors or case.message not in errors[0]:
            failures.append("the message lacks '%s'" % case.message)
        left = sorted(set(os.listdir(folder)) - inputs)
        if left:
            failures.append("left behind: %s" % ", ".join(left))
        if status is not None and status < 0 or status in (134, 139):
            failures.append("crashed (status %s)" % status)
    # A warning without VTK's object address and terminal colours, so the table is the same
    # from run to run.
    warnings = [re.sub(r"\x1b\[[0-9;]*m", "", l.split("): ", 1)[-1]).strip()
                for l in out.splitlines() if "WARN|" in l]
    gives = errors[0][len(name) + 9:] if errors else \
        ("warns: " + warnings[0] if warnings else "rendered")
    row = {"case": case.name, "ranks": case.ranks, "exit": status, "gives": gives,
           "env": case.env.get("HVR_TEST_FAIL", ""), "ok": not failures}
    if failures:
        print("FAILED %s: %s\n%s" % (case.name, "; ".join(failures), out), flush=True)
    return row, failures


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--hvr-render", required=True)
    p.add_argument("--hvr-miniapp")
    p.add_argument("--mpiexec", required=True)
    p.add_argument("--workdir", required=True)
    p.add_argument("--results", required=True, help="folder for this group's table rows")
    p.add_argument("--group", required=True,
                   choices=["inputs", "options", "outputs", "ranks", "numeric"])
    args = p.parse_args()
    shutil.rmtree(args.workdir, ignore_errors=True)
    os.makedirs(args.workdir)
    cases = {"inputs": input_cases, "options": option_cases,
             "outputs": lambda: output_cases(args), "ranks": rank_cases,
             "numeric": numeric_cases}[args.group]()
    rows, failed = [], []
    for i, case in enumerate(cases):
        row, failures = check(case, args, os.path.join(args.workdir, "case%02d" % i))
        rows.append(row)
        if failures:
            failed.append("%s: %s" % (case.name, "; ".join(failures)))
    if args.group == "numeric":
        images = [read_raw(os.path.join(args.workdir, "case%02d" % i, "out.raw"))
                  for i in range(len(cases))]
        for i in range(1, len(cases)):
            error = max(abs(a - b) for a, b in zip(images[0], images[i]))
            rows[i]["gives"] = "max difference %.2g from the field at 0" % error
            if not error <= 1e-5:
                failed.append("%s: the image differs by %g from the field's own" %
                              (cases[i].name, error))
                rows[i]["ok"] = False
        brightest = max(images[0][i] for i in range(len(images[0])) if i % 4 != 3)
        rows[0]["gives"] = "the reference image (brightest channel %.2f)" % brightest
        if not brightest > 0.05:
            failed.append("the field's own image is blank: the identity would say nothing")
    os.makedirs(args.results, exist_ok=True)
    with open(os.path.join(args.results, args.group + ".json"), "w") as f:
        json.dump(rows, f, indent=1)
    for f in failed:
        print("FAILED: " + f)
    print("%d of %d cases as required" % (len(cases) - len(failed), len(cases)))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
