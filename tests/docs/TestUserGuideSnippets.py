# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""Every Python snippet of docs/user-guide.md, extracted and run as written with pvpython under
Xvfb, from a folder laid out as the top of the source tree (build/ and .cache/data/ linked in).
Each must succeed, and every PNG a snippet writes must show something: more than 2% of its
pixels differ from its corner pixel."""

import argparse
import os
import re
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "plugin"))
import hvrtest  # noqa: E402  (the tests' shared main)


def snippets(guide):
    return re.findall(r"```python\n(.*?)```", open(guide).read(), re.S)


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--guide", required=True)
    p.add_argument("--build", required=True)
    p.add_argument("--data-dir", required=True)
    p.add_argument("--pvpython", required=True)
    p.add_argument("--xvfb-run", required=True)
    p.add_argument("--workdir", required=True)
    args = p.parse_args()
    found = snippets(args.guide)
    if not found:
        raise AssertionError("no Python snippet in %s" % args.guide)
    from PIL import Image
    for i, code in enumerate(found):
        work = os.path.join(args.workdir, "snippet%d" % i)
        os.makedirs(os.path.join(work, ".cache"), exist_ok=True)
        for link, target in (("build", args.build), (os.path.join(".cache", "data"),
                                                     args.data_dir)):
            path = os.path.join(work, link)
            if not os.path.lexists(path):
                os.symlink(os.path.abspath(target), path)
        for name in os.listdir(work):
            if name.endswith(".png"):
                os.remove(os.path.join(work, name))
        script = os.path.join(work, "snippet.py")
        with open(script, "w") as f:
            f.write(code)
        print("+ snippet %d: %s" % (i, code.splitlines()[-1]), flush=True)
        # A fresh Xvfb now and then refuses pvpython's connection ("bad X server connection"):
        # the X server's failure, not the snippet's, so that one failure is tried once more on a
        # new display. Any other failure, or that one twice, fails the test.
        for attempt in (1, 2):
            command = [args.xvfb_run, "-n", str(hvrtest.free_display()), "-s",
                       "-screen 0 1280x1024x24", "env",
                       "LD_PRELOAD=" + os.path.join(args.build, "lib", "libhvrXMLReparseFix.so"),
                       args.pvpython, "snippet.py"]
            done = subprocess.run(command, cwd=work, stdout=subprocess.PIPE,
                                  stderr=subprocess.STDOUT, text=True, timeout=300)
            if done.returncode == 0 or hvrtest.XVFB_REFUSED not in done.stdout:
                break
            print("snippet %d: the X server refused the connection; trying once more" % i,
                  flush=True)
        if done.returncode != 0:
            raise AssertionError("snippet %d failed (exit %d):\n%s\n%s" % (
                i, done.returncode, code, done.stdout))
        for name in sorted(os.listdir(work)):
            if name.endswith(".png"):
                image = np.asarray(Image.open(os.path.join(work, name)).convert("RGB"), float)
                shown = float((np.abs(image - image[0, 0]).max(axis=2) > 10).mean())
                print("snippet %d wrote %s: %.0f%% of its pixels show something" % (
                    i, name, 100 * shown), flush=True)
                if shown < 0.02:
                    raise AssertionError("snippet %d wrote a blank %s" % (i, name))


hvrtest.main(main)
