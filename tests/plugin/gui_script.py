# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
# Run inside the paraview GUI (paraview --script=gui_script.py --exit) by TestGui.py. It loads the
# plugin, opens the data in a render view, turns the view's camera, applies the filter with the
# array's own colour map and opacity function and the view's camera (hvr_paraview), renders,
# edits the opacity function and renders again, and shows the image in the view for a
# screenshot. It writes the images, the transfer functions (ParaView's export) and the camera
# for TestGui.py to compare with hvr-render.
import os
import sys

from paraview.simple import *

sys.path.insert(0, os.environ["HVR_GUI_SCRIPTS"])
import gui_common  # noqa: E402

workdir = gui_common.WORKDIR


def main():
    LoadPlugin(os.environ["HVR_PLUGIN"], remote=True, ns=globals())
    import hvr_paraview

    reader = OpenDataFile(os.environ["HVR_GUI_INPUT"])
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [400, 300]
    Show(reader, view)
    ResetCamera(view)
    camera = view.GetActiveCamera()
    camera.Azimuth(40)
    camera.Elevation(25)
    Render(view)

    renderer = HybridVolumeRenderer(Input=reader)
    renderer.Scalars = ["POINTS", "Temp"]
    renderer.SamplesPerRay = 250
    colors, opacity = hvr_paraview.UseArrayTransferFunction(renderer)
    hvr_paraview.CopyViewCamera(renderer, view, size=False)
    renderer.ImageSize = [120, 90]
    record = {"camera": list(renderer.CameraPosition) + list(renderer.CameraFocalPoint) +
              list(renderer.CameraViewUp) + [renderer.CameraViewAngle], "renders": [],
              "progress": [], "unit_distance": renderer.OpacityUnitDistance}
    # What ParaView's progress bar listens to.
    algorithm = renderer.GetClientSideObject()
    algorithm.AddObserver("ProgressEvent",
                          lambda caller, event: record["progress"].append(caller.GetProgress()))


    def render(name):
        image = hvr_paraview.FetchImage(renderer)
        hvr_paraview.SaveRaw(image, os.path.join(workdir, name + ".raw"))
        ExportTransferFunction(colors, opacity, "HVR GUI test " + name,
                               os.path.join(workdir, name + ".json"))
        record["renders"].append(name)


    render("first")
    # An edit as the opacity editor makes it: the filter must render again with the new function.
    low, high = colors.RGBPoints[0], colors.RGBPoints[-4]
    opacity.Points = [low, 0.0, 0.5, 0.0, low + 0.6 * (high - low), 0.05, 0.5, 0.0,
                      high, 0.5, 0.5, 0.0]
    render("edited")

    Hide(reader, view)
    # The image over opaque black, for the screenshot (the default background is transparent).
    renderer.Background = [0, 0, 0, 1]
    hvr_paraview.ShowImage(renderer, view)
    Render(view)
    SaveScreenshot(os.path.join(workdir, "screenshot.png"), view, ImageResolution=[400, 300])
    return record


gui_common.run(main, "gui.json")
