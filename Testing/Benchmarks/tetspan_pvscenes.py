# SPDX-License-Identifier: BSD-3-Clause
"""ParaView scenes benchmark: the "TetSpan Volume" representation measured from pvbatch.

    xvfb-run -a -s "-screen 0 1280x1024x24" pvbatch Testing/Benchmarks/tetspan_pvscenes.py \
        [--quick] [--build BUILD] [--estimate]

Scenes: the three thesis datasets (Blunt Fin, Combustor, LOX Post; Plot3D files of Testing/Data
read by ParaView's PLOT3DReader, split by TetSpan's Structured To Tetrahedra filter), ParaView's
colour presets applied with ApplyPreset and a 3-node linear-RGB map, ParaView's default opacity
ramp over the data range, sampling Exact and MidPoint, algorithms Koyamada, Melting Cells and
Auto. Per configuration: time per frame (the camera turned by 1 degree about the view up between
frames), the wall time of Render() against the core's TimeTotal, the mapper's statistics, and the
image error against a reference drawn with the colour map sampled at 16,384 linear-RGB nodes.
Also: a same-view frame, and a frame that changes time step against a steady frame. The full run
writes Testing/Benchmarks/RESULTS-paraview.md; --quick (Blunt Fin, 600x600, two maps) writes
BUILD/bench-quick/RESULTS-paraview.md. The plan and its estimate are printed first.
"""
import argparse
import glob
import json
import math
import os
import platform
import statistics
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
DATA = os.path.join(ROOT, "Testing", "Data")
sys.path.insert(0, HERE)
import benchlib as bl  # noqa: E402  (machine description, source commit, tables)

PRESETS = ["Cool to Warm", "Viridis (matplotlib)", "Inferno (matplotlib)", "Jet",
           "Black-Body Radiation", "Rainbow Uniform"]
RGB3 = "3-node RGB"  # blue-white-red, ColorSpace RGB
MAPS = PRESETS + [RGB3]
QUICK_MAPS = ["Cool to Warm", RGB3]
ALGORITHMS = ["Koyamada", "Melting Cells", "Auto"]
SAMPLINGS = ["Exact", "MidPoint"]
REFERENCE_NODES = 16384
# Rough seconds of one 600x600 Koyamada MidPoint frame on the 2-core development machine, and the
# factors of the other settings (for the printed estimate only).
BASE_600 = {"bf": 0.3, "cc": 0.3, "op": 0.6}
FACTOR = {"Exact": 1.3, "MidPoint": 1.0, "Koyamada": 1.0, "Melting Cells": 1.0, "Auto": 1.0}
# A reference frame: an Exact frame through 16,384 colour nodes (about 10x the pieces of a
# preset's), and the mapper's transfer-function update for those nodes in its first frame.
REFERENCE_FACTOR = 10.0
REFERENCE_SETUP = 12.0

# The maps of the time target, timed in interleaved rounds.
ROUND_MAPS = ["Cool to Warm", "Viridis (matplotlib)", RGB3]

TARGETS = {
    "maps": "Exact with Cool to Warm or Viridis <= 1.3x the 3-node RGB map",
    "psnr": "image within 50 dB PSNR of the dense reference",
    "timestep": "time-step frame <= 1.2x steady",
    "overhead": "ParaView frame <= core time * 1.1 + 5 ms",
}


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true",
                   help="Blunt Fin only, 600x600, two maps; report under BUILD/bench-quick/")
    p.add_argument("--build", default=None,
                   help="build folder with the plugin (default: ./build, else the newest build*)")
    p.add_argument("--plugin", default=None, help="TetSpan.so (default: found in --build)")
    p.add_argument("--out", default=None, help="report path")
    p.add_argument("--frames", type=int, default=None,
                   help="timed frames per configuration (default 4, quick 3)")
    p.add_argument("--estimate", action="store_true", help="print the plan and exit")
    args, _ = p.parse_known_args()
    return args


def find_plugin(args):
    """(build folder, TetSpan.so) from --plugin / --build, else ./build, else the newest build*."""
    if args.plugin:
        plugin = os.path.abspath(args.plugin)
        build = args.build or os.path.dirname(plugin)
        return build, plugin
    builds = [args.build] if args.build else (
        [os.path.join(ROOT, "build")] + sorted(glob.glob(os.path.join(ROOT, "build*")),
                                                key=os.path.getmtime, reverse=True))
    for build in builds:
        hits = glob.glob(os.path.join(build, "lib*", "**", "TetSpan", "TetSpan.so"),
                         recursive=True)
        if hits:
            return os.path.abspath(build), os.path.abspath(hits[0])
    sys.exit("TetSpan.so not found (build the plugin, or pass --build / --plugin)")


# ---------------------------------------------------------------------------------------------
# The plan


class Config:
    """One timed configuration: dataset, size, colour map, sampling, algorithm; reference: its
    image is compared with the dense reference of (dataset, size, map)."""

    def __init__(self, ds, size, cmap, sampling, algorithm, section, reference):
        self.ds, self.size, self.cmap = ds, size, cmap
        self.sampling, self.algorithm, self.section = sampling, algorithm, section
        self.reference = reference

    def key(self):
        return (self.ds, self.size, self.cmap, self.sampling, self.algorithm)


def make_plan(quick):
    """The configurations in run order (grouped by dataset, size and map, so that each map's
    reference is rendered once, just before its configurations). Full run: every map at
    600x600 (Exact, Koyamada), sampling x algorithm with Cool to Warm at 600x600 and 900x900;
    references for the presets at 600x600 and for Cool to Warm at 900x900 (the 3-node map is
    linear in RGB, so its Exact image is its own reference). Quick: Blunt Fin at 600x600, Cool
    to Warm and the 3-node map, both with sampling x algorithm and references. The maps of the
    time target are also timed in interleaved rounds (run_map_rounds) at every size."""
    datasets = ["bf"] if quick else ["bf", "cc", "op"]
    sizes = [600] if quick else [600, 900]
    plan = []
    for ds in datasets:
        for size in sizes:
            maps = QUICK_MAPS if quick else (MAPS if size == 600 else ["Cool to Warm"])
            for cmap in maps:
                ref = quick or (cmap != RGB3 and (size == 600 or cmap == "Cool to Warm"))
                plan.append(Config(ds, size, cmap, "Exact", "Koyamada", "maps", ref))
                if cmap == "Cool to Warm" or (quick and cmap == RGB3):
                    for sampling in SAMPLINGS:
                        for alg in ALGORITHMS:
                            if (sampling, alg) != ("Exact", "Koyamada"):
                                plan.append(Config(ds, size, cmap, sampling, alg, "algorithms",
                                                   ref))
    return plan


