# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""pvbatch on N ranks: the plugin loads, examples/pvbatch/hvr_render.py renders real data through
ParaView's reader, RedistributeDataSet and ParaView's own colour map and opacity proxies, and
its image equals hvr-render's (one process, VTK reader, the preset read from JSON); the ranks'
samples add up to the one-process count. Bad input (a vector array) fails with the filter's
message on every rank and writes nothing."""

import os

import hvrtest


def main():
    p = hvrtest.parser(__doc__)
    p.add_argument("--pvbatch", required=True)
    p.add_argument("--ranks", type=int, required=True)
    args = hvrtest.setup(p.parse_args())
    preset = hvrtest.write_test_preset(os.path.join(args.workdir, "preset.json"))
    disk = os.path.join(args.data_dir, "disk_out_ref.ex2")
    fire = os.path.join(args.data_dir, "fire_ug.vtu")
    cases = [dict(input=disk, array="Temp", mode="hybrid", threshold=64, tf=preset)]
    if args.ranks > 1:
        cases += [dict(input=disk, array="Temp", mode="image", tf="dense"),
                  dict(input=disk, array="Temp", mode="object", tf=preset),
                  dict(input=fire, array="t", mode="hybrid", threshold=8, tf="middle")]
    script = os.path.join(args.examples, "pvbatch", "hvr_render.py")
    for i, case in enumerate(cases):
        # Off: N ranks must give the one process's image and samples, and with termination each
        # rank would stop on its own cells (within 1e-4 of it, as ctest -R EarlyRay asserts).
        case.update(size=(120, 90), samples_per_ray=250, early_termination="off")
        name = "case%d_%s" % (i, case["mode"])
        expected, reference = hvrtest.cli_reference(args, case, name + "_cli")
        raw = os.path.join(args.workdir, name + "_pvbatch.raw")
        timings = os.path.join(args.workdir, name + "_pvbatch.json")
        hvrtest.run(hvrtest.mpiexec(args, args.ranks, [args.pvbatch, script]) +
                    hvrtest.settings_options(case) +
                    ["--plugin", args.plugin, "--output", raw[:-4] + ".png", "--output-raw", raw,
                     "--timings", timings, "--quiet"], hvrtest.environment(args))
        what = "%s on %d rank%s, %s" % (os.path.basename(case["input"]), args.ranks,
                                        "s" if args.ranks > 1 else "", case["mode"])
        hvrtest.assert_same_image(hvrtest.read_raw(raw, case["size"]), expected, what)
        hvrtest.assert_same_samples(hvrtest.read_timings(timings), reference, what)

    bad = dict(cases[0], array="V")
    output = os.path.join(args.workdir, "bad.png")
    log = hvrtest.run_failing(hvrtest.mpiexec(args, args.ranks, [args.pvbatch, script]) +
                              hvrtest.settings_options(bad) + ["--output", output],
                              hvrtest.environment(args))
    message = "array 'V' has 3 components; volume rendering needs a scalar (1-component) array"
    # pvbatch tags each rank's messages [pvbatch.R] when there are several ranks.
    tags = ["[pvbatch.%d" % r for r in range(args.ranks)] if args.ranks > 1 else ["[pvbatch "]
    lines = [line for line in log.splitlines() if message in line]
    missing = [t for t in tags if not any(t in line for line in lines)]
    if missing:
        raise AssertionError("no error message from %s:\n%s" % (", ".join(missing), log))
    if any(f.startswith("bad.png") for f in os.listdir(args.workdir)):
        raise AssertionError("a failed render left a file behind")
    print("bad input: every rank reported: %s" % message)


hvrtest.main(main)
