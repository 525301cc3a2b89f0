# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""Client-server: mpiexec -n 2 pvserver on a free loopback port, a pvpython client that connects,
loads the plugin on the server (and the client), runs the filter on the server's ranks and
fetches the image to the client; the image equals hvr-render's. The server is stopped whatever
happens."""

import os
import signal
import subprocess
import time

import hvrtest


def wait_for(log_path, text, process, timeout):
    deadline = time.time() + timeout
    while time.time() < deadline:
        with open(log_path) as f:
            if text in f.read():
                return
        if process.poll() is not None:
            break
        time.sleep(0.2)
    with open(log_path) as f:
        raise AssertionError("pvserver did not print '%s' (exit %s):\n%s" % (
            text, process.poll(), f.read()))


def stop(process):
    """Stops the server's whole process group: mpiexec and its ranks."""
    if process.poll() is None:
        os.killpg(process.pid, signal.SIGTERM)
        try:
            process.wait(10)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()


def main():
    p = hvrtest.parser(__doc__)
    p.add_argument("--pvserver", required=True)
    p.add_argument("--pvpython", required=True)
    p.add_argument("--ranks", type=int, default=2)
    args = hvrtest.setup(p.parse_args())
    case = dict(input=os.path.join(args.data_dir, "disk_out_ref.ex2"), array="Temp",
                mode="hybrid", threshold=8, size=(100, 80), samples_per_ray=250,
                tf=hvrtest.write_test_preset(os.path.join(args.workdir, "preset.json")))
    expected, reference = hvrtest.cli_reference(args, case, "cli")

    port = hvrtest.free_port()
    log_path = os.path.join(args.workdir, "pvserver.log")
    env = hvrtest.environment(args)
    with open(log_path, "w") as log:
        server = subprocess.Popen(
            hvrtest.mpiexec(args, args.ranks, [args.pvserver, "--server-port=%d" % port]),
            env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        wait_for(log_path, "Accepting connection", server, 120)
        raw = os.path.join(args.workdir, "client.raw")
        timings = os.path.join(args.workdir, "client.json")
        hvrtest.run([args.pvpython, os.path.join(args.examples, "pvbatch", "hvr_render.py"),
                     "--server", "localhost:%d" % port, "--plugin", args.plugin,
                     "--output", os.path.join(args.workdir, "client.png"), "--output-raw", raw,
                     "--timings", timings, "--quiet"] + hvrtest.settings_options(case), env)
        got = hvrtest.read_timings(timings)
        if got["ranks"] != args.ranks:
            raise AssertionError("the filter ran on %d ranks, not the server's %d" % (
                got["ranks"], args.ranks))
        what = "pvserver on %d ranks, pvpython client" % args.ranks
        hvrtest.assert_same_image(hvrtest.read_raw(raw, case["size"]), expected, what)
        hvrtest.assert_same_samples(got, reference, what)
    finally:
        stop(server)


hvrtest.main(main)