def estimate(plan, frames):
    """Seconds the plan should take on the development machine (frames, references, loading)."""
    total = 0.0
    refs = set()
    for c in plan:
        px = (c.size * c.size / 360000.0) ** 0.9
        frame = BASE_600[c.ds] * px * FACTOR[c.sampling] * FACTOR[c.algorithm]
        warm = 3 if c.algorithm == "Auto" else 1
        total += frame * (frames + warm) + 0.3  # + the colour map and property changes
        ref = (c.ds, c.size, c.cmap)
        if c.reference and ref not in refs:
            refs.add(ref)
            total += BASE_600[c.ds] * px * FACTOR["Exact"] * REFERENCE_FACTOR + REFERENCE_SETUP
    datasets = sorted(set(c.ds for c in plan))
    total += sum(6.0 if ds == "op" else 3.0 for ds in datasets)  # reading and splitting
    for ds, size in sorted(set((c.ds, c.size) for c in plan)):
        px = (size * size / 360000.0) ** 0.9
        total += len(ROUND_MAPS) * (map_rounds(frames) + 1) * (
            BASE_600[ds] * px * FACTOR["Exact"] + 0.3)
    total += 25.0  # time steps: writing, reading, 2 x frames
    for ds, size in sorted(set((c.ds, c.size) for c in plan)):
        px = (size * size / 360000.0) ** 0.9
        # Frame floors: 4 x (frames + 1) without TetSpan's work, 2 x (frames + 1) Exact.
        total += (frames + 1) * (4 * 0.1 + 2 * BASE_600[ds] * px * FACTOR["Exact"])
    return total, len(refs)


# ---------------------------------------------------------------------------------------------
# ParaView


def dataset(ds):
    """(label, PLOT3DReader arguments, scalar)."""
    def files(xyz, q):
        return {"FileName": os.path.join(DATA, xyz), "QFileName": [os.path.join(DATA, q)]}
    common = {"AutoDetectFormat": 0, "BinaryFile": 1, "MultiGrid": 0, "HasByteCount": 0,
              "ByteOrder": "BigEndian", "TwoDimensionalGeometry": 0, "ForceRead": 1,
              "Functions": []}
    if ds == "bf":
        return "Blunt Fin", dict(files("bluntfinxyz.bin", "bluntfinq.bin"), IBlanking=0,
                                 **common), "Density"
    if ds == "cc":
        return "Combustor", dict(files("combxyz.bin", "combq.bin"), IBlanking=0,
                                 **common), "Density"
    # The post's density is 1.0 everywhere in this copy: its stagnation energy is rendered.
    return "LOX Post", dict(files("postxyz.bin", "postq.bin"), IBlanking=1,
                            **common), "StagnationEnergy"


def reset_camera(pv, view):
    """Resets the camera to the visible data; returns its (position, focal point, view up),
    read from the camera itself (the view's camera properties are not updated by a reset)."""
    pv.ResetCamera(view)
    cam = view.GetActiveCamera()
    return list(cam.GetPosition()), list(cam.GetFocalPoint()), list(cam.GetViewUp())


