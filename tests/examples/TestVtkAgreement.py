# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""hvr-render against VTK's own exact integrator: vtkUnstructuredGridVolumeRayCastMapper with
vtkUnstructuredGridLinearRayIntegrator (ParaView's VTK, in this process, under xvfb-run), on the
same tetrahedra, camera, transfer function and opacity unit distance.

  --scene fire   fire_ug.vtu, array t, cut into tetrahedra once (vtkDataSetTriangleFilter) and
                 written to a file that both renderers read;
  --scene cube   the closed-form case colour-ramp (hvr-reference --write-case): the unit cube of
                 3072 tetrahedra with the linear field f = x + 2y + 3z.

The two conventions that differ, and how they are mapped:
  - Opacity. VTK's linear integrator takes a scalar opacity a as the extinction tau = a / u per
    unit length (u: the unit distance); HVR, as VTK's other mappers, takes it as the opacity of a
    slab of thickness u, tau = -ln(1 - a) / u. HVR integrates through its 1024-entry table,
    linear in colour and in log2(1 - a) (so in tau) between entries; VTK's integrator is linear
    in colour and tau between control points. VTK is given control points at the table's 1024
    scalars with the table's colours and the scalar opacity -ln(1 - a) = -ln(2) log2(1 - a), so
    both integrate the same piecewise-linear extinction and colour exactly.
  - Ray positions. vtkUnstructuredGridBunykRayCastFunction projects points to
    (ndc + 1) / 2 * size (TransformPoints) and casts the ray of pixel i at i in those
    coordinates: at the pixel's lower-left corner, half a pixel from HVR's pixel centre
    (i + 1/2). The VTK camera's window centre is moved by one pixel in normalised device
    coordinates (2 / size / 2 per half pixel: 1 / size), which puts VTK's rays at HVR's pixel
    centres.
  - The display. VTK draws its ray image as a texture whose texel centres lie on the viewport's
    edges (vtkOpenGLRayCastImageDisplayHelper: texture coordinates from half a texel to the image
    size less half a texel), linearly filtered: the window's pixel p shows the rays at
    (p + 1/2) (size - 1) / size, interpolated. The comparison applies the same interpolation
    to HVR's image (displayed()), so both are compared at the same ray positions.
  - Quantisation. VTK stores each channel as int(255 c), truncated; its value v stands for
    (v + 1/2) / 255.
VTK stops a ray once its opacity reaches 0.99; the transfer function peaks at an opacity of 0.5
so that few rays get there.

Bar: the RMSE over the R, G and B of the pixels visible in HVR's image (hvraccuracy) is at most 1
(one 8-bit step), both for --integration exact and for the default 1000 samples per ray. The
RMSE with VTK's rays left at the pixel corners is printed too, to show that the mapping matters."""

import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "scripts"))
import hvraccuracy  # noqa: E402
from TestAccuracy import cube_scene, parser, run  # noqa: E402

from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction  # noqa: E402
from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter  # noqa: E402
from vtkmodules.vtkIOXML import (vtkXMLUnstructuredGridReader,  # noqa: E402
                                 vtkXMLUnstructuredGridWriter)
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer,  # noqa: E402
                                         vtkRenderWindow, vtkVolume, vtkVolumeProperty,
                                         vtkWindowToImageFilter)
from vtkmodules.vtkRenderingVolume import (  # noqa: E402
    vtkUnstructuredGridLinearRayIntegrator, vtkUnstructuredGridVolumeRayCastMapper)
import vtkmodules.vtkRenderingOpenGL2  # noqa: E402,F401
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: E402,F401

WIDTH, HEIGHT = 128, 96
TABLE_SIZE = 1024  # hvr::TransferFunctionTable::TableSize
BAR = 1.0
# The transfer function over the data range, as fractions of it: RGB colour points, opacity.
COLOURS = [(0.0, 0.23, 0.30, 0.75), (0.5, 0.87, 0.87, 0.87), (1.0, 0.71, 0.02, 0.15)]
OPACITIES = [(0.0, 0.0), (0.1, 0.0), (1.0, 0.5)]


