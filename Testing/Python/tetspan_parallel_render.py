# SPDX-License-Identifier: BSD-3-Clause
"""pvbatch script of TestPVTetSpanParallel: renders the test's scenes through "TetSpan Volume"
and saves one screenshot per scene, on one rank or under mpiexec (the script runs on rank 0;
ParaView redistributes the data over the ranks and IceT composites their images).

Scenes: the Blunt Fin, the LOX Post (blanked: a non-convex mesh) and SPX, each with every
algorithm, Exact sampling, a parallel and a perspective oblique camera; and two opaque halves
of a box (red at x < 0, blue at x > 0) seen from +x and from -x, where the image shows the half
nearer the eye: compositing the ranks in the reverse order would show the other one; and a
"seam": big cells turned so that the ranks' cuts pass through them, a colour step and rays
grazing it, where each cell on one rank (TetSpanCropToRankCuts off) composites out of order.
Early ray termination and FXAA are off (a rank cannot know the alpha in front of it, and ParaView filters
the composited image with FXAA in parallel only), so that the one-rank image is the reference.

    [mpiexec -np N] pvbatch tetspan_parallel_render.py --plugin <TetSpan.so> --data <dir>
        --temp <dir> --prefix <name> [--no-crop] [--size S]
    pvpython tetspan_parallel_render.py --server HOST:PORT ... (a client of mpiexec pvserver)
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tetspan_pvtest import parse_args, plot3d_reader  # noqa: E402

args = parse_args(__doc__, lambda parser: (
    parser.add_argument("--prefix", required=True, help="stem of the screenshots' names"),
    parser.add_argument("--no-crop", action="store_true",
                        help="TetSpanCropToRankCuts off (each cell on one rank)"),
    parser.add_argument("--size", type=int, default=240, help="view width and height"),
    parser.add_argument("--server", default="", help="HOST:PORT of a pvserver to render on "
                        "(the script is then a pvpython client)")))

from paraview.simple import *  # noqa: E402,F401,F403
from paraview import servermanager  # noqa: E402

if args.server:
    host, port = args.server.rsplit(":", 1)
    Connect(host, int(port))
    LoadPlugin(args.plugin, remote=False, ns=globals())  # the client's half: the proxies
LoadPlugin(args.plugin, remote=True, ns=globals())
ALGORITHMS = ["Koyamada", "SBRC", "H-SBRC EA", "H-SBRC BBA", "Melting Cells"]  # the labels

view = CreateView("RenderView")
view.ViewSize = [args.size, args.size]
view.OrientationAxesVisibility = 0
view.UseFXAA = 0
if hasattr(view, "UseColorPaletteForBackground"):
    view.UseColorPaletteForBackground = 0
view.Background = [0.0, 0.0, 0.0]


def color(disp, array, lo, hi, rgb, alpha, unit):
    """A linear-RGB colour map and an opacity function with nodes at lo..hi, fixed (no rescale)."""
    ColorBy(disp, ("POINTS", array))
    xs = [lo + (hi - lo) * k / (len(rgb) - 1) for k in range(len(rgb))]
    lut = GetColorTransferFunction(array)
    lut.ColorSpace = "RGB"
    lut.AutomaticRescaleRangeMode = "Never"
    lut.RGBPoints = [v for x, c in zip(xs, rgb) for v in (x,) + tuple(c)]
    pwf = GetOpacityTransferFunction(array)
    pwf.AllowDuplicateScalars = 1
    pwf.Points = [v for x, a in zip(xs, alpha) for v in (x, a, 0.5, 0.0)]
    disp.TetSpanScalarOpacityUnitDistance = unit


def show(source):
    disp = Show(source, view)
    disp.SetRepresentationType("TetSpan Volume")
    disp.TetSpanSamplingMode = "Exact"
    disp.TetSpanEarlyRayTermination = 1.0
    disp.TetSpanAutoAdjustSampleDistances = 0
    disp.TetSpanCropToRankCuts = 0 if args.no_crop else 1
    return disp


def look(bounds, direction, perspective):
    centre = [0.5 * (bounds[2 * i] + bounds[2 * i + 1]) for i in range(3)]
    diagonal = sum((bounds[2 * i + 1] - bounds[2 * i]) ** 2 for i in range(3)) ** 0.5
    view.CameraParallelProjection = 0 if perspective else 1
    view.CameraFocalPoint = centre
    view.CameraPosition = [c + 2.5 * diagonal * d for c, d in zip(centre, direction)]
    view.CameraViewUp = [0.0, 0.0, 1.0] if abs(direction[2]) < 0.9 else [0.0, 1.0, 0.0]
    view.CameraViewAngle = 30.0
    view.CameraParallelScale = 0.55 * diagonal


saved = []


def shoot(name):
    name = name.replace(" ", "").replace("-", "")
    path = os.path.join(args.temp, "%s_%s.png" % (args.prefix, name))
    Render(view)
    SaveScreenshot(path, view, ImageResolution=[args.size, args.size], TransparentBackground=0)
    saved.append(name)


BLUE_WHITE_RED = [(0.1, 0.2, 0.9), (0.3, 0.7, 1.0), (1.0, 1.0, 1.0), (1.0, 0.6, 0.2),
                  (0.9, 0.1, 0.1)]
datasets = []
fin = StructuredToTetrahedra(Input=plot3d_reader(args.data, "bluntfin"))
datasets.append(("bluntfin", fin, "Density", (0.19, 4.35), [0.0, 0.4, 0.15, 0.7, 1.0], 2.0))
# The LOX Post's density is 1 everywhere: coloured by the distance from the post's axis instead.
post = Calculator(Input=StructuredToTetrahedra(
    Input=plot3d_reader(args.data, "post", iblanking=True)), ResultArrayName="R",
    Function="sqrt(coordsX*coordsX+coordsY*coordsY)")
datasets.append(("loxpost", post, "R", (0.0, 15.0), [0.05, 0.3, 0.1, 0.6, 0.2], 8.0))
spx = LegacyVTKReader(FileNames=[os.path.join(args.data, "spx.vtk")])
datasets.append(("spx", spx, None, None, [0.0, 0.3, 0.1, 0.6, 1.0], 0.5))
for name, source, array, value_range, alpha, unit in datasets:
    source.UpdatePipeline()
    info = source.GetDataInformation()
    bounds = info.GetBounds()
    if array is None:
        array = source.PointData.keys()[0]
    if value_range is None:
        value_range = source.PointData[array].GetRange()
    disp = show(source)
    color(disp, array, value_range[0], value_range[1], BLUE_WHITE_RED, alpha, unit)
    for algorithm in ALGORITHMS:
        disp.TetSpanAlgorithm = algorithm
        for perspective in (0, 1):
            look(bounds, (0.55, -0.62, 0.56), perspective)
            shoot("%s_%s_%s" % (name, algorithm, "perspective" if perspective else "parallel"))
    Hide(source, view)

# Two opaque halves: x < 0 red, x > 0 blue (the scalar is x).
wavelet = Wavelet(WholeExtent=[-12, 12, -8, 8, -8, 8])
coords = Calculator(Input=wavelet, ResultArrayName="X", Function="coordsX")
halves = StructuredToTetrahedra(Input=coords)
disp = show(halves)
color(disp, "X", -12.0, 12.0, [(0.9, 0.05, 0.05), (0.9, 0.05, 0.05), (0.05, 0.1, 0.9),
                               (0.05, 0.1, 0.9)], [1.0, 1.0, 1.0, 1.0], 0.5)
halves.UpdatePipeline()
hb = halves.GetDataInformation().GetBounds()
for algorithm in ("Koyamada", "Melting Cells"):
    disp.TetSpanAlgorithm = algorithm
    for side, direction in (("plusx", (1.0, 0.15, 0.1)), ("minusx", (-1.0, 0.15, 0.1))):
        look(hb, direction, 0)
        shoot("halves_%s_%s" % (algorithm, side))
Hide(halves, view)

# A seam: big cells, turned 30 degrees about z so that the ranks' axis-aligned cuts pass through
# them, a colour step and rays that graze the step. With each cell on one rank a cut is a
# staircase of tets that a ray leaves and re-enters.
turned = Transform(Input=Calculator(Input=Wavelet(WholeExtent=[-4, 5, -4, 4, -4, 4]),
                                    ResultArrayName="X", Function="coordsX"))
turned.Transform.Rotate = [0.0, 0.0, 30.0]
coarse = StructuredToTetrahedra(Input=turned)
disp = show(coarse)
color(disp, "X", 0.3, 0.7, [(0.9, 0.05, 0.05), (0.05, 0.1, 0.9)], [0.6, 0.6], 2.0)
coarse.UpdatePipeline()
cb = coarse.GetDataInformation().GetBounds()
for algorithm in ("Koyamada", "Melting Cells"):
    disp.TetSpanAlgorithm = algorithm
    look(cb, (0.12, -1.0, 0.35), 0)
    shoot("seam_%s" % algorithm)
Hide(coarse, view)

ranks = servermanager.ActiveConnection.GetNumberOfDataPartitions()
with open(os.path.join(args.temp, "%s.json" % args.prefix), "w") as f:
    json.dump({"ranks": ranks, "images": saved}, f)
print("%s: %d images on %d rank(s)" % (args.prefix, len(saved), ranks))