class Bench:
    def __init__(self, args, plugin, pydir, workdir):
        from paraview import simple
        self.pv = simple
        self.args = args
        self.workdir = workdir
        self.ns = {"__name__": "tetspan_pvscenes"}  # receives the plugin's constructors
        simple.LoadPlugin(plugin, ns=self.ns)
        sys.path.insert(0, pydir)
        import tetspan.TetSpanRenderers  # noqa: F401 (the mapper's API on the client objects)
        import tetspan.TetSpanRepresentations  # noqa: F401
        self.sources = {}
        # The camera is reset explicitly (show), not by the first Render() of the view.
        simple._DisableFirstRenderCameraReset()
        self.view = simple.CreateView("RenderView")
        self.view.OrientationAxesVisibility = 0
        if hasattr(self.view, "UseColorPaletteForBackground"):
            self.view.UseColorPaletteForBackground = 0
        self.view.Background = [0.0, 0.0, 0.0]
        self.display = None
        self.current = None
        self.float_images = None
        self.angle = 0.0

    # -- scene -----------------------------------------------------------------------------

    def tets(self, ds):
        if ds not in self.sources:
            label, reader_args, scalar = dataset(ds)
            started = time.time()
            reader = self.pv.PLOT3DReader(**reader_args)
            tets = self.ns["StructuredToTetrahedra"](Input=reader)
            tets.UpdatePipeline()
            info = tets.GetDataInformation()
            lo, hi = tets.PointData[scalar].GetRange()
            self.sources[ds] = {"label": label, "tets": tets, "scalar": scalar, "range": (lo, hi),
                                "cells": info.GetNumberOfCells(),
                                "points": info.GetNumberOfPoints(),
                                "load": time.time() - started}
        return self.sources[ds]

    def show(self, ds, size):
        """Shows dataset ds alone in the view, sized size x size, with the base camera."""
        src = self.tets(ds)
        if self.current != (ds, size):
            if self.display is not None:
                self.pv.Hide(self.sources[self.current[0]]["tets"], self.view)
            self.view.ViewSize = [size, size]
            disp = self.pv.Show(src["tets"], self.view)
            disp.SetRepresentationType("TetSpan Volume")
            self.pv.ColorBy(disp, ("POINTS", src["scalar"]))
            if hasattr(disp, "TetSpanAutoAdjustSampleDistances"):
                disp.TetSpanAutoAdjustSampleDistances = 0  # still frames: one ray per pixel
            self.display = disp
            self.rep = disp.GetClientSideObject().GetActiveRepresentation()
            self.mapper = self.rep.GetTetSpanMapper()
            if self.float_images is None:
                self.float_images = hasattr(self.mapper, "GetLastImage")
            self.view.CameraParallelProjection = 0
            # A first frame delivers the data, so that the camera is reset to its bounds.
            self.pv.Render(self.view)
            self.base_camera = reset_camera(self.pv, self.view)
            self.current = (ds, size)
        return src

    def set_angle(self, degrees):
        """The base camera turned by `degrees` about its view up through the focal point."""
        pos, fp, up = self.base_camera
        a = math.radians(degrees)
        n = math.sqrt(sum(u * u for u in up))
        k = [u / n for u in up]
        v = [p - f for p, f in zip(pos, fp)]
        # Rodrigues' rotation of v about k.
        kv = [k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2], k[0] * v[1] - k[1] * v[0]]
        kdv = sum(a_ * b_ for a_, b_ in zip(k, v))
        r = [v[i] * math.cos(a) + kv[i] * math.sin(a) + k[i] * kdv * (1 - math.cos(a))
             for i in range(3)]
        self.view.CameraPosition = [fp[i] + r[i] for i in range(3)]
        self.view.CameraFocalPoint = fp
        self.view.CameraViewUp = up
        self.angle = degrees

    def apply_map(self, src, cmap):
        """Colour map cmap over the data range, ParaView's default opacity ramp over it."""
        lo, hi = src["range"]
        lut = self.pv.GetColorTransferFunction(src["scalar"])
        pwf = self.pv.GetOpacityTransferFunction(src["scalar"])
        lut.AutomaticRescaleRangeMode = "Never"
        # ParaView's Discretize setting (a reference map turns it off).
        lut.SMProxy.GetProperty("Discretize").ResetToDefault()
        lut.SMProxy.UpdateVTKObjects()
        if cmap == RGB3:
            lut.ColorSpace = "RGB"
            lut.RGBPoints = [lo, 0.0, 0.0, 1.0, 0.5 * (lo + hi), 1.0, 1.0, 1.0, hi, 1.0, 0.0, 0.0]
        else:
            lut.ApplyPreset(cmap, True)
            lut.RescaleTransferFunction(lo, hi)
        pwf.Points = [lo, 0.0, 0.5, 0.0, hi, 1.0, 0.5, 0.0]
        return lut

    def apply_reference_map(self, src, cmap):
        """The map evaluated at REFERENCE_NODES points over the range, as a linear-RGB map.
        vtkColorTransferFunction::GetTable evaluates it as VTK's volume mappers do (in its own
        colour space, without the lookup table's discretization). The nodes are set on the
        colour function itself (BuildFunctionFromTable, one sort), not through the proxy, whose
        per-node updates take tens of seconds for so many nodes; restore_map undoes it."""
        import numpy as np
        lut = self.apply_map(src, cmap)
        lo, hi = src["range"]
        table = np.zeros(3 * REFERENCE_NODES)
        ctf = lut.GetClientSideObject()
        ctf.GetTable(lo, hi, REFERENCE_NODES, table)
        ctf.SetColorSpaceToRGB()
        ctf.DiscretizeOff()
        ctf.BuildFunctionFromTable(lo, hi, REFERENCE_NODES, table)
        return lut

    def restore_map(self, src):
        """The colour function as its proxy says (after apply_reference_map)."""
        lut = self.pv.GetColorTransferFunction(src["scalar"])
        for name in ("ColorSpace", "Discretize", "RGBPoints"):
            lut.SMProxy.UpdateProperty(name, 1)
        return lut

    def set_rendering(self, sampling, algorithm):
        self.display.TetSpanSamplingMode = sampling
        self.display.TetSpanAlgorithm = algorithm

    # -- frames ----------------------------------------------------------------------------

    def frame(self):
        """One Render(): wall seconds and the mapper's statistics, with the mapper's own time
        (vtkAbstractVolumeMapper::GetTimeToDraw: its Render() as a whole) as "MapperTime"."""
        started = time.perf_counter()
        self.pv.Render(self.view)
        wall = time.perf_counter() - started
        stats = json.loads(self.rep.GetLastStatisticsAsJSON())
        stats["MapperTime"] = self.mapper.GetTimeToDraw()
        return wall, stats

    def image(self, stem):
        """The last frame's image: the float RGBA when the mapper gives it, else a screenshot's
        RGB on the black background (the premultiplied colour, 8 bits)."""
        import numpy as np
        if self.float_images:
            from vtkmodules.vtkCommonCore import vtkFloatArray
            from vtkmodules.util.numpy_support import vtk_to_numpy
            rgba = vtkFloatArray()
            self.mapper.GetLastImage(rgba)
            w, h = self.mapper.GetImageInUseSize()
            return vtk_to_numpy(rgba).reshape(h, w, 4).astype(np.float64)
        from vtkmodules.vtkIOImage import vtkPNGReader
        from vtkmodules.util.numpy_support import vtk_to_numpy
        png = os.path.join(self.workdir, stem + ".png")
        self.pv.SaveScreenshot(png, self.view, ImageResolution=list(self.view.ViewSize))
        r = vtkPNGReader()
        r.SetFileName(png)
        r.Update()
        img = r.GetOutput()
        w, h, _ = img.GetDimensions()
        a = vtk_to_numpy(img.GetPointData().GetScalars()).reshape(h, w, -1)
        return a[:, :, :3].astype(np.float64) / 255.0


def error(a, b):
    import numpy as np
    if a is None or b is None or a.shape != b.shape:
        return None
    d = a - b
    rmse = float(np.sqrt(np.mean(d * d)))
    return {"psnr": None if rmse == 0 else 20.0 * math.log10(1.0 / rmse), "rmse": rmse,
            "max": float(np.max(np.abs(d)))}


def fxaa_default(floors):
    """Whether the view's FXAA was on in the timed frames (ParaView's setting)."""
    return any(f.get("fxaa") for f in floors.values())


def summary(values):
    return {"min": min(values), "median": statistics.median(values), "max": max(values),
            "n": len(values)}


def run_config(bench, c, frames, reference):
    """Warm-up frame(s) at the base view (its image is compared with the reference), then
    `frames` timed frames, each turned 1 degree further about the view up."""
    src = bench.show(c.ds, c.size)
    lut = bench.apply_map(src, c.cmap)
    space, map_nodes = str(lut.ColorSpace).strip("'"), len(lut.RGBPoints) // 4
    bench.set_rendering(c.sampling, c.algorithm)
    bench.set_angle(0.0)
    # Auto tries three algorithms on the first frames of a scene.
    warm = 3 if c.algorithm == "Auto" else 1
    for i in range(warm):
        if i:
            bench.set_angle(-0.5 * i)
        first_wall, first = bench.frame()
    if warm > 1:
        bench.set_angle(0.0)
        first_wall, first = bench.frame()
    img = bench.image("cfg")
    walls, cores, mappers, stats = [], [], [], []
    for k in range(1, frames + 1):
        bench.set_angle(float(k))
        wall, s = bench.frame()
        walls.append(wall)
        cores.append(s["TimeTotal"])
        mappers.append(s["MapperTime"])
        stats.append(s)
    last = stats[-1]
    pieces = last.get("Pieces", last.get("Samples", 0))
    row = {"config": c, "wall": summary(walls), "core": summary(cores),
           "overhead": [w - t for w, t in zip(walls, cores)],
           "mapper_outside": [m - t for m, t in zip(mappers, cores)],
           "view_outside": [w - m for w, m in zip(walls, mappers)],
           "overhead_ok": [w <= 1.1 * t + 0.005 for w, t in zip(walls, cores)],
           "used": last.get("AlgorithmUsed", "?"), "pieces": pieces,
           "intersections": last.get("Intersections", 0),
           "tf_nodes": last.get("TransferFunctionNodes"),
           "tf_error": last.get("TransferFunctionError"),
           "first_wall": first_wall, "first_core": first.get("TimeTotal"),
           "space": space, "map_nodes": map_nodes, "error": error(img, reference)}
    return row


