# SPDX-License-Identifier: BSD-3-Clause
"""Parallel benchmark: "TetSpan Volume" under ParaView's MPI engine, ranks x threads.

    xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" pvpython \
        Testing/Benchmarks/tetspan_parallel.py [--build BUILD] [--quick] [--out FILE]

For every (ranks, threads per rank) of 1, 2, 4 x 1, 2 and every scene it runs `mpiexec -np R
pvbatch --symmetric` on this file (the worker), which renders the scene through "TetSpan Volume",
Exact, 600x600, the camera turned by 2 degrees about the view up before each of the timed frames.
The scenes: the Blunt Fin (Structured To Tetrahedra, 187,395 tets), the Blunt Fin refined twice
per axis (1.5M tets, the thesis's Delta Wing scale; refined on rank 0, as a serial reader
delivers it) and wavelet grids split the same way, 64^3 points (1.25M tets) and 170^3 points
(24.1M tets, the size of the benchmark's synthetic grid; 2.4 GB per rank at 4 ranks, 5.9 GB on
one). Every rank writes, per frame, the time of its own TetSpan render (the mapper's TimeTotal)
and its peak resident memory; rank 0 also writes the wall time of the whole Render() (redistribution
done before the timed frames, so it is rendering, compositing and ParaView's frame). The report
gives per configuration the frame time (median and min), the slowest rank's TetSpan time, the
rest (IceT compositing and ParaView's frame), the load imbalance (slowest over mean rank time)
and the memory per rank, then a cost model fitted to them (its assumptions stated) and its
prediction for 64 and 1,024 ranks. Writes Testing/Benchmarks/RESULTS-parallel.md (--quick:
BUILD/bench-quick/RESULTS-parallel.md, Blunt Fin only, 1 and 2 ranks; --scenes picks others).
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
DATA = os.path.join(ROOT, "Testing", "Data")
sys.path.insert(0, os.path.join(ROOT, "Testing", "Python"))
from tetspan_pvtest import child_env, plot3d_reader  # noqa: E402
SIZE = 600
FRAMES = 6
# key: (title, the grid to split (from paraview.simple's names), array, colour range); one pvbatch
# run per scene and configuration, so that the peak memory is the scene's. Every grid is split
# into five tets per hexahedron; 170^3 points give the benchmark's 24.1M-tet size.
SCENES = {
    "bluntfin": ("Blunt Fin", lambda ns: plot3d_reader(DATA, "bluntfin"), "Density",
                 (0.197, 4.336)),
    "bluntfin2": ("Blunt Fin refined x2", lambda ns: refined_bluntfin(ns, 2), "Density",
                  (0.197, 4.336)),
    "wavelet64": ("Wavelet 64^3", lambda ns: ns["Wavelet"](
        WholeExtent=[0, 63] * 3, Center=[31.5] * 3), "RTData", (37.4, 276.8)),
    "wavelet170": ("Wavelet 170^3", lambda ns: ns["Wavelet"](
        WholeExtent=[0, 169] * 3, Center=[84.5] * 3), "RTData", (37.4, 276.8)),
}


def refine_index_space(a, r):
    """Array a (k, j, i[, c]) refined r times along its three index axes, linearly on each
    (trilinear in index space, as tetspan-render --refine)."""
    import numpy as np
    for axis in range(3):
        n = a.shape[axis]
        t = np.linspace(0.0, n - 1.0, (n - 1) * r + 1)
        i0 = np.minimum(np.floor(t).astype(int), n - 2)
        w = (t - i0).reshape([-1 if d == axis else 1 for d in range(a.ndim)])
        a = np.take(a, i0, axis=axis) * (1.0 - w) + np.take(a, i0 + 1, axis=axis) * w
    return a


def refined_bluntfin(ns, r):
    """The Blunt Fin's grid refined r times per axis (points and Density), on rank 0 only, for
    Structured To Tetrahedra: a serial source, which "TetSpan Volume" redistributes. The other
    ranks hold empty structured grids."""
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkStructuredGrid
    from vtkmodules.vtkIOParallel import vtkMultiBlockPLOT3DReader
    from vtkmodules.vtkParallelCore import vtkDummyController, vtkMultiProcessController
    from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
    grid = vtkStructuredGrid()
    if vtkMultiProcessController.GetGlobalController().GetLocalProcessId() == 0:
        # VTK's reader itself, with a controller of its own: this rank alone reads.
        reader = vtkMultiBlockPLOT3DReader()
        reader.SetController(vtkDummyController())
        reader.SetXYZFileName(os.path.join(DATA, "bluntfinxyz.bin"))
        reader.SetQFileName(os.path.join(DATA, "bluntfinq.bin"))
        reader.AutoDetectFormatOff()
        reader.BinaryFileOn()
        reader.MultiGridOff()
        reader.HasByteCountOff()
        reader.SetByteOrderToBigEndian()
        reader.IBlankingOff()
        reader.TwoDimensionalGeometryOff()
        reader.ForceReadOn()
        reader.Update()
        block = reader.GetOutput().GetBlock(0)
        ni, nj, nk = block.GetDimensions()
        pts = vtk_to_numpy(block.GetPoints().GetData()).reshape(nk, nj, ni, 3)
        rho = vtk_to_numpy(block.GetPointData().GetArray("Density")).reshape(nk, nj, ni)
        pts, rho = refine_index_space(pts.astype(float), r), refine_index_space(rho, r)
        grid.SetDimensions(pts.shape[2], pts.shape[1], pts.shape[0])
        points = vtkPoints()
        points.SetData(numpy_to_vtk(pts.reshape(-1, 3).copy(), deep=True))
        grid.SetPoints(points)
        density = numpy_to_vtk(rho.reshape(-1).copy(), deep=True)
        density.SetName("Density")
        grid.GetPointData().AddArray(density)
    source = ns["PVTrivialProducer"]()
    source.GetClientSideObject().SetOutput(grid)
    return source


def worker(args):
    """Runs on every rank (pvbatch --symmetric): renders and writes this rank's timings."""
    import resource
    from paraview.simple import (ColorBy, CreateView, GetColorTransferFunction,
                                 GetOpacityTransferFunction, LoadPlugin, Render, Show)
    from vtkmodules.vtkParallelCore import vtkMultiProcessController
    from tetspan_pvtest import end_all_ranks_on_error, import_wrapped_modules
    end_all_ranks_on_error()
    args.python_dir = ""
    import_wrapped_modules(args)
    import paraview.simple as simple
    LoadPlugin(args.plugin, remote=False)  # adds the plugin's proxies to paraview.simple
    ns = vars(simple)
    rank = vtkMultiProcessController.GetGlobalController().GetLocalProcessId()
    view = CreateView("RenderView")
    view.ViewSize = [SIZE, SIZE]
    view.OrientationAxesVisibility = 0
    view.UseFXAA = 0
    # Fixed colour ranges (the data's): every rank maps its piece with the same function.
    name, make, array, value_range = SCENES[args.scene]
    source = ns["StructuredToTetrahedra"](Input=make(ns))
    disp = Show(source, view)
    disp.SetRepresentationType("TetSpan Volume")
    ColorBy(disp, ("POINTS", array))
    lut = GetColorTransferFunction(array)
    lut.AutomaticRescaleRangeMode = "Never"
    lut.RescaleTransferFunction(*value_range)
    GetOpacityTransferFunction(array).RescaleTransferFunction(*value_range)
    disp.TetSpanSamplingMode = "Exact"
    disp.TetSpanNumberOfThreads = args.threads
    disp.TetSpanAutoAdjustSampleDistances = 0
    view.ResetCamera()
    camera = view.GetActiveCamera()
    camera.Elevation(30.0)
    Render(view)  # redistribution, mesh build, first frame
    Render(view)
    mapper = disp.GetClientSideObject().GetActiveRepresentation().GetTetSpanMapper()
    frames = []
    for _ in range(FRAMES):
        camera.Azimuth(2.0)
        t0 = time.perf_counter()
        Render(view)
        wall = time.perf_counter() - t0
        stats = json.loads(mapper.GetLastStatisticsAsJSON())
        frames.append({"wall": wall, "tetspan": stats.get("TimeTotal", 0.0),
                       "intersections": stats.get("Intersections", 0),
                       "threads": stats.get("Threads", 0)})
    out = [{"scene": name, "frames": frames, "cells": source.GetDataInformation()
            .GetNumberOfCells()}]
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # MB
    with open(os.path.join(args.temp, "rank%d.json" % rank), "w") as f:
        json.dump({"rank": rank, "scenes": out, "peak_mb": peak}, f)


