# SPDX-License-Identifier: BSD-3-Clause
"""pvpython / pvbatch test of the "TetSpan Volume" representation on the Blunt Fin.

PLOT3DReader -> Structured To Tetrahedra -> Show -> 'TetSpan Volume', colored by Density. For
each algorithm: set the property, render, SaveScreenshot, compare the screenshot with the
baseline (vtkTesting, one baseline for all algorithms since all are exact; an algorithm-specific
TestPVTetSpanRepresentation_<Algorithm>.png in the baseline folder wins when present) and read
the mapper behind the representation to prove the property reached it. Then: sampling mode,
threads, early ray termination, color map and opacity editing, ParaView's LOD and the render
window's abort. Exits non-zero on any failure.

    pvpython --force-offscreen-rendering TestPVTetSpanRepresentation.py --plugin <TetSpan.so>
        --data Testing/Data --temp <dir> --baseline Testing/Data/Baseline [--generate]
"""
import json
import os
import shutil
import time

from paraview.simple import *  # noqa: F401,F403
from tetspan_pvtest import (bluntfin_reader, check, finish,  # noqa: E402
                            import_wrapped_modules, parse_args)


def own_options(parser):
    """The options of this test alone (pvbatch runs it under another --name)."""
    parser.add_argument("--name", default="TestPVTetSpanRepresentation",
                        help="prefix of the screenshots in --temp")
    parser.add_argument("--generate", action="store_true",
                        help="copy the Koyamada screenshot to the baseline folder")
    parser.add_argument("--algorithms", nargs="*", default=None,
                        help="only these algorithms (default: all six), for debugging")


args = parse_args(__doc__, own_options)
# The wrapped TetSpan classes, so that the client-side objects are seen with their own API.
import_wrapped_modules(args)
from vtkmodules.vtkTestingRendering import vtkTesting  # noqa: E402
from vtkmodules.vtkCommonCore import vtkCommand  # noqa: E402
from vtkmodules.vtkImagingCore import vtkImageDifference  # noqa: E402
from vtkmodules.vtkIOImage import vtkPNGReader  # noqa: E402

THRESHOLD = 10.0  # vtkTesting's image metric (VTK 9.2), as in VTK's own regression tests
SIZE = [300, 300]
ALGORITHMS = ["Koyamada", "SBRC", "H-SBRC EA", "H-SBRC BBA", "Melting Cells", "Auto"]
# Names in the mapper's statistics (GetLastAlgorithmUsed).
CORE_NAMES = ["Koyamada", "SBRC", "HSBRC_EA", "HSBRC_BBA", "MeltingCells", "Auto"]


def compare(png, stem):
    """vtkTesting image comparison of png against <baseline>/<stem>.png."""
    base = os.path.abspath(os.path.join(args.baseline, stem + ".png"))
    t = vtkTesting()
    for a in ("-V", base, "-T", args.temp):
        t.AddArgument(a)
    return t.RegressionTest(png, THRESHOLD) == vtkTesting.PASSED


def image_error(png_a, png_b):
    """vtkImageDifference's thresholded error between two PNG files."""
    ra, rb = vtkPNGReader(), vtkPNGReader()
    ra.SetFileName(png_a)
    rb.SetFileName(png_b)
    diff = vtkImageDifference()
    diff.SetInputConnection(ra.GetOutputPort())
    diff.SetImageConnection(rb.GetOutputPort())
    diff.Update()
    return diff.GetThresholdedError()


LoadPlugin(args.plugin, ns=globals())

reader = bluntfin_reader(args.data)
tets = StructuredToTetrahedra(Input=reader)

view = CreateView("RenderView")
view.ViewSize = SIZE
view.OrientationAxesVisibility = 0
if hasattr(view, "UseColorPaletteForBackground"):
    view.UseColorPaletteForBackground = 0
view.Background = [0.1, 0.1, 0.15]
view.CameraPosition = [-16.0, 21.3, 39.3]
view.CameraFocalPoint = [3.3, 4.2, 2.9]
view.CameraViewUp = [0.0, 1.0, 0.0]
view.CameraViewAngle = 30.0
view.CameraParallelProjection = 0

disp = Show(tets, view)
check("TetSpan Volume" in disp.Representation.Available, "'TetSpan Volume' offered for the tets")
disp.SetRepresentationType("TetSpan Volume")
check(disp.Representation == "TetSpan Volume", "representation type set")
ColorBy(disp, ("POINTS", "Density"))
lut = GetColorTransferFunction("Density")
pwf = GetOpacityTransferFunction("Density")
lut.ApplyPreset("Cool to Warm", True)
disp.RescaleTransferFunctionToDataRange(False, True)
lo, hi = tets.PointData["Density"].GetRange()
OPACITY = [lo, 0.0, 0.5, 0.0, 1.1, 0.02, 0.5, 0.0, hi, 1.0, 0.5, 0.0]
pwf.Points = OPACITY
disp.TetSpanScalarOpacityUnitDistance = 0.3

rep = disp.GetClientSideObject().GetActiveRepresentation()
check(rep.GetClassName() == "vtkTetSpanVolumeRepresentation",
      "active representation is vtkTetSpanVolumeRepresentation (%s)" % rep.GetClassName())
mapper = rep.GetTetSpanMapper()
check(mapper.GetClassName() == "vtkTetSpanVolumeMapper", "GetTetSpanMapper()")


def stats():
    """The mapper's statistics, read through the proxy's information property."""
    disp.SMProxy.UpdatePropertyInformation()
    return json.loads(disp.SMProxy.GetProperty("TetSpanLastStatistics").GetElement(0))