def map_rounds(frames):
    """Rounds of the colour-map target: three times a configuration's frames, as the ratio of
    two frame times is noisier than one time."""
    return 3 * frames


def run_map_rounds(bench, ds, size, frames):
    """Exact, Koyamada: `frames` rounds in which every map of ROUND_MAPS renders one frame (the
    order rotating from round to round), each at a view not rendered before (turned 1 degree
    further), so that a drifting machine load affects all maps alike. The core's TimeTotal
    excludes the transfer-function update that every map change brings; the wall time of
    Render() includes it."""
    src = bench.show(ds, size)
    bench.set_rendering("Exact", "Koyamada")
    times = {m: {"core": [], "wall": []} for m in ROUND_MAPS}
    angle = 100.0
    for k in range(frames + 1):
        order = ROUND_MAPS[k % len(ROUND_MAPS):] + ROUND_MAPS[:k % len(ROUND_MAPS)]
        for m in order:
            bench.apply_map(src, m)
            angle += 1.0
            bench.set_angle(angle)
            wall, s = bench.frame()
            if k:  # the first round warms up every map
                times[m]["core"].append(s["TimeTotal"])
                times[m]["wall"].append(wall)
    base = times[RGB3]["core"]
    out = {}
    for m in ROUND_MAPS:
        out[m] = {"core": summary(times[m]["core"]), "wall": summary(times[m]["wall"]),
                  "ratios": [a / b for a, b in zip(times[m]["core"], base)]}
    return out


def run_reference(bench, ds, size, cmap):
    src = bench.show(ds, size)
    bench.apply_reference_map(src, cmap)
    bench.set_rendering("Exact", "Koyamada")
    bench.set_angle(0.0)
    wall, s = bench.frame()
    img = bench.image("reference")
    bench.restore_map(src)
    return img, wall, s


def run_same_view(bench, ds, size, frames):
    """Cool to Warm, Exact, Koyamada: in every round a frame turned 1 degree further, then a
    frame of that same view and settings (interleaved, so that a drifting machine load affects
    both alike)."""
    src = bench.show(ds, size)
    bench.apply_map(src, "Cool to Warm")
    bench.set_rendering("Exact", "Koyamada")
    bench.set_angle(0.0)
    bench.frame()
    turned = {"wall": [], "core": []}
    same = {"wall": [], "core": []}
    for k in range(1, frames + 1):
        bench.set_angle(float(k))
        for record in (turned, same):
            wall, s = bench.frame()
            record["wall"].append(wall)
            record["core"].append(s["TimeTotal"])
    return {"same": {key: summary(v) for key, v in same.items()},
            "turned": {key: summary(v) for key, v in turned.items()}}


def run_floor(bench, ds, size, frames):
    """What a frame costs without TetSpan's work: Render() with the volume shown but fully
    transparent (the core skips every ray; the mapper still packs and draws its image), with the
    view's FXAA as ParaView sets it and off, in alternating frames; then the 3-node map's Exact
    Koyamada frames the same two ways (the overhead target without the view's post-processing);
    then the data shown as ParaView's Outline instead (a frame with one visible prop and next to
    nothing to draw), and hidden. The opacity is restored."""
    src = bench.show(ds, size)
    bench.apply_map(src, RGB3)
    bench.set_rendering("Exact", "Koyamada")
    pwf = bench.pv.GetOpacityTransferFunction(src["scalar"])
    lo, hi = src["range"]
    fxaa = bench.view.UseFXAA
    def fxaa_frames(key, first_angle):
        res = {f: {"wall": [], "mapper": [], "core": []} for f in (key, key + "_nofxaa")}
        for k in range(frames + 1):
            bench.set_angle(first_angle + k)
            for f in ((key, key + "_nofxaa") if k % 2 else (key + "_nofxaa", key)):
                bench.view.UseFXAA = fxaa if f == key else 0
                wall, s = bench.frame()
                if k:
                    res[f]["wall"].append(wall)
                    res[f]["mapper"].append(s["MapperTime"])
                    res[f]["core"].append(s["TimeTotal"])
        bench.view.UseFXAA = fxaa
        return res
    pwf.Points = [lo, 0.0, 0.5, 0.0, hi, 0.0, 0.5, 0.0]
    out = fxaa_frames("transparent", 200.0)
    bench.apply_map(src, RGB3)
    out.update(fxaa_frames("volume", 350.0))
    out.update({"outline": [], "empty": []})
    def view_frames(key, first_angle):
        for k in range(frames + 1):
            bench.set_angle(first_angle + k)
            started = time.perf_counter()
            bench.pv.Render(bench.view)
            if k:
                out[key].append(time.perf_counter() - started)
    bench.display.SetRepresentationType("Outline")
    view_frames("outline", 250.0)
    bench.display.SetRepresentationType("TetSpan Volume")
    bench.pv.Hide(src["tets"], bench.view)
    view_frames("empty", 300.0)
    bench.pv.Show(src["tets"], bench.view)
    bench.apply_map(src, RGB3)
    res = {"outline": summary(out["outline"]), "empty": summary(out["empty"]), "fxaa": fxaa}
    for key in ("transparent", "transparent_nofxaa", "volume", "volume_nofxaa"):
        res[key] = {k: summary(v) for k, v in out[key].items()}
        res[key]["ok"] = [w <= 1.1 * t + 0.005 for w, t in zip(out[key]["wall"],
                                                              out[key]["core"])]
        res[key]["overhead"] = [w - t for w, t in zip(out[key]["wall"], out[key]["core"])]
    return res


