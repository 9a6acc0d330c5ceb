"""ParaView GUI test, run as `paraview --dr --script=<this file>` under Xvfb (ParaView 5.11's
`--test-script` does not run Python scripts). Loads the TetSpan plugin from the build tree, opens
the Blunt Fin with ParaView's Plot3D reader, applies "Structured To Tetrahedra" and the
"TetSpan Volume" representation in the GUI's own view, saves a screenshot and compares it with
the baseline (vtkTesting, threshold 10). The GUI stays up for TETSPAN_GUI_HOLD seconds (for a
whole-window screenshot, see TETSPAN_GUI_KEEP below); the process exits with 0 on success, 1 on
failure.

Environment: TETSPAN_PLUGIN, TETSPAN_DATA, TETSPAN_BASELINE (png), TETSPAN_TEMP (dir)."""
import os
import sys
import traceback

# The GUI's Python shell swallows stdout: the log goes to a file too.
LOG = open(os.path.join(os.environ.get("TETSPAN_TEMP", "."), "TestGUITetSpanRepresentation.log"), "w")


def log(*args):
    LOG.write(" ".join(str(a) for a in args) + "\n")
    LOG.flush()


def run():
    from paraview.simple import (ColorBy, GetActiveViewOrCreate, LoadPlugin, PLOT3DReader,
                                 Render, SaveScreenshot, SetActiveSource, Show)
    LoadPlugin(os.environ["TETSPAN_PLUGIN"], ns=globals())
    # The wrapped TetSpan modules (next to the plugin in the build tree) make the
    # representation's Python type known, so that its mapper can be inspected.
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(os.environ["TETSPAN_PLUGIN"])),
                                    "..", "..", "..", "python3", "site-packages"))
    import tetspan.TetSpanRenderers  # noqa: F401
    import tetspan.TetSpanRepresentations  # noqa: F401
    data = os.environ["TETSPAN_DATA"]
    reader = PLOT3DReader(FileName=os.path.join(data, "bluntfinxyz.bin"),
                          QFileName=[os.path.join(data, "bluntfinq.bin")], AutoDetectFormat=0,
                          BinaryFile=1, MultiGrid=0, HasByteCount=0, ByteOrder="BigEndian",
                          IBlanking=0, ForceRead=1)
    tets = globals()["StructuredToTetrahedra"](Input=reader)
    view = GetActiveViewOrCreate("RenderView")
    view.OrientationAxesVisibility = 0
    disp = Show(tets, view)
    disp.SetRepresentationType("TetSpan Volume")
    ColorBy(disp, ("POINTS", "Density"))
    disp.TetSpanAlgorithm = "SBRC"
    disp.TetSpanSamplingMode = "Exact"
    view.CameraPosition = [3.3, 4.2, 40.0]
    view.CameraFocalPoint = [3.3, 4.2, 2.9]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.CameraParallelProjection = 0
    SetActiveSource(tets)
    Render(view)
    shot = os.path.join(os.environ["TETSPAN_TEMP"], "TestGUITetSpanRepresentation.png")
    SaveScreenshot(shot, view, ImageResolution=[400, 300])
    used = disp.GetClientSideObject().GetActiveRepresentation().GetTetSpanMapper()
    if used.GetLastAlgorithmUsed() != "SBRC":
        log("the mapper rendered with", used.GetLastAlgorithmUsed(), "instead of SBRC")
        return False
    from vtkmodules.vtkTestingRendering import vtkTesting
    testing = vtkTesting()
    for arg in ("-V", os.environ["TETSPAN_BASELINE"], "-T", os.environ["TETSPAN_TEMP"]):
        testing.AddArgument(arg)
    result = testing.RegressionTest(shot, 10.0)
    log("GUI screenshot regression:", "passed" if result == vtkTesting.PASSED else "FAILED")
    return result == vtkTesting.PASSED


try:
    ok = run()
except Exception:
    log(traceback.format_exc())
    ok = False
log("result:", "ok" if ok else "FAILED")
# TETSPAN_GUI_KEEP=1 leaves the GUI running (its event loop paints the window) so that a
# whole-window screenshot can be taken from outside; otherwise exit with the result.
if os.environ.get("TETSPAN_GUI_KEEP") != "1":
    os._exit(0 if ok else 1)