def write_preset(path, low, high):
    """A ParaView colour-map preset (RGB space) of COLOURS and OPACITIES over [low, high]."""
    span = high - low
    preset = {"Name": "vtk-agreement", "ColorSpace": "RGB",
              "RGBPoints": [v for x, r, g, b in COLOURS for v in (low + x * span, r, g, b)],
              "Points": [v for x, a in OPACITIES for v in (low + x * span, a, 0.5, 0.0)]}
    with open(path, "w") as f:
        json.dump([preset], f)


def table_transfer_function(low, high):
    """VTK's colour and opacity functions at the renderer's table entries (see the module's
    docstring): the colours as vtkColorTransferFunction.GetTable gives them to the renderer, the
    opacity as the renderer's entries log2(1 - a), in float, turned into -ln(1 - a)."""
    span = high - low
    ctf = vtkColorTransferFunction()
    ctf.SetColorSpaceToRGB()
    for x, r, g, b in COLOURS:
        ctf.AddRGBPoint(low + x * span, r, g, b)
    opacity = vtkPiecewiseFunction()
    for x, a in OPACITIES:
        opacity.AddPoint(low + x * span, a)
    table = [0.0] * (3 * TABLE_SIZE)
    ctf.GetTable(low, high, TABLE_SIZE, table)
    colours = vtkColorTransferFunction()
    colours.SetColorSpaceToRGB()
    extinction = vtkPiecewiseFunction()
    for i in range(TABLE_SIZE):
        x = low + span * i / (TABLE_SIZE - 1)
        colours.AddRGBPoint(x, table[3 * i], table[3 * i + 1], table[3 * i + 2])
        a = min(max(opacity.GetValue(x), 0.0), 1.0 - 2.0 ** -40)
        log2 = float(np.float32(math.log2(1.0 - a))) if a > 0 else 0.0
        extinction.AddPoint(x, -math.log(2.0) * log2)
    return colours, extinction


def camera_of(bounds):
    """An oblique camera outside the bounds, looking at their centre (view angle 30)."""
    centre = [(bounds[2 * a] + bounds[2 * a + 1]) / 2 for a in range(3)]
    diagonal = math.sqrt(sum((bounds[2 * a + 1] - bounds[2 * a]) ** 2 for a in range(3)))
    direction = np.array([0.45, -0.8, 0.4])
    direction /= np.linalg.norm(direction)
    position = np.array(centre) + 1.9 * diagonal * direction
    return list(position), centre, [0.0, 0.0, 1.0], 30.0


def render_vtk(grid, array, colours, extinction, unit, camera, shift):
    """VTK's image as float RGB (premultiplied, over black), rows bottom up."""
    grid.GetPointData().SetActiveScalars(array)
    mapper = vtkUnstructuredGridVolumeRayCastMapper()
    mapper.SetInputData(grid)
    mapper.SetRayIntegrator(vtkUnstructuredGridLinearRayIntegrator())
    mapper.AutoAdjustSampleDistancesOff()
    mapper.SetImageSampleDistance(1.0)
    prop = vtkVolumeProperty()
    prop.SetColor(colours)
    prop.SetScalarOpacity(extinction)
    prop.SetScalarOpacityUnitDistance(unit)
    prop.SetInterpolationTypeToLinear()
    prop.ShadeOff()
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    renderer = vtkRenderer()
    renderer.SetBackground(0, 0, 0)
    renderer.AddVolume(volume)
    position, focal, up, angle = camera
    cam = renderer.GetActiveCamera()
    cam.SetPosition(position)
    cam.SetFocalPoint(focal)
    cam.SetViewUp(up)
    cam.SetViewAngle(angle)
    if shift:
        cam.SetWindowCenter(1.0 / WIDTH, 1.0 / HEIGHT)
    renderer.ResetCameraClippingRange()
    window = vtkRenderWindow()
    window.SetSize(WIDTH, HEIGHT)
    window.SetMultiSamples(0)
    window.AddRenderer(renderer)
    window.Render()
    grab = vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.SetInputBufferTypeToRGB()
    grab.ReadFrontBufferOff()
    grab.Update()
    image = grab.GetOutput()
    rgb = vtk_to_numpy(image.GetPointData().GetScalars()).reshape(HEIGHT, WIDTH, 3)
    window.Finalize()
    return (rgb.astype(np.float64) + 0.5) / 255.0


