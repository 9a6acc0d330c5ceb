#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Time ratios of two renderers on the same scene, measured in interleaved rounds.

On a shared machine whose speed drifts by 2x within minutes, two medians taken minutes apart do
not compare. Here every round runs both renderers of a pair back to back (A B, then B A in the
next round, so that a steady drift cancels), the ratio is taken within each round, and the
report gives the median and the range of the per-round ratios next to the pairs' targets. A pair
of two TetSpan core algorithms runs in one process per round, frame by frame (tetspan-render
--interleave: A B, B A, ...), and its round's ratio is the median of the per-frame ratios: the
load changes within a second here, so frames seconds apart, in separate processes, still differ
by up to 30%; a VTK mapper's pair runs as two processes.

  bunyk      VTK Bunyk (default integrator) / Koyamada MidPoint     target: at least 8
  bunyk-lin  VTK Bunyk (linear integrator) / Koyamada Exact         target: at least 15
  mc         Melting Cells / Koyamada, MidPoint                     target: at most 0.5 at 900²,
                                                                    averaged over the views
  mc-full    the same, Melting Cells redoing its visibility         for reference (no target)
             preprocessing every frame (--mc-no-cache)
  bunyk-fastest      VTK Bunyk (default) / Auto MidPoint,           target: at least 20
                     both with a turning camera (--orbit 1)
  bunyk-lin-fastest  VTK Bunyk (linear) / Auto Exact, --orbit 1     target: at least 60
  threads    Koyamada MidPoint, one thread / all cores, --orbit 1   target: at least 1.85
  threads-mc Melting Cells MidPoint, the same                       target: at least 1.85
(Auto picks the fastest TetSpan path for the scene; the report names what it used. A process
has one thread count, so the thread pairs run two processes a round, as the VTK pairs do.)

