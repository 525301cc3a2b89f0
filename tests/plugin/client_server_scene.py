# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""Run by pvpython for TestClientServer.py --representation: disk_out_ref as HVR Volume,
coloured by Temp, with an opaque slice through it and its outline, at a set camera; saves the
screenshot and writes what the test checks (the ranks holding the volume's and the slice's
points). With --server it is a client of that pvserver, whose ranks get the data split by
RedistributeDataSet (each rank renders its own piece); without, everything is builtin."""

import argparse
import json
import os
import sys

from paraview import simple

sys.path.insert(0, os.path.join(os.environ["HVR_EXAMPLES"], "pvbatch"))
import hvr_script_common as common  # noqa: E402

SIZE = [240, 180]


def ranks_holding(source):
    """The ranks holding some of source's points: the range of Process Id Scalars' array."""
    ids = simple.ProcessIdScalars(Input=source)
    ids.UpdatePipeline()
    low, high = ids.GetDataInformation().GetPointDataInformation().GetArrayInformation(
        "ProcessId").GetComponentRange(0)
    simple.Delete(ids)
    return [int(low), int(high)]


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--server", metavar="HOST:PORT")
    p.add_argument("--plugin", required=True)
    p.add_argument("--input", required=True)
    p.add_argument("--output", required=True, help="the screenshot, PNG")
    p.add_argument("--record", required=True, help="what the test checks, JSON")
    args = p.parse_args()
    args.no_redistribute = False

    common.connect(args)
    common.load_plugin(args.plugin)
    source = common.open_input(args)
    view = simple.CreateView("RenderView")
    view.ViewSize = SIZE
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [0, 0, 0]
    # FXAA smooths the finished picture after the volumes in builtin, but not in client-server:
    # ParaView's own Volume representation differs by up to 99 (8-bit) along edges between the
    # two with FXAA on, and not at all with it off. The test compares compositing, without it.
    view.UseFXAA = 0

    volume = simple.Show(source, view)
    volume.SetRepresentationType("HVR Volume")
    simple.ColorBy(volume, ("POINTS", "Temp"))
    volume.RescaleTransferFunctionToDataRange(False, True)
    volume.HVRSamplesPerRay = 250
    # Opaque geometry on every rank: a slice through the middle of the disk, and its outline.
    cut = simple.Slice(Input=source)
    cut.SliceType.Normal = [0, 1, 0]
    cut.SliceType.Origin = [0, 0, 0]
    cut_display = simple.Show(cut, view)
    cut_display.ColorArrayName = ["POINTS", ""]
    cut_display.AmbientColor = cut_display.DiffuseColor = [0.9, 0.8, 0.2]
    outline = simple.Show(simple.Outline(Input=source), view)
    outline.ColorArrayName = ["POINTS", ""]
    outline.AmbientColor = outline.DiffuseColor = [1.0, 1.0, 1.0]

    simple.ResetCamera(view)
    camera = view.GetActiveCamera()
    camera.Azimuth(40)
    camera.Elevation(25)
    simple.Render(view)
    simple.SaveScreenshot(args.output, view, ImageResolution=SIZE, TransparentBackground=0)
    with open(args.record, "w") as f:
        json.dump({"partitions": simple.servermanager.ActiveConnection.GetNumberOfDataPartitions(),
                   "volume_ranks": ranks_holding(source), "slice_ranks": ranks_holding(cut)}, f)


main()
