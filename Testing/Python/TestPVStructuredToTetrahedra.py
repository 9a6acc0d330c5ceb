# SPDX-License-Identifier: BSD-3-Clause
"""pvpython test: the TetSpan plugin's filters through paraview.simple on the Blunt Fin.

Reads the Blunt Fin with ParaView's own PLOT3DReader (settings of Testing/Data/README.md),
applies "Structured To Tetrahedra" in both modes, then "Tetrahedral Connectivity", and checks
the counts and the arrays. Exits non-zero on any failure.
"""
from paraview.simple import *  # noqa: F401,F403
from tetspan_pvtest import bluntfin_reader, check as quiet_check, finish, parse_args  # noqa: E402
from paraview import servermanager

args = parse_args(__doc__)


def check(cond, what):
    quiet_check(cond, what, quiet=True)  # many checks: print the failures only


LoadPlugin(args.plugin, ns=globals())
check("StructuredToTetrahedra" in globals(), "StructuredToTetrahedra defined by the plugin")
check("TetrahedralConnectivity" in globals(), "TetrahedralConnectivity defined by the plugin")

reader = bluntfin_reader(args.data)
reader.UpdatePipeline()

tets = StructuredToTetrahedra(Input=reader)
tets.UpdatePipeline()
info = tets.GetDataInformation()
check(info.GetNumberOfCells() == 187395, "five-tet cells %d == 187395" % info.GetNumberOfCells())
check(info.GetNumberOfPoints() == 40960, "points %d == 40960" % info.GetNumberOfPoints())
check(tets.PointData.GetArray("Density") is not None, "Density passed to the tets")

tets.Mode = "Six Tetrahedra"
tets.UpdatePipeline()
info = tets.GetDataInformation()
check(info.GetNumberOfCells() == 224874, "six-tet cells %d == 224874" % info.GetNumberOfCells())
tets.Mode = "Five Tetrahedra"

conn = TetrahedralConnectivity(Input=tets)
conn.UpdatePipeline()
out = servermanager.Fetch(conn)
check(out.GetNumberOfCells() == 187395, "connectivity cells %d" % out.GetNumberOfCells())
nb = out.GetCellData().GetArray("TetSpanNeighbors")
nf = out.GetCellData().GetArray("TetSpanNeighborFaces")
check(nb is not None and nb.GetNumberOfComponents() == 4, "TetSpanNeighbors, 4 components")
check(nf is not None and nf.GetNumberOfComponents() == 4, "TetSpanNeighborFaces, 4 components")
fd = out.GetFieldData()
for name in ("TetSpanBoundaryFaces", "TetSpanNonManifoldFaces", "TetSpanDegenerateTets",
             "TetSpanFlippedTets", "TetSpanDuplicatePoints"):
    check(fd.GetArray(name) is not None, name + " present")
if fd.GetArray("TetSpanBoundaryFaces") is not None:
    # 2 triangles per boundary quad of the 40x32x32 grid.
    expected = 2 * 2 * (39 * 31 + 31 * 31 + 39 * 31)
    got = int(fd.GetArray("TetSpanBoundaryFaces").GetValue(0))
    check(got == expected, "boundary faces %d == %d" % (got, expected))
    check(int(fd.GetArray("TetSpanNonManifoldFaces").GetValue(0)) == 0, "no non-manifold face")
    check(int(fd.GetArray("TetSpanFlippedTets").GetValue(0)) == 0, "no flipped tet")

finish("TestPVStructuredToTetrahedra")
