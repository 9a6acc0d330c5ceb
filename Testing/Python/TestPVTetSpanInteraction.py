# SPDX-License-Identifier: BSD-3-Clause
"""pvpython test of "TetSpan Volume" during camera interaction: interactive renders fit ParaView's
interactive frame budget, the still render after them is the full-quality image.

ParaView renders interactively at a desired update rate of 5 frames per second (the render
window's DesiredUpdateRate; still renders ask for 0.002). The Blunt Fin at 900x900, Exact, one
thread, costs more than that budget, so the mapper (AutoAdjustSampleDistances) must cast fewer
rays while the camera turns (it aims at the volume's share of the budget, vtkProp's
AllocatedRenderTime): the checks are that interactive frames use a coarser image sample distance
than still frames, that the fastest whole interactive render (InteractiveRender's wall time)
fits the budget, and that the still render after the interaction uses one ray per
pixel and gives the same float image as the still render before it. If this machine renders the
still frame within the budget, the interactive frames must keep one ray per pixel instead.

    pvpython --force-offscreen-rendering TestPVTetSpanInteraction.py --plugin <TetSpan.so>
        --data Testing/Data
"""
import time

from paraview.simple import *  # noqa: F401,F403
from tetspan_pvtest import (bluntfin_reader, check, finish,  # noqa: E402
                            import_wrapped_modules, parse_args)

args = parse_args(__doc__)
import_wrapped_modules(args)
from vtkmodules.vtkCommonCore import vtkFloatArray  # noqa: E402

SIZE = [900, 900]
INTERACTIVE_FRAMES = 8

LoadPlugin(args.plugin, ns=globals())
tets = StructuredToTetrahedra(Input=bluntfin_reader(args.data))
view = CreateView("RenderView")
view.ViewSize = SIZE
view.OrientationAxesVisibility = 0
view.CameraPosition = [-16.0, 21.3, 39.3]
view.CameraFocalPoint = [3.3, 4.2, 2.9]
view.CameraViewUp = [0.0, 1.0, 0.0]
view.CameraViewAngle = 30.0
disp = Show(tets, view)
disp.SetRepresentationType("TetSpan Volume")
ColorBy(disp, ("POINTS", "Density"))
GetColorTransferFunction("Density").ApplyPreset("Cool to Warm", True)
disp.RescaleTransferFunctionToDataRange(False, True)
disp.TetSpanSamplingMode = "Exact"
disp.TetSpanNumberOfThreads = 1
disp.TetSpanScalarOpacityUnitDistance = 0.3
mapper = disp.GetClientSideObject().GetActiveRepresentation().GetTetSpanMapper()
window = view.GetRenderWindow()


def float_image():
    image = vtkFloatArray()
    mapper.GetLastImage(image)
    return [image.GetValue(i) for i in range(image.GetNumberOfValues())]


start = time.perf_counter()
view.SMProxy.StillRender()
still_time = time.perf_counter() - start
still_rate = window.GetDesiredUpdateRate()
still_distance = mapper.GetLastImageSampleDistance()
still_image = float_image()
check(still_distance == 1.0, "still render: one ray per pixel (distance %g)" % still_distance)

camera = GetActiveCamera()
saved = (camera.GetPosition(), camera.GetFocalPoint(), camera.GetViewUp())
times, distances = [], []
for _ in range(INTERACTIVE_FRAMES):
    camera.Azimuth(1.0)
    start = time.perf_counter()
    view.SMProxy.InteractiveRender()
    times.append(time.perf_counter() - start)
    distances.append(mapper.GetLastImageSampleDistance())
rate = window.GetDesiredUpdateRate()
budget = 1.0 / rate
print("still: rate %g, %.3f s at distance %g" % (still_rate, still_time, still_distance))
print("interactive: rate %g (budget %.3f s), times %s, distances %s" % (
    rate, budget, ["%.3f" % t for t in times], ["%.2f" % d for d in distances]))
check(rate > still_rate, "interactive renders ask for a higher update rate than still renders")
if still_time > budget:
    check(min(distances) > still_distance,
          "interactive frames cast fewer rays than the still frame (%.3f s > budget %.3f s)"
          % (still_time, budget))
    check(min(times) <= budget, "the fastest interactive frame, %.3f s, fits the budget %.3f s"
          % (min(times), budget))
else:
    check(max(distances) == still_distance,
          "the still frame fits the budget, so interactive frames keep its distance")

# The still render that follows the interaction: full quality, the image before it.
camera.SetPosition(saved[0])
camera.SetFocalPoint(saved[1])
camera.SetViewUp(saved[2])
view.SMProxy.StillRender()
check(mapper.GetLastImageSampleDistance() == still_distance,
      "still render after the interaction: distance %g" % mapper.GetLastImageSampleDistance())
after = float_image()
worst = max((abs(a - b) for a, b in zip(after, still_image)), default=float("inf"))
check(len(after) == len(still_image) and worst <= 1e-6,
      "still image after the interaction equals the one before (max difference %.3g)" % worst)
finish("TestPVTetSpanInteraction")
