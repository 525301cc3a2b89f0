# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""pvpython helpers for the Hybrid Volume Renderer filter, embedded in HVRPlugin.

After ``LoadPlugin(...)``, ``import hvr_paraview`` gives:

- ``CopyViewCamera(renderer, view=None)``: the view's camera (and size) into the filter;
- ``UseArrayTransferFunction(renderer, array=None)``: the array's ParaView colour map and
  opacity function into the filter, ranged to the data;
- ``FetchImage(renderer)``: the rendered vtkImageData from rank 0, on the client;
- ``ShowImage(renderer, view=None)``: the image in a render view, as its colours;
- ``TimingTable(image)``, ``FormatTimingTable(table)``, ``WriteTimings(table, path, **info)``;
- ``SavePNG(image, path)``, ``SaveRaw(image, path)``.
"""

import json
import os

from paraview import servermanager
from paraview import simple

_LOAD_IMBALANCE = "LoadImbalance"


def CopyViewCamera(renderer, view=None, size=True):
    """Copies the render view's camera into the filter and switches it to the explicit camera.
    With size=True the image size becomes the view's size, so the picture frames the same."""
    view = view or simple.GetActiveView()
    if view is None:
        raise RuntimeError("CopyViewCamera: there is no active render view; pass view=")
    renderer.CameraMode = "Explicit"
    renderer.CameraPosition = list(view.CameraPosition)
    renderer.CameraFocalPoint = list(view.CameraFocalPoint)
    renderer.CameraViewUp = list(view.CameraViewUp)
    renderer.CameraViewAngle = view.CameraViewAngle
    if size:
        renderer.ImageSize = list(view.ViewSize)


def _selected_array(renderer):
    scalars = list(renderer.Scalars)
    if len(scalars) < 2 or not scalars[1]:
        raise RuntimeError("the filter has no scalar array selected; set Scalars")
    return scalars[0], scalars[1]


def UseArrayTransferFunction(renderer, array=None, rescale=True):
    """Uses the array's own colour map and opacity function (the ones ParaView's colour map
    editor edits). With rescale=True both are ranged to the array's data range."""
    association, name = _selected_array(renderer) if array is None else ("POINTS", array)
    colors = simple.GetColorTransferFunction(name)
    opacity = simple.GetOpacityTransferFunction(name)
    if rescale:
        source = renderer.Input
        info = source.GetDataInformation()
        attributes = info.GetCellDataInformation() if association == "CELLS" else \
            info.GetPointDataInformation()
        array_info = attributes.GetArrayInformation(name)
        if array_info is None:
            raise RuntimeError("the input has no array named '%s'" % name)
        low, high = array_info.GetComponentRange(0)
        colors.RescaleTransferFunction(low, high)
        opacity.RescaleTransferFunction(low, high)
    renderer.ColorTransferFunction = colors
    renderer.ScalarOpacityFunction = opacity
    return colors, opacity


def FetchImage(renderer):
    """The image rank 0 holds, brought to the client (pvbatch, pvpython or the GUI)."""
    renderer.UpdatePipeline()
    if renderer.GetDataInformation().GetNumberOfPoints() == 0:
        raise RuntimeError("the Hybrid Volume Renderer produced no image; its error message "
                           "is above (or in the Output Messages window)")
    return servermanager.Fetch(renderer, 0)


def ShowImage(renderer, view=None):
    """Shows the filter's image in the render view as its colours: a Slice of its RGBA with Map
    Scalars off (ParaView 5.11 has no hint by which a filter turns it off for its output), the
    view in 2D, looking at the image. Returns the display."""
    view = view or simple.GetActiveViewOrCreate("RenderView")
    display = simple.Show(renderer, view)
    simple.ColorBy(display, ("POINTS", "RGBA"))
    display.MapScalars = 0
    view.InteractionMode = "2D"
    view.CameraPosition = [0, 0, 1]
    view.CameraFocalPoint = [0, 0, 0]
    view.CameraViewUp = [0, 1, 0]
    simple.ResetCamera(view)
    return display


def TimingTable(image):
    """{'per_rank': {metric: [value per rank]}, 'load_imbalance': {phase: value}} from the
    image's field data."""
    fields = image.GetFieldData()
    per_rank, imbalance = {}, {}
    for i in range(fields.GetNumberOfArrays()):
        array = fields.GetArray(i)
        name = array.GetName()
        values = [array.GetValue(j) for j in range(array.GetNumberOfTuples())]
        if name.endswith(_LOAD_IMBALANCE):
            imbalance[name[: -len(_LOAD_IMBALANCE)] + "Seconds"] = values[0]
        else:
            per_rank[name] = values
    if not per_rank:
        raise RuntimeError("the image has no timing table; is it the filter's rank-0 output?")
    return {"per_rank": per_rank, "load_imbalance": imbalance}


def FormatTimingTable(table):
    """The table as hvr-render prints it: a row per metric, a column per rank."""
    per_rank, imbalance = table["per_rank"], table["load_imbalance"]
    ranks = len(next(iter(per_rank.values())))
    lines = ["%-28s" % "metric \\ rank" + "".join(" %12d" % r for r in range(ranks)) +
             " %12s" % "imbalance"]
    for name, values in per_rank.items():
        timed = name in imbalance
        row = "%-28s" % name + "".join((" %12.4f" if timed else " %12.0f") % v for v in values)
        if timed:
            row += " %12.3f" % imbalance[name]
        lines.append(row)
    return "\n".join(lines)


def WriteTimings(table, path, **info):
    """Writes the table as JSON (the schema of hvr-render --timings), whole or not at all."""
    document = dict(info)
    document["ranks"] = len(next(iter(table["per_rank"].values())))
    document.update(table)
    partial = path + ".part"
    with open(partial, "w") as out:
        json.dump(document, out, indent=2)
    os.replace(partial, path)


def SaveRaw(image, path):
    """Writes the image's RGBAFloat array as raw little-endian floats, rows bottom up (the format
    of hvr-render --output-raw), whole or not at all."""
    from vtkmodules.util.numpy_support import vtk_to_numpy

    rgba = image.GetPointData().GetArray("RGBAFloat")
    if rgba is None:
        raise RuntimeError("the image has no RGBAFloat array; is it the filter's rank-0 output?")
    partial = path + ".part"
    vtk_to_numpy(rgba).astype("<f4").tofile(partial)
    os.replace(partial, path)


def SavePNG(image, path):
    """Writes the image's RGBA array as a PNG, whole or not at all."""
    from vtkmodules.vtkIOImage import vtkPNGWriter

    image.GetPointData().SetActiveScalars("RGBA")
    writer = vtkPNGWriter()
    writer.SetInputData(image)
    partial = path + ".part.png"
    writer.SetFileName(partial)
    writer.Write()
    if writer.GetErrorCode():
        raise RuntimeError("cannot write '%s'" % path)
    os.replace(partial, path)
