#!/usr/bin/python3
# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""A strongly graded CFD-like mesh for make bench-peers: flow past a cylinder in a channel.

The cross-section (a box with a cylinder of radius 0.5 cut out) is meshed in 2D by gmsh with a
boundary layer on the cylinder: the first layer is --first-layer thick and each next one --ratio
times thicker, out to where the triangles meet the wake's and then the far field's size. The
section is extruded along z in --layers equal steps, each prism cut into 3 tetrahedra, so the
tetrahedra's volumes span the span of the triangles' areas: more than 6 decades.

The point array "speed" is velocity-magnitude-like and smooth: the potential flow past the
cylinder, times a boundary-layer factor tanh(d / delta) of the distance d to the wall (sharp,
delta = 0.01, inside the boundary layer's cells), with a wake behind the cylinder that
meanders along z.

Writes a .vtu of VTK_TETRA cells that hvr-render and ParaView read, and prints the number of
tetrahedra, the smallest and largest cell volume and their span in decades."""

import argparse
import math
import os
import sys
import time

import numpy as np

RADIUS = 0.5
BOX = (-3.0, 9.0, -3.0, 3.0)  # x min, x max, y min, y max of the cross-section
BOUNDARY_LAYER_DELTA = 0.01


def mesh_section(args):
    """The 2D mesh of the cross-section extruded along z: node coordinates and tetrahedra."""
    import gmsh

    gmsh.initialize(["gmsh", "-v", "2" if not args.quiet else "0"])
    gmsh.option.setNumber("General.NumThreads", 0)
    gmsh.model.add("graded-cylinder")
    geo = gmsh.model.geo
    x0, x1, y0, y1 = BOX
    far = args.far_size
    corners = [geo.addPoint(x, y, 0, far) for x, y in ((x0, y0), (x1, y0), (x1, y1), (x0, y1))]
    box = [geo.addLine(corners[i], corners[(i + 1) % 4]) for i in range(4)]
    centre = geo.addPoint(0, 0, 0)
    rim = [geo.addPoint(RADIUS * math.cos(a), RADIUS * math.sin(a), 0, args.wall_size)
           for a in (0, math.pi / 2, math.pi, 3 * math.pi / 2)]
    circle = [geo.addCircleArc(rim[i], centre, rim[(i + 1) % 4]) for i in range(4)]
    outer = geo.addCurveLoop(box)
    inner = geo.addCurveLoop(circle)
    section = geo.addPlaneSurface([outer, inner])
    # Tetrahedra: each extruded prism is cut into three (recombine off).
    geo.extrude([(2, section)], 0, 0, args.height, numElements=[args.layers], recombine=False)
    geo.synchronize()

    field = gmsh.model.mesh.field
    # The boundary layer: a graded stack of thin triangles on the cylinder.
    layer = field.add("BoundaryLayer")
    field.setNumbers(layer, "CurvesList", circle)
    field.setNumber(layer, "Size", args.first_layer)
    field.setNumber(layer, "Ratio", args.ratio)
    field.setNumber(layer, "Thickness", args.layer_thickness)
    field.setNumber(layer, "Quads", 0)
    field.setAsBoundaryLayer(layer)
    # Around the cylinder and along the wake the triangles grow from the wall size to the far
    # field's size with the distance to the cylinder and to the wake's centre line.
    distance = field.add("Distance")
    field.setNumbers(distance, "CurvesList", circle)
    field.setNumber(distance, "NumPointsPerCurve", 200)
    near = field.add("Threshold")
    field.setNumber(near, "InField", distance)
    field.setNumber(near, "SizeMin", args.wall_size)
    field.setNumber(near, "SizeMax", far)
    field.setNumber(near, "DistMin", args.layer_thickness)
    field.setNumber(near, "DistMax", 2.5)
    wake = field.add("Box")
    field.setNumber(wake, "VIn", args.wake_size)
    field.setNumber(wake, "VOut", far)
    field.setNumber(wake, "XMin", 0.0)
    field.setNumber(wake, "XMax", x1)
    field.setNumber(wake, "YMin", -1.2)
    field.setNumber(wake, "YMax", 1.2)
    field.setNumber(wake, "ZMin", -1.0)
    field.setNumber(wake, "ZMax", args.height + 1.0)
    field.setNumber(wake, "Thickness", 1.5)
    smallest = field.add("Min")
    field.setNumbers(smallest, "FieldsList", [near, wake])
    field.setAsBackgroundMesh(smallest)
    gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
    gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
    gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0)
    gmsh.option.setNumber("Mesh.Algorithm", 6)
    gmsh.model.mesh.generate(3)

    tags, coordinates, _ = gmsh.model.mesh.getNodes()
    points = np.asarray(coordinates, dtype=np.float64).reshape(-1, 3)
    index = np.zeros(int(tags.max()) + 1, dtype=np.int64)
    index[tags.astype(np.int64)] = np.arange(len(tags))
    element_tags, nodes = gmsh.model.mesh.getElementsByType(4)  # 4: the 4-node tetrahedron
    tets = index[np.asarray(nodes, dtype=np.int64).reshape(-1, 4)]
    gmsh.finalize()
    # Only the points of the tetrahedra: gmsh's node list also holds the geometry's own points
    # (the circle's centre) and the lower-dimensional meshes' nodes.
    used, compact = np.unique(tets, return_inverse=True)
    return points[used], compact.reshape(-1, 4)


def speed(points, height):
    """The velocity-magnitude-like field at the points (free stream 1)."""
    x, y, z = points[:, 0], points[:, 1], points[:, 2]
    r2 = np.maximum(x * x + y * y, RADIUS * RADIUS)
    theta = np.arctan2(y, x)
    q = RADIUS * RADIUS / r2
    potential = np.sqrt(np.maximum(1.0 - 2.0 * q * np.cos(2.0 * theta) + q * q, 0.0))
    wall = np.tanh((np.sqrt(r2) - RADIUS) / BOUNDARY_LAYER_DELTA)
    # A wake that widens downstream and meanders with z, smooth at its start.
    behind = np.clip(x / RADIUS, 0.0, None)
    onset = 1.0 - np.exp(-behind * behind)
    width = RADIUS * (0.8 + 0.12 * behind)
    centre = 0.35 * RADIUS * np.sin(2.0 * math.pi * z / height + 0.6 * behind) * onset
    deficit = 0.75 * onset * np.exp(-((y - centre) / width) ** 2) / (1.0 + 0.08 * behind)
    return potential * wall * (1.0 - deficit)


def volumes(points, tets):
    p = points[tets]
    return np.einsum("ij,ij->i", np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]),
                     p[:, 3] - p[:, 0]) / 6.0


def write_vtu(path, points, tets, scalar):
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import VTK_TETRA, vtkCellArray, vtkUnstructuredGrid
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter

    grid = vtkUnstructuredGrid()
    vtk_points = vtkPoints()
    vtk_points.SetData(numpy_support.numpy_to_vtk(points, deep=True))
    grid.SetPoints(vtk_points)
    cells = vtkCellArray()
    offsets = np.arange(0, 4 * len(tets) + 1, 4, dtype=np.int64)
    cells.SetData(numpy_support.numpy_to_vtkIdTypeArray(offsets, deep=True),
                  numpy_support.numpy_to_vtkIdTypeArray(tets.ravel().astype(np.int64), deep=True))
    grid.SetCells(VTK_TETRA, cells)
    array = numpy_support.numpy_to_vtk(scalar.astype(np.float32), deep=True)
    array.SetName("speed")
    grid.GetPointData().SetScalars(array)
    writer = vtkXMLUnstructuredGridWriter()
    writer.SetFileName(path + ".part")
    writer.SetInputData(grid)
    writer.SetDataModeToAppended()
    writer.SetCompressorTypeToZLib()
    if not writer.Write():
        raise SystemExit("graded-mesh: error: cannot write '%s'; check that its folder exists"
                         % path)
    os.replace(path + ".part", path)


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--output", default="graded-cylinder.vtu")
    p.add_argument("--layers", type=int, default=14, help="tetrahedra layers along z")
    p.add_argument("--height", type=float, default=3.0, help="extent along z")
    p.add_argument("--first-layer", type=float, default=2e-6,
                   help="thickness of the boundary layer's first cells")
    p.add_argument("--ratio", type=float, default=1.3, help="growth of the boundary layer")
    p.add_argument("--layer-thickness", type=float, default=0.06,
                   help="thickness of the boundary layer")
    p.add_argument("--wall-size", type=float, default=0.02, help="cell size along the wall")
    p.add_argument("--wake-size", type=float, default=0.08, help="cell size in the wake")
    p.add_argument("--far-size", type=float, default=0.6, help="cell size of the far field")
    p.add_argument("--quiet", action="store_true")
    args = p.parse_args()
    start = time.monotonic()
    points, tets = mesh_section(args)
    v = volumes(points, tets)
    if not (v > 0).all():
        # gmsh orients extruded tetrahedra either way; VTK wants positive ones.
        flip = v < 0
        tets[flip] = tets[flip][:, [0, 2, 1, 3]]
        v = np.abs(v)
    if not (v > 0).all():
        raise SystemExit("graded-mesh: error: %d degenerate tetrahedra" % int((v <= 0).sum()))
    write_vtu(args.output, points, tets, speed(points, args.height))
    span = math.log10(v.max() / v.min())
    print("graded-mesh: wrote %s: %d tetrahedra, %d points, cell volumes %.3g to %.3g "
          "(%.1f decades), %.0f s" % (args.output, len(tets), len(points), v.min(), v.max(),
                                     span, time.monotonic() - start))
    return 0


if __name__ == "__main__":
    sys.exit(main())
