#!/usr/bin/env python3
"""Speed against error, from the last run of bench_koyamada.py (its images and JSON statistics in
build/bench-koyamada): one marker per method (TetSpan Koyamada MidPoint / Exact, VTK Bunyk
default / linear), median render time against RMSE to the double-precision exact reference, for
Blunt Fin and LOX Post at 600x600 (and the other sizes/datasets as fainter markers). Writes
Testing/Benchmarks/speed-vs-error.png with matplotlib.

    /usr/bin/python3 Testing/Benchmarks/plot_speed_error.py [--build build]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
METHODS = [("koyamada-midpoint", "TetSpan Koyamada MidPoint", "o"),
           ("koyamada-exact", "TetSpan Koyamada Exact", "s"),
           ("vtk-bunyk", "VTK Bunyk (default integrator)", "^"),
           ("vtk-bunyk-linear", "VTK Bunyk (linear integrator)", "v")]
DATASETS = [("bluntfin", "Blunt Fin"), ("comb", "Combustor"), ("post", "LOX Post")]


def rmse(bin_dir, a, b):
    out = subprocess.run([os.path.join(bin_dir, "tetspan-compare"), "--json", a, b],
                         capture_output=True, text=True, check=True).stdout
    return json.loads(out)["rmse"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--out", default=os.path.join(HERE, "speed-vs-error.png"))
    opts = parser.parse_args()
    work = os.path.join(opts.build, "bench-koyamada")
    bin_dir = os.path.join(opts.build, "bin")
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True)
    for ax, (tag, name) in zip(axes, [DATASETS[0], DATASETS[2]]):
        for size in (300, 600, 900):
            for method, label, marker in METHODS:
                stats = os.path.join(work, "%s_%d_%s.json" % (tag, size, method))
                ext = "exr" if method.startswith("koyamada") else "png"
                image = os.path.join(work, "%s_%d_%s.%s" % (tag, size, method, ext))
                ref = os.path.join(work, "%s_%d_reference_%s.exr"
                                   % (tag, size, "corner" if method.startswith("vtk") else "centre"))
                if not (os.path.exists(stats) and os.path.exists(image) and os.path.exists(ref)):
                    continue
                with open(stats) as f:
                    times = json.load(f)["times"][1:]
                t = statistics.median(times)
                e = max(rmse(bin_dir, image, ref), 1e-7)  # exact-vs-exact is 0: draw at the floor
                main_size = size == 600
                ax.scatter([t], [e], marker=marker, s=70 if main_size else 25,
                           alpha=1.0 if main_size else 0.35, color="C%d" % METHODS.index(
                               (method, label, marker)), label=label if main_size else None)
                if main_size:
                    ax.annotate("%d²" % size, (t, e), textcoords="offset points", xytext=(5, 4),
                                fontsize=7)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title("%s (large markers: 600x600; small: 300, 900)" % name, fontsize=9)
        ax.set_xlabel("median render time (s), 2-core machine")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("RMSE vs. double-precision exact reference")
    axes[0].legend(fontsize=8, loc="best")
    fig.suptitle("Speed against error (bench_koyamada.py run; lower left is better)")
    fig.tight_layout()
    fig.savefig(opts.out, dpi=110)
    print("wrote", opts.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