def run_time_steps(bench, frames, size):
    """Blunt Fin tets written twice as .vtu (Density, then Density plus a wave along x of 5% of
    its range, clamped to the range: the same geometry, other values and about the same
    rendering cost), read as a two-step series. A steady frame (one time step) against a frame
    that changes time step; both turn the camera 1 degree."""
    import numpy as np
    from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
    from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter
    pv = bench.pv
    src = bench.tets("bf")
    grid = pv.servermanager.Fetch(src["tets"])
    lo, hi = src["range"]
    folder = os.path.join(bench.workdir, "timesteps")
    os.makedirs(folder, exist_ok=True)
    files = []
    density = vtk_to_numpy(grid.GetPointData().GetArray("Density")).astype(np.float64)
    x = vtk_to_numpy(grid.GetPoints().GetData())[:, 0].astype(np.float64)
    wave = 0.05 * (hi - lo) * np.sin(2.0 * np.pi * (x - x.min()) / max(np.ptp(x), 1e-30))
    for step, values in enumerate((density, np.clip(density + wave, lo, hi))):
        g = vtkUnstructuredGrid()
        g.SetPoints(grid.GetPoints())
        g.SetCells(grid.GetCellTypesArray(), grid.GetCells())
        a = numpy_to_vtk(values.astype(np.float32), deep=1)
        a.SetName("Density")
        g.GetPointData().AddArray(a)
        path = os.path.join(folder, "bluntfin_%d.vtu" % step)
        w = vtkXMLUnstructuredGridWriter()
        w.SetFileName(path)
        w.SetInputData(g)
        w.SetDataModeToAppended()
        w.EncodeAppendedDataOff()
        w.SetCompressorTypeToNone()
        w.Write()
        files.append(path)
    reader = pv.XMLUnstructuredGridReader(FileName=files)
    reader.PointArrayStatus = ["Density"]
    reader.UpdatePipelineInformation()
    times = list(reader.TimestepValues)
    if bench.display is not None:
        pv.Hide(bench.sources[bench.current[0]]["tets"], bench.view)
    bench.current = None
    view = bench.view
    view.ViewSize = [size, size]
    disp = pv.Show(reader, view)
    disp.SetRepresentationType("TetSpan Volume")
    pv.ColorBy(disp, ("POINTS", "Density"))
    if hasattr(disp, "TetSpanAutoAdjustSampleDistances"):
        disp.TetSpanAutoAdjustSampleDistances = 0
    disp.TetSpanSamplingMode = "Exact"
    disp.TetSpanAlgorithm = "Koyamada"
    rep = disp.GetClientSideObject().GetActiveRepresentation()
    mapper = rep.GetTetSpanMapper()
    lut = pv.GetColorTransferFunction("Density")
    lut.AutomaticRescaleRangeMode = "Never"
    lut.ApplyPreset("Cool to Warm", True)
    lut.RescaleTransferFunction(lo, hi)
    pv.GetOpacityTransferFunction("Density").Points = [lo, 0.0, 0.5, 0.0, hi, 1.0, 0.5, 0.0]
    view.CameraParallelProjection = 0
    view.ViewTime = times[0]
    pv.Render(view)
    bench.display, bench.rep, bench.mapper = disp, rep, mapper
    bench.base_camera = reset_camera(pv, view)

    def counters():
        if hasattr(mapper, "GetNumberOfMeshBuilds"):
            return mapper.GetNumberOfMeshBuilds(), mapper.GetNumberOfScalarUpdates()
        return None

    def frame(change_time, record):
        started = time.perf_counter()
        if change_time:
            frame.step = (frame.step + 1) % len(times)
            view.ViewTime = times[frame.step]
            reader.UpdatePipeline(times[frame.step])
        read_done = time.perf_counter()
        pv.Render(view)
        done = time.perf_counter()
        record["wall"].append(done - started)
        record["read"].append(read_done - started)
        record["render"].append(done - read_done)
        record["core"].append(json.loads(rep.GetLastStatisticsAsJSON())["TimeTotal"])
    frame.step = 0

    # Both steps once (reading, mesh and scalars), then rounds of a steady frame (the camera
    # turned) and a changing frame (turned again, the other time step).
    for t in times + [times[0]]:
        view.ViewTime = t
        pv.Render(view)
    before = counters()
    steady = {"wall": [], "read": [], "render": [], "core": []}
    changing = {"wall": [], "read": [], "render": [], "core": []}
    for k in range(1, frames + 1):
        bench.set_angle(2.0 * k)
        frame(False, steady)
        bench.set_angle(2.0 * k + 1.0)
        frame(True, changing)
    after = counters()
    steady = {key: summary(v) for key, v in steady.items()}
    changing = {key: summary(v) for key, v in changing.items()}
    pv.Hide(reader, view)
    bench.display = None
    return {"steps": len(times), "cells": grid.GetNumberOfCells(), "steady": steady,
            "changing": changing, "counters": (before, after), "frames": frames,
            "file_bytes": sum(os.path.getsize(f) for f in files)}


# ---------------------------------------------------------------------------------------------
# Report


def fmt_ms(seconds):
    return bl.ms(seconds) if seconds is not None else "-"


def psnr_cell(e):
    if e is None:
        return "-"
    return "inf" if e["psnr"] is None else "%.1f" % e["psnr"]