def displayed(image):
    """image as vtkOpenGLRayCastImageDisplayHelper shows a ray image of its size: pixel p at
    ray position (p + 1/2) (size - 1) / size, linearly interpolated, along both axes."""
    for axis in (0, 1):
        n = image.shape[axis]
        position = (np.arange(n) + 0.5) * (n - 1) / n
        k = np.floor(position).astype(int)
        f = position - k
        shape = [1, 1, 1]
        shape[axis] = n
        f = f.reshape(shape)
        image = (1 - f) * np.take(image, k, axis=axis) + \
            f * np.take(image, np.minimum(k + 1, n - 1), axis=axis)
    return image


def main():
    args = parser(__doc__, ["fire", "cube"]).parse_args()
    os.makedirs(args.workdir, exist_ok=True)

    if args.scene == "fire":
        source, array = os.path.join(args.data_dir, "fire_ug.vtu"), "t"
    else:
        cube_scene(args)
        source, array = os.path.join(args.workdir, "colour-ramp.vtu"), "f"
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(source)
    tetrahedra = vtkDataSetTriangleFilter()
    tetrahedra.SetInputConnection(reader.GetOutputPort())
    tetrahedra.TetrahedraOnlyOn()
    tetrahedra.Update()
    grid = tetrahedra.GetOutput()
    path = os.path.join(args.workdir, "tetrahedra.vtu")
    writer = vtkXMLUnstructuredGridWriter()
    writer.SetFileName(path)
    writer.SetInputData(grid)
    writer.Write()

    # The renderer's scalar range: the array's, in float.
    values = vtk_to_numpy(grid.GetPointData().GetArray(array)).astype(np.float32)
    low, high = float(values.min()), float(values.max())
    bounds = grid.GetBounds()
    diagonal = math.sqrt(sum((bounds[2 * a + 1] - bounds[2 * a]) ** 2 for a in range(3)))
    unit = diagonal / 100.0
    camera = camera_of(bounds)
    preset = os.path.join(args.workdir, "preset.json")
    write_preset(preset, low, high)

    colours, extinction = table_transfer_function(low, high)
    vtk_images = {shift: render_vtk(grid, array, colours, extinction, unit, camera, shift)
                  for shift in (True, False)}

    position, focal, up, angle = camera
    camera_option = ",".join("%.17g" % v for v in list(position) + list(focal) + list(up) +
                             [angle])
    failures = []
    for integration in ("exact", "sampled"):
        raw = os.path.join(args.workdir, "hvr-%s.raw" % integration)
        run([args.hvr_render, "--quiet", "--input", path, "--array", array, "--tf", preset,
             "--unit-distance", "%.17g" % unit, "--camera", camera_option,
             "--size", "%dx%d" % (WIDTH, HEIGHT), "--background", "0,0,0,0",
             "--integration", integration, "--output", raw[:-4] + ".png", "--output-raw", raw])
        hvr = displayed(hvraccuracy.read_rgba(raw, WIDTH, HEIGHT))
        for shift, image in vtk_images.items():
            vtk_rgba = np.concatenate([image, hvr[..., 3:]], axis=2)
            e = hvraccuracy.errors(vtk_rgba, hvr)
            print("%s, hvr-render %s (default samples per ray) against VTK, rays %s: RMSE %.4g, "
                  "max %.4g (1/255), %d visible pixels"
                  % (args.scene, integration, "at pixel centres" if shift else
                     "left at VTK's pixel corners", e["rmse"], e["max"], e["visible_pixels"]),
                  flush=True)
            if shift and not e["rmse"] <= BAR:
                failures.append("%s, %s: RMSE %.4g above %g" % (args.scene, integration,
                                                                 e["rmse"], BAR))
            if shift and e["visible_pixels"] < WIDTH * HEIGHT // 20:
                failures.append("%s: only %d visible pixels" % (args.scene, e["visible_pixels"]))
    if failures:
        raise AssertionError("; ".join(failures))
    print("ok")


if __name__ == "__main__":
    main()
