# SPDX-License-Identifier: BSD-3-Clause
"""All six TetSpan algorithms side by side (2x3 layout), each with its render time on screen.

    xvfb-run -a pvpython Examples/Python/pv_compare_algorithms.py [--dataset bluntfin]
        [--out compare.png]

One render view per algorithm (Koyamada, SBRC, H-SBRC EA, H-SBRC BBA, Melting Cells, Auto), all
showing the same tetrahedralized NASA dataset with the same camera and transfer functions. Each
view is rendered once to warm up the caches, then again to time it; the time, the algorithm
that really ran and the ray-segment count are written into the view. The layout is saved as
one screenshot and the times are printed as JSON lines.
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from paraview.simple import *  # noqa: E402,F401,F403
import tetspan_pv_common as common  # noqa: E402


def main():
    parser = common.argument_parser(__doc__.splitlines()[0], "compare_algorithms.png")
    parser.add_argument("--dataset", default="bluntfin", choices=sorted(common.DATASETS))
    parser.set_defaults(size=[1500, 900])
    args = parser.parse_args()
    common.load_plugin(args.plugin, globals())

    reader = common.read_plot3d(args.data, args.dataset)
    tets = StructuredToTetrahedra(Input=reader)
    tets.UpdatePipeline()
    knee = {"bluntfin": 0.18, "combustor": 0.45, "loxpost": 0.8}[args.dataset]

    layout = CreateLayout("TetSpan algorithms")
    # Split into 2 rows, each into 3 columns; cells are numbered as a binary tree.
    layout.SplitVertical(0, 0.5)
    cells = []
    for row in (1, 2):
        left = layout.SplitHorizontal(row, 1.0 / 3.0)
        right = layout.SplitHorizontal(left + 1, 0.5)
        cells += [left, right, right + 1]
    w, h = args.size[0] // 3, args.size[1] // 2

    views, displays, texts = [], [], []
    camera = None
    for cell, algorithm in zip(cells, common.ALGORITHMS):
        view = CreateView("RenderView")
        AssignViewToLayout(view=view, layout=layout, hint=cell)
        view.ViewSize = [w, h]
        view.OrientationAxesVisibility = 0
        disp = common.show_tetspan(tets, view, common.array_of(args.dataset), opacity_knee=knee)
        disp.TetSpanAlgorithm = algorithm
        disp.TetSpanSamplingMode = args.sampling
        if camera is None:
            view.ResetCamera()
            camera = GetActiveCamera()
            camera.Azimuth(-35.0)
            camera.Elevation(25.0)
            view.ResetCamera()
        else:
            view.CameraPosition = camera.GetPosition()
            view.CameraFocalPoint = camera.GetFocalPoint()
            view.CameraViewUp = camera.GetViewUp()
            view.CameraViewAngle = camera.GetViewAngle()
        text = Text(Text=algorithm)
        tdisp = Show(text, view)
        tdisp.WindowLocation = "Upper Left Corner"
        tdisp.FontSize = 14
        views.append(view)
        displays.append(disp)
        texts.append(text)

    results = []
    for view, disp, text, algorithm in zip(views, displays, texts, common.ALGORITHMS):
        Render(view)  # warm-up: mesh, adjacency and scalars are cached by the mapper
        Render(view)
        s = common.statistics(disp)
        text.Text = "%s\n%.3f s  (ran: %s, %d threads)\n%d ray segments" % (
            algorithm, s["TimeTotal"], s["AlgorithmUsed"], s["Threads"], s["RaySegments"])
        results.append({"Algorithm": algorithm, "Used": s["AlgorithmUsed"],
                        "TimeTotal": s["TimeTotal"], "RaySegments": s["RaySegments"],
                        "Intersections": s["Intersections"]})
    # The text change re-renders each view; the volume frame is redrawn with it.
    SaveScreenshot(args.out, layout, ImageResolution=args.size)
    for r in results:
        print(json.dumps(r))
    print("wrote", args.out)


if __name__ == "__main__":
    main()