Usage (VTK's mappers need an X display, e.g. under xvfb-run):
  tetspan_ratios.py [--pairs bunyk,bunyk-lin,...] [--datasets bf,cc,op] [--sizes 600,900]
                    [--views V1,V2] [--rounds 5] [--repeat 3] [--results FILE.md]
--sizes and --views replace each pair's own scenes (600x600 V1 for the Bunyk and thread pairs,
900x900 V1-V4 for Melting Cells). The default pairs are the Bunyk and thread ones
(RESULTS-ratios.md); RESULTS-ratios-mc.md is
`--pairs mc,mc-full --results Testing/Benchmarks/RESULTS-ratios-mc.md`.
"""
import argparse
import os
import statistics
import sys
import time

import benchlib as bl
import tetspan_bench as tb

# name: (numerator (method, sampling), denominator (method, sampling), target, "min"/"max",
# the pair's own image size and views)
PAIRS = {
    "bunyk": (("vtk-bunyk", "midpoint"), ("koyamada", "midpoint"), 8.0, "min", "600", "V1"),
    "bunyk-lin": (("vtk-bunyk-linear", "exact"), ("koyamada", "exact"), 15.0, "min", "600", "V1"),
    "mc": (("mc", "midpoint"), ("koyamada", "midpoint"), 0.5, "max", "900", "V1,V2,V3,V4"),
    "mc-full": (("mc", "midpoint"), ("koyamada", "midpoint"), None, "max", "900", "V1,V2,V3,V4"),
    "bunyk-fastest": (("vtk-bunyk", "midpoint"), ("auto", "midpoint"), 20.0, "min", "600", "V1"),
    "bunyk-lin-fastest": (("vtk-bunyk-linear", "exact"), ("auto", "exact"), 60.0, "min", "600",
                          "V1"),
    "threads": (("koyamada", "midpoint"), ("koyamada", "midpoint"), 1.85, "min", "600", "V1"),
    "threads-mc": (("mc", "midpoint"), ("mc", "midpoint"), 1.85, "min", "600", "V1"),
}
# Further tetspan-render options of the numerator's and the denominator's runs.
EXTRA = {"mc-full": (("--mc-no-cache",), ()),
         "bunyk-fastest": (("--orbit", "1"), ("--orbit", "1")),
         "bunyk-lin-fastest": (("--orbit", "1"), ("--orbit", "1")),
         "threads": (("--threads", "1", "--orbit", "1"), ("--orbit", "1")),
         "threads-mc": (("--threads", "1", "--orbit", "1"), ("--orbit", "1"))}
# Pairs of core algorithms that still run as two processes a round (a thread count each).
SEPARATE = {"threads", "threads-mc"}
LABEL = {
    "bunyk": "VTK Bunyk default / Koyamada MidPoint",
    "bunyk-lin": "VTK Bunyk linear / Koyamada Exact",
    "mc": "Melting Cells / Koyamada (MidPoint)",
    "mc-full": "Melting Cells full frames / Koyamada (MidPoint)",
    "bunyk-fastest": "VTK Bunyk default / Auto MidPoint, turning camera",
    "bunyk-lin-fastest": "VTK Bunyk linear / Auto Exact, turning camera",
    "threads": "Koyamada MidPoint, one thread / all cores, turning camera",
    "threads-mc": "Melting Cells MidPoint, one thread / all cores, turning camera",
}


def run(runner, ds, size, view, method, sampling, repeat, tag, extra=()):
    """Median and min of the timed frames of one run (after one warm-up frame, or Auto's trial
    frames: tetspan_bench.Job), and the algorithm the core used for the last."""
    job = tb.Job(ds, size, view, method, sampling=sampling, repeat=repeat + 1, extra=extra)
    stats = runner.render(tag, job.args({}))
    t = bl.timing(stats, job.warmup)
    return t["median"], t["min"], stats.get("algorithm_used", method)


def run_interleaved(runner, ds, size, view, a, b, sampling, repeat, tag, extra=()):
    """Core algorithms a and b frame by frame in one process (the first pair is the warm-up):
    the median of the per-frame ratios a / b, the ratio of the minima, and both medians."""
    job = tb.Job(ds, size, view, a, sampling=sampling, repeat=repeat + 1,
                 extra=("--interleave", b) + tuple(extra))
    stats = runner.render(tag, job.args({}))
    ta, tb_ = stats["times"][1:], stats["interleave"]["times"][1:]
    ratios = [x / y for x, y in zip(ta, tb_)]
    return (statistics.median(ratios), min(ta) / min(tb_), statistics.median(ta),
            statistics.median(tb_))


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--pairs",
                   default="bunyk,bunyk-lin,bunyk-fastest,bunyk-lin-fastest,threads,threads-mc")
    p.add_argument("--datasets", default="bf,cc,op")
    p.add_argument("--sizes", default=None)
    p.add_argument("--views", default=None)
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--repeat", type=int, default=3, help="timed renders per run (plus a warm-up)")
    p.add_argument("--build", default=os.path.join(bl.ROOT, "build"))
    p.add_argument("--workdir", default=None)
    p.add_argument("--results", default=os.path.join(bl.HERE, "RESULTS-ratios.md"))
    p.add_argument("--resume", action="store_true",
                   help="reuse the runs already in the workdir (same commands): rewrite the report")
    o = p.parse_args()
    pairs = o.pairs.split(",")
    for name in pairs:
        if name not in PAIRS:
            sys.exit("unknown pair %s (known: %s)" % (name, ", ".join(PAIRS)))
    datasets = o.datasets.split(",")
    workdir = o.workdir or os.path.join(o.build, "bench-ratios")
    runner = bl.Runner(o.build, workdir, resume=o.resume)
    started = time.strftime("%Y-%m-%d %H:%M")
    load0 = os.getloadavg()[0]
    t0 = time.time()
    rows = []
    for name in pairs:
        (na, sa), (nb, sb), target, kind, own_sizes, own_views = PAIRS[name]
        interleaved = (not na.startswith("vtk") and not nb.startswith("vtk") and sa == sb and
                       name not in SEPARATE)
        extra, extra_b = EXTRA.get(name, ((), ()))
        if extra_b and interleaved:
            sys.exit("pair %s: an interleaved pair's options are the numerator's" % name)
        used = set()  # the algorithms the core reports for the denominator (Auto's choice)
        sizes = [bl.parse_size(x) for x in (o.sizes or own_sizes).split(",")]
        views = (o.views or own_views).split(",")
        for ds in datasets:
            for size in sizes:
                ratios, min_ratios, times_a, times_b = [], [], [], []
                for view in views:
                    per_view, per_view_min = [], []
                    for r in range(o.rounds):
                        if interleaved:
                            tag = "%s_%s_%s_%s%s_%s_%s_r%d" % (
                                ds, bl.size_text(size), view, na, "".join(extra), nb, sa, r)
                            ratio, ratio_min, ma, mb = run_interleaved(
                                runner, ds, size, view, na, nb, sa, o.repeat, tag, extra)
                            per_view.append(ratio)
                            per_view_min.append(ratio_min)
                            times_a.append(ma)
                            times_b.append(mb)
                            print("%s %s %s %s round %d: %.3f (mins %.3f)" % (
                                name, ds, bl.size_text(size), view, r + 1, ratio, ratio_min),
                                flush=True)
                            continue
                        order = [(0, na, sa, times_a, extra), (1, nb, sb, times_b, extra_b)]
                        if r % 2:
                            order.reverse()
                        got = {}
                        for side, method, sampling, sink, options in order:
                            tag = "%s_%s_%s_%s_%s%s_r%d" % (
                                ds, bl.size_text(size), view, method, sampling,
                                "".join(x.lstrip("-") for x in options), r)
                            got[side] = run(runner, ds, size, view, method, sampling,
                                            o.repeat, tag, options)
                            sink.append(got[side][0])
                        used.add(got[1][2])
                        per_view.append(got[0][0] / got[1][0])
                        per_view_min.append(got[0][1] / got[1][1])
                        print("%s %s %s %s round %d: %.3f (mins %.3f)" % (
                            name, ds, bl.size_text(size), view, r + 1, per_view[-1],
                            per_view_min[-1]), flush=True)
                    ratios.append(per_view)
                    min_ratios.append(per_view_min)
                # Averaged over the views: the mean of each view's median ratio.
                view_medians = [statistics.median(v) for v in ratios]
                flat = [x for v in ratios for x in v]
                mean = statistics.mean(view_medians)
                mean_min = statistics.mean(statistics.median(v) for v in min_ratios)
                met = None if target is None else (
                    mean >= target if kind == "min" else mean <= target)
                label = LABEL[name] + (" (Auto used %s)" % ", ".join(sorted(used))
                                       if nb == "auto" else "")
                rows.append([label, tb.dataset(ds)["label"], bl.size_label(size),
                             ",".join(views), "%.2f" % mean,
                             "%.2f-%.2f" % (min(flat), max(flat)), "%.2f" % mean_min,
                             " ".join("%.2f" % m for m in view_medians),
                             bl.ms(statistics.median(times_a)), bl.ms(statistics.median(times_b)),
                             "-" if target is None else
                             ("%s %g" % ("≥" if kind == "min" else "≤", target)),
                             "-" if met is None else ("yes" if met else "no")])
    info = bl.machine_info(runner)
    header = ["ratio", "dataset", "image", "views", "ratio (mean of the views' medians)",
              "per-round range", "same from each run's fastest frame", "median per view",
              "numerator ms (median)", "denominator ms (median)", "target", "met"]
    lines = ["# TetSpan: time ratios in interleaved rounds", "",
             "- Machine: %s; %d logical CPUs; %s" % (info["cpu"], info["cpus"], info["os"]),
             "- Commit: %s" % info["commit"],
             "- Software: %s" % info["software"],
             ("- Report rewritten by `tetspan_ratios.py %s` at %s from the runs kept in the "
              "work folder (their times are those of the invocation that made them)." % (
                  " ".join(sys.argv[1:]), started)) if o.resume else
             ("- Run: `tetspan_ratios.py %s`, %s, %.0f min; load average (1 min) %.2f before, "
              "%.2f after." % (" ".join(sys.argv[1:]), started, (time.time() - t0) / 60, load0,
                               os.getloadavg()[0])),
             "- Method: a pair with a VTK mapper runs both renderers of a round as separate "
             "processes back to back (the order alternates between rounds), each with one "
             "warm-up and %d timed frames, and the round's ratio is that of the two medians; a "
             "pair of two TetSpan core algorithms runs one process per round that renders them "
             "frame by frame (tetspan-render --interleave, the order alternating, one warm-up "
             "pair and %d timed pairs), and the round's ratio is the median of the per-frame "
             "ratios. The column from the fastest frames divides the two minima instead (noise "
             "only ever adds time). A view's figure is the median over the rounds, and views "
             "are averaged. All cores, parallel projection, early termination 0.99, "
             "tetspan-render's default transfer function; \"met\" judges the medians. "
             "Melting Cells' timed frames reuse the visibility preprocessing its warm-up frame "
             "built (face orientations, Screen, tiles, dependencies), as frames of an unchanged "
             "view do (a transfer-function edit, a still camera); the mc-full pair "
             "(--mc-no-cache) redoes it every frame, as a new view (a rotating camera) does. "
             "The turning-camera pairs (--orbit 1) turn the camera by one degree before "
             "every frame, for both renderers, so that nothing view-dependent is reused; Auto's "
             "runs time the frames after its %d trial frames, those rendered with its choice. "
             "The thread pairs run the same renderer with one thread and with all cores, two "
             "processes a round as for a VTK mapper."
             % (o.repeat, o.repeat, tb.AUTO_TRIAL_FRAMES), ""]
    lines += bl.table(header, rows)
    text = "\n".join(lines) + "\n"
    with open(o.results, "w") as f:
        f.write(text)
    print(text)


if __name__ == "__main__":
    main()
