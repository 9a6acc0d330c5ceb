# SPDX-License-Identifier: BSD-3-Clause
"""pvpython test of the plugin's load paths and failure modes.

- a wrong path and a file that is not a plugin give ParaView's clear error (a RuntimeError
  naming the file), and ParaView keeps working;
- loading the plugin twice is harmless (same proxies, filters and representation work);
- PV_PLUGIN_PATH (ParaView 5.11's variable) loads it automatically in a new pvpython.
"""
import os
import subprocess
import sys

from paraview.simple import *  # noqa: F401,F403
from tetspan_pvtest import check, finish, parse_args  # noqa: E402
from paraview import servermanager

args = parse_args(__doc__)


def load_error(path):
    try:
        LoadPlugin(path, ns=globals())
    except RuntimeError as e:
        return str(e)
    return None


missing = os.path.join(args.temp, "no-such-dir", "TetSpan.so")
err = load_error(missing)
check(err is not None and missing in err, "wrong path: RuntimeError naming it (%s)" % err)
not_a_plugin = os.path.join(args.data, "tetraMesh.vtk")
err = load_error(not_a_plugin)
check(err is not None and not_a_plugin in err, "not a plugin: RuntimeError naming it (%s)" % err)
pxm = servermanager.ProxyManager()
check(pxm.GetPrototypeProxy("filters", "TetSpanStructuredToTetrahedra") is None,
      "nothing registered by the failed loads")

LoadPlugin(args.plugin, ns=globals())
LoadPlugin(args.plugin, ns=globals())
check("StructuredToTetrahedra" in globals() and "TetrahedralConnectivity" in globals(),
      "filters defined after loading twice")
check(pxm.GetPrototypeProxy("representations", "TetSpanVolumeRepresentation") is not None,
      "representation proxy registered")

# The plugin still works after the second load: filter + representation on a small mesh.
reader = LegacyVTKReader(FileNames=[os.path.join(args.data, "tetraMesh.vtk")])
conn = TetrahedralConnectivity(Input=reader)
disp = Show(conn)
disp.SetRepresentationType("TetSpan Volume")
check(disp.Representation == "TetSpan Volume", "TetSpan Volume selectable")
check(list(disp.Representation.Available).count("TetSpan Volume") == 1,
      "the representation type is listed once")

# PV_PLUGIN_PATH in a fresh interpreter.
env = dict(os.environ)
env["PV_PLUGIN_PATH"] = os.path.dirname(os.path.abspath(args.plugin))
code = ("from paraview.simple import *\n"
        "from paraview import servermanager as sm\n"
        "pxm = sm.ProxyManager()\n"
        "ok = pxm.GetPrototypeProxy('filters', 'TetSpanStructuredToTetrahedra') is not None\n"
        "ok = ok and pxm.GetPrototypeProxy('representations', 'TetSpanVolumeRepresentation')"
        " is not None\n"
        "print('PLUGIN_AUTOLOADED' if ok else 'PLUGIN_MISSING')\n")
exe = sys.executable if "pvpython" in os.path.basename(sys.executable) else "pvpython"
run = subprocess.run([exe, "-c", code], env=env, capture_output=True, text=True, timeout=60)
check("PLUGIN_AUTOLOADED" in run.stdout, "PV_PLUGIN_PATH loads the plugin (%s)"
      % run.stdout.strip().splitlines()[-1:] if run.stdout.strip() else run.stderr[-300:])

finish("TestPVPluginLoad")
