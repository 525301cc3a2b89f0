#!/usr/bin/python3
# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""The inputs make bench-peers gives every renderer, checked from the files:

--check graded-mesh: scripts/graded-mesh.py (coarsened along z, to be quick) writes a valid mesh
  of tetrahedra whose cell volumes span at least 6 decades, all positive, that tiles its domain:
  the volumes sum to the box's minus the cylinder's, (12 x 6 - pi 0.5^2) x 3, to within what
  the polygonal circle leaves out; its speed lies in [0, 2] (the potential flow's largest is
  twice the free stream) and is 0 on the cylinder's wall.
--check tetrahedra: the .vtu hvr-tetrahedra writes holds the tetrahedra hvr-render renders:
  hvr-render gives the same image from it as from the input it was made of (fire_ug's
  hexahedra, split by the renderer)."""
import argparse
import math
import os
import subprocess
import sys

import numpy as np


def read_grid(path):
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    points = numpy_support.vtk_to_numpy(grid.GetPoints().GetData()).astype(np.float64)
    types = numpy_support.vtk_to_numpy(grid.GetCellTypesArray())
    connectivity = numpy_support.vtk_to_numpy(grid.GetCells().GetConnectivityArray())
    offsets = numpy_support.vtk_to_numpy(grid.GetCells().GetOffsetsArray())
    speed = numpy_support.vtk_to_numpy(grid.GetPointData().GetArray("speed"))
    return points, types, connectivity, offsets, speed


def check_graded_mesh(args):
    path = os.path.join(args.workdir, "graded-coarse.vtu")
    out = subprocess.run([sys.executable, args.script, "--layers", "1", "--output", path,
                          "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         text=True)
    print(out.stdout)
    assert out.returncode == 0, "graded-mesh.py failed"
    points, types, connectivity, offsets, speed = read_grid(path)
    assert (types == 10).all(), "cells other than VTK_TETRA (10): %s" % set(types.tolist())
    assert (np.diff(offsets) == 4).all()
    tets = connectivity.reshape(-1, 4)
    assert tets.min() >= 0 and tets.max() < len(points)
    assert len(np.unique(tets)) == len(points), "points no tetrahedron uses"
    p = points[tets]
    volume = np.einsum("ij,ij->i", np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]),
                       p[:, 3] - p[:, 0]) / 6.0
    assert (volume > 0).all(), "%d tetrahedra not positively oriented" % (volume <= 0).sum()
    span = math.log10(volume.max() / volume.min())
    print("%d tetrahedra, volumes %.3g to %.3g: %.2f decades" % (len(tets), volume.min(),
                                                                 volume.max(), span))
    assert span >= 6.0, "cell volumes span %.2f decades, not 6" % span
    domain = (12.0 * 6.0 - math.pi * 0.25) * 3.0
    # The circle is a polygon of more than 100 sides: it leaves out less than 1e-3 of its area.
    assert abs(volume.sum() - domain) <= 1e-3 * math.pi * 0.25 * 3.0, \
        "the volumes sum to %.9g, not %.9g" % (volume.sum(), domain)
    assert speed.min() >= 0.0 and speed.max() <= 2.0, (speed.min(), speed.max())
    radius = np.hypot(points[:, 0], points[:, 1])
    wall = np.abs(radius - 0.5) < 5e-7
    assert wall.sum() > 100, "no points on the wall"
    assert np.abs(speed[wall]).max() < 1e-6, "speed on the wall %g" % np.abs(speed[wall]).max()


def check_tetrahedra(args):
    fire = os.path.join(args.data_dir, "fire_ug.vtu")
    grid = os.path.join(args.workdir, "fire-tetrahedra.vtu")
    subprocess.run([os.path.join(args.build, "bin", "hvr-tetrahedra"), "--input", fire,
                    "--array", "t", "--write", grid], check=True)
    images = []
    for source in (fire, grid):
        raw = os.path.join(args.workdir, os.path.basename(source) + ".raw")
        subprocess.run([os.path.join(args.build, "bin", "hvr-render"), "--quiet", "--input",
                        source, "--array", "t", "--size", "96x96", "--output",
                        raw + ".png", "--output-raw", raw], check=True)
        images.append(np.fromfile(raw, dtype="<f4"))
    difference = float(np.abs(images[0] - images[1]).max())
    print("largest difference between the two images: %g" % difference)
    assert images[0].max() > 0.05, "the image is empty"
    assert difference == 0.0, "hvr-render differs on hvr-tetrahedra's grid by %g" % difference


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--check", choices=["graded-mesh", "tetrahedra"], required=True)
    p.add_argument("--build")
    p.add_argument("--data-dir")
    p.add_argument("--script")
    p.add_argument("--workdir", required=True)
    args = p.parse_args()
    os.makedirs(args.workdir, exist_ok=True)
    {"graded-mesh": check_graded_mesh, "tetrahedra": check_tetrahedra}[args.check](args)
    print("ok")


if __name__ == "__main__":
    main()