os.makedirs(args.temp, exist_ok=True)
for index, name in enumerate(ALGORITHMS):
    if args.algorithms is not None and name not in args.algorithms:
        continue
    disp.TetSpanAlgorithm = name
    Render(view)
    png = os.path.join(args.temp, "%s_%s.png" % (args.name, CORE_NAMES[index]))
    SaveScreenshot(png, view, ImageResolution=SIZE)
    s = stats()
    check(mapper.GetAlgorithm() == index, "%s: mapper Algorithm == %d" % (name, index))
    check(rep.GetActiveVolumeMapper() is mapper or
          rep.GetActiveVolumeMapper().GetClassName() == "vtkTetSpanVolumeMapper",
          "%s: the active volume mapper is TetSpan's" % name)
    used = s["AlgorithmUsed"]
    # Every algorithm renders this view itself; Auto reports the algorithm it chose.
    ok_used = used in CORE_NAMES[:-1] if name == "Auto" else used == CORE_NAMES[index]
    check(ok_used and used == mapper.GetLastAlgorithmUsed(),
          "%s: last algorithm used %s" % (name, used))
    check(s["Intersections"] > 100000 and not s["Aborted"],
          "%s: rendered (%d intersections, %.3f s)" % (name, s["Intersections"], s["TimeTotal"]))
    stem = "TestPVTetSpanRepresentation_" + CORE_NAMES[index]
    if not os.path.exists(os.path.join(args.baseline, stem + ".png")):
        stem = "TestPVTetSpanRepresentation"
    if args.generate and index == 0:
        shutil.copyfile(png, os.path.join(args.baseline, "TestPVTetSpanRepresentation.png"))
    check(compare(png, stem), "%s: screenshot matches %s.png" % (name, stem))
disp.TetSpanAlgorithm = "Koyamada"

# Sampling modes, threads, early ray termination reach the mapper.
base = stats()
for mode, value in (("MidPoint", 0), ("Equidistant", 1), ("Exact", 2)):
    disp.TetSpanSamplingMode = mode
    Render(view)
    check(mapper.GetSamplingMode() == value, "sampling %s reaches the mapper" % mode)
    s = stats()
    if mode == "MidPoint":
        check(s["Samples"] < base["Samples"], "MidPoint takes fewer samples (%d < %d)"
              % (s["Samples"], base["Samples"]))
disp.TetSpanNumberOfThreads = 1
Render(view)
check(stats()["Threads"] == 1, "one thread")
disp.TetSpanNumberOfThreads = 0
disp.TetSpanEarlyRayTermination = 1.0
Render(view)
check(mapper.GetEarlyRayTerminationOpacity() == 1.0 and stats()["TerminatedRays"] == 0,
      "early ray termination off: no terminated ray")
disp.TetSpanEarlyRayTermination = 0.2
Render(view)
check(stats()["TerminatedRays"] > base["TerminatedRays"],
      "early ray termination 0.2 terminates more rays")
disp.TetSpanEarlyRayTermination = 0.99

# Color map and opacity editing drive the mapper like the built-in volume modes.
Render(view)
ref = os.path.join(args.temp, args.name + "_ref.png")
SaveScreenshot(ref, view, ImageResolution=SIZE)
lut.ApplyPreset("Grayscale", True)
Render(view)
gray = os.path.join(args.temp, args.name + "_gray.png")
SaveScreenshot(gray, view, ImageResolution=SIZE)
check(image_error(gray, ref) > 100.0, "a new color preset changes the image (error %.1f)"
      % image_error(gray, ref))
lut.ApplyPreset("Cool to Warm", True)
pwf.Points = [lo, 0.0, 0.5, 0.0, hi, 0.0, 0.5, 0.0]
Render(view)
s = stats()
check(s["Samples"] == 0, "a fully transparent opacity function renders nothing (%d samples)"
      % s["Samples"])
pwf.Points = OPACITY

# ParaView's level of detail: with LOD on, the volume is replaced by the LOD geometry (the
# mapper does not run) or, with an interactive image sample distance, rendered coarser.
Render(view)
still = stats()
still_size = mapper.GetImageInUseSize()
view.LODThreshold = 0.0
view.SMProxy.InteractiveRender()
check(stats()["TimeTotal"] == still["TimeTotal"] and stats()["Pixels"] == still["Pixels"],
      "interactive render with LOD: the mapper is not run (LOD geometry shown)")
disp.TetSpanInteractiveImageSampleDistance = 3.0
view.SMProxy.InteractiveRender()
lod_size = mapper.GetImageInUseSize()
check(lod_size[0] * 2 < still_size[0] and lod_size[0] > 0,
      "interactive render with sample distance 3: coarse rays (%s vs %s)"
      % (lod_size, still_size))
view.LODThreshold = 1000.0
disp.TetSpanInteractiveImageSampleDistance = 0.0
Render(view)
check(mapper.GetImageInUseSize()[0] == still_size[0], "still render at full resolution again")

# The render window's abort (a new event arriving while rendering) stops the mapper.
window = view.GetRenderWindow()


def abort(obj, event):
    obj.SetAbortRender(1)


tag = window.AddObserver(vtkCommand.AbortCheckEvent, abort)
# vtkRenderWindow::CheckAbortStatus fires AbortCheckEvent at most every 0.2 s: a frame that
# follows the last check sooner than that (a fast frame) would never see it.
time.sleep(0.3)
Render(view)
window.RemoveObserver(tag)
check(stats()["Aborted"], "AbortRender during the frame aborts the mapper")
Render(view)
check(not stats()["Aborted"], "next frame completes")

finish(args.name)
