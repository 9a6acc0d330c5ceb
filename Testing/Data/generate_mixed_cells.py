# SPDX-License-Identifier: BSD-3-Clause
"""Writes MixedCells.vtu: a conforming volume mesh of hexahedra, wedges, pyramids and tetrahedra
with a double and an integer point array (run once; the .vtu is committed).

    /usr/bin/python3 Testing/Data/generate_mixed_cells.py [OUT.vtu]

A rectilinear lattice of NX x NY x NZ boxes (uneven spacing, so every face is a rectangle),
filled by horizontal layers:
- k = 0, 1: one hexahedron per box;
- k = 2: two wedges per box, split along the plane through the edges (x0, z0) and (x1, z1), so
  their triangles lie on the y faces (matching those of the neighbouring box) and their
  quadrilaterals on the x and z faces;
- k = 3: a point at the box centre, a pyramid on the bottom face and on each side face, and two
  tetrahedra on the top face, split along its (x0, y0)-(x1, y1) diagonal;
- k = 4, 5: six tetrahedra per box (the Kuhn split around the diagonal (0,0,0)-(1,1,1)), whose
  bottom faces have that same diagonal.
So a quadrilateral is only ever shared by two non-tetrahedral cells (split alike by
vtkDataSetTriangleFilter, which orders by point id) and a triangle by two cells that have it as
a face: the tetrahedralization has no inner boundary. The script checks it (boundary area equals
the box's surface, tet volume equals the box's volume, no face shared by more than two tets).

Point arrays: "Wave" (vtkDoubleArray), a smooth analytic field; "Index" (vtkIntArray), the
lattice index i + 2 j + 3 k (the centre points: the rounded mean of their box's corners).
"""
import math
import sys

from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkIntArray, vtkPoints
from vtkmodules.vtkCommonDataModel import (VTK_HEXAHEDRON, VTK_PYRAMID, VTK_TETRA, VTK_WEDGE,
                                           vtkUnstructuredGrid)
from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter

NX, NY, NZ = 10, 10, 6
XS = [i * (1.0 + 0.04 * i) for i in range(NX + 1)]
YS = [j * (1.0 - 0.03 * j) for j in range(NY + 1)]
ZS = [0.8 * k * (1.0 + 0.05 * k) for k in range(NZ + 1)]


def wave(x, y, z):
    """Smooth field: a Gaussian blob over a slow oscillation."""
    cx, cy, cz = 0.55 * XS[-1], 0.45 * YS[-1], 0.5 * ZS[-1]
    r2 = ((x - cx) / XS[-1]) ** 2 + ((y - cy) / YS[-1]) ** 2 + ((z - cz) / ZS[-1]) ** 2
    return 2.0 * math.exp(-8.0 * r2) + 0.5 * math.sin(0.7 * x) * math.cos(0.9 * y) + 0.1 * z


def pid(i, j, k):
    return i + (NX + 1) * (j + (NY + 1) * k)


def sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def det(p0, p1, p2, p3):
    a, b, c = sub(p1, p0), sub(p2, p0), sub(p3, p0)
    return (a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2]) +
            a[2] * (b[0] * c[1] - b[1] * c[0]))


