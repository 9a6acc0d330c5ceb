# SPDX-License-Identifier: BSD-3-Clause
"""Shared helpers of the TetSpan pvpython examples (not an example itself).

Finds and loads the TetSpan plugin, reads the NASA Plot3D datasets with ParaView's own
PLOT3DReader and shows them with the "TetSpan Volume" representation.
"""
import argparse
import glob
import json
import os

from paraview.simple import (ColorBy, CreateView, GetActiveCamera, GetColorTransferFunction,
                             GetOpacityTransferFunction, LoadPlugin, PLOT3DReader, Render,
                             SaveScreenshot, Show)

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
ALGORITHMS = ["Koyamada", "SBRC", "H-SBRC EA", "H-SBRC BBA", "Melting Cells", "Auto"]

# Plot3D file pairs in Testing/Data, IBlanking (reader settings of Testing/Data/README.md) and
# the array to render. The LOX post's density is constant (1.0): it shows velocity magnitude.
DATASETS = {
    "bluntfin": ("bluntfinxyz.bin", "bluntfinq.bin", 0, "Density"),
    "combustor": ("combxyz.bin", "combq.bin", 0, "Density"),
    "loxpost": ("postxyz.bin", "postq.bin", 1, "VelocityMagnitude"),
}
FUNCTIONS = {"VelocityMagnitude": "Scalar - Velocity magnitude"}


def find_plugin():
    """TETSPAN_PLUGIN, else the newest TetSpan.so in a build*/ tree of this checkout."""
    if os.environ.get("TETSPAN_PLUGIN"):
        return os.environ["TETSPAN_PLUGIN"]
    hits = glob.glob(os.path.join(ROOT, "build*", "lib", "paraview-*", "plugins", "TetSpan",
                                  "TetSpan.so"))
    return max(hits, key=os.path.getmtime) if hits else "TetSpan.so"


def argument_parser(description, default_out):
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--plugin", default=find_plugin(),
                        help="TetSpan.so (default: $TETSPAN_PLUGIN or build*/ of this checkout)")
    parser.add_argument("--data", default=os.path.join(ROOT, "Testing", "Data"),
                        help="folder of the Plot3D files")
    parser.add_argument("--algorithm", default="Auto", choices=ALGORITHMS)
    parser.add_argument("--sampling", default="Exact", choices=["MidPoint", "Equidistant", "Exact"])
    parser.add_argument("--size", type=int, nargs=2, default=[800, 600], metavar=("W", "H"))
    parser.add_argument("--out", default=default_out, help="screenshot (PNG)")
    return parser


def load_plugin(path, ns):
    LoadPlugin(path, ns=ns)


def read_plot3d(data_dir, name):
    xyz, q, iblanking, array = DATASETS[name]
    reader = PLOT3DReader(FileName=os.path.join(data_dir, xyz),
                          QFileName=[os.path.join(data_dir, q)])
    reader.AutoDetectFormat = 0
    reader.BinaryFile = 1
    reader.MultiGrid = 0
    reader.HasByteCount = 0
    reader.ByteOrder = "BigEndian"
    reader.IBlanking = iblanking
    reader.TwoDimensionalGeometry = 0
    reader.ForceRead = 1
    # Density is always read; other arrays are derived functions of the reader.
    reader.Functions = [FUNCTIONS[array]] if array in FUNCTIONS else []
    return reader


def array_of(name):
    """The point array an example renders for a dataset."""
    return DATASETS[name][3]


def show_tetspan(source, view, array="Density", preset="Cool to Warm", opacity_knee=None):
    """Shows source as "TetSpan Volume" colored by a point array, with an opacity ramp that is
    transparent below opacity_knee (a fraction of the range) and opaque at the maximum."""
    disp = Show(source, view)
    disp.SetRepresentationType("TetSpan Volume")
    # Only "Volume", "Slice" and "NVIDIA IndeX" choose a color array by themselves.
    ColorBy(disp, ("POINTS", array))
    lut = GetColorTransferFunction(array)
    lut.ApplyPreset(preset, True)
    disp.RescaleTransferFunctionToDataRange(False, True)
    lo, hi = source.PointData[array].GetRange()
    pwf = GetOpacityTransferFunction(array)
    if opacity_knee is not None:
        knee = lo + opacity_knee * (hi - lo)
        pwf.Points = [lo, 0.0, 0.5, 0.0, knee, 0.02, 0.5, 0.0, hi, 1.0, 0.5, 0.0]
    return disp


def statistics(disp):
    """The TetSpan mapper's statistics of the last frame (works in client/server too)."""
    disp.SMProxy.UpdatePropertyInformation()
    return json.loads(disp.SMProxy.GetProperty("TetSpanLastStatistics").GetElement(0))


def render_dataset(description, name, default_out, opacity_knee, ns):
    """The per-dataset example: PLOT3DReader -> Structured To Tetrahedra -> "TetSpan Volume"
    with the dataset's array and opacity knee, a three-quarter view, a screenshot and the mapper's
    statistics printed as JSON. ns is the calling script's globals (the plugin's proxies go there)."""
    args = argument_parser(description, default_out).parse_args()
    load_plugin(args.plugin, ns)
    reader = read_plot3d(args.data, name)
    tets = ns["StructuredToTetrahedra"](Input=reader)
    view = CreateView("RenderView")
    view.ViewSize = args.size
    view.OrientationAxesVisibility = 1
    disp = show_tetspan(tets, view, array_of(name), opacity_knee=opacity_knee)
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
    print(json.dumps(statistics(disp)))
    print("wrote", args.out)
