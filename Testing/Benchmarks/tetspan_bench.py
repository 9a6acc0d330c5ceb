#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""TetSpan's benchmark: every table of the thesis's chapter 4 on this machine, for TetSpan's
algorithms and VTK's own unstructured-grid volume mappers, plus error, scaling and memory.

One command (VTK's mappers open an offscreen GLX window, hence the X server):

    xvfb-run -a -s "-screen 0 1280x1024x24" /usr/bin/python3 Testing/Benchmarks/tetspan_bench.py

Full mode (about 40 minutes on the 2-core development machine; the plan and its estimate are
printed first, --estimate prints only them) writes Testing/Benchmarks/RESULTS.md,
speed-vs-error.png and scaling.png. --quick (a few minutes: Blunt Fin and SPX at 300x300 and
600x600, small synthetic meshes, 3 timed renders) writes them under build/bench-quick/ instead,
so the committed report is only replaced by a full run.

What is measured (tetspan-render, one process per run, --repeat: 1 warm-up + 5 timed renders
in full mode, Auto's six trial frames instead of the warm-up; times are the median with min-max
of the timed ones, every ratio is between runs of the same invocation of this script):
  - Datasets: Blunt Fin, Combustor, LOX Post (the thesis's), SPX (non-convex, LLNL); full mode
    adds the Blunt Fin refined 2x per axis (1.5M tets, standing in for the thesis's Delta Wing)
    and a synthetic 170^3-point curvilinear grid (24.1M tets, tetspan-render --synthetic 170).
  - Views V1..V4 = (0,0,0), (0,90,0), (90,0,0), (45,45,45); 300x300, 600x600, 900x900, and
    1920x1080 at V1; Table 4.9's 530x230 (Blunt Fin) and 300x200 (Combustor).
  - Algorithms Koyamada, SBRC, H-SBRC EA/BBA, Melting Cells, Auto (MidPoint sampling, early
    termination 0.99, all cores; one extra render with --dissect gives T_S, T_I', T_CA, T_SC),
    and VTK's Bunyk ray caster (default = pre-integration, and linear integrator), ZSweep (small
    cases only: about 30 s a frame on the Blunt Fin at 300x300) and projected tetrahedra
    (approximate; OpenGL, here Mesa's software rasterizer). VTK's mappers are skipped on the
    two large meshes.
  - Sampling MidPoint, Equidistant at D/100, D/400, D/1600 (D the bounding-box diagonal), Exact;
    error RMSE, PSNR, max abs over RGBA against a double-precision Exact render without early
    termination (float EXR; for VTK's 8-bit images a reference with rays at pixel corners).
  - Memory: core mesh bytes against the thesis's 28N + 33C, Screen, per-algorithm overhead =
    the growth of the resident set over the renders beyond Koyamada's, peak RSS.
  - Scaling: threads 1, 2, all; pixels 300x300 -> 1920x1080; cells 0.2M -> 24M (the synthetic
    grid at several sizes, the Blunt Fin refined 1-3x), with fitted exponents.
  - The memory variants of thesis 3.6 (per-scanline Screen, MC without ray lists) beside the
    base algorithms: time, Screen and MC memory.
Asserts nothing about speed. --resume reuses the runs of an interrupted invocation (same
commands) from the work directory.
"""
import argparse
import math
import os
import statistics
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import benchlib as bl  # noqa: E402
import thesis  # noqa: E402
from benchlib import LABELS, SHORT, TETSPAN_ALGORITHMS as ALGS, ms, table  # noqa: E402

VIEWS = [("V1", "0,0,0"), ("V2", "0,90,0"), ("V3", "90,0,0"), ("V4", "45,45,45")]
VIEW = dict(VIEWS)
EQ_DIVISORS = [100, 400, 1600]
SAMPLINGS = ["midpoint"] + ["eq%d" % d for d in EQ_DIVISORS] + ["exact"]
SAMPLING_LABEL = dict([("midpoint", "MidPoint"), ("exact", "Exact")] +
                      [("eq%d" % d, "Equidistant D/%d" % d) for d in EQ_DIVISORS])
WIDE = (1920, 1080)
# Cell scaling: synthetic grids (points per axis) and Blunt Fin refinements.
SYNTHETIC_FULL, SYNTHETIC_QUICK = [34, 60, 100, 170], [12, 20, 34]
REFINE_FULL = ["bf", "bf2", "bf3"]
# The memory variants of thesis 3.6, each after its base run.
VARIANTS = [("koyamada", ()), ("koyamada", ("--scanline-screen",)), ("sbrc", ()),
            ("sbrc", ("--scanline-screen",)), ("mc", ()), ("mc", ("--mc-sec",))]


def d(name):
    return os.path.join(bl.DATA, name)


def dataset(key):
    """label, thesis column, tetspan-render input arguments, cost hints."""
    bf = ["--xyz", d("bluntfinxyz.bin"), "--q", d("bluntfinq.bin"), "--scalar", "Density"]
    fixed = {
        "bf": ("Blunt Fin", "BF", bf, 187395, 0.15),
        "cc": ("Combustor", "CC", ["--xyz", d("combxyz.bin"), "--q", d("combq.bin"),
                                    "--scalar", "Density"], 215040, 0.14),
        # Density is constant 1.0 in this copy of the post: its stagnation energy is rendered.
        "op": ("LOX Post", "OP", ["--xyz", d("postxyz.bin"), "--q", d("postq.bin"), "--iblanking",
                                   "--scalar", "StagnationEnergy"], 513375, 0.25),
        "spx": ("SPX", None, ["--input", d("spx.vtk")], 12936, 0.08),
    }
    if key in fixed:
        label, col, args, cells, t600 = fixed[key]
    elif key.startswith("bf") and key[2:].isdigit():
        r = int(key[2:])
        label, col, args = ("Blunt Fin x%d (%.1fM tets%s)" % (r, 187395 * r ** 3 / 1e6,
                                                              ", for DW" if r == 2 else ""),
                            "DW" if r == 2 else None, bf + ["--refine", str(r)])
        cells, t600 = 187395 * r ** 3, 0.15 * r ** 0.9
    elif key.startswith("syn") and key[3:].isdigit():
        n = int(key[3:])
        cells = 5 * (n - 1) ** 3
        count = ("%.1fM" % (cells / 1e6)) if cells >= 1e6 else "%dk" % (cells // 1000)
        label, col, args = ("Synthetic %d³ (%s tets)" % (n, count), None,
                            ["--synthetic", str(n)])
        t600 = 0.03 + 0.0063 * n
    else:
        raise KeyError(key)
    return {"key": key, "label": label, "thesis": col, "args": args, "cells": cells,
            "t600": t600, "vtk": key in fixed, "load": 0.3 + cells * 0.7e-6}


# Auto's first frames of a scene try its candidates (AutoChooser::Explore: Koyamada, H-SBRC BBA,
# Melting Cells, twice in turn); its choice renders from the seventh frame on.
AUTO_TRIAL_FRAMES = 6


class Job:
    """One tetspan-render run: `repeat` renders, the first `warmup` of them untimed (none of a
    single render; one, or Auto's trial frames, for which an Auto run renders AUTO_TRIAL_FRAMES
    - 1 more, so that it times as many frames of its choice as the others time)."""

    def __init__(self, ds, size, view, method, sampling="midpoint", threads=0, repeat=6,
                 dissect=False, image=None, ert=None, corner=False, kind="time", extra=()):
        self.extra = tuple(extra)  # further tetspan-render options (the memory variants)
        self.ds, self.size, self.view, self.method = ds, size, view, method
        if repeat > 1 and method == "auto":
            repeat += AUTO_TRIAL_FRAMES - 1
        self.warmup = 0 if repeat == 1 else (AUTO_TRIAL_FRAMES if method == "auto" else 1)
        self.sampling, self.threads, self.repeat = sampling, threads, repeat
        self.dissect, self.image, self.ert, self.corner, self.kind = (
            dissect, image, ert, corner, kind)
        self.tag = "_".join([ds, bl.size_text(size), view, method, sampling, "t%d" % threads] +
                            (["ert%g" % ert] if ert is not None else []) +
                            (["corner"] if corner else []) +
                            [x.lstrip("-") for x in self.extra])

    def args(self, diag):
        info = dataset(self.ds)
        a = info["args"] + ["--size", bl.size_text(self.size), "--view", VIEW[self.view],
                            "--algorithm", self.method, "--threads", str(self.threads),
                            "--repeat", str(self.repeat)]
        if not self.method.startswith("vtk"):
            if self.sampling.startswith("eq"):
                step = diag[self.ds] / int(self.sampling[2:])
                a += ["--sampling", "equidistant:%.6g" % step]
            else:
                a += ["--sampling", self.sampling]
        if self.ert is not None:
            a += ["--ert", str(self.ert)]
        if self.corner:
            a += ["--vtk-pixel-convention"]
        if self.dissect:
            a += ["--dissect"]
        return a + list(self.extra)

    def estimate(self, cores):
        """Rough seconds on the 2-core development machine (for the printed plan)."""
        info = dataset(self.ds)
        px = (self.size[0] * self.size[1] / 360000.0) ** 0.8
        vf = {"V1": 1.0, "V2": 0.45, "V3": 0.7, "V4": 1.0}[self.view]
        base = info["t600"] * px * vf
        big = info["cells"] > 3e6
        alg = {"koyamada": 1.0, "auto": 1.0, "hsbrc-ea": 1.3 if big else 1.15,
               "hsbrc-bba": 1.3 if big else 1.15, "sbrc": 4.5 if big else 1.5,
               "mc": 4.0 if big else 1.5, "vtk-bunyk": 5.5, "vtk-bunyk-linear": 13.0,
               "vtk-pt": 1.0}
        if self.method == "vtk-zsweep":
            frame = 2e-10 * info["cells"] ** 1.7 * (self.size[0] * self.size[1]) ** 0.45
        else:
            frame = base * alg[self.method]
            frame *= {"midpoint": 1.0, "exact": 1.9, "eq100": 1.0, "eq400": 1.3,
                      "eq1600": 2.7}[self.sampling]
            if self.threads == 1:
                frame *= min(cores, 2)
        extra = 1.5 * frame if self.dissect else 0.0
        startup = 0.6 if self.method.startswith("vtk") else 0.05
        return info["load"] + startup + self.repeat * frame + extra


class Plan:
    def __init__(self):
        self.jobs = {}
        self.order = []

    def add(self, job):
        if job.tag not in self.jobs:
            self.jobs[job.tag] = job
            self.order.append(job.tag)
        return job.tag


def run_timing(stats):
    """The timed frames of a run's statistics (benchlib.timing after its job's warm-up)."""
    return bl.timing(stats, stats["job"].warmup)


def build_plan(opts, cores):
    """Every run, in order; returns the plan and the configuration the report needs."""
    full = not opts.quick
    rep = opts.repeats + 1
    cfg = {"full": full, "repeats": opts.repeats}
    selected = opts.datasets.split(",") if opts.datasets else (
        ["bf", "cc", "op", "spx"] if full else ["bf", "spx"])
    sizes = [bl.parse_size(s) for s in opts.sizes.split(",")] if opts.sizes else (
        [(300, 300), (600, 600), (900, 900)] if full else [(300, 300), (600, 600)])
    matrix = list(selected) + (["bf2"] if full and not opts.datasets else [])
    views = [v for v, _ in VIEWS if not opts.views or v in opts.views.split(",")]
    if "V1" not in views:
        views.insert(0, "V1")  # the error, memory and scaling sections are at V1
    cfg.update(selected=selected, sizes=sizes, matrix=matrix, views=views)
    vtk = not opts.no_vtk
    plan = Plan()

    # Tables 4.2-4.8: every view, size and algorithm, with the dissection frame.
    for ds in matrix:
        for size in sizes:
            for view in views:
                for alg in ALGS:
                    plan.add(Job(ds, size, view, alg, repeat=rep, dissect=True,
                                 image=".exr" if view == "V1" else None))
    # 1920x1080 at V1 (pixel scaling, Auto check); quick mode: the first dataset only.
    wide_ds = matrix if full else matrix[:1]
    if not opts.sizes:
        for ds in wide_ds:
            for alg in ALGS:
                plan.add(Job(ds, WIDE, "V1", alg, repeat=rep))
    cfg["wide"] = wide_ds if not opts.sizes else []
    # Table 4.9's scenes.
    t49 = [(ds, sz) for ds, sz in (("bf", (530, 230)), ("cc", (300, 200))) if ds in selected]
    for ds, sz in t49:
        for alg in ALGS:
            plan.add(Job(ds, sz, "V1", alg, repeat=rep))
        if vtk:
            for m in ("vtk-bunyk", "vtk-bunyk-linear", "vtk-pt"):
                plan.add(Job(ds, sz, "V1", m, repeat=rep, image=".png"))
    cfg["t49"] = t49

    # Speed against error (V1): references, samplings, VTK's mappers.
    sampling_ds = [ds for ds in selected if dataset(ds)["vtk"]]
    plot_size = (600, 600) if (600, 600) in sizes else max(
        [s for s in sizes if s[0] <= 600] or sizes[:1])
    plot_ds = [ds for ds in ("bf", "op", "spx") if ds in sampling_ds] or sampling_ds[:2]
    cfg.update(sampling_ds=sampling_ds, plot_size=plot_size, plot_ds=plot_ds)
    zsweep = {}
    for ds in sampling_ds:
        for size in sizes:
            plan.add(Job(ds, size, "V1", "koyamada", "exact", repeat=1, ert=1.0, image=".exr",
                         kind="reference"))
            if vtk:
                plan.add(Job(ds, size, "V1", "koyamada", "exact", repeat=1, ert=1.0, corner=True,
                             image=".exr", kind="reference"))
            algs = ALGS if (ds in plot_ds and size == plot_size) else ["koyamada"]
            for alg in algs:
                for s in SAMPLINGS:
                    if s == "midpoint" and ds in matrix:
                        continue  # the matrix run (V1 writes its image)
                    plan.add(Job(ds, size, "V1", alg, s, repeat=rep, image=".exr"))
            if vtk:
                methods = ["vtk-bunyk", "vtk-bunyk-linear", "vtk-pt"]
                # ZSweep: SPX at every size; the Blunt Fin at 300x300 in full mode (30 s a frame).
                if ds == "spx" or (full and ds == "bf" and size == (300, 300)):
                    methods.append("vtk-zsweep")
                    zsweep.setdefault(ds, []).append(size)
                for m in methods:
                    plan.add(Job(ds, size, "V1", m, repeat=rep, image=".png"))
    cfg["zsweep"] = zsweep

    # Threads: 1, 2, all cores (0 = all: the matrix run).
    thread_ds = "bf" if "bf" in selected else selected[0]
    thread_counts = sorted(set([1, 2, cores]))
    for t in thread_counts:
        for alg in ALGS:
            plan.add(Job(thread_ds, plot_size, "V1", alg, threads=0 if t == cores else t,
                         repeat=rep, dissect=(t == cores and thread_ds in matrix),
                         image=".exr" if t == cores and thread_ds in matrix else None))
    cfg.update(thread_ds=thread_ds, thread_counts=thread_counts)

    # Cells: the synthetic grid at several sizes, the Blunt Fin refined (full mode).
    syn = [int(n) for n in opts.synthetic.split(",")] if opts.synthetic else (
        SYNTHETIC_FULL if full else SYNTHETIC_QUICK)
    syn_ds = ["syn%d" % n for n in syn]
    refine_ds = REFINE_FULL if full else []
    for ds in syn_ds + refine_ds:
        for alg in ALGS:
            plan.add(Job(ds, plot_size, "V1", alg, repeat=rep,
                         dissect=ds in matrix and plot_size in sizes,
                         image=".exr" if ds in matrix and plot_size in sizes else None))
    if full:
        plan.add(Job(syn_ds[-1], plot_size, "V1", "koyamada", threads=1, repeat=rep))
    cfg.update(syn_ds=syn_ds, refine_ds=refine_ds)

    # The memory variants of thesis 3.6 against the base algorithms (V1).
    variant_scenes = [(ds, sz) for ds in ("bf", "spx") if ds in selected
                      for sz in ([plot_size, WIDE] if full and not opts.sizes else [plot_size])]
    for ds, size in variant_scenes:
        for alg, extra in VARIANTS:
            plan.add(Job(ds, size, "V1", alg, repeat=rep, extra=extra))
    cfg["variant_scenes"] = variant_scenes
    return plan, cfg


# ---------------------------------------------------------------------------------------------
# Running


def run_plan(plan, cfg, runner, cores):
    results = {}
    diag = {}
    total_est = sum(plan.jobs[t].estimate(cores) for t in plan.order)
    started = time.time()
    done_est = 0.0
    # References first: they give the bounding-box diagonal for the equidistant steps.
    order = sorted(plan.order, key=lambda t: 0 if plan.jobs[t].kind == "reference" else 1)
    for i, tag in enumerate(order):
        job = plan.jobs[tag]
        if job.sampling.startswith("eq") and job.ds not in diag:
            probe = runner.render(job.ds + "_probe", dataset(job.ds)["args"] + ["--size", "8x8"])
            b = probe["mesh"]["bounds"]
            diag[job.ds] = math.dist(b[0::2], b[1::2])
        stats = runner.render(tag, job.args(diag), job.image)
        stats["job"] = job
        results[tag] = stats
        b = stats["mesh"]["bounds"]
        diag.setdefault(job.ds, math.dist(b[0::2], b[1::2]))
        done_est += job.estimate(cores)
        elapsed = time.time() - started
        t = run_timing(stats)
        print("[%4d/%d %5.0f s, est. %4.0f s left] %-60s %9s ms%s" % (
            i + 1, len(order), elapsed, max(0.0, total_est - done_est) *
            (elapsed / max(done_est, 1e-9) if done_est > 30 else 1.0),
            tag, ms(t["median"]), " (resumed)" if stats["resumed"] else ""), flush=True)
    cfg["diag"] = diag
    return results


class Results:
    """Look-ups into the finished runs."""

    def __init__(self, results, cfg, runner):
        self.r, self.cfg, self.runner = results, cfg, runner

    def get(self, ds, size, view, method, sampling="midpoint", threads=0, **kw):
        tag = Job(ds, size, view, method, sampling, threads, **kw).tag
        return self.r.get(tag)

    def t(self, *a, **kw):
        s = self.get(*a, **kw)
        if s is None:
            return None
        return run_timing(s)

    def ref(self, ds, size, corner=False):
        return self.get(ds, size, "V1", "koyamada", "exact", repeat=1, ert=1.0, corner=corner)

    def error(self, ds, size, method, sampling="midpoint", threads=0):
        s = self.get(ds, size, "V1", method, sampling, threads)
        ref = self.ref(ds, size, corner=method.startswith("vtk"))
        if s is None or ref is None or not s.get("image"):
            return None
        return self.runner.compare(ref["image"], s["image"])


# ---------------------------------------------------------------------------------------------
# Report


def fmt_ratio(x):
    return "-" if x is None else "%.2f" % x


def beside(ours, theirs, fmt="%.2f"):
    if ours is not None:
        ours += 0.0  # no "-0.0"
        if fmt % ours == fmt % -0.0:
            ours = 0.0
    if ours is None:
        return "-" if theirs is None else "- (%s)" % (fmt % theirs)
    return (fmt % ours) + ("" if theirs is None else " (%s)" % (fmt % theirs))


def geomean(xs):
    xs = [x for x in xs if x and x > 0]
    return math.exp(statistics.mean(math.log(x) for x in xs)) if xs else None


def dissect_components(s, t):
    """The thesis's T_R, T_S, T_I, T_I', T_CA, T_SC, T_Pre, T_Tot (s) of one run: T_Tot the
    median of the timed renders, T_R vertex projection + ray generation of the last timed frame,
    T_S (and T_I', T_CA, T_SC) from the --dissect frame rescaled to the undissected walk time,
    T_I = T_Tot - T_R - T_S - T_Pre as the thesis derived it."""
    st, ds = s["statistics"], s.get("dissection")
    out = {"T_Tot": t["median"], "T_R": st["TimeProjection"] + st["TimeRayGeneration"],
           "T_Pre": st["TimePreprocessing"]}
    if ds:
        k = st["TimeWalk"] / ds["TimeWalk"] if ds["TimeWalk"] > 0 else 0.0
        out["T_S"] = ds["TimeSampling"] * k
        out["T_I'"] = ds["TimeSpanLookup"] * k
        out["T_CA"] = ds["TimeCellActivation"] * k
        out["T_SC"] = ds["TimeSpanCreation"] * k
        out["T_I"] = max(0.0, out["T_Tot"] - out["T_R"] - out["T_S"] - out["T_Pre"])
    return out


def write_csv(R, path):
    """Every run: median, min, max of the timed renders, counters, memory, error."""
    import csv
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["dataset", "width", "height", "view", "method", "algorithm_used", "sampling",
                    "threads", "ert", "timed", "median_ms", "min_ms", "max_ms", "N", "C", "P",
                    "R", "I", "core_bytes", "screen_bytes", "render_rss_growth_bytes",
                    "peak_rss_bytes", "rmse", "psnr_db", "max_abs", "load_average_1min"])
        for tag in sorted(R.r):
            s = R.r[tag]
            j = s["job"]
            t = run_timing(s)
            st = s.get("statistics") or {}
            mem = s["memory"]
            c = None
            if j.kind == "time" and j.view == "V1" and s.get("image"):
                c = R.error(j.ds, j.size, j.method, j.sampling, j.threads)
            w.writerow([j.ds, j.size[0], j.size[1], j.view, j.method, s["algorithm_used"],
                        j.sampling, j.threads, s["ert"], t["n"], "%.3f" % (1e3 * t["median"]),
                        "%.3f" % (1e3 * t["min"]), "%.3f" % (1e3 * t["max"]), s["mesh"]["N"],
                        s["mesh"]["C"], st.get("Pixels", ""), st.get("RaySegments", ""),
                        st.get("Intersections", ""), s["mesh"]["core_bytes"],
                        st.get("ScreenBytes", ""),
                        mem["render_peak_rss"] - mem["rss_before_render"], mem["peak_rss"],
                        "" if c is None else "%.4g" % c["rmse"],
                        "" if c is None or c["psnr"] is None else "%.2f" % c["psnr"],
                        "" if c is None else "%.4g" % c["max_abs_error"],
                        "" if s.get("load") is None else "%.2f" % s["load"]])


def write_report(R, cfg, info, opts, elapsed, loads, out_dir, results_path, keep_from):
    full = cfg["full"]
    sizes = cfg["sizes"]
    L = []
    cmd = "xvfb-run -a -s \"-screen 0 1280x1024x24\" /usr/bin/python3 " \
          "Testing/Benchmarks/tetspan_bench.py" + ("" if full else " --quick") + \
          ("" if not opts.datasets else " --datasets " + opts.datasets) + \
          ("" if not opts.sizes else " --sizes " + opts.sizes)
    L.append("# TetSpan benchmark: the thesis's chapter 4 on this machine, with VTK's mappers")
    L.append("")
    L.append("- Machine: %s; %d logical CPUs%s; %s RAM; %s" % (
        info["cpu"], info["cpus"], "" if not info["cores"] else " (%d cores)" % info["cores"],
        "?" if not info["memory_gb"] else "%.0f GB" % info["memory_gb"], info["os"]))
    L.append("- Commit: %s" % info["commit"])
    L.append("- Software: %s%s" % (info["software"], "" if not info["gl"] else
                                   "; OpenGL (VTK's mappers): " + info["gl"]))
    L.append("- Run: `%s`, %s, %s in all (%d tetspan-render processes); load average "
             "(1 min) %.2f before, %.2f after. The machine is shared: other processes compete "
             "for the cores, so the min column is the more robust figure."
             % (cmd, time.strftime("%Y-%m-%d %H:%M"), ("%.0f min" % (elapsed / 60.0)) if
                elapsed > 120 else "%.0f s" % elapsed, R.runner.renders,
                loads[0], loads[1]))
    L.append("- Timing: one tetspan-render process per run, %d warm-up + %d timed renders, times "
             "are the median (min-max) of the timed ones in ms, wall clock of one whole frame "
             "(TetSpan: `tetspan::Renderer::Render`; VTK: `vtkRenderWindow::Render` + "
             "`WaitForCompletion`, offscreen). All ratios are between runs of this invocation. "
             "Default transfer function of tetspan-render (blue-white-red, opacity linear in the "
             "scalar, tau = 40 a(s) / D), parallel projection, MidPoint sampling and early "
             "termination 0.99 unless said otherwise, all cores." % (1, cfg["repeats"]))
    L.append("- Every run (median, min, max, counters, memory, error): [%s](%s)." % (
        os.path.basename(cfg["csv"]), os.path.relpath(cfg["csv"], os.path.dirname(results_path))))
    if not full:
        L.append("- **Quick mode**: a subset at fewer repeats, for checking the driver; the "
                 "committed report is a full run.")
    L.append("")

    summary_at = len(L)  # the summary goes here once the numbers are known
    notes = {}

    # ---- Table 4.9: absolute times.
    L.append("## Table 4.9: absolute times at V1 (ms, median (min-max); the thesis's seconds in "
             "brackets)")
    L.append("")
    L.append("Thesis: one 250 MHz UltraSPARC II; LSRC = Lazy Sweep Ray Casting as the thesis "
             "quotes it. Our Delta Wing column is the Blunt Fin refined 2x (1.5M tets), its "
             "scale; VTK rows: Bunyk = vtkUnstructuredGridVolumeRayCastMapper, PT = "
             "vtkProjectedTetrahedraMapper (approximate, OpenGL via Mesa's llvmpipe).")
    L.append("")
    scenes = []
    for col, (tds, tsize) in enumerate(thesis.TABLE_4_9_SCENES):
        ds = {"BF": "bf", "CC": "cc", "OP": "op", "DW": "bf2"}[tds]
        scenes.append((col, ds, bl.parse_size(tsize), "%s %s" % (tds, tsize)))
    scenes = [s for s in scenes if R.get(s[1], s[2], "V1", "koyamada")]
    if not scenes:
        L.append("(Not run: it needs the Blunt Fin, Combustor, LOX Post or the refined Blunt Fin "
                 "with the default sizes.)")
        L.append("")
    if scenes:
        rows = []
        for m in ALGS + ["vtk-bunyk", "vtk-bunyk-linear", "vtk-pt"]:
            cells = []
            for col, ds, size, _ in scenes:
                t = R.t(ds, size, "V1", m)
                th = thesis.TABLE_4_9.get(m, [None] * 6)[col]
                cells.append(("-" if t is None else bl.time_cell(t)) +
                             ("" if th is None else " [%.2f]" % th))
            rows.append([LABELS[m]] + cells)
        for m in ("LSRC (R10000)", "LSRC (Sun)"):
            rows.append([m + ", thesis"] + ["[%.2f]" % thesis.TABLE_4_9[m][c] for c, _, _, _ in
                                            scenes])
        L += table(["algorithm"] + [s[3] for s in scenes], rows)
        L.append("")

    # ---- Tables 4.7 / 4.8: normalized to Koyamada.
    matrix = cfg["matrix"]
    norm_rows = {}  # (ds, size, view) -> {alg: median}
    for ds in matrix:
        for size in sizes:
            for view, _ in VIEWS:
                row = {a: R.t(ds, size, view, a) for a in ALGS}
                if all(row.values()):
                    norm_rows[(ds, size, view)] = row

    def norm_table(title, views, th_table, th_avg):
        L.append(title)
        L.append("")
        header = ["dataset", "image", "Koyamada (ms)"] + [LABELS[a] for a in ALGS[1:]]
        rows, per_size, overall = [], {}, []
        for ds in matrix:
            info = dataset(ds)
            for size in sizes:
                sel = [norm_rows[(ds, size, v)] for v in views if (ds, size, v) in norm_rows]
                if not sel:
                    continue
                koy = statistics.mean(r["koyamada"]["median"] for r in sel)
                vals = [statistics.mean(r[a]["median"] / r["koyamada"]["median"] for r in sel)
                        for a in ALGS[1:]]
                th = [thesis.normalized(th_table, info["thesis"], size[0], a) if size[0] ==
                      size[1] else None for a in ALGS[1:]]
                rows.append([info["label"], bl.size_label(size), ms(koy)] +
                            [beside(v, t) for v, t in zip(vals, th)])
                if info["thesis"]:
                    per_size.setdefault(size, []).append(vals)
                    overall.append(vals)
        for size in sizes:
            if size in per_size:
                avg = [statistics.mean(v[i] for v in per_size[size]) for i in range(len(ALGS) - 1)]
                th = th_avg.get(size[0]) if size[0] == size[1] else None
                rows.append(["**average**", bl.size_label(size), ""] +
                            [beside(a, None if th is None or i >= 4 else th[i])
                             for i, a in enumerate(avg)])
        if overall:
            avg = [statistics.mean(v[i] for v in overall) for i in range(len(ALGS) - 1)]
            th = th_avg["all"]
            rows.append(["**overall**", "", ""] + [beside(a, None if i >= 4 else th[i])
                                                   for i, a in enumerate(avg)])
        L.extend(table(header, rows))
        L.append("")

    L.append("Times normalized to Koyamada's in the same run (ours, then the thesis's in "
             "parentheses). Averages are over the datasets with a thesis column (Blunt Fin x2 "
             "for the Delta Wing); the thesis's Table 4.8 averages Melting Cells on the Delta "
             "Wing over V1 and V4 only.")
    L.append("")
    norm_table("## Table 4.7: normalized to Koyamada, view V1", ["V1"], thesis.TABLE_4_7,
               thesis.TABLE_4_7_AVERAGES)
    norm_table("## Table 4.8: normalized to Koyamada, average of %s" % ", ".join(cfg["views"]),
               cfg["views"],
               thesis.TABLE_4_8, thesis.TABLE_4_8_AVERAGES)

    # ---- Auto check.
    auto_rows = []
    for tag, s in R.r.items():
        j = s["job"]
        if j.method != "auto" or j.sampling != "midpoint" or j.kind != "time":
            continue
        others = {a: R.t(j.ds, j.size, j.view, a, threads=j.threads) for a in ALGS[:-1]}
        if not all(others.values()):
            continue
        at = run_timing(s)
        best = min(others, key=lambda a: others[a]["median"])
        best_min = min(o["min"] for o in others.values())
        auto_rows.append((j, at, best, others[best], at["median"] / others[best]["median"],
                          at["min"] / best_min, s["statistics"]["AlgorithmUsed"]))
    auto_rows.sort(key=lambda r: (r[0].ds, r[0].size, r[0].view, r[0].threads))
    n_ok = sum(1 for r in auto_rows if r[4] <= 1.10)
    n_ok_min = sum(1 for r in auto_rows if min(r[4], r[5]) <= 1.10)
    L.append("## Auto against the best algorithm")
    L.append("")
    L.append("Auto's rule must be within 10%% of the fastest algorithm on every row. Here it is "
             "on **%d of %d** rows by the medians (%d of %d when the min of the timed renders is "
             "used where it is kinder: noise). Auto ran as: %s." % (
                 n_ok, len(auto_rows), n_ok_min, len(auto_rows),
                 ", ".join(sorted(set(r[6] for r in auto_rows))) or "-"))
    L.append("")
    rows = []
    for j, at, best, bt, ratio, ratio_min, used in auto_rows:
        flag = "ok" if ratio <= 1.10 else ("ok by min" if ratio_min <= 1.10 else "**no**")
        rows.append([dataset(j.ds)["label"], bl.size_label(j.size), j.view,
                     "all" if j.threads == 0 else str(j.threads), bl.time_cell(at),
                     LABELS[best], ms(bt["median"]), "%.2f" % ratio, "%.2f" % ratio_min, flag])
    L += table(["dataset", "image", "view", "threads", "Auto (ms)", "fastest", "its ms",
                "Auto / fastest", "by min", "within 10%"], rows)
    L.append("")
    notes["auto"] = (n_ok, n_ok_min, len(auto_rows), auto_rows)

    # ---- Tables 4.3-4.6: dissection.
    diss_ds = [ds for ds in ("bf", "cc", "op", "bf2", "spx") if ds in matrix]
    comps = [("koyamada", ["T_R", "T_S", "T_I", "T_Tot"]),
             ("sbrc", ["T_R", "T_S", "T_I'", "T_CA", "T_SC", "T_Tot"]),
             ("hsbrc-ea", ["T_R", "T_S", "T_I", "T_Tot"]),
             ("hsbrc-bba", ["T_R", "T_S", "T_I", "T_Tot"]),
             ("mc", ["T_Pre", "T_R", "T_S", "T_I", "T_Tot"]), ("auto", ["T_Tot"])]
    L.append("## Tables 4.3-4.6: time dissection and statistics per view")
    L.append("")
    L.append("Ours in ms, the thesis's seconds in parentheses. T_Tot: median frame; T_R: vertex "
             "projection + ray generation (Screen); T_S: sampling and compositing; T_I = T_Tot - "
             "T_R - T_S - T_Pre (the thesis's derivation), for SBRC split into T_I' (span "
             "look-ups), T_CA (cell activation), T_SC (span creation); T_Pre: Melting Cells' "
             "dependency graph. T_S, T_I', T_CA, T_SC come from one extra frame with the "
             "dissection timers on (`--dissect`), rescaled by that frame's walk time to the "
             "undissected one. P pixels with a ray, R ray segments, I ray-cell intersections "
             "(x10^3). SBRC's cell activations and spans: C and H.")
    L.append("")
    for tn, (view, _) in zip(("4.3", "4.4", "4.5", "4.6"), VIEWS):
        cols = [(size, ds) for size in sizes for ds in diss_ds
                if (ds, size, view) in norm_rows]
        if not cols:
            continue
        L.append("### Table %s: view %s = (%s)" % (tn, view, VIEW[view]))
        L.append("")
        header = ["alg.", "T"] + ["%s %s" % (dataset(ds)["thesis"] or dataset(ds)["label"],
                                             bl.size_label(size)) for size, ds in cols]
        rows = []
        for alg, names in comps:
            for name in names:
                cells = []
                for size, ds in cols:
                    s = R.get(ds, size, view, alg)
                    c = dissect_components(s, run_timing(s))
                    th = thesis.dissection(view, alg, name, size[0], dataset(ds)["thesis"]) \
                        if size[0] == size[1] else None
                    v = c.get(name)
                    cells.append(("-" if v is None else ms(v)) +
                                 ("" if th is None else " (%.1f)" % th))
                rows.append([SHORT[alg] if name == names[0] else "", name] + cells)
        for key, field in (("P", "Pixels"), ("R", "RaySegments"), ("I", "Intersections")):
            cells = []
            for size, ds in cols:
                v = R.get(ds, size, view, "koyamada")["statistics"][field] / 1e3
                th = thesis.dissection(view, "stats", key, size[0], dataset(ds)["thesis"]) \
                    if size[0] == size[1] else None
                cells.append(("%.1f" % v if v < 1000 else "%.0f" % v) +
                             ("" if th is None else " (%g)" % th))
            rows.append(["stats" if key == "P" else "", key + " x10^3"] + cells)
        for key, field in (("C", "CellsActivated"), ("H", "SpansCreated")):
            rows.append(["", "SBRC " + key + " x10^3"] + [
                "%.1f" % (R.get(ds, size, view, "sbrc")["statistics"][field] / 1e3)
                for size, ds in cols])
        rows.append(["", "EA span share"] + [
            "%.2f" % (lambda st: st["SpanCells"] / max(1, st["SpanCells"] + st["KoyamadaCells"]))(
                R.get(ds, size, view, "hsbrc-ea")["statistics"]) for size, ds in cols])
        L += table(header, rows)
        L.append("")

    # ---- Table 4.2: memory.
    L.append("## Table 4.2: memory at V1 (MB = 2^20 bytes; the thesis's MBytes in parentheses)")
    L.append("")
    L.append("Core: TetSpan's mesh arrays (double points, 32-byte packed cells with neighbours, "
             "boundary faces) against 28N + 33C (the thesis's float layout). Screen: the ray "
             "lists of Koyamada's run (TetSpan keeps them per thread for the band of rows it "
             "renders, plus the boundary-face bins; the thesis kept the whole image's). "
             "Overhead: how much more the resident set grew over the timed renders than "
             "Koyamada's (VmHWM, reset before the first render after the "
             "heap pages freed by loading went back to the system with malloc_trim; Koyamada "
             "= 0 by definition as in the thesis; page-granular, so +-0.1 MB is noise). Koyamada "
             "growth: the frame's own buffers (Screen, projected vertices, the float RGBA "
             "image, thread stacks). Peak RSS: the whole tetspan-render process (VTK's grid, the "
             "conversion to the core mesh and the renders), max over the algorithms.")
    L.append("")
    mem_scenes = []
    for ds in matrix:
        for size in sizes:
            mem_scenes.append((ds, size))
    for ds in cfg["syn_ds"][-1:] + [x for x in cfg["refine_ds"] if x not in matrix]:
        mem_scenes.append((ds, cfg["plot_size"]))
    rows = []
    for ds, size in mem_scenes:
        runs = {a: R.get(ds, size, "V1", a) for a in ALGS}
        if not all(runs.values()):
            continue
        info = dataset(ds)
        k = runs["koyamada"]
        N, C = k["mesh"]["N"], k["mesh"]["C"]
        growth = {a: (s["memory"]["render_peak_rss"] - s["memory"]["rss_before_render"])
                  for a, s in runs.items()}
        th = thesis.TABLE_4_2.get((info["thesis"], size[0])) if size[0] == size[1] else None
        th_core = thesis.TABLE_4_2_CORE.get(info["thesis"])
        cells = [info["label"], bl.size_label(size), str(N), str(C),
                 beside(bl.mb(k["statistics"]["CoreBytes"]), th_core, "%.1f"),
                 "%.1f" % ((28 * N + 33 * C) / float(1 << 20)),
                 beside(bl.mb(k["statistics"]["ScreenBytes"]), th[0] if th else None, "%.1f"),
                 "%.1f" % bl.mb(growth["koyamada"])]
        for i, a in enumerate(ALGS[1:]):
            ov = bl.mb(growth[a] - growth["koyamada"])
            cells.append(beside(ov, th[2 + i] if th and i < 4 else None, "%.1f"))
        cells.append("%.0f" % bl.mb(max(s["memory"]["peak_rss"] for s in runs.values())))
        rows.append(cells)
    L += table(["dataset", "image", "N", "C", "core", "28N+33C", "Screen", "Koyamada growth"] +
               ["%s overhead" % SHORT[a] for a in ALGS[1:]] + ["peak RSS"], rows)
    L.append("")
    notes["memory"] = rows

    # ---- The memory variants of thesis 3.6.
    L.append("## Memory variants (thesis 3.6): time and memory at V1")
    L.append("")
    L.append("Section 3.6.1 (`--scanline-screen`): the ray casters' Screen built one scanline at a "
             "time from an active list of the front boundary faces instead of a band of rows. "
             "Section 3.6.2 (`--mc-sec`): Melting Cells without ray lists (one ZDepth/SValue/"
             "Sample entry per pixel, front external cells fed from SortedExternalCells). Both "
             "give the base algorithm's image. Screen: the ray-list structures (MB); MC: Melting "
             "Cells' own arrays; growth: resident-set growth over the timed renders.")
    L.append("")
    vrows = []
    for ds, size in cfg.get("variant_scenes", []):
        base_t = {}
        for alg, extra in VARIANTS:
            s = R.get(ds, size, "V1", alg, extra=extra)
            if s is None:
                continue
            t = run_timing(s)
            st = s["statistics"]
            key = alg
            if not extra:
                base_t[key] = t["median"]
            ratio = t["median"] / base_t[key] if extra and base_t.get(key) else None
            vrows.append([dataset(ds)["label"], bl.size_label(size),
                          "%s%s" % (SHORT.get(alg, alg), " " + " ".join(extra) if extra else ""),
                          "%s (%s-%s)" % (ms(t["median"]), ms(t["min"]), ms(t["max"])),
                          fmt_ratio(ratio),
                          "%.2f" % bl.mb(st.get("ScreenBytes", 0)),
                          "%.2f" % bl.mb(st.get("MeltingCellsBytes", 0)),
                          "%.1f" % bl.mb(s["memory"]["render_peak_rss"] -
                                         s["memory"]["rss_before_render"])])
    L += table(["dataset", "image", "run", "time (ms)", "vs base", "Screen", "MC", "growth"],
               vrows)
    L.append("")
    notes["variants"] = vrows

    # ---- VTK's mappers and sampling: times and errors.
    L.append("## Against VTK's mappers, and sampling modes: time and error at V1")
    L.append("")
    L.append("Error against the double-precision Koyamada Exact render without early "
             "termination (float EXR) of the same scene: RMSE / PSNR (dB) / max abs over RGBA "
             "(premultiplied). TetSpan's images are float EXR, compared with a reference at "
             "pixel centres; VTK's are 8-bit framebuffer reads compared with a reference with "
             "rays at pixel corners (`--vtk-pixel-convention`, as VTK casts them), so their "
             "error includes 8-bit quantization and VTK's bilinear display of its ray-cast "
             "image. Early termination at 0.99 is part of TetSpan's error. Equidistant steps "
             "are D/k world units, D the bounding-box diagonal. ZSweep ran on %s only (%s)."
             % (", ".join("%s at %s" % (dataset(ds)["label"], ", ".join(
                 bl.size_label(s) for s in szs)) for ds, szs in cfg["zsweep"].items()) or
                "no scene", "about 30 s a frame on the Blunt Fin at 300x300, 110 s at 600x600"))
    L.append("")
    methods = [("koyamada", s) for s in SAMPLINGS] + [(m, "midpoint") for m in bl.VTK_METHODS]
    rows, erows = [], []
    vtk_ratios, vtk_worse = {}, []
    for ds in cfg["sampling_ds"]:
        for size in sizes:
            koy = R.t(ds, size, "V1", "koyamada")
            kex = R.t(ds, size, "V1", "koyamada", "exact")
            if koy is None:
                continue
            row = [dataset(ds)["label"], bl.size_label(size)]
            erow = list(row)
            for m, s in methods:
                t = R.t(ds, size, "V1", m, s)
                row.append("-" if t is None else bl.time_cell(t))
                c = R.error(ds, size, m, s)
                erow.append("-" if c is None else "%.1e / %s / %.3f" % (
                    c["rmse"], bl.psnr_text(c), c["max_abs_error"]))
                if t is not None and m.startswith("vtk"):
                    base = kex if m == "vtk-bunyk-linear" else koy
                    vtk_ratios.setdefault(m, []).append(t["median"] / base["median"])
                    cm = R.error(ds, size, "koyamada")
                    if c is not None and cm is not None:
                        vtk_worse.append(c["rmse"] > cm["rmse"])
            rows.append(row)
            erows.append(erow)
    head = ["dataset", "image"] + ["Koy " + SAMPLING_LABEL[s] if m == "koyamada" else LABELS[m]
                                   for m, s in methods]
    L.append("Times, ms, median (min-max):")
    L.append("")
    L += table(head, rows)
    L.append("")
    L.append("Error, RMSE / PSNR / max abs:")
    L.append("")
    L += table(head, erows)
    L.append("")
    rows = []
    for m in ("vtk-bunyk", "vtk-bunyk-linear", "vtk-zsweep", "vtk-pt"):
        if m in vtk_ratios:
            v = vtk_ratios[m]
            rows.append([LABELS[m], "Koyamada " + ("Exact" if m == "vtk-bunyk-linear" else
                                                   "MidPoint"),
                         "%.1f" % min(v), "%.1f" % geomean(v), "%.1f" % max(v), str(len(v))])
    if rows:
        L.append("VTK's time over TetSpan's (same scene, same run):")
        L.append("")
        L += table(["VTK mapper", "over", "min", "geometric mean", "max", "scenes"], rows)
        L.append("")
    notes["vtk"], notes["vtk_worse"] = vtk_ratios, vtk_worse

    # Every algorithm x sampling on the plot scenes, and identical images.
    ps = cfg["plot_size"]
    rows = []
    identical, worst = [], (0.0, None)
    for ds in cfg["plot_ds"]:
        for s in SAMPLINGS:
            row = [dataset(ds)["label"], SAMPLING_LABEL[s]]
            k = R.get(ds, ps, "V1", "koyamada", s)
            for a in ALGS:
                t = R.t(ds, ps, "V1", a, s)
                row.append("-" if t is None else ms(t["median"]))
                x = R.get(ds, ps, "V1", a, s)
                if a != "koyamada" and x is not None and k is not None and x.get("image") and \
                        k.get("image"):
                    c = R.runner.compare(k["image"], x["image"])
                    identical.append(c["identical"])
                    if c["max_abs_error"] > worst[0]:
                        worst = (c["max_abs_error"], "%s, %s, %s" % (
                            LABELS[a], SAMPLING_LABEL[s], dataset(ds)["label"]))
            c = R.error(ds, ps, "koyamada", s)
            row.append("-" if c is None else "%.1e" % c["rmse"])
            rows.append(row)
    if rows:
        L.append("### Every algorithm and sampling mode at %s (speed-vs-error plot)" %
                 bl.size_label(ps))
        L.append("")
        L.append("Median ms. Every TetSpan algorithm gives the same image in each mode "
                 "(%d of %d images bit-identical to Koyamada's%s), so one RMSE per mode." % (
                     sum(identical), len(identical), "" if worst[1] is None else
                     "; the others differ by at most %.1e (%s)" % worst))
        L.append("")
        L += table(["dataset", "sampling"] + [LABELS[a] for a in ALGS] + ["RMSE"], rows)
        L.append("")
    L.append("![speed vs error](%s)" % os.path.relpath(os.path.join(out_dir, "speed-vs-error.png"),
                                                      os.path.dirname(results_path)))
    L.append("")

    # ---- Scaling.
    L.append("## Scaling")
    L.append("")
    tds = cfg["thread_ds"]
    L.append("### Threads (%s, %s, V1)" % (dataset(tds)["label"], bl.size_label(ps)))
    L.append("")
    rows = []
    cores = os.cpu_count() or 1
    speedups = {}
    for a in ALGS:
        base = R.t(tds, ps, "V1", a, threads=1)
        row = [LABELS[a]]
        for t in cfg["thread_counts"]:
            x = R.t(tds, ps, "V1", a, threads=0 if t == cores else t)
            row.append("-" if x is None else "%s (x%.2f)" % (ms(x["median"]),
                                                             base["median"] / x["median"]))
            if x is not None and t == cores:
                speedups[a] = base["median"] / x["median"]
        rows.append(row)
    big = cfg["syn_ds"][-1]
    b1, ball = R.t(big, ps, "V1", "koyamada", threads=1), R.t(big, ps, "V1", "koyamada")
    L += table(["algorithm"] + ["%d thread%s%s" % (t, "s" if t > 1 else "",
                                                   " (all)" if t == cores else "")
                                for t in cfg["thread_counts"]], rows)
    L.append("")
    if b1 and ball:
        L.append("%s, Koyamada: %s ms on 1 thread, %s ms on all %d (x%.2f)." % (
            dataset(big)["label"], ms(b1["median"]), ms(ball["median"]), cores,
            b1["median"] / ball["median"]))
        L.append("")
    notes["threads"] = speedups

    L.append("### Pixels (V1; fitted exponent k of time ~ pixels^k)")
    L.append("")
    pix_sizes = sorted(set(sizes + ([WIDE] if cfg["wide"] else [])), key=lambda s: s[0] * s[1])
    rows = []
    pix_fits = {}
    for ds in matrix:
        for a in ALGS:
            ts = [(s, R.t(ds, s, "V1", a)) for s in pix_sizes]
            ts = [(s, t) for s, t in ts if t]
            if len(ts) < 2:
                continue
            k = bl.fit_exponent([s[0] * s[1] for s, _ in ts], [t["median"] for _, t in ts])
            ki = bl.fit_exponent([R.get(ds, s, "V1", a)["statistics"]["Intersections"]
                                  for s, _ in ts], [t["median"] for _, t in ts])
            pix_fits[(ds, a)] = (ts, k)
            rows.append([dataset(ds)["label"], LABELS[a]] +
                        [ms(dict(ts)[s]["median"]) if s in dict(ts) else "-" for s in pix_sizes] +
                        ["%.2f" % k, "%.2f" % ki])
    L += table(["dataset", "algorithm"] + [bl.size_label(s) for s in pix_sizes] +
               ["k (pixels)", "k (intersections I)"], rows)
    L.append("")
    L.append("Rays only start on covered pixels, so the time follows the intersections I (the "
             "last column: time ~ I^k) more closely than the pixel count.")
    L.append("")

    L.append("### Cells (%s, V1; fitted exponent k of time ~ cells^k)" % bl.size_label(ps))
    L.append("")
    cell_fits = {}
    rows = []
    for label, series in (("synthetic grid", cfg["syn_ds"]),
                          ("Blunt Fin refined", cfg["refine_ds"])):
        if not series:
            continue
        for a in ALGS:
            pts = [(ds, R.get(ds, ps, "V1", a)) for ds in series]
            pts = [(ds, s) for ds, s in pts if s]
            if len(pts) < 2:
                continue
            cs = [s["mesh"]["C"] for _, s in pts]
            ts = [run_timing(s)["median"] for _, s in pts]
            k = bl.fit_exponent(cs, ts)
            cell_fits[(label, a)] = (cs, ts, k)
            rows.append([label, LABELS[a]] + ["%s: %s" % (
                ("%.2fM" % (c / 1e6)), ms(t)) for c, t in zip(cs, ts)] + ["%.2f" % k])
    width = max((len(r) for r in rows), default=0)
    rows = [r[:-1] + [""] * (width - len(r)) + r[-1:] for r in rows]
    if rows:
        L += table(["series", "algorithm"] + ["C: ms"] * (width - 3) + ["k"], rows)
        L.append("")
    L.append("At a fixed image the rays cross more, smaller cells as C grows: I grows like "
             "C^(1/3) for the synthetic grid's rays, plus per-cell work (Melting Cells and SBRC's "
             "activations touch every cell in view), so k between 1/3 and 1 is expected.")
    L.append("")
    L.append("![scaling](%s)" % os.path.relpath(os.path.join(out_dir, "scaling.png"),
                                               os.path.dirname(results_path)))
    L.append("")
    notes.update(pix_fits=pix_fits, cell_fits=cell_fits)

    # ---- Summary, placed at the top.
    S = ["## Which algorithm when (derived from the numbers below)", ""]
    S += summary(R, cfg, norm_rows, notes)
    S.append("")
    L[summary_at:summary_at] = S

    kept = ""
    if keep_from and os.path.exists(keep_from):
        with open(keep_from) as f:
            old = f.read()
        if bl.KEEP_MARKER in old:
            kept = "\n\n" + old[old.index(bl.KEEP_MARKER):]
    with open(results_path, "w") as f:
        f.write("\n".join(L).rstrip("\n") + kept + ("\n" if not kept.endswith("\n") else ""))
    return notes


def summary(R, cfg, norm_rows, notes):
    out = []
    # Wins by image size and mesh size.
    wins = {}
    ratio = {a: [] for a in ALGS}
    for (ds, size, view), row in norm_rows.items():
        best = min(ALGS[:-1], key=lambda a: row[a]["median"])
        wins.setdefault(best, 0)
        wins[best] += 1
        for a in ALGS:
            ratio[a].append(row[a]["median"] / row["koyamada"]["median"])
    n = len(norm_rows)
    if n:
        order = sorted(wins, key=lambda a: -wins[a])
        out.append("- **Fastest TetSpan algorithm** over the %d dataset x image x view rows of "
                   "Tables 4.3-4.8: %s. Time relative to Koyamada, geometric mean over the rows: "
                   "%s." % (n, ", ".join("%s %d" % (LABELS[a], wins[a]) for a in order),
                            ", ".join("%s %.2f" % (SHORT[a], geomean(ratio[a]))
                                      for a in ALGS[1:])))
        for size in cfg["sizes"]:
            sel = [row for (ds, sz, v), row in norm_rows.items() if sz == size]
            if not sel:
                continue
            g = {a: geomean([r[a]["median"] / r["koyamada"]["median"] for r in sel])
                 for a in ALGS[:-1]}
            best = min(g, key=g.get)
            out.append("  - at %s (%d rows): fastest on average %s; %s." % (
                bl.size_label(size), len(sel), LABELS[best], ", ".join(
                    "%s %.2f" % (SHORT[a], g[a]) for a in ALGS[1:-1])))
        big = [(k, row) for k, row in norm_rows.items() if dataset(k[0])["cells"] > 1e6]
        if big:
            g = {a: geomean([r[a]["median"] / r["koyamada"]["median"] for _, r in big])
                 for a in ALGS[:-1]}
            out.append("  - meshes over 1M cells (%d rows): %s." % (len(big), ", ".join(
                "%s %.2f" % (SHORT[a], g[a]) for a in ALGS[1:-1])))
        koy = []
        for col, (tds, tsize) in enumerate(thesis.TABLE_4_9_SCENES):
            ds = {"BF": "bf", "CC": "cc", "OP": "op", "DW": "bf2"}[tds]
            t = R.t(ds, bl.parse_size(tsize), "V1", "koyamada")
            if t:
                koy.append(thesis.TABLE_4_9["koyamada"][col] / t["median"])
        if koy:
            out.append("- Against the thesis's machine: our Koyamada is x%.0f faster than its "
                       "(geometric mean over Table 4.9's scenes), so its ratios, not its "
                       "seconds, are what compares." % geomean(koy))
    # Large meshes and wide images.
    for ds in (cfg["syn_ds"][-1:] + [x for x in cfg["refine_ds"] if x != "bf"]):
        row = {a: R.t(ds, cfg["plot_size"], "V1", a) for a in ALGS}
        if all(row.values()):
            best = min(ALGS[:-1], key=lambda a: row[a]["median"])
            out.append("- %s at %s: fastest %s (%s ms); %s." % (
                dataset(ds)["label"], bl.size_label(cfg["plot_size"]), LABELS[best],
                ms(row[best]["median"]), ", ".join("%s %.2f" % (
                    SHORT[a], row[a]["median"] / row["koyamada"]["median"]) for a in ALGS[1:])))
    for ds in cfg["wide"]:
        row = {a: R.t(ds, WIDE, "V1", a) for a in ALGS}
        if all(row.values()):
            best = min(ALGS[:-1], key=lambda a: row[a]["median"])
            out.append("- %s at 1920x1080: fastest %s; relative to Koyamada %s." % (
                dataset(ds)["label"], LABELS[best], ", ".join("%s %.2f" % (
                    SHORT[a], row[a]["median"] / row["koyamada"]["median"]) for a in ALGS[1:])))
    n_ok, n_ok_min, total, _ = notes["auto"]
    out.append("- **Auto** is within 10%% of the fastest on %d of %d rows (%d by min times)."
               % (n_ok, total, n_ok_min))
    # Sampling.
    ps = cfg["plot_size"]
    for ds in cfg["plot_ds"]:
        mid = R.t(ds, ps, "V1", "koyamada")
        parts = []
        for s in SAMPLINGS:
            t = R.t(ds, ps, "V1", "koyamada", s)
            c = R.error(ds, ps, "koyamada", s)
            if t and c and mid:
                parts.append("%s x%.2f time, RMSE %.1e" % (SAMPLING_LABEL[s],
                                                           t["median"] / mid["median"], c["rmse"]))
        if parts:
            out.append("- Sampling, %s %s (time relative to MidPoint): %s." % (
                dataset(ds)["label"], bl.size_label(ps), "; ".join(parts)))
    v = notes["vtk"]
    if v:
        fastest = min(v, key=lambda m: geomean(v[m]))
        out.append("- **VTK's mappers** take (geometric mean over the scenes) %s the time of "
                   "TetSpan's Koyamada (the linear ray caster against Koyamada Exact, the others "
                   "against MidPoint); their RMSE is above Koyamada MidPoint's in %d of %d "
                   "VTK images (tables below); the closest to TetSpan is %s%s." % (
                       ", ".join("%s x%.1f" % (SHORT[m], geomean(x)) for m, x in v.items()),
                       sum(notes["vtk_worse"]), len(notes["vtk_worse"]), LABELS[fastest],
                                      " (approximate: it sorts and blends tetrahedra in GL)"
                                      if fastest == "vtk-pt" else ""))
    if notes["threads"]:
        out.append("- Threads: %s speed-up on all %d cores." % (", ".join(
            "%s x%.2f" % (SHORT[a], x) for a, x in notes["threads"].items()),
            os.cpu_count() or 1))
    mem = notes["memory"]
    if mem:
        out.append("- Memory: SBRC's and Melting Cells' overhead beyond Koyamada's is at most "
                   "%s MB and %s MB on these scenes (Table 4.2 below)." % (
                       max((r[8].split(" ")[0] for r in mem), key=float),
                       max((r[11].split(" ")[0] for r in mem), key=float)))
    if n:
        g_all = {a: geomean(ratio[a]) for a in ALGS[:-1]}
        best = min(g_all, key=g_all.get)
        out.append("- **In short**: on this machine %s is the fastest on average (%s); %s "
                   "Auto %s. Exact sampling costs the factor above over MidPoint and is the "
                   "accurate choice%s." % (
                       LABELS[best], "the geometric mean of every row" if best == "koyamada" else
                       "%.2f of Koyamada's time" % g_all[best],
                       "the span and object-order algorithms pay off only where the rows above "
                       "say so (long spans: large images of coarse meshes);" if best == "koyamada"
                       else "Koyamada remains the choice for small images and fine meshes where "
                       "the rows above say so;",
                       "is within 10%% of the fastest on %d of %d rows" % (n_ok, total),
                       "" if not notes["vtk"] else
                       "; VTK's mappers take x%.1f to x%.1f of TetSpan's time on the same scene"
                       % (min(min(x) for x in notes["vtk"].values()),
                          max(max(x) for x in notes["vtk"].values()))))
    return out


# ---------------------------------------------------------------------------------------------
# Plots


def plot(R, cfg, out_dir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ps = cfg["plot_size"]
    panels = [ds for ds in cfg["plot_ds"]]
    if panels:
        fig, axes = plt.subplots(1, len(panels), figsize=(5.2 * len(panels), 4.8), squeeze=False)
        markers = dict(zip(ALGS, "osD^v*"))
        colours = dict(zip(SAMPLINGS, ["C0", "C1", "C2", "C3", "C4"]))
        vtk_style = {"vtk-bunyk": ("X", "k"), "vtk-bunyk-linear": ("P", "k"),
                     "vtk-zsweep": ("h", "0.4"), "vtk-pt": ("p", "0.6")}
        for ax, ds in zip(axes[0], panels):
            for a in ALGS:
                for s in SAMPLINGS:
                    t = R.t(ds, ps, "V1", a, s)
                    c = R.error(ds, ps, "koyamada" if a == "koyamada" else a, s)
                    if t is None or c is None:
                        continue
                    ax.scatter([t["median"]], [max(c["rmse"], 1e-7)], marker=markers[a],
                               color=colours[s], s=45, alpha=0.85,
                               label="%s, %s" % (LABELS[a], SAMPLING_LABEL[s]))
            for m, (mk, col) in vtk_style.items():
                t = R.t(ds, ps, "V1", m)
                c = R.error(ds, ps, m)
                if t is None or c is None:
                    continue
                ax.scatter([t["median"]], [c["rmse"]], marker=mk, color=col, s=80, label=LABELS[m])
                ax.annotate(SHORT[m], (t["median"], c["rmse"]), textcoords="offset points",
                            xytext=(5, 4), fontsize=7)
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_title("%s, %s, V1" % (dataset(ds)["label"], bl.size_label(ps)), fontsize=10)
            ax.set_xlabel("median render time (s)")
            ax.grid(True, which="both", alpha=0.3)
        axes[0][0].set_ylabel("RMSE vs. double-precision Exact reference (no ERT)")
        # One legend: algorithms by marker, sampling by colour, VTK by name.
        from matplotlib.lines import Line2D
        handles = [Line2D([], [], marker=markers[a], ls="", color="0.3", label=LABELS[a])
                   for a in ALGS]
        handles += [Line2D([], [], marker="o", ls="", color=colours[s], label=SAMPLING_LABEL[s])
                    for s in SAMPLINGS]
        handles += [Line2D([], [], marker=mk, ls="", color=col, label=LABELS[m])
                    for m, (mk, col) in vtk_style.items()]
        fig.legend(handles=handles, loc="lower center", ncol=6, fontsize=7, frameon=False)
        fig.suptitle("Speed against error (lower left is better; marker = algorithm, colour = "
                     "sampling; Exact renders equal to the reference drawn at 1e-7)", fontsize=9)
        fig.tight_layout(rect=(0, 0.12, 1, 0.95))
        fig.savefig(os.path.join(out_dir, "speed-vs-error.png"), dpi=110)
        plt.close(fig)

    # Scaling: threads, pixels, cells.
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    cores = os.cpu_count() or 1
    tds = cfg["thread_ds"]
    for a in ALGS:
        base = R.t(tds, ps, "V1", a, threads=1)
        xs, ys = [], []
        for t in cfg["thread_counts"]:
            x = R.t(tds, ps, "V1", a, threads=0 if t == cores else t)
            if base and x:
                xs.append(t)
                ys.append(base["median"] / x["median"])
        axes[0].plot(xs, ys, marker="o", label=LABELS[a])
    axes[0].plot(cfg["thread_counts"], cfg["thread_counts"], "k:", label="ideal")
    axes[0].set_xlabel("threads")
    axes[0].set_ylabel("speed-up over 1 thread")
    axes[0].set_title("%s, %s" % (dataset(tds)["label"], bl.size_label(ps)), fontsize=10)
    if axes[0].get_legend_handles_labels()[0]:
        axes[0].legend(fontsize=7)
    ds0 = cfg["matrix"][0]
    for a in ALGS:
        ts = [(s, R.t(ds0, s, "V1", a)) for s in sorted(set(cfg["sizes"] + (
            [WIDE] if cfg["wide"] else [])), key=lambda s: s[0] * s[1])]
        ts = [(s, t) for s, t in ts if t]
        if len(ts) >= 2:
            k = bl.fit_exponent([s[0] * s[1] for s, _ in ts], [t["median"] for _, t in ts])
            axes[1].plot([s[0] * s[1] for s, _ in ts], [t["median"] for _, t in ts], marker="o",
                         label="%s (k=%.2f)" % (LABELS[a], k))
    axes[1].set_xscale("log")
    axes[1].set_yscale("log")
    axes[1].set_xlabel("pixels")
    axes[1].set_ylabel("median time (s)")
    axes[1].set_title("%s, V1: time ~ pixels^k" % dataset(ds0)["label"], fontsize=10)
    if axes[1].get_legend_handles_labels()[0]:
        axes[1].legend(fontsize=7)
    for series, style in ((cfg["syn_ds"], "-"), (cfg["refine_ds"], "--")):
        for i, a in enumerate(ALGS):
            pts = [R.get(ds, ps, "V1", a) for ds in series]
            pts = [s for s in pts if s]
            if len(pts) < 2:
                continue
            cs = [s["mesh"]["C"] for s in pts]
            ts = [run_timing(s)["median"] for s in pts]
            k = bl.fit_exponent(cs, ts)
            axes[2].plot(cs, ts, style, marker="o", color="C%d" % i,
                         label="%s %s (k=%.2f)" % (LABELS[a], "synthetic" if style == "-"
                                                   else "BF refined", k))
    axes[2].set_xscale("log")
    axes[2].set_yscale("log")
    axes[2].set_xlabel("cells C")
    axes[2].set_ylabel("median time (s)")
    axes[2].set_title("%s, V1: time ~ cells^k" % bl.size_label(ps), fontsize=10)
    if axes[2].get_legend_handles_labels()[0]:
        axes[2].legend(fontsize=6)
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
    fig.suptitle("Scaling (tetspan_bench.py; %s)" % ("full run" if cfg["full"] else "quick run"),
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "scaling.png"), dpi=110)
    plt.close(fig)


# ---------------------------------------------------------------------------------------------


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true",
                        help="a few minutes: Blunt Fin and SPX at 300x300 and 600x600, small "
                             "synthetic meshes, 3 timed renders; writes under build/bench-quick")
    parser.add_argument("--datasets", help="comma-separated subset of bf,cc,op,spx (default: all "
                                           "four, plus the 1.5M-tet refined Blunt Fin in full "
                                           "mode; quick: bf,spx)")
    parser.add_argument("--sizes", help="comma-separated image sizes, e.g. 300,600 or 530x230 "
                                        "(default 300,600,900 and 1920x1080; quick 300,600)")
    parser.add_argument("--views", help="comma-separated subset of V1,V2,V3,V4 for Tables "
                                        "4.3-4.8 (default all four)")
    parser.add_argument("--synthetic", help="points per axis of the synthetic grids for the cell "
                                            "scaling, e.g. 34,60,100,170 (the default; quick: "
                                            "12,20,34)")
    parser.add_argument("--repeats", type=int, default=None,
                        help="timed renders after the warm-up (default 5; quick 3)")
    parser.add_argument("--no-vtk", action="store_true",
                        help="skip VTK's mappers (no X display needed)")
    parser.add_argument("--build", default=os.path.join(bl.ROOT, "build"),
                        help="build directory with bin/tetspan-render (default: build)")
    parser.add_argument("--workdir", help="runs, images and log (default: BUILD/bench or "
                                          "BUILD/bench-quick)")
    parser.add_argument("--results", help="report (default: Testing/Benchmarks/RESULTS.md; "
                                          "quick: WORKDIR/RESULTS.md); the plots go next to it")
    parser.add_argument("--keep-from", default=os.path.join(bl.HERE, "RESULTS.md"),
                        help="take the hand-written sections after the keep marker from this "
                             "file (default: the committed RESULTS.md)")
    parser.add_argument("--resume", action="store_true",
                        help="reuse the runs already in the work directory (same commands)")
    parser.add_argument("--estimate", action="store_true",
                        help="print the plan and its estimated duration, run nothing")
    opts = parser.parse_args()
    if opts.repeats is None:
        opts.repeats = 3 if opts.quick else 5
    if opts.repeats < 1:
        parser.error("--repeats must be >= 1")
    if opts.synthetic and not all(x.isdigit() and 2 <= int(x) <= 256
                                  for x in opts.synthetic.split(",")):
        parser.error("--synthetic takes integers in 2..256")
    if opts.views and any(v not in VIEW for v in opts.views.split(",")):
        parser.error("--views takes V1,V2,V3,V4")
    if opts.datasets:
        bad = [x for x in opts.datasets.split(",") if x not in ("bf", "cc", "op", "spx")]
        if bad:
            parser.error("unknown dataset(s) %s (choose from bf,cc,op,spx)" % ",".join(bad))
    workdir = opts.workdir or os.path.join(opts.build, "bench-quick" if opts.quick else "bench")
    results_path = opts.results or (os.path.join(workdir, "RESULTS.md") if opts.quick else
                                    os.path.join(bl.HERE, "RESULTS.md"))
    out_dir = os.path.dirname(os.path.abspath(results_path))
    cores = os.cpu_count() or 1

    plan, cfg = build_plan(opts, cores)
    est = sum(plan.jobs[t].estimate(cores) for t in plan.order)
    sections = {}
    for t in plan.order:
        j = plan.jobs[t]
        key = "VTK" if j.method.startswith("vtk") else ("large" if dataset(j.ds)["cells"] > 1e6
                                                        else "small")
        sections[key] = sections.get(key, 0.0) + j.estimate(cores)
    print("tetspan_bench: %d runs, estimated %.0f min on the 2-core development machine (%s); "
          "report -> %s" % (len(plan.order), est / 60.0, ", ".join(
              "%s %.0f min" % (k, v / 60.0) for k, v in sorted(sections.items())), results_path),
          flush=True)
    if opts.estimate:
        return 0
    if not opts.no_vtk and not os.environ.get("DISPLAY"):
        sys.exit("VTK's mappers need an X display: run under xvfb-run -a -s \"-screen 0 "
                 "1280x1024x24\" (or pass --no-vtk)")

    runner = bl.Runner(opts.build, workdir, resume=opts.resume)
    info = bl.machine_info(runner)
    load0 = os.getloadavg()[0]
    started = time.time()
    results = run_plan(plan, cfg, runner, cores)
    elapsed = time.time() - started
    R = Results(results, cfg, runner)
    os.makedirs(out_dir, exist_ok=True)
    cfg["csv"] = os.path.join(out_dir, "bench-runs.csv")
    write_csv(R, cfg["csv"])
    write_report(R, cfg, info, opts, elapsed, (load0, os.getloadavg()[0]), out_dir, results_path,
                 opts.keep_from)
    plot(R, cfg, out_dir)
    print("tetspan_bench: %.0f s (estimated %.0f s); wrote %s, %s, %s" % (
        elapsed, est, results_path, os.path.join(out_dir, "speed-vs-error.png"),
        os.path.join(out_dir, "scaling.png")))
    return 0


if __name__ == "__main__":
    sys.exit(main())
