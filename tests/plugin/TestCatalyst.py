# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""In situ: the mini-app on 2 ranks, domains interleaved along the view direction, offers its
piece to the adaptor every step; the C++ Catalyst pipeline and the Catalyst Python script run
together and render every 10 steps and the last (forced). At each output step the two images
are equal, they differ from the previous step's, and they equal hvr-render's image of the same
step's data (dumped by the mini-app) rendered outside Catalyst on 2 ranks and on 1. The
simulation conserves heat (the total changes by the source's input alone), and gives the same
field without Catalyst and with another decomposition."""

import os
import re

import numpy as np

import hvrtest

# The last step is not a multiple of EVERY: the adaptor must force it.
STEPS, EVERY = 25, 10
OUTPUT_STEPS = sorted(set(range(EVERY, STEPS + 1, EVERY)) | {STEPS})


def figures(log):
    """{step: (heat, input, max)} from the mini-app's output."""
    found = {}
    for m in re.finditer(r"^step (\d+) t \S+ heat (\S+) input (\S+) max (\S+) rendered (\w+)",
                         log, re.M):
        found[int(m.group(1))] = tuple(float(m.group(i)) for i in (2, 3, 4)) + (m.group(5),)
    if sorted(found) != OUTPUT_STEPS:
        raise AssertionError("the mini-app reported steps %s:\n%s" % (sorted(found), log))
    return found


def main():
    p = hvrtest.parser(__doc__)
    p.add_argument("--miniapp", required=True)
    p.add_argument("--miniapp-nocatalyst", required=True)
    args = hvrtest.setup(p.parse_args(), clean=True)
    size, samples = (120, 90), 300
    w = lambda name: os.path.join(args.workdir, name)
    env = hvrtest.environment(args)
    env.update(HVR_CATALYST_SIZE="%dx%d" % size, HVR_CATALYST_SAMPLES=str(samples),
               HVR_CATALYST_EVERY=str(EVERY), HVR_CATALYST_OUTPUT=w("python_%06d.png"),
               HVR_CATALYST_OUTPUT_RAW=w("python_%06d.raw"))
    # Early ray termination off: the in situ images must equal hvr-render's on 1 and 2 ranks,
    # and with it each rank stops on its own cells (within 1e-4, ctest -R EarlyRay).
    common = ["--points", "20", "--steps", str(STEPS), "--output-every", str(EVERY),
              "--early-termination", "off"]
    command = hvrtest.mpiexec(args, 2, [
        "-x", "HVR_CATALYST_SIZE", "-x", "HVR_CATALYST_SAMPLES", "-x", "HVR_CATALYST_EVERY",
        "-x", "HVR_CATALYST_OUTPUT", "-x", "HVR_CATALYST_OUTPUT_RAW", args.miniapp] + common + [
        "--decomposition", "interleaved", "--pipeline", "both", "--size", "%dx%d" % size,
        "--samples-per-ray", str(samples), "--output", w("cxx_%06d.png"),
        "--output-raw", w("cxx_%06d.raw"), "--dump", w("dump_%06d")])
    run = figures(hvrtest.run(command, env))

    for step, (heat, source, _, rendered) in run.items():
        if rendered != "yes":
            raise AssertionError("step %d was not rendered" % step)
        error = abs(heat - source) / source
        print("step %d: heat %.12g, initial + source %.12g, relative difference %.2g" % (
            step, heat, source, error))
        if error > 1e-12:
            raise AssertionError("step %d: heat is not conserved" % step)
    for other in (hvrtest.mpiexec(args, 2, [args.miniapp_nocatalyst] + common +
                                  ["--decomposition", "slabs", "--pipeline", "none"]),
                  hvrtest.mpiexec(args, 1, [args.miniapp] + common + ["--pipeline", "none"])):
        again = figures(hvrtest.run(other, env))
        for step in run:
            if again[step][2] != run[step][2] or \
                    abs(again[step][0] - run[step][0]) > 1e-12 * run[step][0]:
                raise AssertionError("step %d: %s gave %s, not %s" % (
                    step, " ".join(other), again[step], run[step]))
        print("same field: %s" % " ".join(os.path.basename(c) for c in other[-9:]))

    # The adaptor is offered every step; only the output steps give images.
    for prefix in ("cxx", "python"):
        steps = sorted(int(f[len(prefix) + 1:-4]) for f in os.listdir(args.workdir)
                       if f.startswith(prefix + "_") and f.endswith(".raw"))
        print("%s pipeline rendered steps %s" % (prefix, steps))
        if steps != OUTPUT_STEPS:
            raise AssertionError("the %s pipeline rendered steps %s, not %s" % (
                prefix, steps, OUTPUT_STEPS))

    previous = None
    for step in sorted(run):
        cxx = hvrtest.read_raw(w("cxx_%06d.raw" % step), size)
        python = hvrtest.read_raw(w("python_%06d.raw" % step), size)
        hvrtest.assert_same_image(python, cxx, "step %d: Python pipeline vs C++ pipeline" % step)
        for ranks in (2, 1):
            case = dict(input=w("dump_%06d.pvtu" % step), array="temperature", mode="hybrid",
                        size=size, samples_per_ray=samples, tf="middle", early_termination="off")
            outside, _ = hvrtest.cli_reference(args, case, "outside_%06d_%d" % (step, ranks),
                                               ranks=ranks)
            hvrtest.assert_same_image(cxx, outside,
                                      "step %d: Catalyst vs hvr-render on %d rank%s" % (
                                          step, ranks, "s" if ranks > 1 else ""))
        if previous is not None:
            change = float(np.abs(cxx - previous).max())
            print("step %d differs from the previous output by up to %.3g" % (step, change))
            if change < 0.01:
                raise AssertionError("step %d: the image did not change" % step)
        previous = cxx


hvrtest.main(main)
