# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""Client-server: mpiexec -n 2 pvserver on a free loopback port, a pvpython client that connects,
loads the plugin on the server (and the client), runs the filter on the server's ranks and
fetches the image to the client; the image equals hvr-render's. With --representation, under
Xvfb: HVR Volume on data split over the server's ranks, with an opaque slice and outline on
every rank, gives the same screenshot as builtin (client_server_scene.py). The server is
stopped whatever happens."""

import os
import shlex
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


def start_server(args, env, wrap=lambda command: command):
    """mpiexec -n ranks pvserver on a free port, in a process group of its own; returns the
    process and the port once it accepts connections."""
    port = hvrtest.free_port()
    log_path = os.path.join(args.workdir, "pvserver.log")
    with open(log_path, "w") as log:
        server = subprocess.Popen(
            wrap(hvrtest.mpiexec(args, args.ranks, [args.pvserver, "--server-port=%d" % port])),
            env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        wait_for(log_path, "Accepting connection", server, 120)
    except AssertionError:
        stop(server)
        raise
    return server, port


def read_png(path):
    from PIL import Image
    import numpy as np
    return np.asarray(Image.open(path).convert("RGB"), dtype=float)


def representation(args):
    """The same scene builtin and on the server's ranks; the volume and the slice are on every
    rank, and the screenshots differ by at most one 8-bit step: builtin blends the volume over
    the opaque image in the 8-bit framebuffer, several ranks blend it in float on rank 0 from
    the depth-composited opaque image, and the two round apart by one step at most."""
    import numpy as np
    env = hvrtest.environment(args)
    env["HVR_EXAMPLES"] = args.examples
    scene = [args.pvpython, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                         "client_server_scene.py"),
             "--plugin", args.plugin, "--input",
             os.path.join(args.data_dir, "disk_out_ref.ex2")]

    def shot(name, server=()):
        png, record = (os.path.join(args.workdir, name + ext) for ext in (".png", ".json"))
        hvrtest.run(hvrtest.under_xvfb(args, dict(env), scene + list(server) + [
            "--output", png, "--record", record]), dict(env, LD_PRELOAD=""))
        return read_png(png), hvrtest.read_timings(record)

    builtin, _ = shot("builtin")
    # Each of the server's ranks renders on an X display of its own (ranks sharing one display
    # lost their connection to it now and then).
    server_env = dict(env)
    server_env.pop("LD_PRELOAD", None)

    def client_shot():
        first = hvrtest.free_display(args.ranks)

        def wrap(command):
            mpiexec, pvserver = command[:-2], command[-2:]
            rank_command = "exec %s -n $((%d + OMPI_COMM_WORLD_RANK)) -s '-screen 0 " \
                "1280x1024x24' env LD_PRELOAD=%s %s" % (
                    args.xvfb_run, first, args.xmlfix,
                    " ".join(shlex.quote(c) for c in pvserver))
            return mpiexec + ["sh", "-c", rank_command]
        server, port = start_server(args, server_env, wrap)
        try:
            return shot("client", ["--server", "localhost:%d" % port])
        finally:
            stop(server)
            with open(os.path.join(args.workdir, "pvserver.log")) as f:
                server_log = f.read()
            client_shot.server_log = server_log

    # A server rank now and then loses its Xvfb display and the whole server ends; that is the
    # X server's failure, not the plugin's, so the scene is tried once more on new displays and
    # a new port, with the first try's output and server log printed. A fault of the plugin
    # fails both tries.
    try:
        remote, record = client_shot()
    except AssertionError as first_try:
        print("the first client-server try failed; trying once more:\n%s\n--- pvserver log:\n%s"
              % (first_try, getattr(client_shot, "server_log", "")), flush=True)
        remote, record = client_shot()
    everywhere = [0, args.ranks - 1]
    if record["partitions"] != args.ranks or record["volume_ranks"] != everywhere or \
            record["slice_ranks"] != everywhere:
        raise AssertionError("the scene is not on all %d ranks: %s" % (args.ranks, record))
    difference = np.abs(remote - builtin)
    covered = float((builtin.max(axis=2) > 5).mean())
    print("HVR Volume with a slice and an outline, pvserver on %d ranks vs builtin: 8-bit max "
          "difference %g, %.2f%% of pixels differ, over %d x %d pixels (%.0f%% covered)" % (
              args.ranks, difference.max(), 100 * float((difference.max(axis=2) > 0).mean()),
              builtin.shape[1], builtin.shape[0], 100 * covered), flush=True)
    if covered < 0.05:
        raise AssertionError("the builtin image is nearly empty; the test shows nothing")
    if difference.max() > 1:
        raise AssertionError("the server's image differs from builtin by %g > 1"
                             % difference.max())


def main():
    p = hvrtest.parser(__doc__)
    p.add_argument("--pvserver", required=True)
    p.add_argument("--pvpython", required=True)
    p.add_argument("--ranks", type=int, default=2)
    p.add_argument("--representation", action="store_true")
    p.add_argument("--xvfb-run")
    args = hvrtest.setup(p.parse_args())
    if args.representation:
        representation(args)
        return
    case = dict(input=os.path.join(args.data_dir, "disk_out_ref.ex2"), array="Temp",
                mode="hybrid", threshold=8, size=(100, 80), samples_per_ray=250,
                tf=hvrtest.write_test_preset(os.path.join(args.workdir, "preset.json")),
                # the server's ranks must give the one process's image and samples: off, since
                # with termination each rank stops on its own cells (within 1e-4)
                early_termination="off")
    expected, reference = hvrtest.cli_reference(args, case, "cli")

    env = hvrtest.environment(args)
    server, port = start_server(args, env)
    try:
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
