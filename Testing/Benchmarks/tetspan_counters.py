#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Where a frame's time goes: instructions, cache misses, mispredicted branches and cycles per
ray-cell intersection, for every algorithm and sampling mode.

    Testing/Benchmarks/tetspan_counters.py [--build BUILD] [--baseline OTHER/bin/tetspan-render]
        [--datasets bf,op] [--size 600] [--out FILE]

For each dataset (view V1, the camera turned by 1 degree about the view up before each frame:
tetspan-render --orbit 1, so nothing view-dependent is reused) and each algorithm x sampling:
- cycles per intersection, measured: one thread, fastest of 5 frames, times the clock rate that
  /proc/cpuinfo reports, over the frame's intersections;
- instructions, level-1 data misses, last-level data misses and mispredicted branches per
  intersection, from valgrind's cachegrind (its simulated caches and branch predictor, one
  thread): a run of two frames minus a run of one, so that loading and the mesh build are left
  out. Cachegrind models a cache of this machine's sizes, not its timing; read the misses as
  traffic, the cycles as the measured cost.
With --baseline, every case is also run with that binary (an older build) and the table gives
its figures in brackets, so that a change shows where its time went. The cachegrind runs go two
at a time (one per core), after all timed runs. Writes Testing/Benchmarks/RESULTS-counters.md.

Cachegrind does not execute AVX-512 (the CPU check fails under it): Melting Cells' rows run its
four-lane AVX2 steps (--mc-avx2) for both the counts and the cycles, so that they describe the
same code; where the CPU has AVX-512, one more row gives the eight-lane steps' cycles alone.
"""
import argparse
import functools
import json
import os
import re
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
from tetspan_ab import DATA, DATASETS  # noqa: E402

# --algorithm key: the algorithm_used it reports when it does not fall back to another.
ALGORITHMS = {"koyamada": "Koyamada", "sbrc": "SBRC", "hsbrc-ea": "HSBRC_EA",
              "hsbrc-bba": "HSBRC_BBA", "mc": "MeltingCells"}
# The eight-lane Melting Cells row (timed only): its key and label.
WIDE = "mc-avx512"
WIDE_LABEL = "mc, eight AVX-512 lanes (cycles only)"
SAMPLINGS = ["midpoint", "exact"]
EVENTS = {"I": "I\\s+refs", "D1": "D1\\s+misses", "LLd": "LLd\\s+misses",
          "Mis": "Mispredicts"}


@functools.lru_cache(maxsize=None)
def has_option(binary, option):
    """Whether the binary's --help names option (asked once per binary and option)."""
    help_text = subprocess.run([binary, "--help"], stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True).stdout
    return option in help_text


def cpu_has_avx512():
    with open("/proc/cpuinfo") as f:
        flags = next((line.split(":")[1].split() for line in f if line.startswith("flags")), [])
    return all(f in flags for f in ("avx512f", "avx512dq", "avx512vl", "avx512bw"))


def command(binary, args, dataset, algorithm, sampling, threads, repeat, stats=None):
    cmd = [binary] + [os.path.join(DATA, a) if a.endswith(".bin") else a
                           for a in DATASETS[dataset][1]]
    if algorithm == WIDE:
        algorithm = "mc"
    elif algorithm == "mc" and has_option(binary, "--mc-avx2"):
        cmd.append("--mc-avx2")  # what cachegrind runs (a build before it had AVX2 only)
    cmd += ["--algorithm", algorithm, "--sampling", sampling, "--size",
            "%dx%d" % (args.size, args.size), "--view", "0,0,0", "--orbit", "1", "--threads",
            str(threads), "--repeat", str(repeat)]
    return cmd + (["--stats", stats] if stats else [])


def timed(binary, args, dataset, algorithm, sampling, work):
    """Fastest of 5 one-thread frames and that frame's intersections (the last frame's)."""
    stats = os.path.join(work, "stats.json")
    subprocess.run(command(binary, args, dataset, algorithm, sampling, 1, 5, stats), check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(stats) as f:
        report = json.load(f)
    return {"seconds": report["min"], "intersections": report["statistics"]["Intersections"],
            "used": report["algorithm_used"]}


def counted(binary, args, dataset, algorithm, sampling):
    """Cachegrind's events of one frame: two frames' run minus one frame's."""
    totals = []
    for repeat in (1, 2):
        cmd = ["valgrind", "--tool=cachegrind", "--cache-sim=yes", "--branch-sim=yes",
               "--cachegrind-out-file=/dev/null"] + command(binary, args, dataset, algorithm,
                                                           sampling, 1, repeat)
        r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                           check=True)
        events = {}
        for key, label in EVENTS.items():
            m = re.search(r"%s:\s+([\d,]+)" % label, r.stderr)
            events[key] = int(m.group(1).replace(",", "")) if m else 0
        totals.append(events)
    return {k: totals[1][k] - totals[0][k] for k in EVENTS}


