#!/usr/bin/env python3
"""Scaling of TetSpan's Koyamada renderer: time against threads (1, 2, ... all cores), against
pixels (300x300 -> 1920x1080) and against cells (the three NASA datasets), with the fitted
exponent of time ~ size^k. MidPoint sampling, view V1, median of the timed repeats after a
warm-up. Writes Testing/Benchmarks/RESULTS-scaling.md. Asserts nothing.

    /usr/bin/python3 Testing/Benchmarks/bench_scaling.py [--build build]
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
DATA = os.path.join(ROOT, "Testing", "Data")
BF = ["--xyz", os.path.join(DATA, "bluntfinxyz.bin"), "--q", os.path.join(DATA, "bluntfinq.bin")]
DATASETS = [
    ("Blunt Fin", BF),
    ("Combustor", ["--xyz", os.path.join(DATA, "combxyz.bin"), "--q", os.path.join(DATA, "combq.bin")]),
    ("LOX Post", ["--xyz", os.path.join(DATA, "postxyz.bin"), "--q", os.path.join(DATA, "postq.bin"),
                  "--iblanking", "--scalar", "StagnationEnergy"]),
]


def render(bin_dir, scene, size, threads=0, repeat=6):
    with tempfile.TemporaryDirectory() as tmp:
        stats = os.path.join(tmp, "s.json")
        subprocess.run([os.path.join(bin_dir, "tetspan-render")] + scene +
                       ["--size", size, "--threads", str(threads), "--repeat", str(repeat),
                        "--sampling", "midpoint", "--stats", stats,
                        "--out", os.path.join(tmp, "i.png")], check=True, capture_output=True)
        with open(stats) as f:
            s = json.load(f)
    return statistics.median(s["times"][1:]), s


def fit(xs, ys):
    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    mx, my = statistics.mean(lx), statistics.mean(ly)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sum((a - mx) ** 2 for a in lx)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--out", default=os.path.join(HERE, "RESULTS-scaling.md"))
    opts = parser.parse_args()
    bin_dir = os.path.join(opts.build, "bin")
    cores = os.cpu_count() or 1
    out = ["# Scaling of Koyamada's renderer (TetSpan core)\n",
           "Machine: %d CPUs (lscpu: see RESULTS.md); load average %.1f at the start. MidPoint, "
           "view (0,0,0), median of 5 renders after a warm-up.\n" % (cores, os.getloadavg()[0])]

    out.append("## Threads (Blunt Fin, 600x600)\n")
    out.append("| threads | time (ms) | speed-up |")
    out.append("|---|---|---|")
    base = None
    for t in sorted(set([1, 2, cores])):
        tm, _ = render(bin_dir, BF, "600x600", threads=t)
        base = base or tm
        out.append("| %d | %.1f | %.2f |" % (t, 1e3 * tm, base / tm))
        print("threads", t, tm, flush=True)
    out.append("")

    out.append("## Pixels (Blunt Fin, all cores)\n")
    out.append("| image | pixels | rays (P) | intersections (I) | time (ms) | ns per intersection and core |")
    out.append("|---|---|---|---|---|---|")
    pix, times = [], []
    for size in ["300x300", "600x600", "900x900", "1920x1080"]:
        tm, s = render(bin_dir, BF, size)
        w, h = (int(v) for v in size.split("x"))
        st = s["statistics"]
        pix.append(w * h)
        times.append(tm)
        out.append("| %s | %d | %d | %d | %.1f | %.1f |" % (
            size, w * h, st["Pixels"], st["Intersections"], 1e3 * tm,
            1e9 * tm * cores / max(1, st["Intersections"])))
        print(size, tm, flush=True)
    out.append("\nFitted exponent: time ~ pixels^%.2f.\n" % fit(pix, times))

    out.append("## Cells (600x600, all cores)\n")
    out.append("| dataset | cells | intersections (I) | time (ms) |")
    out.append("|---|---|---|---|")
    cells, times = [], []
    for name, scene in DATASETS:
        tm, s = render(bin_dir, scene, "600x600")
        cells.append(s["mesh"]["C"])
        times.append(tm)
        out.append("| %s | %d | %d | %.1f |" % (name, s["mesh"]["C"], s["statistics"]["Intersections"],
                                              1e3 * tm))
        print(name, tm, flush=True)
    out.append("\nFitted exponent: time ~ cells^%.2f (three meshes of different shape: the time "
               "follows the intersections I, not C).\n" % fit(cells, times))
    out.append("Not measured yet: the 1.5M-tet refined Blunt Fin and a 20M-tet synthetic mesh.\n")
    with open(opts.out, "w") as f:
        f.write("\n".join(out) + "\n")
    print("wrote", opts.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