def build():
    coords, index = [], []
    for k in range(NZ + 1):
        for j in range(NY + 1):
            for i in range(NX + 1):
                coords.append((XS[i], YS[j], ZS[k]))
                index.append(i + 2 * j + 3 * k)
    cells = []  # (type, point ids)

    def tet(a, b, c, d):
        # Positively oriented, as VTK_TETRA expects (det[p1-p0, p2-p0, p3-p0] > 0).
        if det(coords[a], coords[b], coords[c], coords[d]) < 0:
            b, c = c, b
        cells.append((VTK_TETRA, [a, b, c, d]))

    for k in range(NZ):
        for j in range(NY):
            for i in range(NX):
                v = {(a, b, c): pid(i + a, j + b, k + c)
                     for a in (0, 1) for b in (0, 1) for c in (0, 1)}
                if k < 2:
                    cells.append((VTK_HEXAHEDRON, [v[0, 0, 0], v[1, 0, 0], v[1, 1, 0], v[0, 1, 0],
                                                   v[0, 0, 1], v[1, 0, 1], v[1, 1, 1],
                                                   v[0, 1, 1]]))
                elif k == 2:
                    # VTK_WEDGE: (0,1,2) has its right-hand normal pointing away from (3,4,5).
                    cells.append((VTK_WEDGE, [v[0, 0, 0], v[1, 0, 1], v[1, 0, 0],
                                              v[0, 1, 0], v[1, 1, 1], v[1, 1, 0]]))
                    cells.append((VTK_WEDGE, [v[0, 0, 0], v[0, 0, 1], v[1, 0, 1],
                                              v[0, 1, 0], v[0, 1, 1], v[1, 1, 1]]))
                elif k == 3:
                    corners = list(v.values())
                    centre = len(coords)
                    coords.append(tuple(sum(coords[c][a] for c in corners) / 8.0
                                        for a in range(3)))
                    index.append(int(round(sum(index[c] for c in corners) / 8.0)))
                    # VTK_PYRAMID: the base (0,1,2,3) has its right-hand normal towards the apex.
                    faces = [
                        [v[0, 0, 0], v[0, 1, 0], v[1, 1, 0], v[1, 0, 0]],  # z = 0
                        [v[0, 0, 0], v[1, 0, 0], v[1, 0, 1], v[0, 0, 1]],  # y = 0
                        [v[0, 1, 0], v[0, 1, 1], v[1, 1, 1], v[1, 1, 0]],  # y = 1
                        [v[0, 0, 0], v[0, 0, 1], v[0, 1, 1], v[0, 1, 0]],  # x = 0
                        [v[1, 0, 0], v[1, 1, 0], v[1, 1, 1], v[1, 0, 1]],  # x = 1
                    ]
                    for f in faces:
                        cells.append((VTK_PYRAMID, f + [centre]))
                    tet(v[0, 0, 1], v[1, 0, 1], v[1, 1, 1], centre)
                    tet(v[0, 0, 1], v[1, 1, 1], v[0, 1, 1], centre)
                else:
                    # Kuhn split: one tet per path (0,0,0) -> (1,1,1) along the axes.
                    for order in ((0, 1, 2), (0, 2, 1), (1, 0, 2), (1, 2, 0), (2, 0, 1),
                                  (2, 1, 0)):
                        p = [0, 0, 0]
                        path = [v[tuple(p)]]
                        for axis in order:
                            p[axis] = 1
                            path.append(v[tuple(p)])
                        tet(*path)
    grid = vtkUnstructuredGrid()
    points = vtkPoints()
    points.SetDataTypeToDouble()
    for c in coords:
        points.InsertNextPoint(c)
    grid.SetPoints(points)
    for t, ids in cells:
        grid.InsertNextCell(t, len(ids), ids)
    w = vtkDoubleArray()
    w.SetName("Wave")
    n = vtkIntArray()
    n.SetName("Index")
    for c, m in zip(coords, index):
        w.InsertNextValue(wave(*c))
        n.InsertNextValue(m)
    grid.GetPointData().AddArray(w)
    grid.GetPointData().AddArray(n)
    grid.GetPointData().SetActiveScalars("Wave")
    return grid


def check(grid):
    """The tetrahedralization of grid covers the box once and has no inner boundary."""
    tri = vtkDataSetTriangleFilter()
    tri.SetInputData(grid)
    tri.TetrahedraOnlyOn()
    tri.Update()
    tets = tri.GetOutput()
    faces = {}
    volume = 0.0
    for c in range(tets.GetNumberOfCells()):
        ids = [tets.GetCell(c).GetPointId(a) for a in range(4)]
        p = [tets.GetPoint(a) for a in ids]
        volume += abs(det(*p)) / 6.0
        for f in ((1, 2, 3), (0, 2, 3), (0, 1, 3), (0, 1, 2)):
            key = tuple(sorted(ids[a] for a in f))
            faces[key] = faces.get(key, 0) + 1
    area = 0.0
    for key, count in faces.items():
        if count > 2:
            sys.exit("face %s shared by %d tets" % (key, count))
        if count == 1:
            a, b, c = (tets.GetPoint(x) for x in key)
            u, v = sub(b, a), sub(c, a)
            n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
            area += 0.5 * math.sqrt(n[0] ** 2 + n[1] ** 2 + n[2] ** 2)
    lx, ly, lz = XS[-1], YS[-1], ZS[-1]
    box_area, box_volume = 2 * (lx * ly + ly * lz + lz * lx), lx * ly * lz
    print("%d cells -> %d tets; volume %.9g (box %.9g), boundary area %.9g (box %.9g)" % (
        grid.GetNumberOfCells(), tets.GetNumberOfCells(), volume, box_volume, area, box_area))
    if abs(volume - box_volume) > 1e-9 * box_volume or abs(area - box_area) > 1e-9 * box_area:
        sys.exit("the tetrahedralization is not conforming")


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "MixedCells.vtu"
    grid = build()
    counts = {}
    for c in range(grid.GetNumberOfCells()):
        counts[grid.GetCellType(c)] = counts.get(grid.GetCellType(c), 0) + 1
    print("points %d, hexahedra %d, wedges %d, pyramids %d, tetrahedra %d" % (
        grid.GetNumberOfPoints(), counts[VTK_HEXAHEDRON], counts[VTK_WEDGE], counts[VTK_PYRAMID],
        counts[VTK_TETRA]))
    check(grid)
    writer = vtkXMLUnstructuredGridWriter()
    writer.SetFileName(out)
    writer.SetInputData(grid)
    writer.SetDataModeToAppended()
    writer.EncodeAppendedDataOff()
    writer.SetCompressorTypeToZLib()
    writer.Write()
    print("wrote " + out)


if __name__ == "__main__":
    main()
