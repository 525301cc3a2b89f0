# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""What the ParaView-side tests share: their command line, a clean environment for ParaView
processes, running a command with a time limit, the command-line renderer's reference image,
and image comparison. The tests run under /usr/bin/python3 and drive pvbatch, pvserver,
pvpython, paraview and the mini-app as real processes."""

import argparse
import json
import os
import shlex
import socket
import subprocess
import sys

import numpy as np

TOLERANCE = 1e-5


def parser(description):
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--hvr-render", required=True)
    p.add_argument("--plugin", required=True)
    p.add_argument("--xmlfix", required=True, help="libhvrXMLReparseFix.so, preloaded")
    p.add_argument("--data-dir", required=True)
    p.add_argument("--examples", required=True, help="the examples/ source folder")
    p.add_argument("--mpiexec", required=True, help="mpiexec and its options, one string")
    p.add_argument("--workdir", required=True)
    return p


def setup(args, clean=False):
    """Makes the work folder (emptied first with clean=True, for tests that check which files
    appear) and splits the mpiexec command."""
    os.makedirs(args.workdir, exist_ok=True)
    if clean:
        for name in os.listdir(args.workdir):
            os.remove(os.path.join(args.workdir, name))
    args.mpiexec = shlex.split(args.mpiexec)
    return args


def environment(args):
    """The caller's environment without any MPI job's variables (a process started from here is
    a new job), with the expat fix preloaded and the plugin named."""
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("OMPI_", "PMIX_", "PRTE_", "OPAL_"))}
    # Extends LD_PRELOAD rather than replacing it, so a sanitizer runtime the caller preloads
    # (make test-sanitize) stays first.
    env["LD_PRELOAD"] = ":".join(p for p in (env.get("LD_PRELOAD", ""), args.xmlfix) if p)
    env["HVR_PLUGIN"] = args.plugin
    env["OMPI_MCA_rmaps_base_oversubscribe"] = "1"
    if os.getuid() == 0:
        env["OMPI_ALLOW_RUN_AS_ROOT"] = "1"
        env["OMPI_ALLOW_RUN_AS_ROOT_CONFIRM"] = "1"
    return env


def mpiexec(args, ranks, command):
    """command under mpiexec on ranks ranks, the environment passed on to every rank."""
    return args.mpiexec + ["-n", str(ranks), "-x", "LD_PRELOAD", "-x", "HVR_PLUGIN"] + command


def _execute(command, env, timeout, must_fail):
    """Runs command with its output captured; a timeout fails the test either way."""
    print(("+ (must fail) " if must_fail else "+ ") + " ".join(shlex.quote(c) for c in command),
          flush=True)
    try:
        return subprocess.run(command, env=env, timeout=timeout, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True)
    except subprocess.TimeoutExpired as e:
        raise AssertionError("%s after %d s: %s\n%s" % (
            "hung instead of failing" if must_fail else "timed out", timeout, command[0],
            e.stdout or ""))


# What pvpython and pvbatch print when the fresh Xvfb that xvfb-run started refuses them. It
# happens now and then on a loaded machine, on display numbers never used before; why is not
# known yet.
XVFB_REFUSED = "bad X server connection"


def run(command, env, timeout=300):
    """Runs command; on a non-zero exit or a timeout, fails with its output. A command under
    xvfb-run (under_xvfb) whose X server refused it (XVFB_REFUSED) runs once more, on a new
    display: any other failure, or that one twice, fails."""
    done = _execute(command, env, timeout, must_fail=False)
    if (done.returncode != 0 and XVFB_REFUSED in done.stdout and len(command) > 2
            and os.path.basename(command[0]) == "xvfb-run" and command[1] == "-n"):
        print("the X server refused the connection; once more on a new display. The first "
              "try's output:\n" + done.stdout, flush=True)
        command = command[:2] + [str(free_display())] + command[3:]
        done = _execute(command, env, timeout, must_fail=False)
    if done.returncode != 0:
        raise AssertionError("exit %d: %s\n%s" % (done.returncode, " ".join(command),
                                                  done.stdout))
    return done.stdout


def run_failing(command, env, timeout=300):
    """Runs command, which must fail (non-zero exit, no timeout); returns its output."""
    done = _execute(command, env, timeout, must_fail=True)
    if done.returncode == 0:
        raise AssertionError("succeeded but must fail: %s\n%s" % (" ".join(command),
                                                                  done.stdout))
    return done.stdout


def settings_options(s):
    """The options hvr-render and examples/pvbatch/hvr_render.py share. The unit distance is
    given to both (default 0, hvr-render's automatic), since the filter's default in ParaView
    is ParaView's."""
    options = ["--input", s["input"], "--array", s["array"], "--mode", s["mode"],
               "--size", "%dx%d" % tuple(s["size"]), "--samples-per-ray",
               str(s["samples_per_ray"]), "--tf", s["tf"],
               "--unit-distance", "%.17g" % s.get("unit_distance", 0)]
    if "threshold" in s:
        options += ["--threshold", str(s["threshold"])]
    if "early_termination" in s:
        options += ["--early-termination", s["early_termination"]]
    return options


def cli_reference(args, settings, name, options=(), ranks=None):
    """The command-line renderer's float image and timing table for settings (and any further
    options), in one process, or under mpiexec on ranks ranks."""
    raw = os.path.join(args.workdir, name + ".raw")
    timings = os.path.join(args.workdir, name + ".json")
    command = [args.hvr_render] if ranks is None else mpiexec(args, ranks, [args.hvr_render])
    # The filter's default background is transparent; hvr-render's command line is opaque black.
    run(command + settings_options(settings) + ["--background", "0,0,0,0"] + list(options) +
        ["--output", os.path.join(args.workdir, name + ".png"), "--output-raw", raw,
         "--timings", timings, "--quiet"], environment(args))
    return read_raw(raw, settings["size"]), read_timings(timings)


def read_timings(path):
    with open(path) as f:
        return json.load(f)


def assert_same_samples(got, expected, what):
    """Conservation: the ranks' samples add up to the one-process count."""
    total = sum(got["per_rank"]["Samples"])
    reference = expected["per_rank"]["Samples"][0]
    print("%s: %d samples summed over the ranks, %d in one process" % (what, total, reference),
          flush=True)
    if total != reference:
        raise AssertionError("%s: %d samples, not %d" % (what, total, reference))


def read_raw(path, size):
    width, height = size
    image = np.fromfile(path, dtype="<f4")
    if image.size != width * height * 4:
        raise AssertionError("%s holds %d floats, not %d x %d x 4" % (path, image.size, width,
                                                                     height))
    return image.reshape(height, width, 4)


def assert_same_image(got, expected, what, tolerance=TOLERANCE):
    difference = float(np.abs(got - expected).max())
    covered = float((expected[..., :3].max(axis=2) > 0.02).mean())
    print("%s: max difference %.3g over %d x %d pixels (%.0f%% covered)" % (
        what, difference, expected.shape[1], expected.shape[0], 100 * covered), flush=True)
    if covered < 0.05:
        raise AssertionError("%s: the reference image is nearly empty; the test shows nothing"
                             % what)
    if not difference <= tolerance:
        raise AssertionError("%s: images differ by %.3g > %.0e" % (what, difference, tolerance))


def write_test_preset(path):
    """A colour map unlike the defaults (Lab space, uneven points) with an opacity function of
    its own, as ParaView's Export preset writes it; both renderers stretch it to the data."""
    preset = [{
        "Name": "HVR test map",
        "ColorSpace": "Lab",
        "RGBPoints": [0.0, 0.05, 0.1, 0.6, 0.35, 0.1, 0.8, 0.4, 0.7, 0.95, 0.8, 0.1,
                      1.0, 0.8, 0.05, 0.05],
        "Points": [0.0, 0.0, 0.5, 0.0, 0.4, 0.05, 0.5, 0.0, 0.8, 0.3, 0.5, 0.0,
                   1.0, 0.6, 0.5, 0.0],
    }]
    with open(path, "w") as f:
        json.dump(preset, f)
    return path


def run_gui_script(args, name):
    """Runs tests/plugin/<name> in the paraview GUI under Xvfb (paraview --script=... --exit),
    with HVR_GUI_WORKDIR and HVR_GUI_INPUT (disk_out_ref) set. The GUI's Python shell swallows
    exceptions, so the scripts write gui_error.txt instead, which fails the test here."""
    env = environment(args)
    env["HVR_GUI_WORKDIR"] = args.workdir
    env["HVR_GUI_INPUT"] = os.path.join(args.data_dir, "disk_out_ref.ex2")
    # Where the scripts find gui_common.py.
    env["HVR_GUI_SCRIPTS"] = os.path.dirname(os.path.abspath(__file__))
    script = os.path.join(env["HVR_GUI_SCRIPTS"], name)
    run(under_xvfb(args, env, [args.paraview, "--script=" + script, "--exit"]), env)
    error = os.path.join(args.workdir, "gui_error.txt")
    if os.path.exists(error):
        raise AssertionError("the GUI script failed:\n" + open(error).read())


_displays_given = set()


def free_display(count=1):
    """The first of count consecutive display numbers no X server holds. xvfb-run -a tries :99
    first in every process, so two started at once can pick the same one; starting from a
    number of this process's own makes that unlikely. A number is never given twice in one
    process: xvfb-run kills its server without waiting for it, and a server still shutting down
    removes the socket of the next one started on its number."""
    start = 100 + os.getpid() % 800
    for n in list(range(start, 1000 - count)) + list(range(100, start)):
        taken = range(n, n + count)
        if not any(m in _displays_given or os.path.exists("/tmp/.X%d-lock" % m)
                   or os.path.exists("/tmp/.X11-unix/X%d" % m) for m in taken):
            _displays_given.update(taken)
            return n
    raise RuntimeError("no free X display numbers between 100 and 999")


def under_xvfb(args, env, command):
    """command under xvfb-run, on a display of its own. What env preloads (the expat fix, which
    environment() adds, after any sanitizer runtime the caller preloads) goes to command alone:
    the X server must not get it, so it leaves env."""
    preload = env.pop("LD_PRELOAD", "") or args.xmlfix
    return [args.xvfb_run, "-n", str(free_display()), "-s", "-screen 0 1280x1024x24", "env",
            "LD_PRELOAD=" + preload] + command


def write_script(args, name, text):
    """Writes a pvbatch script of the test into its work folder; returns its path."""
    path = os.path.join(args.workdir, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def main(body):
    """Runs body(); a failure prints its message and exits 1."""
    try:
        body()
    except AssertionError as e:
        print("FAILED: %s" % e, flush=True)
        sys.exit(1)
    print("PASSED", flush=True)
