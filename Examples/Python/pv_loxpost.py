# SPDX-License-Identifier: BSD-3-Clause
"""NASA LOX post (38x76x38 with IBlanking, 513,375 tets) with the TetSpan volume representation.

    xvfb-run -a pvpython Examples/Python/pv_loxpost.py [--algorithm SBRC] [--out loxpost.png]

PLOT3DReader -> Structured To Tetrahedra -> "TetSpan Volume" colored by velocity magnitude (its density is constant); writes a
screenshot and prints the mapper's statistics of the frame.
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from paraview.simple import *  # noqa: E402,F401,F403
import tetspan_pv_common as common  # noqa: E402


def main():
    args = common.argument_parser(__doc__.splitlines()[0], "loxpost.png").parse_args()
    common.load_plugin(args.plugin, globals())
    reader = common.read_plot3d(args.data, "loxpost")
    tets = StructuredToTetrahedra(Input=reader)
    view = CreateView("RenderView")
    view.ViewSize = args.size
    view.OrientationAxesVisibility = 1
    disp = common.show_tetspan(tets, view, common.array_of("loxpost"), opacity_knee=0.8)
    disp.TetSpanAlgorithm = args.algorithm
    disp.TetSpanSamplingMode = args.sampling
    disp.SetScalarBarVisibility(view, True)
    view.ResetCamera()
    camera = GetActiveCamera()
    camera.Azimuth(-35.0)
    camera.Elevation(25.0)
    view.ResetCamera()
    Render(view)
    SaveScreenshot(args.out, view, ImageResolution=args.size)
    print(json.dumps(common.statistics(disp)))
    print("wrote", args.out)


if __name__ == "__main__":
    main()
