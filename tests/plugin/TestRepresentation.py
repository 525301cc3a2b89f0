# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""The HVR Volume representation in the paraview GUI under Xvfb. --run-gui runs
representation_script.py once (the fixture of the checks); each --check asserts one identity on
its screenshots:
  matches-hvr-render  disk_out_ref at a set camera equals hvr-render at that camera (8-bit);
  follows-camera      after the camera turns the image changes, and equals hvr-render there;
  color-map-edit      an edit of the opacity function's proxy re-renders, as hvr-render does;
  shade               Shade on (with Specular 0.3) changes the image, to hvr-render's with
                      --shading on --specular 0.3 (ParaView's light kit);
  progress            each render reports progress climbing from 0 to 1;
  depth-compositing   a slab of constant colour c and opacity cut by an opaque plane: in front
                      of the plane C = c a(d) + (1 - a(d)) C_plane, a(d) = 1 - (1 - a0)^(d / u),
                      d the ray's length in the slab before the plane; elsewhere C = C_plane."""

import math
import os

import numpy as np

import hvrtest

# The slab of representation_script.py: the wavelet's bounds, its transfer function and unit
# distance, and the plane's view depth from the camera at z = 60.
SLAB_HALF_WIDTH, SLAB_FRONT, PLANE_Z, EYE_Z = 10.0, 10.0, 2.0, 60.0
SLAB_COLOR, SLAB_OPACITY, SLAB_UNIT = np.array([0.2, 0.5, 0.9]), 0.3, 4.0


def read_png(path):
    from PIL import Image
    return np.asarray(Image.open(path).convert("RGB"), dtype=float)


def run_gui(args):
    hvrtest.run_gui_script(args, "representation_script.py")
    if not os.path.exists(os.path.join(args.workdir, "representation.json")):
        raise AssertionError("the GUI script did not finish")


def record(args):
    return hvrtest.read_timings(os.path.join(args.workdir, "representation.json"))


def hvr_render_png(args, name, rec, extra=()):
    """hvr-render's picture of the GUI's scene name: its camera, size, transfer function and
    unit distance, over the view's opaque black background; extra: more options."""
    out = os.path.join(args.workdir, name + "_cli.png")
    hvrtest.run([args.hvr_render, "--input", os.path.join(args.data_dir, "disk_out_ref.ex2"),
                 "--array", "Temp", "--size", "%dx%d" % tuple(rec["size"]),
                 "--samples-per-ray", "250", "--tf", os.path.join(args.workdir, name + ".json"),
                 "--unit-distance", "%.17g" % rec["unit_distance"],
                 "--camera", ",".join("%.17g" % v for v in rec[name]),
                 "--background", "0,0,0,1", "--output", out, "--quiet"] + list(extra),
                hvrtest.environment(args))
    return read_png(out)


def assert_same_png(got, expected, what, tolerance=1.0):
    difference = float(np.abs(got - expected).max())
    covered = float((expected.max(axis=2) > 5).mean())
    print("%s: 8-bit max difference %g over %d x %d pixels (%.0f%% covered)" % (
        what, difference, expected.shape[1], expected.shape[0], 100 * covered), flush=True)
    if covered < 0.02:
        raise AssertionError("%s: the reference image is nearly empty" % what)
    if difference > tolerance:
        raise AssertionError("%s: images differ by %g > %g" % (what, difference, tolerance))


def check_matches(args, name, extra=()):
    rec = record(args)
    got = read_png(os.path.join(args.workdir, name + ".png"))
    assert_same_png(got, hvr_render_png(args, name, rec, extra),
                    "HVR Volume (%s) vs hvr-render" % name)
    return got


def check_changed(args, before, after, what):
    a = read_png(os.path.join(args.workdir, before + ".png"))
    b = read_png(os.path.join(args.workdir, after + ".png"))
    change = float(np.abs(a - b).max())
    print("%s changed the image by up to %g (8-bit)" % (what, change), flush=True)
    if change < 20:
        raise AssertionError("%s did not change the image" % what)


def check_progress(args):
    progress = record(args)["progress"]
    print("progress events: %d, from %.2f to %.2f" % (len(progress), min(progress or [0]),
                                                     max(progress or [0])), flush=True)
    # Several renders: each climbs from 0 to 1 without going back.
    climbs = all(b >= a or b == 0 for a, b in zip(progress, progress[1:]))
    # Values between 0 and 1 come from the renders alone (an update reports only 0 and 1).
    between = sum(1 for v in progress if 0 < v < 1)
    if between < 3 or max(progress) < 0.99 or not climbs:
        raise AssertionError("the representation did not report progress from 0 to 1: %s"
                             % progress)


def check_depth_compositing(args):
    rec = record(args)
    width, height = rec["size"]
    got = read_png(os.path.join(args.workdir, "slab.png")) / 255.0
    plane = read_png(os.path.join(args.workdir, "plane.png")) / 255.0
    # Each pixel's ray E + s D(x, y), D . forward = 1, as vtkCamera's (view angle 30, vertical).
    tan_h = math.tan(math.radians(rec["slab"][9]) / 2)
    tan_w = tan_h * width / height
    x = ((np.arange(width) + 0.5) * 2.0 / width - 1.0) * tan_w
    y = ((np.arange(height)[::-1] + 0.5) * 2.0 / height - 1.0) * tan_h  # PNG rows from the top
    sx, sy = np.meshgrid(x, y)
    norm = np.sqrt(1 + sx ** 2 + sy ** 2)
    depth = EYE_Z - PLANE_Z
    margin = 1.0  # away from the slab's sides, where a ray may leave through them
    inside = (np.abs(depth * sx) < SLAB_HALF_WIDTH - margin) & \
             (np.abs(depth * sy) < SLAB_HALF_WIDTH - margin)
    outside = (np.abs((EYE_Z - SLAB_FRONT) * sx) > SLAB_HALF_WIDTH + margin) | \
              (np.abs((EYE_Z - SLAB_FRONT) * sy) > SLAB_HALF_WIDTH + margin)
    d = (SLAB_FRONT - PLANE_Z) * norm
    alpha = 1 - (1 - SLAB_OPACITY) ** (d / SLAB_UNIT)
    expected = SLAB_COLOR[None, None, :] * alpha[..., None] + (1 - alpha[..., None]) * plane
    front = float(np.abs(got - expected)[inside].max()) * 255
    around = float(np.abs(got - plane)[outside].max()) * 255
    print("in front of the plane (%d pixels): 8-bit max difference from the closed form %.2f"
          % (inside.sum(), front), flush=True)
    print("beside the slab (%d pixels): 8-bit max difference from the plane alone %.2f"
          % (outside.sum(), around), flush=True)
    if inside.sum() < 1000 or outside.sum() < 1000:
        raise AssertionError("the slab or its surroundings cover too few pixels")
    # 8-bit rounding of both images, and one sample's share of the opacity integral.
    if front > 2.0 or around > 1.0:
        raise AssertionError("depth compositing is off: %.2f in front, %.2f beside" % (front,
                                                                                    around))


def main():
    p = hvrtest.parser(__doc__)
    p.add_argument("--paraview", required=True)
    p.add_argument("--xvfb-run", required=True)
    p.add_argument("--run-gui", action="store_true")
    p.add_argument("--check", choices=["matches-hvr-render", "follows-camera", "color-map-edit",
                                       "shade", "progress", "depth-compositing"])
    args = hvrtest.setup(p.parse_args(), clean=p.parse_args().run_gui)
    if args.run_gui:
        run_gui(args)
    if args.check == "matches-hvr-render":
        check_matches(args, "first")
    elif args.check == "follows-camera":
        check_changed(args, "first", "turned", "turning the camera")
        check_matches(args, "turned")
    elif args.check == "color-map-edit":
        check_changed(args, "turned", "edited", "editing the opacity function's proxy")
        check_matches(args, "edited")
    elif args.check == "shade":
        check_changed(args, "edited", "shaded", "turning Shade on")
        check_matches(args, "shaded", ["--shading", "on", "--specular", "0.3"])
    elif args.check == "progress":
        check_progress(args)
    elif args.check == "depth-compositing":
        check_depth_compositing(args)


hvrtest.main(main)
