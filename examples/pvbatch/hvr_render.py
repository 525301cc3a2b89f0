# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""Renders a data set with the Hybrid Volume Renderer in pvbatch, in parallel:

    mpiexec -n 2 pvbatch examples/pvbatch/hvr_render.py --input disk_out_ref.ex2 --array Temp

and saves the image (PNG), and prints and saves the per-rank, per-phase timing table."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hvr_script_common as common


def main():
    p = common.make_parser(__doc__)
    p.add_argument("--camera", choices=sorted(common.CAMERAS), default="mid-zoom")
    p.add_argument("--output", default="hvr.png", help="the image, PNG (default hvr.png)")
    p.add_argument("--timings", help="the timing table as JSON")
    p.add_argument("--output-raw",
                   help="the float RGBA image as raw little-endian floats, rows bottom up")
    p.add_argument("--quiet", action="store_true", help="no table")
    args = p.parse_args()

    common.connect(args)
    common.load_plugin(args.plugin)
    import hvr_paraview

    renderer = common.make_renderer(common.open_input(args), args)
    renderer.CameraMode = common.CAMERAS[args.camera]
    try:
        image = hvr_paraview.FetchImage(renderer)
    except RuntimeError as e:
        raise SystemExit("error: %s" % e)
    table = hvr_paraview.TimingTable(image)
    if not args.quiet:
        print(hvr_paraview.FormatTimingTable(table))
    hvr_paraview.SavePNG(image, args.output)
    if args.output_raw:
        hvr_paraview.SaveRaw(image, args.output_raw)
    if args.timings:
        hvr_paraview.WriteTimings(table, args.timings, mode=args.mode, threshold=args.threshold,
                                  size=common.parse_size(args.size),
                                  samples_per_ray=args.samples_per_ray, camera=args.camera)


main()
