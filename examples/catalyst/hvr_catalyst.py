# script-version: 2
# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""A Catalyst Python script (ParaView 5.11, version 2) that volume renders the simulation's
"input" grid with HVRPlugin's Hybrid Volume Renderer and writes one PNG per output step from
rank 0. The adaptor hands it every rank's piece; all ranks run it.

Settings come from the environment, with these defaults:
  HVR_PLUGIN                 path of HVRPlugin.so (default: the build tree's)
  HVR_CATALYST_ARRAY         point array to render (temperature)
  HVR_CATALYST_EVERY         render every N steps, and the steps the adaptor forces (10)
  HVR_CATALYST_OUTPUT        PNG names, printf of the step (hvr_python_%06d.png)
  HVR_CATALYST_OUTPUT_RAW    float RGBA names, printf of the step (none)
  HVR_CATALYST_SIZE          image size WxH (512x512)
  HVR_CATALYST_SAMPLES       samples per ray (500)
  HVR_CATALYST_MODE          Object order | Image order | Hybrid (Hybrid)
  HVR_CATALYST_EARLY_TERMINATION  Auto | On | Off (Auto)
"""
import os

from paraview import catalyst
from paraview.simple import *

_here = os.path.dirname(os.path.abspath(__file__))
_plugin = os.environ.get("HVR_PLUGIN") or os.path.join(
    _here, "..", "..", "build", "lib", "paraview-5.11", "plugins", "HVRPlugin", "HVRPlugin.so")
LoadPlugin(_plugin, remote=False, ns=globals())

every = int(os.environ.get("HVR_CATALYST_EVERY", "10"))
output = os.environ.get("HVR_CATALYST_OUTPUT", "hvr_python_%06d.png")
output_raw = os.environ.get("HVR_CATALYST_OUTPUT_RAW", "")

# The grid the adaptor names "input".
producer = TrivialProducer(registrationName="input")
renderer = HybridVolumeRenderer(registrationName="hvr", Input=producer)
renderer.Scalars = ["POINTS", os.environ.get("HVR_CATALYST_ARRAY", "temperature")]
renderer.ImageSize = [int(v) for v in os.environ.get("HVR_CATALYST_SIZE", "512x512").split("x")]
renderer.SamplesPerRay = int(os.environ.get("HVR_CATALYST_SAMPLES", "500"))
renderer.Mode = os.environ.get("HVR_CATALYST_MODE", "Hybrid")
renderer.EarlyRayTermination = os.environ.get("HVR_CATALYST_EARLY_TERMINATION", "Auto")

options = catalyst.Options()


# The steps this script asked for. ParaView also executes a version 2 script on the first step
# it sees, before the script could answer, so catalyst_execute checks.
requested = set()


def RequestDataDescription(description):
    """The steps this script renders: every HVR_CATALYST_EVERY steps, and any step the adaptor
    forces (the last). It asks for the whole mesh and every field."""
    if description.GetForceOutput() or description.GetTimeStep() % every == 0:
        requested.add(description.GetTimeStep())
        grid = description.GetInputDescriptionByName("input")
        grid.AllFieldsOn()
        grid.GenerateMeshOn()


def catalyst_execute(info):
    if info.timestep not in requested:
        return
    renderer.UpdatePipeline()
    # Every rank runs the filter; rank 0 holds the image.
    image = renderer.GetClientSideObject().GetOutputDataObject(0)
    if image.GetPointData().GetArray("RGBA") is None:
        return  # another rank, or the renderer failed and said why
    import hvr_paraview
    hvr_paraview.SavePNG(image, output % info.timestep)
    if output_raw:
        hvr_paraview.SaveRaw(image, output_raw % info.timestep)
