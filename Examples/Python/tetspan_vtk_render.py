"""Plain VTK (vtkmodules) + the Python-wrapped TetSpan modules, no ParaView GUI.

Reads a tetrahedral mesh (default: Testing/Data/spx.vtk), renders it with vtkTetSpanVolumeMapper
offscreen and writes a PNG; prints the mapper's statistics.

    PYTHONPATH=build/lib/python3/site-packages xvfb-run -a /usr/bin/python3 \
        Examples/Python/tetspan_vtk_render.py --out out/spx.png
"""
import argparse
import json
import os
import sys

from vtkmodules.vtkIOLegacy import vtkUnstructuredGridReader
from vtkmodules.vtkIOImage import vtkPNGWriter
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer, vtkRenderWindow,
                                         vtkVolume, vtkVolumeProperty, vtkWindowToImageFilter)
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401 (OpenGL backend)
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401

from tetspan.TetSpanFilters import vtkTetSpanTetrahedralConnectivity
from tetspan.TetSpanRenderers import vtkTetSpanVolumeMapper


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--input", default=os.path.join(here, "..", "..", "Testing", "Data", "spx.vtk"))
    parser.add_argument("--out", default="spx.png")
    parser.add_argument("--size", type=int, default=400)
    parser.add_argument("--sampling", choices=["midpoint", "equidistant", "exact"], default="exact")
    args = parser.parse_args()

    reader = vtkUnstructuredGridReader()
    reader.SetFileName(args.input)
    # Normalises orientation and stores neighbour arrays that the mapper reuses.
    connectivity = vtkTetSpanTetrahedralConnectivity()
    connectivity.SetInputConnection(reader.GetOutputPort())
    connectivity.Update()
    grid = connectivity.GetOutput()
    lo, hi = grid.GetPointData().GetScalars().GetRange()

    color = vtkColorTransferFunction()
    color.AddRGBPoint(lo, 0.1, 0.2, 0.9)
    color.AddRGBPoint(0.5 * (lo + hi), 1.0, 1.0, 1.0)
    color.AddRGBPoint(hi, 0.9, 0.1, 0.1)
    opacity = vtkPiecewiseFunction()
    opacity.AddPoint(lo, 0.0)
    opacity.AddPoint(hi, 1.0)
    prop = vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetScalarOpacityUnitDistance(grid.GetLength() / 6.0)

    mapper = vtkTetSpanVolumeMapper()
    mapper.SetInputData(grid)
    getattr(mapper, "SetSamplingModeTo" + {"midpoint": "MidPoint", "equidistant": "Equidistant",
                                           "exact": "Exact"}[args.sampling])()
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    ren = vtkRenderer()
    ren.AddVolume(volume)
    ren.ResetCamera()
    win = vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(args.size, args.size)
    win.AddRenderer(ren)
    win.Render()

    grab = vtkWindowToImageFilter()
    grab.SetInput(win)
    grab.ReadFrontBufferOff()
    writer = vtkPNGWriter()
    writer.SetFileName(args.out)
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()
    stats = json.loads(mapper.GetLastStatisticsAsJSON())
    print(json.dumps(stats))
    return 0 if stats["Intersections"] > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
