# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""The ParaView side of make bench-peers, run by pvbatch: one scene with one of ParaView's
unstructured-grid volume mappers.

    pvbatch scripts/bench_peers_paraview.py SCENE.json MAPPER PREFIX

SCENE.json (written by scripts/bench-peers.py) gives the .vtu of tetrahedra, the point array,
the image size, the camera (position, focal point, view up, view angle), the colour map
(RGBPoints and ColorSpace, in the data's range), the opacity function (Points: value,
opacity, midpoint, sharpness) and the same as an attenuation coefficient, the Scalar Opacity
Unit Distance and the renders to time.
MAPPER is the Volume representation's Select Mapper: "Projected tetra", "Z sweep",
"Bunyk ray cast" or "Resample To Image" (at ParaView's default Sampling Dimensions, 128^3).

The first render builds what the mapper keeps between renders; each timed render after it moves
nothing but marks the camera modified, so that every mapper does all of its per-view work again.
Writes PREFIX.raw (the last render as float RGBA, rows bottom up, over a black background: the
premultiplied colour, as hvr-render writes it with a transparent background) and PREFIX.json
(the first render's time and the timed renders')."""

import json
import sys
import time

from paraview import simple
from vtkmodules.util import numpy_support
from vtkmodules.vtkRenderingCore import vtkWindowToImageFilter


def main(scene_path, mapper, prefix):
    with open(scene_path) as f:
        scene = json.load(f)
    reader = simple.XMLUnstructuredGridReader(FileName=[scene["input"]])
    reader.PointArrayStatus = [scene["array"]]
    reader.UpdatePipeline()

    # simple.Render would otherwise reset the camera to the data on the view's first render.
    simple._DisableFirstRenderCameraReset()
    view = simple.CreateRenderView()
    width, height = scene["size"]
    view.ViewSize = [width, height]
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [0.0, 0.0, 0.0]
    view.EnableRenderOnInteraction = 0
    # Full quality on every render: no reduced level of detail, no antialiasing pass.
    view.LODThreshold = 1e20
    view.UseFXAA = 0

    display = simple.Show(reader, view)
    display.SetRepresentationType("Volume")
    simple.ColorBy(display, ("POINTS", scene["array"]))
    lut = simple.GetColorTransferFunction(scene["array"])
    lut.AutomaticRescaleRangeMode = "Never"
    lut.ColorSpace = scene["color_space"]
    lut.RGBPoints = scene["rgb_points"]
    opacity = simple.GetOpacityTransferFunction(scene["array"])
    # Projected tetra, Bunyk ray cast and Z sweep read the opacity function as an attenuation
    # coefficient; the scene gives them the one that makes the same optical model.
    opacity.Points = scene["opacity_points" if mapper == "Resample To Image"
                           else "attenuation_points"]
    display.ScalarOpacityFunction = opacity
    display.ScalarOpacityUnitDistance = scene["unit_distance"]
    display.SelectMapper = mapper

    camera = view.GetActiveCamera()
    camera.SetPosition(scene["camera"]["position"])
    camera.SetFocalPoint(scene["camera"]["focal_point"])
    camera.SetViewUp(scene["camera"]["view_up"])
    camera.SetViewAngle(scene["camera"]["view_angle"])
    view.CameraParallelProjection = 0

    start = time.perf_counter()
    simple.Render(view)
    first = time.perf_counter() - start
    seconds = []
    for _ in range(scene["repeat"]):
        camera.Modified()
        start = time.perf_counter()
        simple.Render(view)
        seconds.append(time.perf_counter() - start)

    grab = vtkWindowToImageFilter()
    grab.SetInput(view.GetRenderWindow())
    grab.SetInputBufferTypeToRGB()
    grab.ReadFrontBufferOff()
    grab.ShouldRerenderOff()
    grab.Update()
    image = grab.GetOutput()
    got = image.GetDimensions()
    if (got[0], got[1]) != (width, height):
        raise SystemExit("bench_peers_paraview: the render window is %dx%d, not %dx%d"
                         % (got[0], got[1], width, height))
    rgb = numpy_support.vtk_to_numpy(image.GetPointData().GetScalars()).reshape(height, width, 3)
    import numpy as np
    rgba = np.ones((height, width, 4), dtype="<f4")
    rgba[..., :3] = rgb.astype(np.float32) / 255.0
    rgba.tofile(prefix + ".raw")
    with open(prefix + ".json", "w") as f:
        json.dump({"mapper": mapper, "first_seconds": first, "seconds": seconds}, f)


if __name__ == "__main__":
    if len(sys.argv) != 4:
        raise SystemExit("usage: pvbatch bench_peers_paraview.py SCENE.json MAPPER PREFIX")
    main(*sys.argv[1:])