def write_report(path, quick, machine, plugin, frames, rows, refs, rounds, same, steps, elapsed,
                 float_images, sources, floors):
    L = []
    L.append("# TetSpan in ParaView: scenes, colour maps and frame times")
    L.append("")
    L.append("Machine: %s, %s logical CPUs%s, %s; OpenGL: %s." % (
        machine["cpu"], machine["cpus"],
        (" (%d cores)" % machine["cores"]) if machine.get("cores") else "",
        ("%.0f GB" % machine["memory_gb"]) if machine.get("memory_gb") else "memory unknown",
        machine.get("gl") or "unknown"))
    L.append("Source commit %s; %s; %s." % (machine["commit"], machine["software"],
                                           machine["os"]))
    L.append("Run: `xvfb-run -a -s \"-screen 0 1280x1024x24\" pvbatch "
             "Testing/Benchmarks/tetspan_pvscenes.py%s` (%s, %d timed frames per "
             "configuration, %.0f s)." % (" --quick" if quick else "", "quick" if quick else
                                          "full", frames, elapsed))
    L.append("")
    L.append("## What is measured")
    L.append("")
    L.append("- Scenes: %s, read by ParaView's `PLOT3DReader` (Testing/Data, the settings of "
             "Testing/Data/README.md) and split by TetSpan's `Structured To Tetrahedra` "
             "(five tets per hexahedron), shown as \"TetSpan Volume\" in one render view, "
             "coloured by Density (LOX Post: StagnationEnergy, its density being constant), "
             "black background, ParaView's reset camera (perspective)." %
             ", ".join("%s (%d tets)" % (s["label"], s["cells"]) for s in sources))
    L.append("- Colour maps: ParaView's presets applied with `ApplyPreset` (the lookup table "
             "as ParaView leaves it, Discretize included) and a 3-node blue-white-red map in "
             "linear RGB; opacity: ParaView's default ramp (0 to 1) over the data range; "
             "ScalarOpacityUnitDistance: ParaView's default for the data.")
    L.append("- Time per frame: `Render()` of the view in pvbatch (wall clock), after warm-up "
             "frames (Auto: three, its trials), with the camera turned by 1 degree about its "
             "view up before every timed frame, so that nothing view-dependent is reused; min "
             "and median of the timed frames. \"core\" is the mapper's `TimeTotal` of the same "
             "frames.")
    L.append("- Statistics: the representation's `GetLastStatisticsAsJSON` of the last timed "
             "frame: pieces (the `Samples` counter: transfer-function evaluations, in Exact "
             "mode the integrated pieces), ray-cell intersections, and the transfer-function "
             "model's nodes and error when the statistics give them.")
    L.append("- Image error: the warm-up frame (the base view) against a reference of the same "
             "view, drawn with Exact, Koyamada and the colour map evaluated at %d points over "
             "the data range (`vtkColorTransferFunction::GetTable`, i.e. as VTK's volume "
             "mappers evaluate it, in the map's colour space, without discretization) set as a "
             "linear-RGB map. %s PSNR with peak 1, max = largest absolute channel "
             "difference." % (REFERENCE_NODES, "Images: the mapper's float premultiplied RGBA "
                              "(`vtkTetSpanVolumeMapper::GetLastImage`)." if float_images else
                              "Images: 8-bit screenshots (RGB on black: the premultiplied "
                              "colour), as the mapper offers no float image."))
    L.append("")

    # Targets.
    L.append("## Targets")
    L.append("")
    trows = []
    by_key = {r["config"].key(): r for r in rows}
    for (ds, size), maps in rounds.items():
        for cmap in ("Cool to Warm", "Viridis (matplotlib)"):
            ratio = statistics.median(maps[cmap]["ratios"])
            trows.append([TARGETS["maps"], "%s %dx%d %s (median of the rounds' core-time "
                          "ratios)" % (
                dataset(ds)[0], size, size, cmap), "%.2fx (rounds %.2f-%.2f)" % (
                ratio, min(maps[cmap]["ratios"]), max(maps[cmap]["ratios"])),
                "yes" if ratio <= 1.3 else "no"])
    for r in rows:
        c = r["config"]
        if c.sampling == "Exact" and c.algorithm == "Koyamada" and c.cmap != RGB3:
            e = r["error"]
            ok = e is not None and (e["psnr"] is None or e["psnr"] >= 50.0)
            trows.append([TARGETS["psnr"], "%s %dx%d %s" % (dataset(c.ds)[0], c.size, c.size,
                                                            c.cmap),
                          psnr_cell(e) + " dB", "yes" if ok else "no"])
    if steps:
        ratio = steps["changing"]["wall"]["median"] / steps["steady"]["wall"]["median"]
        trows.append([TARGETS["timestep"], "Blunt Fin %d steps, reading included" %
                      steps["steps"], "%.2fx" % ratio, "yes" if ratio <= 1.2 else "no"])
        ratio = steps["changing"]["render"]["median"] / steps["steady"]["render"]["median"]
        trows.append([TARGETS["timestep"], "the same, Render() only (after the reader's "
                      "update)", "%.2fx" % ratio, "yes" if ratio <= 1.2 else "no"])
    n_ok = sum(sum(r["overhead_ok"]) for r in rows)
    n_all = sum(len(r["overhead_ok"]) for r in rows)
    worst = max((max(r["overhead"]) for r in rows), default=0.0)
    trows.append([TARGETS["overhead"], "all timed frames (the view's FXAA %s)" % (
                  "on" if fxaa_default(floors) else "off"), "%d of %d frames; largest "
                  "Render() - TimeTotal %s ms" % (n_ok, n_all, fmt_ms(worst)),
                  "yes" if n_ok == n_all else "no"])
    for key, label in (("volume", "FXAA as above"), ("volume_nofxaa", "the view's FXAA off")):
        ok = [o for f in floors.values() for o in f[key]["ok"]]
        over = [o for f in floors.values() for o in f[key]["overhead"]]
        if ok:
            trows.append([TARGETS["overhead"], "3-node map, Exact, Koyamada, alternating "
                          "frames, %s" % label, "%d of %d frames; largest Render() - "
                          "TimeTotal %s ms" % (sum(ok), len(ok), fmt_ms(max(over))),
                          "yes" if all(ok) else "no"])
    L += bl.table(["target", "case", "measured", "met"], trows)
    L.append("")

    # Colour maps.
    L.append("## Colour maps (Exact, Koyamada)")
    L.append("")
    L.append("Time against the 3-node map of the same scene; pieces per intersection is the "
             "integration work per ray-cell crossing, which transfer-function nodes inside a "
             "crossing raise.")
    L.append("")
    mrows = []
    for r in rows:
        c = r["config"]
        if c.sampling != "Exact" or c.algorithm != "Koyamada":
            continue
        base = by_key.get((c.ds, c.size, RGB3, "Exact", "Koyamada"))
        ratio = "%.2fx" % (r["wall"]["median"] / base["wall"]["median"]) if base else "-"
        mrows.append([dataset(c.ds)[0], "%dx%d" % (c.size, c.size), c.cmap,
                      r["space"], str(r["map_nodes"]),
                      fmt_ms(r["wall"]["min"]), fmt_ms(r["wall"]["median"]), ratio,
                      str(r["pieces"]), str(r["intersections"]),
                      "%.2f" % (r["pieces"] / r["intersections"]) if r["intersections"] else "-",
                      str(r["tf_nodes"]) if r["tf_nodes"] is not None else "-",
                      ("%.2g" % r["tf_error"]) if r["tf_error"] is not None else "-",
                      psnr_cell(r["error"]),
                      "%.4f" % r["error"]["max"] if r["error"] else "-"])
    L += bl.table(["dataset", "size", "map", "space", "map nodes", "min ms", "median ms",
                   "/ 3-node", "pieces", "intersections", "pieces / int.", "TF nodes",
                   "TF error", "PSNR dB", "max abs"], mrows)
    L.append("")

    # Interleaved rounds.
    L.append("## Colour maps in interleaved rounds (Exact, Koyamada)")
    L.append("")
    L.append("%d rounds per scene; in each, every map renders one frame at a new view (the "
             "order rotating), after a round that warms them up. Core = TimeTotal (the map "
             "change's transfer-function update is outside it, inside Render()); the ratio is "
             "against the 3-node map of the same round, whose view is 1 or 2 degrees away (the "
             "fastest times of the maps come from views up to %d degrees apart, so they are not "
             "compared)." % (map_rounds(frames), len(ROUND_MAPS) * map_rounds(frames)))
    L.append("")
    qrows = []
    for (ds, size), maps in rounds.items():
        for m, v in maps.items():
            qrows.append([dataset(ds)[0], "%dx%d" % (size, size), m,
                          fmt_ms(v["core"]["min"]), fmt_ms(v["core"]["median"]),
                          fmt_ms(v["wall"]["median"]),
                          "%.2f (%.2f-%.2f)" % (statistics.median(v["ratios"]), min(v["ratios"]),
                                                max(v["ratios"]))])
    L += bl.table(["dataset", "size", "map", "core min ms", "core median ms",
                   "Render() median ms", "/ 3-node, median (range)"], qrows)
    L.append("")

    # Sampling and algorithms.
    L.append("## Sampling and algorithms")
    L.append("")
    arows = []
    for r in rows:
        c = r["config"]
        if c.cmap not in ("Cool to Warm",) and not (quick and c.cmap == RGB3):
            continue
        arows.append([dataset(c.ds)[0], "%dx%d" % (c.size, c.size), c.cmap, c.sampling,
                      c.algorithm, r["used"], fmt_ms(r["wall"]["min"]),
                      fmt_ms(r["wall"]["median"]), fmt_ms(r["core"]["median"]),
                      str(r["pieces"]), str(r["intersections"]),
                      "%.2f" % (r["pieces"] / r["intersections"]) if r["intersections"] else "-",
                      psnr_cell(r["error"]),
                      "%.4f" % r["error"]["max"] if r["error"] else "-"])
    L += bl.table(["dataset", "size", "map", "sampling", "algorithm", "used", "min ms",
                   "median ms", "core median ms", "pieces", "intersections", "pieces / int.",
                   "PSNR dB", "max abs"], arows)
    L.append("")

    # ParaView frame against the core.
    L.append("## ParaView frame against the core")
    L.append("")
    L.append("Render() wall time against the mapper's TimeTotal of the same frame (median over "
             "the timed frames), split into the mapper's own time outside the core (its "
             "Render() as a whole, GetTimeToDraw, less TimeTotal: input checks, the 8-bit "
             "image, the texture upload and draw) and the view's time outside the mapper "
             "(ParaView's render passes; with Mesa's llvmpipe under Xvfb, the rasterization "
             "of the whole frame on the CPU, beside the core's threads), and the first frame "
             "after a change of map or settings (which rebuilds the transfer function).")
    L.append("")
    orows = []
    for r in rows:
        c = r["config"]
        med_over = statistics.median(r["overhead"])
        orows.append([dataset(c.ds)[0], "%dx%d" % (c.size, c.size), c.cmap, c.sampling,
                      c.algorithm, fmt_ms(r["wall"]["median"]), fmt_ms(r["core"]["median"]),
                      fmt_ms(med_over), fmt_ms(statistics.median(r["mapper_outside"])),
                      fmt_ms(statistics.median(r["view_outside"])),
                      "%d/%d" % (sum(r["overhead_ok"]), len(r["overhead_ok"])),
                      fmt_ms(r["first_wall"]), fmt_ms(r["first_core"])])
    L += bl.table(["dataset", "size", "map", "sampling", "algorithm", "Render() ms",
                   "core ms", "difference ms", "mapper outside core ms",
                   "view outside mapper ms", "frames within target", "first Render() ms",
                   "first core ms"], orows)
    L.append("")
    L.append("The same views without TetSpan's work (medians): the volume shown fully "
             "transparent (the core skips every ray, the mapper still packs and draws its "
             "image), with the view's FXAA (ParaView's anti-aliasing pass over the whole "
             "frame, a view setting) as ParaView sets it and off, in alternating frames; the "
             "data shown as ParaView's Outline (one "
             "visible prop, next to nothing to draw: what any frame costs the view), and the "
             "data hidden. Then frames of the volume (3-node map, Exact, Koyamada) with FXAA "
             "on and off, alternating: Render() less the core's time.")
    L.append("")
    frows = []
    for (ds, size), f in sorted(floors.items()):
        t, tn = f["transparent"], f["transparent_nofxaa"]
        v, vn = f["volume"], f["volume_nofxaa"]
        frows.append([dataset(ds)[0], "%dx%d" % (size, size), fmt_ms(t["wall"]["median"]),
                      fmt_ms(tn["wall"]["median"]), fmt_ms(t["mapper"]["median"]),
                      fmt_ms(t["core"]["median"]), fmt_ms(f["outline"]["median"]),
                      fmt_ms(f["empty"]["median"]),
                      fmt_ms(statistics.median(v["overhead"])),
                      fmt_ms(statistics.median(vn["overhead"])),
                      "%d/%d" % (sum(vn["ok"]), len(vn["ok"]))])
    L += bl.table(["dataset", "size", "transparent volume: Render() ms",
                   "the same, FXAA off ms", "mapper ms", "core ms", "Outline: Render() ms",
                   "hidden: Render() ms", "volume: Render() - core ms",
                   "the same, FXAA off ms", "FXAA off: frames within target"], frows)
    L.append("")

    # References.
    L.append("## References (%d-node linear-RGB maps)" % REFERENCE_NODES)
    L.append("")
    rrows = [[dataset(k[0])[0], "%dx%d" % (k[1], k[1]), k[2], fmt_ms(v["wall"]),
              fmt_ms(v["core"]), str(v.get("tf_nodes", "-"))] for k, v in refs.items()]
    L += bl.table(["dataset", "size", "map", "Render() ms", "core ms", "TF nodes"], rrows)
    L.append("")

    if same:
        L.append("## Same view")
        L.append("")
        L.append("%s %dx%d, Cool to Warm, Exact, Koyamada, %d rounds of a frame turned 1 degree "
                 "further and a frame of that same view and settings." % (
                     dataset(same["ds"])[0], same["size"], same["size"],
                     same["turned"]["wall"]["n"]))
        L.append("")
        srows = [[label, fmt_ms(same[k]["wall"]["min"]), fmt_ms(same[k]["wall"]["median"]),
                  fmt_ms(same[k]["core"]["median"])]
                 for label, k in (("turned", "turned"), ("same view", "same"))]
        L += bl.table(["frames", "min ms", "median ms", "core median ms"], srows)
        L.append("")

    if steps:
        L.append("## Time steps")
        L.append("")
        L.append("Blunt Fin tets (%d) written as two .vtu files (binary, uncompressed, %.1f MB "
                 "each) with different Density values on the same geometry (the second step "
                 "adds a wave along x of 5%% of the range), read by "
                 "`XMLUnstructuredGridReader` as a time series, %dx%d, Cool to Warm, Exact, "
                 "Koyamada; %d rounds of a steady frame (the camera turned 1 degree, the same "
                 "time step) and a changing frame (turned again, the other time step: the "
                 "reader's `UpdatePipeline(t)`, then `Render()`)." % (
                     steps["cells"], steps["file_bytes"] / 2.0 / 2 ** 20, steps["size"],
                     steps["size"], steps["frames"]))
        L.append("")
        s, c = steps["steady"], steps["changing"]
        L += bl.table(["frames", "frame median ms (min)", "reader ms", "Render() ms",
                       "core ms"],
                      [["steady", "%s (%s)" % (fmt_ms(s["wall"]["median"]),
                                              fmt_ms(s["wall"]["min"])), "-",
                        fmt_ms(s["render"]["median"]), fmt_ms(s["core"]["median"])],
                       ["changing time step", "%s (%s)" % (fmt_ms(c["wall"]["median"]),
                                                          fmt_ms(c["wall"]["min"])),
                        fmt_ms(c["read"]["median"]), fmt_ms(c["render"]["median"]),
                        fmt_ms(c["core"]["median"])]])
        before, after = steps["counters"]
        L.append("")
        if before is not None:
            L.append("Mapper counters (mesh builds, scalar updates): %s before the rounds, %s "
                     "after them (%d time-step changes)." % (before, after, steps["frames"]))
        else:
            L.append("The mapper reports no mesh-build or scalar-update counters.")
        L.append("")
    with open(path, "w") as f:
        f.write("\n".join(L) + "\n")