def run_config(args, scene, ranks, threads, temp):
    env = child_env(mpiexec=True)
    for f in os.listdir(temp):
        os.remove(os.path.join(temp, f))
    command = [args.mpiexec, "-np", str(ranks), "--bind-to", "none", args.pvbatch, "--symmetric",
               os.path.abspath(__file__), "--worker", "--plugin", args.plugin, "--temp", temp,
               "--threads", str(threads), "--scene", scene]
    done = subprocess.run(command, env=env, capture_output=True, text=True, timeout=1800)
    if done.returncode != 0:
        sys.stderr.write(done.stdout[-3000:] + done.stderr[-3000:])
        raise SystemExit("%d ranks x %d threads failed" % (ranks, threads))
    return [json.load(open(os.path.join(temp, "rank%d.json" % r))) for r in range(ranks)]


def summarize(results):
    """Per scene: frame times (rank 0's wall), slowest rank's TetSpan time per frame, the rest."""
    rows = {}
    for s, scene in enumerate(results[0]["scenes"]):
        walls = [f["wall"] for f in scene["frames"]]
        per_frame_max = [max(r["scenes"][s]["frames"][k]["tetspan"] for r in results)
                         for k in range(len(walls))]
        per_frame_mean = [statistics.mean(r["scenes"][s]["frames"][k]["tetspan"] for r in results)
                          for k in range(len(walls))]
        rest = [w - m for w, m in zip(walls, per_frame_max)]
        rows[scene["scene"]] = {
            "cells": scene["cells"], "wall_median": statistics.median(walls),
            "wall_min": min(walls), "tetspan_max": statistics.median(per_frame_max),
            "rest": statistics.median(rest),
            "imbalance": statistics.median(m / a for m, a in zip(per_frame_max, per_frame_mean)
                                           if a > 0),
            "peak_mb": max(r["peak_mb"] for r in results),
            "threads": results[0]["scenes"][s]["frames"][0]["threads"]}
    return rows


