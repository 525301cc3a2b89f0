# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""What the pvbatch scripts share: their command line, loading the plugin, reading the data,
and setting up the Hybrid Volume Renderer with ParaView's own transfer function proxies."""

import argparse
import json
import os
import sys

from paraview import simple

HERE = os.path.dirname(os.path.abspath(__file__))
MODES = {"object": "Object order", "image": "Image order", "hybrid": "Hybrid"}
CAMERAS = {"zoom-out": "Zoom out", "mid-zoom": "Mid zoom", "zoom-in": "Zoom in",
           "inside": "Inside"}
OPACITY_PRESETS = {"almost-transparent": "Almost transparent", "light": "Light",
                   "middle": "Middle", "dense": "Dense", "nearly-opaque": "Nearly opaque"}


def default_plugin():
    """HVR_PLUGIN, or the plugin of the build tree next to the sources."""
    if os.environ.get("HVR_PLUGIN"):
        return os.environ["HVR_PLUGIN"]
    return os.path.join(HERE, "..", "..", "build", "lib", "paraview-5.11", "plugins",
                        "HVRPlugin", "HVRPlugin.so")


def make_parser(description):
    p = argparse.ArgumentParser(description=description,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--input", required=True,
                   help="data file ParaView can open (.vtu, .pvtu, .vti, .ex2, ...)")
    p.add_argument("--array", required=True, help="point or cell array to render")
    p.add_argument("--mode", choices=sorted(MODES), default="hybrid")
    p.add_argument("--threshold", type=float, default=0.0,
                   help="small-cell threshold in estimated samples (hybrid mode); default 0: "
                        "automatic, chosen for each frame by a cost model")
    p.add_argument("--size", default="512x512", help="image size WxH (default 512x512)")
    p.add_argument("--samples-per-ray", type=int, default=1000)
    p.add_argument("--tf", default="middle",
                   help="opacity preset (%s) with the array's ParaView colour map, or a "
                        "ParaView colour-map preset JSON file loaded into the array's colour "
                        "map and opacity function" % ", ".join(OPACITY_PRESETS))
    p.add_argument("--unit-distance", type=float,
                   help="opacity unit distance (default: ParaView's Scalar Opacity Unit "
                        "Distance for the input, its bounds' diagonal / the cube root of its "
                        "number of cells; 0: the bounds' diagonal / 500, hvr-render's default)")
    p.add_argument("--early-termination", choices=["auto", "on", "off"], default="auto",
                   help="early ray termination (default auto: on where the transfer function "
                        "can make a ray opaque within the data, off elsewhere)")
    p.add_argument("--colormap", default="Cool to Warm",
                   help="ParaView preset name for the array's colour map (default Cool to Warm)")
    p.add_argument("--no-redistribute", action="store_true",
                   help="render the pieces the reader gives each rank, without "
                        "RedistributeDataSet (default: redistribute on more than one rank)")
    p.add_argument("--plugin", default=default_plugin(), help="path of HVRPlugin.so")
    p.add_argument("--server", metavar="HOST:PORT",
                   help="run as a pvpython client of a pvserver (started, for example, with "
                        "mpiexec -n 2 pvserver --server-port=PORT); paths are the server's")
    return p


def connect(args):
    """Connects to --server, if given; pvbatch and plain pvpython render in this process."""
    if not args.server:
        return
    host, _, port = args.server.rpartition(":")
    if not host or not port.isdigit():
        raise SystemExit("error: --server must be HOST:PORT, not '%s'" % args.server)
    if not simple.Connect(host, int(port)):
        raise SystemExit("error: cannot connect to pvserver at %s" % args.server)


def parse_size(text):
    try:
        w, h = (int(v) for v in text.lower().split("x"))
        if w > 0 and h > 0:
            return [w, h]
    except ValueError:
        pass
    raise SystemExit("error: --size must be WxH with positive integers, not '%s'" % text)


def load_plugin(path):
    """Loads the plugin where the filter runs (the server, or this process in pvbatch) and, in
    client-server mode, on the client too, for its Python helpers."""
    if not os.path.exists(path):
        raise SystemExit("error: the plugin '%s' does not exist; build it (make build) or pass "
                         "--plugin" % path)
    simple.LoadPlugin(path, remote=True)
    if simple.servermanager.ActiveConnection.IsRemote():
        simple.LoadPlugin(path, remote=False)


def open_input(args):
    if not args.server and not os.path.exists(args.input):
        raise SystemExit("error: cannot open '%s': no such file" % args.input)
    reader = simple.OpenDataFile(args.input)
    if reader is None:
        raise SystemExit("error: ParaView has no reader for '%s'" % args.input)
    ranks = simple.servermanager.ActiveConnection.GetNumberOfDataPartitions()
    source = reader
    if ranks > 1 and not args.no_redistribute:
        source = simple.RedistributeDataSet(Input=reader)
    source.UpdatePipeline()
    return source


def _association(source, name):
    info = source.GetDataInformation()
    if info.GetPointDataInformation().GetArrayInformation(name):
        return "POINTS"
    if info.GetCellDataInformation().GetArrayInformation(name):
        return "CELLS"
    raise SystemExit("error: the input has no point or cell array named '%s'" % name)


def _preset_opacity_points(path, low, high):
    """The preset's opacity points stretched to [low, high], as hvr-render stretches them."""
    with open(path) as f:
        document = json.load(f)
    preset = document[0] if isinstance(document, list) else document
    points = preset.get("Points")
    if not points:
        return preset["Name"], None
    xs = points[0::4]
    span = xs[-1] - xs[0]
    stretched = []
    for i in range(0, len(points), 4):
        x = low + (points[i] - xs[0]) / span * (high - low) if span > 0 else low
        stretched += [x, points[i + 1], points[i + 2], points[i + 3]]
    return preset["Name"], stretched


def make_renderer(source, args):
    """The filter, set from the command line; colours come from the array's ParaView colour
    map (edited as any ParaView colour map), opacity from a preset or the array's function."""
    import hvr_paraview

    association = _association(source, args.array)
    renderer = simple.HybridVolumeRenderer(Input=source)
    renderer.Scalars = [association, args.array]
    renderer.Mode = MODES[args.mode]
    renderer.SmallCellThreshold = args.threshold
    renderer.ImageSize = parse_size(args.size)
    renderer.SamplesPerRay = args.samples_per_ray
    renderer.EarlyRayTermination = args.early_termination.capitalize()
    if args.unit_distance is not None:
        renderer.OpacityUnitDistance = args.unit_distance
    colors, opacity = hvr_paraview.UseArrayTransferFunction(renderer)
    low, high = colors.RGBPoints[0], colors.RGBPoints[-4]
    if args.tf in OPACITY_PRESETS:
        colors.ApplyPreset(args.colormap, True)
        renderer.ScalarOpacityFunction = None
        renderer.OpacityPreset = OPACITY_PRESETS[args.tf]
    elif os.path.exists(args.tf):
        simple.ImportPresets(args.tf)
        name, points = _preset_opacity_points(args.tf, low, high)
        colors.ApplyPreset(name, True)
        if points:
            opacity.Points = points
        else:
            renderer.ScalarOpacityFunction = None
    else:
        raise SystemExit("error: --tf '%s' is neither an opacity preset (%s) nor a file"
                         % (args.tf, ", ".join(OPACITY_PRESETS)))
    return renderer