def main():
    args = parse_args()
    quick = args.quick
    frames = args.frames or (3 if quick else 4)
    plan = make_plan(quick)
    seconds, nrefs = estimate(plan, frames)
    print("Plan: %d configurations, %d references, %d timed frames each; a same-view case and "
          "a time-step case. Estimate: %.0f s (%.1f min)" % (len(plan), nrefs, frames, seconds,
                                                            seconds / 60.0))
    for c in plan:
        print("  %s %dx%d  %-22s %-8s %s" % (c.ds, c.size, c.size, c.cmap, c.sampling,
                                            c.algorithm))
    if args.estimate:
        return
    build, plugin = find_plugin(args)
    pydir = os.path.join(build, "lib", "python3", "site-packages")
    if not os.path.isdir(os.path.join(pydir, "tetspan")):
        hits = glob.glob(os.path.join(build, "lib*", "python3", "site-packages"))
        pydir = hits[0] if hits else pydir
    if args.out:
        out = os.path.abspath(args.out)
    elif quick:
        out = os.path.join(build, "bench-quick", "RESULTS-paraview.md")
    else:
        out = os.path.join(HERE, "RESULTS-paraview.md")
    workdir = os.path.join(os.path.dirname(out) if quick else os.path.join(build, "bench-pv"))
    os.makedirs(workdir, exist_ok=True)
    os.makedirs(os.path.dirname(out), exist_ok=True)
    print("plugin %s; report %s" % (plugin, out))

    started = time.time()
    bench = Bench(args, plugin, pydir, workdir)
    import paraview

    class Version:
        def version(self):
            return "ParaView %s (pvbatch), Python %s, plugin %s" % (
                paraview.__version__ if hasattr(paraview, "__version__") else
                bench.pv.GetParaViewVersion(), platform.python_version(),
                os.path.relpath(plugin, ROOT))
    machine = bl.machine_info(Version())

    rows, refs, reference, rounds = [], {}, {}, {}
    for i, c in enumerate(plan):
        rk = (c.ds, c.size, c.cmap)
        if c.reference and rk not in refs:
            img, wall, s = run_reference(bench, c.ds, c.size, c.cmap)
            reference = {rk: img}
            refs[rk] = {"wall": wall, "core": s["TimeTotal"],
                        "tf_nodes": s.get("TransferFunctionNodes", "-")}
            print("reference %s %dx%d %s: %s ms (core %s ms)" % (
                c.ds, c.size, c.size, c.cmap, fmt_ms(wall), fmt_ms(s["TimeTotal"])))
        r = run_config(bench, c, frames, reference.get(rk))
        rows.append(r)
        print("%s %dx%d %-22s %-8s %-13s used %-12s median %s ms (core %s), pieces/int %s, "
              "PSNR %s" % (c.ds, c.size, c.size, c.cmap, c.sampling, c.algorithm, r["used"],
                           fmt_ms(r["wall"]["median"]), fmt_ms(r["core"]["median"]),
                           "%.2f" % (r["pieces"] / r["intersections"]) if r["intersections"]
                           else "-", psnr_cell(r["error"])))
        if i + 1 == len(plan) or (plan[i + 1].ds, plan[i + 1].size) != (c.ds, c.size):
            rounds[(c.ds, c.size)] = run_map_rounds(bench, c.ds, c.size, map_rounds(frames))
            print("rounds %s %dx%d: %s" % (c.ds, c.size, c.size, ", ".join(
                "%s %s ms" % (m, fmt_ms(v["core"]["median"]))
                for m, v in rounds[(c.ds, c.size)].items())))
        sys.stdout.flush()
    floors = {}
    for ds, size in sorted(set((c.ds, c.size) for c in plan)):
        floors[(ds, size)] = run_floor(bench, ds, size, frames)
        f = floors[(ds, size)]
        print("floor %s %dx%d: transparent volume %s ms (FXAA off %s ms, mapper %s ms), "
              "outline %s ms, hidden %s ms; volume Render() - core %s ms, FXAA off %s ms" % (
                  ds, size, size, fmt_ms(f["transparent"]["wall"]["median"]),
                  fmt_ms(f["transparent_nofxaa"]["wall"]["median"]),
                  fmt_ms(f["transparent"]["mapper"]["median"]),
                  fmt_ms(f["outline"]["median"]), fmt_ms(f["empty"]["median"]),
                  fmt_ms(statistics.median(f["volume"]["overhead"])),
                  fmt_ms(statistics.median(f["volume_nofxaa"]["overhead"]))))
    same = run_same_view(bench, "bf", 600, frames)
    same.update({"ds": "bf", "size": 600})
    print("same view: median %s ms, turned %s ms" % (fmt_ms(same["same"]["wall"]["median"]),
                                                     fmt_ms(same["turned"]["wall"]["median"])))
    steps = run_time_steps(bench, frames + 2, 600)
    steps["size"] = 600
    print("time steps: steady %s ms, changing %s ms (reader %s ms, Render %s ms)" % (
        fmt_ms(steps["steady"]["wall"]["median"]), fmt_ms(steps["changing"]["wall"]["median"]),
        fmt_ms(steps["changing"]["read"]["median"]),
        fmt_ms(steps["changing"]["render"]["median"])))
    elapsed = time.time() - started
    sources = [bench.sources[ds] for ds in sorted(bench.sources, key=["bf", "cc", "op"].index)]
    write_report(out, quick, machine, plugin, frames, rows, refs, rounds, same, steps, elapsed,
                 bench.float_images, sources, floors)
    print("wrote %s (%.0f s, estimate %.0f s)" % (out, elapsed, seconds))


if __name__ == "__main__":
    main()