def fit(configs, scene):
    """T(P) = W / (P t) * b + c0 + c1 log2 P over the runs of `scene`: W the one-rank, one-thread
    TetSpan work, t threads per rank (at most the cores per rank: oversubscribed runs are
    left out), b the imbalance measured, c0 + c1 log2 P ParaView's frame and IceT's compositing
    (least squares on the measured rest)."""
    import math
    one = configs.get((1, 1), {}).get(scene)
    if not one:
        return None
    work = one["tetspan_max"]
    pts = [(p, rows[scene]["rest"]) for (p, t), rows in configs.items() if scene in rows]
    n = len(pts)
    xs = [math.log2(p) for p, _ in pts]
    ys = [r for _, r in pts]
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    c1 = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else 0.0
    c0 = my - c1 * mx
    imb = max(rows[scene]["imbalance"] for rows in configs.values() if scene in rows)
    return {"work": work, "c0": c0, "c1": c1, "imbalance": imb,
            "predict": {p: work / p * imb + c0 + c1 * math.log2(p) for p in (64, 1024)}}


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--plugin", default="")
    parser.add_argument("--temp", default="")
    parser.add_argument("--threads", type=int, default=0)
    parser.add_argument("--scene", default="bluntfin", choices=sorted(SCENES))
    parser.add_argument("--scenes", default="", help="comma-separated keys of SCENES (default: "
                        "all of them; --quick: bluntfin)")
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--out", default="")
    parser.add_argument("--pvbatch", default=shutil.which("pvbatch") or "pvbatch")
    parser.add_argument("--mpiexec", default=shutil.which("mpiexec") or "mpiexec")
    args = parser.parse_args()
    if args.worker:
        worker(args)
        return
    sys.path.insert(0, HERE)
    import benchlib as bl
    args.plugin = args.plugin or os.path.join(args.build, "lib", "paraview-5.11", "plugins",
                                              "TetSpan", "TetSpan.so")
    out = args.out or (os.path.join(args.build, "bench-quick", "RESULTS-parallel.md") if args.quick
                       else os.path.join(HERE, "RESULTS-parallel.md"))
    rank_counts = [1, 2] if args.quick else [1, 2, 4]
    configs = {}
    temp = tempfile.mkdtemp(prefix="tetspan-parallel-")
    scene_keys = (args.scenes.split(",") if args.scenes else
                  ["bluntfin"] if args.quick else list(SCENES))
    for ranks in rank_counts:
        for threads in (1, 2):
            configs[(ranks, threads)] = {}
            for key in scene_keys:
                print("%s: %d rank(s) x %d thread(s)" % (key, ranks, threads), flush=True)
                started = time.time()
                configs[(ranks, threads)].update(summarize(run_config(args, key, ranks, threads,
                                                                      temp)))
                print("  %.0f s" % (time.time() - started), flush=True)
    shutil.rmtree(temp, ignore_errors=True)

    info = bl.machine_info(args.pvbatch)
    lines = ["# TetSpan under ParaView's MPI engine: ranks x threads", "",
             "Generated by `Testing/Benchmarks/tetspan_parallel.py`%s on commit %s: %s (%d "
             "logical CPUs, %s cores, %.0f GB), %s; %s." % (
                 " --quick" if args.quick else "", info["commit"], info["cpu"], info["cpus"],
                 info["cores"], info["memory_gb"] or 0, info["os"], info["software"]), "",
             "`mpiexec -np R pvbatch --symmetric`, unbound ranks, 'TetSpan Volume' (Koyamada, "
             "Exact, early termination 0.99, %dx%d), %d frames with the camera turned 2 degrees "
             "about the view up before each. Frame: rank 0's wall time of Render(); TetSpan: the "
             "slowest rank's render (the mapper's TimeTotal), median over frames; rest: frame "
             "minus that (IceT compositing and ParaView's frame); imbalance: slowest over mean "
             "rank time. Ranks x threads above the machine's CPUs oversubscribe it." % (
                 SIZE, SIZE, FRAMES), ""]
    scenes = list(next(iter(configs.values())).keys())
    for scene in scenes:
        cells = next(iter(configs.values()))[scene]["cells"]
        lines += ["## %s (%s tets)" % (scene, "{:,}".format(cells)), ""]
        rows = []
        for (ranks, threads), result in sorted(configs.items()):
            r = result[scene]
            over = " (oversubscribed)" if ranks * threads > info["cpus"] else ""
            rows.append(["%d x %d%s" % (ranks, threads, over), bl.ms(r["wall_median"]),
                         bl.ms(r["wall_min"]), bl.ms(r["tetspan_max"]), bl.ms(r["rest"]),
                         "%.2f" % r["imbalance"], "%.0f" % r["peak_mb"]])
        lines += bl.table(["ranks x threads", "frame (ms, median)", "frame (ms, min)",
                           "TetSpan, slowest rank (ms)", "rest (ms)", "imbalance",
                           "peak memory per rank (MB)"], rows)
        lines += ["", "Peak memory: the largest rank's resident set at the end of the scene's "
                  "own run (ParaView's share, the source and its redistribution included)."]
        model = fit({k: v for k, v in configs.items() if k[0] * k[1] <= info["cpus"]}, scene)
        if model:
            lines += ["", "Model: T(P) = W b / P + c0 + c1 log2 P, with W = %s ms (one rank, one "
                      "thread), b = %.2f (the largest imbalance measured), c0 = %s ms, c1 = %s ms "
                      "(least squares on the rest of the runs that do not oversubscribe). "
                      "Predicted: %s ms on 64 ranks, %s ms on 1,024. Assumptions: one thread per "
                      "rank; cells spread evenly (the kd-tree balances points, not rays); IceT's "
                      "compositing grows with log2 P at this image size (binary swap) and the "
                      "network of a cluster costs what this machine's shared memory does; the "
                      "work per rank shrinks as 1/P while the image size stays %dx%d, so far "
                      "below the measured range the rest (c0 + c1 log2 P) dominates." % (
                          bl.ms(model["work"]), model["imbalance"], bl.ms(model["c0"]),
                          bl.ms(model["c1"]), bl.ms(model["predict"][64]),
                          bl.ms(model["predict"][1024]), SIZE, SIZE)]
        lines.append("")
    os.makedirs(os.path.dirname(out), exist_ok=True)
    with open(out, "w") as f:
        f.write("\n".join(lines))
    print("wrote " + out)


if __name__ == "__main__":
    main()