def clock_hz():
    with open("/proc/cpuinfo") as f:
        mhz = [float(line.split(":")[1]) for line in f if line.startswith("cpu MHz")]
    return 1e6 * max(mhz) if mhz else 0.0


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", default=os.path.join(ROOT, "build"))
    p.add_argument("--baseline", default="", help="another tetspan-render, shown in brackets")
    p.add_argument("--baseline-label", default="", help="what the report calls it (a commit)")
    p.add_argument("--datasets", default="bf")
    p.add_argument("--size", type=int, default=600)
    p.add_argument("--out", default=os.path.join(HERE, "RESULTS-counters.md"))
    args = p.parse_args()
    args.render = os.path.join(args.build, "bin", "tetspan-render")
    import benchlib as bl
    datasets = args.datasets.split(",")
    binaries = [args.render] + ([os.path.abspath(args.baseline)] if args.baseline else [])
    cases = [(b, d, a, s) for d in datasets for s in SAMPLINGS for a in ALGORITHMS
             for b in binaries]
    wide = cpu_has_avx512() and has_option(args.render, "--mc-avx2")
    wide_cases = [(args.render, d, WIDE, s) for d in datasets for s in SAMPLINGS] if wide else []
    work = tempfile.mkdtemp(prefix="tetspan-counters-")
    times = {}
    for case in cases + wide_cases:  # each baseline run right after its own: the machine drifts
        print("timing %s %s %s %s" % case, flush=True)
        times[case] = timed(case[0], args, *case[1:], work)
    with ThreadPoolExecutor(max_workers=max(1, min(2, os.cpu_count() or 1))) as pool:
        events = dict(zip(cases, pool.map(lambda c: counted(c[0], args, *c[1:]), cases)))
    hz = clock_hz()

    info = bl.machine_info(args.render)
    lines = ["# Where a frame's time goes: counters per ray-cell intersection", "",
             "Generated by `Testing/Benchmarks/tetspan_counters.py` on commit %s: %s (%d logical "
             "CPUs, %s cores, %.0f GB, %.0f MHz), %s; %s." % (
                 info["commit"], info["cpu"], info["cpus"], info["cores"],
                 info["memory_gb"] or 0, hz / 1e6, info["os"], info["software"]), "",
             "tetspan-render, %dx%d, view V1 turned by 1 degree before each frame (`--orbit 1`), "
             "one thread, the tool's 3-node transfer function. Cycles: the fastest of 5 frames "
             "times the clock rate, over the frame's intersections I. Instructions, level-1 "
             "and last-level data misses and mispredicted branches: valgrind cachegrind's "
             "counts for one frame (a two-frame run minus a one-frame run), over I. "
             "Cachegrind simulates caches of this machine's sizes and a simple branch "
             "predictor: read its misses as traffic, the cycles as the measured cost. "
             "Cachegrind does not execute AVX-512: the mc rows are Melting Cells' four-lane "
             "AVX2 steps (`--mc-avx2`), counted and timed%s." % (
                 args.size, args.size,
                 "; the row after them times its eight-lane AVX-512 steps, the default on this "
                 "CPU (no counts)" if wide else ""), ""]
    if args.baseline:
        lines += ["Figures in brackets: the same runs of %s, each timed right after this "
                  "build's." % (args.baseline_label or "`%s`" % args.baseline), ""]

    def figures(binary, dataset, algorithm, sampling):
        t, e = times[(binary, dataset, algorithm, sampling)], events[(binary, dataset, algorithm,
                                                                      sampling)]
        n = float(t["intersections"]) or 1.0
        return {"ms": t["seconds"] * 1e3, "cycles": t["seconds"] * hz / n, "I": e["I"] / n,
                "D1": e["D1"] / n, "LLd": e["LLd"] / n, "Mis": e["Mis"] / n,
                "used": t["used"], "intersections": t["intersections"]}

    formats = {"ms": "%.1f", "cycles": "%.0f", "I": "%.0f", "D1": "%.2f", "LLd": "%.3f",
               "Mis": "%.2f"}
    for dataset in datasets:
        lines += ["## %s" % DATASETS[dataset][0], ""]
        rows = []
        for sampling in SAMPLINGS:
            for algorithm in ALGORITHMS:
                now = figures(args.render, dataset, algorithm, sampling)
                old = (figures(binaries[1], dataset, algorithm, sampling) if args.baseline
                       else None)
                label = algorithm if now["used"] == ALGORITHMS[algorithm] else "%s (ran %s)" % (
                    algorithm, now["used"])
                rows.append([label, sampling, "{:,}".format(now["intersections"])] + [
                    formats[k] % now[k] + (" (%s)" % (formats[k] % old[k]) if old else "")
                    for k in ("ms", "cycles", "I", "D1", "LLd", "Mis")])
            if (args.render, dataset, WIDE, sampling) in times:
                t = times[(args.render, dataset, WIDE, sampling)]
                n = float(t["intersections"]) or 1.0
                rows.append([WIDE_LABEL, sampling, "{:,}".format(t["intersections"]),
                             formats["ms"] % (t["seconds"] * 1e3),
                             formats["cycles"] % (t["seconds"] * hz / n)] + ["-"] * 4)
        lines += bl.table(["algorithm", "sampling", "intersections I", "frame (ms, 1 thread)",
                           "cycles / I", "instructions / I", "L1 data misses / I",
                           "last-level data misses / I", "mispredicted branches / I"], rows)
        lines.append("")
    with open(args.out, "w") as f:
        f.write("\n".join(lines))
    print("wrote " + args.out)


if __name__ == "__main__":
    main()
