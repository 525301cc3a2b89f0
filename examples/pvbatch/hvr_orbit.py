# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""Renders a camera orbit around a data set with the Hybrid Volume Renderer in pvbatch:

    mpiexec -n 2 pvbatch examples/pvbatch/hvr_orbit.py --input disk_out_ref.ex2 --array Temp \\
        --frames 36 --output orbit_%03d.png

The camera starts at the paper's mid-zoom preset and turns about the data's centre around the
view-up axis, 360 / frames degrees a frame; frame i is written to the --output pattern % i."""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hvr_script_common as common


def orbit_cameras(bounds, frames, view_angle):
    """Position, focal point and view up of each frame: the mid-zoom preset's direction and
    distance (hvr::MakePresetCamera), turned about the view up through the data's centre."""
    from vtkmodules.vtkRenderingCore import vtkCamera

    centre = [(bounds[2 * i] + bounds[2 * i + 1]) / 2 for i in range(3)]
    diagonal = math.sqrt(sum((bounds[2 * i + 1] - bounds[2 * i]) ** 2 for i in range(3)))
    direction = [0.0, -1.0, -0.3]
    norm = math.sqrt(sum(d * d for d in direction))
    # Mid zoom: 0.8 of the distance at which the bounding sphere just fits the view.
    distance = 0.8 * 0.5 * diagonal / math.sin(math.radians(view_angle) / 2)
    camera = vtkCamera()
    camera.SetFocalPoint(centre)
    camera.SetPosition([centre[i] - direction[i] / norm * distance for i in range(3)])
    camera.SetViewUp(0, 0, 1)
    camera.OrthogonalizeViewUp()
    for _ in range(frames):
        yield camera.GetPosition(), camera.GetFocalPoint(), camera.GetViewUp()
        camera.Azimuth(360.0 / frames)


def main():
    p = common.make_parser(__doc__)
    p.add_argument("--frames", type=int, default=36, help="frames in the orbit (default 36)")
    p.add_argument("--output", default="orbit_%03d.png",
                   help="PNG file name pattern with one integer field (default orbit_%%03d.png)")
    args = p.parse_args()
    if args.frames < 1:
        raise SystemExit("error: --frames must be at least 1")
    try:
        args.output % 0
    except TypeError:
        raise SystemExit("error: --output must hold one integer field such as %%03d, not '%s'"
                         % args.output)

    common.connect(args)
    common.load_plugin(args.plugin)
    import hvr_paraview

    source = common.open_input(args)
    renderer = common.make_renderer(source, args)
    bounds = source.GetDataInformation().GetBounds()
    for frame, (position, focal, up) in enumerate(
            orbit_cameras(bounds, args.frames, renderer.CameraViewAngle)):
        renderer.CameraMode = "Explicit"
        renderer.CameraPosition = list(position)
        renderer.CameraFocalPoint = list(focal)
        renderer.CameraViewUp = list(up)
        try:
            image = hvr_paraview.FetchImage(renderer)
        except RuntimeError as e:
            raise SystemExit("error: %s" % e)
        hvr_paraview.SavePNG(image, args.output % frame)
        total = hvr_paraview.TimingTable(image)["per_rank"]["TotalSeconds"]
        print("frame %d of %d: %s, %.3f s (slowest rank)" % (frame + 1, args.frames,
                                                           args.output % frame, max(total)))


main()
