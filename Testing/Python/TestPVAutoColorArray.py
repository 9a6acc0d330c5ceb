# SPDX-License-Identifier: BSD-3-Clause
"""pvpython test: switching to "TetSpan Volume" picks a colouring array by itself, as ParaView
5.11 does for its own "Volume" type, with no ColorBy call (vtkTetSpanColorArrayPicker).

- Blunt Fin tets shown with Solid Color, then SetRepresentationType("TetSpan Volume"): coloured
  by the same point array that the built-in "Volume" picks on a second display of the same data
  (Density), the colour map spans the array's range, no colour legend is shown (as for Volume in
  pvpython; the GUI's combo box shows one) and the render really draws the volume;
- assigning disp.Representation = "TetSpan Volume" does the same;
- an array the user chose is kept, other representation types are left alone, and a state file
  is loaded as it was saved;
- the same in a fresh pvpython that loads the plugin through PV_PLUGIN_PATH (the initializer
  also runs when the plugin is loaded at start-up).
"""
import json
import os
import subprocess
import sys

from paraview.simple import *  # noqa: F401,F403
from tetspan_pvtest import bluntfin_reader, check, finish, parse_args  # noqa: E402

args = parse_args(__doc__, lambda parser: parser.add_argument(
    "--child", action="store_true", help="internal: the PV_PLUGIN_PATH run"))

if not args.child:
    LoadPlugin(args.plugin, ns=globals())
reader = bluntfin_reader(args.data)
tets = servermanager.filters.StructuredToTetrahedra(Input=reader)
view = CreateView("RenderView")
view.ViewSize = [200, 150]
view.OrientationAxesVisibility = 0


def solid_display(representation="Surface"):
    """A display of the tets with no colouring array, as after choosing Solid Color."""
    disp = Show(tets, view)
    disp.SetRepresentationType(representation)
    disp.ColorArrayName = ["POINTS", ""]
    check(disp.ColorArrayName[1] == "", "the display starts with Solid Color")
    return disp


# What ParaView's own Volume picks on the same data.
disp = solid_display()
disp.SetRepresentationType("Volume")
expected = list(disp.ColorArrayName)
check(expected == ["POINTS", "Density"], "built-in Volume picks %s" % expected)
Hide(tets, view)

# TetSpan Volume through SetRepresentationType, no ColorBy.
disp = solid_display()
disp.SetRepresentationType("TetSpan Volume")
check(list(disp.ColorArrayName) == expected,
      "TetSpan Volume picks %s like Volume" % list(disp.ColorArrayName))
# The legend is the GUI's business (vtkTetSpanScalarBarAutoStart); pvpython shows none, as for
# Volume.
check(not disp.SMProxy.IsScalarBarVisible(view.SMProxy), "pvpython shows no colour legend")
lut = disp.LookupTable
check(lut is not None, "a colour map is attached")
drange = tets.PointData["Density"].GetRange()
if lut is not None:
    lrange = (lut.RGBPoints[0], lut.RGBPoints[-4])
    check(abs(lrange[0] - drange[0]) < 1e-6 and abs(lrange[1] - drange[1]) < 1e-6,
          "colour map range %s is the Density range %s" % (lrange, drange))
    pwf = GetOpacityTransferFunction("Density")
    check(abs(pwf.Points[0] - drange[0]) < 1e-6 and abs(pwf.Points[-4] - drange[1]) < 1e-6,
          "opacity range follows")
Render(view)
disp.UpdatePropertyInformation()
stats = json.loads(disp.SMProxy.GetProperty("TetSpanLastStatistics").GetElement(0) or "{}")
print("statistics:", stats)
check(stats.get("RaySegments", 0) > 0, "the render integrated %s ray segments through the volume"
      % stats.get("RaySegments", 0))
Hide(tets, view)

# The property path (what the GUI combo box and state-less Python assignments do).
disp = solid_display()
disp.Representation = "TetSpan Volume"
check(list(disp.ColorArrayName) == expected, "Representation = 'TetSpan Volume' picks the array")
Hide(tets, view)

# A user's array is kept; other types do not colour.
disp = Show(tets, view)
disp.SetRepresentationType("Surface")
ColorBy(disp, ("POINTS", "StagnationEnergy"))
disp.SetRepresentationType("TetSpan Volume")
check(disp.ColorArrayName[1] == "StagnationEnergy", "an array already chosen is kept")
Hide(tets, view)
disp = solid_display()
disp.SetRepresentationType("Wireframe")
check(disp.ColorArrayName[1] == "", "Wireframe stays Solid Color")
Hide(tets, view)

# A state file is loaded as saved: a TetSpan Volume display the user set to Solid Color stays so.
disp = Show(tets, view)
disp.SetRepresentationType("TetSpan Volume")
disp.ColorArrayName = ["POINTS", ""]
state = os.path.join(args.temp, "TestPVAutoColorArray%s.pvsm" % ("_child" if args.child else ""))
SaveState(state)
ResetSession()
LoadState(state)
loaded = [p for p in GetRepresentations().values() if p.Representation == "TetSpan Volume"]
check(len(loaded) == 1 and loaded[0].ColorArrayName[1] == "",
      "a loaded state keeps its Solid Color TetSpan Volume display")

if not args.child:
    env = dict(os.environ, PV_PLUGIN_PATH=os.path.dirname(os.path.abspath(args.plugin)))
    child = subprocess.run([sys.executable if "pvpython" in sys.executable else "pvpython",
                            "--force-offscreen-rendering", os.path.abspath(__file__), "--child",
                            "--plugin", args.plugin, "--data", args.data, "--temp", args.temp],
                           env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           universal_newlines=True, timeout=120)
    print("--- PV_PLUGIN_PATH run ---\n" + child.stdout.strip() + "\n---")
    check(child.returncode == 0, "the same checks pass with the plugin loaded by PV_PLUGIN_PATH")

finish("TestPVAutoColorArray")
