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
Early ray termination and FXAA are off (a rank cannot know the alpha in front of it, and
ParaView filters the composited image with FXAA in parallel only), so that the one-rank image is
the reference. Under pvbatch --symmetric every rank runs the script: the cameras come from the
data of all ranks, and an error on one rank ends the job.

    [mpiexec -np N] pvbatch [--symmetric] tetspan_parallel_render.py --plugin <TetSpan.so>
        --data <dir> --temp <dir> --prefix <name> [--no-crop] [--size S] [--float]
    pvpython tetspan_parallel_render.py --server HOST:PORT ... (a client of mpiexec pvserver)
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tetspan_pvtest import (end_all_ranks_on_error, import_wrapped_modules,  # noqa: E402
                            parse_args, plot3d_reader)

args = parse_args(__doc__, lambda parser: (
    parser.add_argument("--prefix", required=True, help="stem of the screenshots' names"),
    parser.add_argument("--no-crop", action="store_true",
                        help="TetSpanCropToRankCuts off (each cell on one rank)"),
    parser.add_argument("--size", type=int, default=240, help="view width and height"),
    parser.add_argument("--float", action="store_true", help="also save each scene's float "
                        "image as <prefix>_<scene>.npy (one rank only: the mapper's own image, "
                        "premultiplied RGB x 255, rows from the bottom, before any rounding)"),
    parser.add_argument("--server", default="", help="HOST:PORT of a pvserver to render on "
                        "(the script is then a pvpython client)")))

from paraview.simple import *  # noqa: E402,F401,F403
import paraview.simple  # noqa: E402
from paraview import servermanager  # noqa: E402
if args.float:
    import_wrapped_modules(args)
    import numpy as np
    from vtkmodules.vtkCommonCore import vtkFloatArray
    from vtkmodules.util.numpy_support import vtk_to_numpy

if args.server:
    host, port = args.server.rsplit(":", 1)
    Connect(host, int(port))
    LoadPlugin(args.plugin, remote=False, ns=globals())  # the client's half: the proxies
LoadPlugin(args.plugin, remote=True, ns=globals())
ALGORITHMS = ["Koyamada", "SBRC", "H-SBRC EA", "H-SBRC BBA", "Melting Cells"]  # the labels

# paraview.simple's first Render() resets the camera to the data, which under --symmetric is
# each rank's own: every shot uses the camera that look() sets instead.
paraview.simple._DisableFirstRenderCameraReset()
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
process_module = servermanager.vtkProcessModule.GetProcessModule()
if process_module.GetSymmetricMPIMode():
    end_all_ranks_on_error()


def everywhere(info, array=None):
    """The bounds (or, given an array name, the value range of that point array) of a source's
    data on all ranks, from its data information. Under pvbatch --symmetric every rank runs this
    script and the data information covers only the rank's own data; otherwise all of it."""
    if array is None:
        ranges = info.GetBounds()
    else:
        known = info.GetPointDataInformation().GetArrayInformation(array)
        ranges = known.GetComponentRange(0) if known else None
    if not process_module.GetSymmetricMPIMode():
        return list(ranges)
    from vtkmodules.vtkCommonCore import vtkDoubleArray
    from vtkmodules.vtkParallelCore import vtkCommunicator
    count = 2 if array else 6
    if info.GetNumberOfPoints() == 0 or ranges is None:  # a rank without data adds nothing
        ranges = [1e300, -1e300] * (count // 2)
    mine, shared = vtkDoubleArray(), vtkDoubleArray()
    mine.SetNumberOfTuples(count)
    for i, v in enumerate(ranges):  # one MIN reduction: the maxima negated
        mine.SetValue(i, v if i % 2 == 0 else -v)
    process_module.GetGlobalController().AllReduce(mine, shared, vtkCommunicator.MIN_OP)
    return [shared.GetValue(i) * (1 if i % 2 == 0 else -1) for i in range(count)]


def shoot(disp, name):
    name = name.replace(" ", "").replace("-", "")
    path = os.path.join(args.temp, "%s_%s.png" % (args.prefix, name))
    Render(view)
    SaveScreenshot(path, view, ImageResolution=[args.size, args.size], TransparentBackground=0)
    if args.float:
        # On a black background the screenshot is the mapper's image rounded to 8 bits (see
        # TetSpanImageDisplay.h), so this is the one-rank image before its own rounding.
        mapper = disp.GetClientSideObject().GetActiveRepresentation().GetTetSpanMapper()
        rgba = vtkFloatArray()
        mapper.GetLastImage(rgba)
        w, h = mapper.GetImageInUseSize()
        image = 255.0 * vtk_to_numpy(rgba).reshape(h, w, 4)[:, :, :3].astype(np.float64)
        np.save(os.path.join(args.temp, "%s_%s.npy" % (args.prefix, name)), image)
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
datasets.append(("spx", spx, "scalar", None, [0.0, 0.3, 0.1, 0.6, 1.0], 0.5))
for name, source, array, value_range, alpha, unit in datasets:
    source.UpdatePipeline()
    info = source.GetDataInformation()
    bounds = everywhere(info)
    if value_range is None:
        value_range = everywhere(info, array)
    disp = show(source)
    color(disp, array, value_range[0], value_range[1], BLUE_WHITE_RED, alpha, unit)
    for algorithm in ALGORITHMS:
        disp.TetSpanAlgorithm = algorithm
        for perspective in (0, 1):
            look(bounds, (0.55, -0.62, 0.56), perspective)
            shoot(disp, "%s_%s_%s" % (name, algorithm,
                                      "perspective" if perspective else "parallel"))
    Hide(source, view)

# Two opaque halves: x < 0 red, x > 0 blue (the scalar is x).
wavelet = Wavelet(WholeExtent=[-12, 12, -8, 8, -8, 8])
coords = Calculator(Input=wavelet, ResultArrayName="X", Function="coordsX")
halves = StructuredToTetrahedra(Input=coords)
disp = show(halves)
color(disp, "X", -12.0, 12.0, [(0.9, 0.05, 0.05), (0.9, 0.05, 0.05), (0.05, 0.1, 0.9),
                               (0.05, 0.1, 0.9)], [1.0, 1.0, 1.0, 1.0], 0.5)
halves.UpdatePipeline()
hb = everywhere(halves.GetDataInformation())
for algorithm in ("Koyamada", "Melting Cells"):
    disp.TetSpanAlgorithm = algorithm
    for side, direction in (("plusx", (1.0, 0.15, 0.1)), ("minusx", (-1.0, 0.15, 0.1))):
        look(hb, direction, 0)
        shoot(disp, "halves_%s_%s" % (algorithm, side))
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
cb = everywhere(coarse.GetDataInformation())
for algorithm in ("Koyamada", "Melting Cells"):
    disp.TetSpanAlgorithm = algorithm
    look(cb, (0.12, -1.0, 0.35), 0)
    shoot(disp, "seam_%s" % algorithm)
Hide(coarse, view)

ranks = servermanager.ActiveConnection.GetNumberOfDataPartitions()
if process_module.GetPartitionId() == 0:  # one report, also under --symmetric
    with open(os.path.join(args.temp, "%s.json" % args.prefix), "w") as f:
        json.dump({"ranks": ranks, "images": saved}, f)
    print("%s: %d images on %d rank(s)" % (args.prefix, len(saved), ranks))
