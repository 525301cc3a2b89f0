# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""The filter's ParaView defaults, in a real pvbatch run on disk_out_ref:
  - its colour map and opacity function are the selected array's own, ranged to the data: the
    default render equals an explicit one (UseArrayTransferFunction on a filter whose functions
    were cleared), and equals hvr-render given those functions as ParaView exports them;
  - its Opacity Unit Distance is ParaView's Scalar Opacity Unit Distance: the value ParaView's
    own Volume representation of the same data takes."""

import os

import hvrtest

SCRIPT = r'''
import json
import sys
from paraview.simple import *
plugin, data, workdir = sys.argv[1:4]
LoadPlugin(plugin, remote=True, ns=globals())
import hvr_paraview

reader = OpenDataFile(data)
# ParaView's data-dependent defaults come from the input's data information (the GUI's Apply
# updates the reader before the filter is made).
reader.UpdatePipeline()
record = {}
renderers = {}
for name in ("default", "explicit"):
    renderer = HybridVolumeRenderer(Input=reader)
    renderer.SamplesPerRay = 250
    renderer.ImageSize = [120, 90]
    renderers[name] = renderer
association, array = list(renderers["default"].Scalars)
colors, opacity = GetColorTransferFunction(array), GetOpacityTransferFunction(array)
record["array"] = array
record["default_is_the_arrays"] = [renderers["default"].ColorTransferFunction == colors,
                                   renderers["default"].ScalarOpacityFunction == opacity]
record["unit_distance"] = renderers["default"].OpacityUnitDistance
hvr_paraview.SaveRaw(hvr_paraview.FetchImage(renderers["default"]), workdir + "/default.raw")
ExportTransferFunction(colors, opacity, "array functions", workdir + "/functions.json")

explicit = renderers["explicit"]
explicit.ColorTransferFunction = None
explicit.ScalarOpacityFunction = None
hvr_paraview.UseArrayTransferFunction(explicit)
hvr_paraview.SaveRaw(hvr_paraview.FetchImage(explicit), workdir + "/explicit.raw")

# ParaView's own Volume representation of the same data, coloured by the same array.
display = Show(reader, CreateView("RenderView"))
display.SetRepresentationType("Volume")
ColorBy(display, (association, array))
record["paraview_unit_distance"] = display.ScalarOpacityUnitDistance
bounds = reader.GetDataInformation().GetBounds()
record["diagonal"] = sum((bounds[2 * a + 1] - bounds[2 * a]) ** 2 for a in range(3)) ** 0.5
json.dump(record, open(workdir + "/defaults.json", "w"))
'''


def main():
    p = hvrtest.parser(__doc__)
    p.add_argument("--pvbatch", required=True)
    args = hvrtest.setup(p.parse_args())
    script = hvrtest.write_script(args, "defaults.py", SCRIPT)
    disk = os.path.join(args.data_dir, "disk_out_ref.ex2")
    hvrtest.run([args.pvbatch, script, args.plugin, disk, args.workdir],
                hvrtest.environment(args))
    record = hvrtest.read_timings(os.path.join(args.workdir, "defaults.json"))
    size = (120, 90)
    default = hvrtest.read_raw(os.path.join(args.workdir, "default.raw"), size)

    print("default array %s; its colour map and opacity function are the filter's: %s" % (
        record["array"], record["default_is_the_arrays"]), flush=True)
    if record["default_is_the_arrays"] != [True, True]:
        raise AssertionError("the filter's default functions are not the array's own")
    explicit = hvrtest.read_raw(os.path.join(args.workdir, "explicit.raw"), size)
    hvrtest.assert_same_image(default, explicit, "defaults vs UseArrayTransferFunction")

    print("Opacity Unit Distance %.17g; ParaView's Volume takes %.17g; diagonal / 500 is %.6g"
          % (record["unit_distance"], record["paraview_unit_distance"],
             record["diagonal"] / 500), flush=True)
    if record["unit_distance"] != record["paraview_unit_distance"]:
        raise AssertionError("the unit distance default is not ParaView's")

    case = dict(input=disk, array=record["array"], mode="hybrid", size=size,
                samples_per_ray=250, tf=os.path.join(args.workdir, "functions.json"),
                unit_distance=record["unit_distance"])
    expected, _ = hvrtest.cli_reference(args, case, "cli")
    hvrtest.assert_same_image(default, expected, "defaults vs hvr-render with the array's "
                                                 "functions and ParaView's unit distance")


hvrtest.main(main)
