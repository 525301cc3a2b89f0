# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
# Run inside the paraview GUI (paraview --script=representation_script.py --exit) by
# TestRepresentation.py. It shows disk_out_ref as HVR Volume, the way a user picks it from the
# Representation menu, coloured by Temp with the array's own colour map and opacity function,
# takes screenshots at a set camera, after a turn of the camera, and after an edit of the
# opacity function through its proxy, with Shade on, then a slab of constant colour and opacity cut by an
# opaque plane, with and without the volume. It writes the screenshots, the transfer
# functions (ParaView's export), the cameras and the unit distances for TestRepresentation.py.
import os
import sys

from paraview.simple import *

sys.path.insert(0, os.environ["HVR_GUI_SCRIPTS"])
import gui_common  # noqa: E402

workdir = gui_common.WORKDIR
SIZE = [200, 150]


def camera_of(view):
    c = view.GetActiveCamera()
    return list(c.GetPosition()) + list(c.GetFocalPoint()) + list(c.GetViewUp()) + [
        c.GetViewAngle()]


def shot(view, name):
    SaveScreenshot(os.path.join(workdir, name + ".png"), view, ImageResolution=SIZE,
                   TransparentBackground=0)


def main():
    LoadPlugin(os.environ["HVR_PLUGIN"], remote=False, ns=globals())
    record = {"size": SIZE}
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = SIZE
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [0, 0, 0]

    # disk_out_ref as HVR Volume, coloured by Temp.
    reader = OpenDataFile(os.environ["HVR_GUI_INPUT"])
    display = Show(reader, view)
    display.SetRepresentationType("HVR Volume")
    ColorBy(display, ("POINTS", "Temp"))
    display.RescaleTransferFunctionToDataRange(False, True)
    display.HVRSamplesPerRay = 250
    colors = GetColorTransferFunction("Temp")
    opacity = GetOpacityTransferFunction("Temp")
    record["unit_distance"] = display.ScalarOpacityUnitDistance
    # What ParaView's progress bar listens to: the representation's progress events.
    record["progress"] = []
    hvr_volume = display.GetClientSideObject().GetActiveRepresentation()
    hvr_volume.AddObserver("ProgressEvent",
                           lambda caller, event: record["progress"].append(caller.GetProgress()))
    ResetCamera(view)
    camera = view.GetActiveCamera()
    camera.Azimuth(40)
    camera.Elevation(25)
    Render(view)
    for name in ("first", "turned", "edited", "shaded"):
        if name == "turned":
            camera.Azimuth(70)
            camera.Elevation(-30)
        if name == "edited":
            # An edit as the opacity editor makes it, through the opacity function's proxy.
            low, high = colors.RGBPoints[0], colors.RGBPoints[-4]
            opacity.Points = [low, 0.0, 0.5, 0.0, low + 0.6 * (high - low), 0.05, 0.5, 0.0,
                              high, 0.5, 0.5, 0.0]
        if name == "shaded":
            # ParaView's own shading properties, as the Volume representation has them.
            display.Shade = 1
            display.Specular = 0.3
        Render(view)
        shot(view, name)
        record[name] = camera_of(view)
        ExportTransferFunction(colors, opacity, "HVR representation test " + name,
                               os.path.join(workdir, name + ".json"))
    Hide(reader, view)

    # A slab of constant colour and opacity (the wavelet's cells, a transfer function flat over
    # its range) cut by an opaque plane facing the camera.
    slab = Wavelet()
    slab_display = Show(slab, view)
    slab_display.SetRepresentationType("HVR Volume")
    ColorBy(slab_display, ("POINTS", "RTData"))
    slab_display.HVRSamplesPerRay = 1000
    slab_display.ScalarOpacityUnitDistance = 4.0
    low, high = 0.0, 1000.0
    slab_colors = GetColorTransferFunction("RTData")
    slab_colors.RGBPoints = [low, 0.2, 0.5, 0.9, high, 0.2, 0.5, 0.9]
    slab_colors.AutomaticRescaleRangeMode = "Never"
    slab_opacity = GetOpacityTransferFunction("RTData")
    slab_opacity.Points = [low, 0.3, 0.5, 0.0, high, 0.3, 0.5, 0.0]
    plane = Plane(Origin=[-40, -40, 2], Point1=[40, -40, 2], Point2=[-40, 40, 2])
    plane_display = Show(plane, view)
    plane_display.ColorArrayName = ["POINTS", ""]
    plane_display.AmbientColor = plane_display.DiffuseColor = [1.0, 0.8, 0.0]
    view.CameraPosition = [0, 0, 60]
    view.CameraFocalPoint = [0, 0, 0]
    view.CameraViewUp = [0, 1, 0]
    view.CameraViewAngle = 30
    Render(view)
    shot(view, "slab")
    record["slab"] = camera_of(view)
    Hide(slab, view)
    Render(view)
    shot(view, "plane")
    return record


gui_common.run(main, "representation.json")
