#!/usr/bin/env python3
"""TetSpan's algorithms side by side, in the layout of the thesis's Tables 4.3-4.8.

For Blunt Fin, Combustor and LOX Post at 300x300, 600x600 and 900x900 and views
V1..V4 = (0,0,0), (0,90,0), (90,0,0), (45,45,45), renders with Koyamada, SBRC, H-SBRC (EA, BBA),
Melting Cells and Auto in one run (MidPoint sampling, early termination 0.99), the median of
the timed repeats after one warm-up, and prints/writes:
  - times normalized to Koyamada per view and averaged over the views (Tables 4.7-4.8),
  - the counters P, R, I, cells activated, spans created, H-SBRC's schema split (Tables 4.3-4.6),
  - the memory overhead beyond the core mesh (Table 4.2's layout),
next to the thesis's own normalized figures where it has them. Asserts nothing about speed.

    /usr/bin/python3 Testing/Benchmarks/bench_algorithms.py [--quick] [--build build]
"""
import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
DATA = os.path.join(ROOT, "Testing", "Data")

DATASETS = [
    ("Blunt Fin", ["--xyz", "bluntfinxyz.bin", "--q", "bluntfinq.bin"]),
    ("Combustor", ["--xyz", "combxyz.bin", "--q", "combq.bin"]),
    # Density is constant in this copy of the post: render its stagnation energy, blanked.
    ("LOX Post", ["--xyz", "postxyz.bin", "--q", "postq.bin", "--iblanking",
                  "--scalar", "StagnationEnergy"]),
]
LARGE = [("Blunt Fin x2 (1.5M tets)", ["--xyz", "bluntfinxyz.bin", "--q", "bluntfinq.bin",
                                       "--refine", "2"])]
VIEWS = [("V1", "0,0,0"), ("V2", "0,90,0"), ("V3", "90,0,0"), ("V4", "45,45,45")]
ALGORITHMS = ["koyamada", "sbrc", "hsbrc-ea", "hsbrc-bba", "mc", "auto"]
# Thesis Table 4.7/4.8 (times normalized to Koyamada, averaged over the views), where given.
THESIS = {("sbrc", 600): "0.60-0.62", ("hsbrc-ea", 600): "0.60-0.62",
          ("hsbrc-bba", 600): "0.60-0.62", ("sbrc", 900): "0.51-0.53",
          ("hsbrc-ea", 900): "0.51-0.53", ("hsbrc-bba", 900): "0.51-0.53"}


def data_args(args):
    out = []
    for a in args:
        out.append(os.path.join(DATA, a) if a.endswith(".bin") else a)
    return out


def render(bin_dir, scene, algorithm, size, view, repeat, extra=()):
    with tempfile.TemporaryDirectory() as tmp:
        stats = os.path.join(tmp, "s.json")
        cmd = [os.path.join(bin_dir, "tetspan-render")] + scene + [
            "--algorithm", algorithm, "--size", size if isinstance(size, str) else "%dx%d" % (size, size),
            "--view", view,
            "--sampling", "midpoint", "--repeat", str(repeat), "--stats", stats,
            "--out", os.path.join(tmp, "i.png")] + list(extra)
        subprocess.run(cmd, check=True, capture_output=True, text=True)
        with open(stats) as f:
            return json.load(f)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--quick", action="store_true", help="Blunt Fin at 300x300 only")
    parser.add_argument("--large", action="store_true",
                        help="the 1.5M-tet refined Blunt Fin at 600x600 and 1920x1080, and the "
                             "Blunt Fin at 1920x1080 (writes RESULTS-algorithms-large.md)")
    parser.add_argument("--out", default=os.path.join(HERE, "RESULTS-algorithms.md"))
    opts = parser.parse_args()
    bin_dir = os.path.join(opts.build, "bin")
    datasets = DATASETS[:1] if opts.quick else DATASETS
    sizes = [300] if opts.quick else [300, 600, 900]
    if opts.large:
        datasets = [DATASETS[0]] + LARGE
        sizes = ["1920x1080", 600]
        if opts.out == os.path.join(HERE, "RESULTS-algorithms.md"):
            opts.out = os.path.join(HERE, "RESULTS-algorithms-large.md")
    repeat = 3 if opts.quick else 4  # the first is the warm-up
    started = time.time()
    load0 = os.getloadavg()[0]
    rows = []
    for name, args in datasets:
        scene = data_args(args)
        for size in sizes:
            for vname, view in VIEWS:
                row = {"dataset": name, "size": size, "view": vname, "alg": {}}
                for alg in ALGORITHMS:
                    s = render(bin_dir, scene, alg, size, view, repeat)
                    times = s["times"][1:]
                    st = s["statistics"]
                    row["alg"][alg] = {"median": statistics.median(times), "min": min(times),
                                       "stats": st}
                k = row["alg"]["koyamada"]["median"]
                print("%-10s %9s %s  Koyamada %7.1f ms  " % (name, size, vname, 1e3 * k) +
                      "  ".join("%s %.2f" % (a, row["alg"][a]["median"] / k)
                                for a in ALGORITHMS[1:]), flush=True)
                rows.append(row)
    elapsed = time.time() - started
    write_report(opts, rows, sizes, datasets, elapsed, load0, os.getloadavg()[0], bin_dir)


def machine(bin_dir):
    model = "unknown"
    try:
        for line in subprocess.run(["lscpu"], capture_output=True, text=True).stdout.splitlines():
            if line.startswith("Model name"):
                model = line.split(":", 1)[1].strip()
    except OSError:
        pass
    version = subprocess.run([os.path.join(bin_dir, "tetspan-render"), "--version"],
                             capture_output=True, text=True).stdout.strip()
    return model, os.cpu_count(), version


def write_report(opts, rows, sizes, datasets, elapsed, load0, load1, bin_dir):
    model, cpus, version = machine(bin_dir)
    out = []
    out.append("# TetSpan algorithms side by side (thesis Tables 4.2-4.8 layout)\n")
    out.append("Machine: %s, %d CPUs; %s. Load average %.1f before, %.1f after; %.0f s.\n"
               % (model, cpus, version, load0, load1, elapsed))
    out.append("Command: `/usr/bin/python3 Testing/Benchmarks/bench_algorithms.py%s`. MidPoint "
               "sampling, early termination 0.99, all cores, median of %s timed renders after "
               "a warm-up; times normalized to Koyamada measured in the same run. H-SBRC uses "
               "the built-in cost model (no calibration file).\n"
               % (" --quick" if opts.quick else (" --large" if opts.large else ""),
                  "2" if opts.quick else "3"))
    # Tables 4.7-4.8: normalized, averaged over views.
    out.append("## Times normalized to Koyamada, averaged over V1..V4 (Tables 4.7-4.8)\n")
    out.append("| dataset | size | Koyamada (ms) | " +
               " | ".join(ALGORITHMS[1:]) + " | thesis SBRC/H-SBRC |")
    out.append("|---|---|---|" + "---|" * (len(ALGORITHMS) - 1) + "---|")
    for name, _ in datasets:
        for size in sizes:
            sel = [r for r in rows if r["dataset"] == name and r["size"] == size]
            k = statistics.mean(r["alg"]["koyamada"]["median"] for r in sel)
            cells = ["%.2f" % statistics.mean(r["alg"][a]["median"] / r["alg"]["koyamada"]["median"]
                                              for r in sel) for a in ALGORITHMS[1:]]
            out.append("| %s | %s | %.1f | %s | %s |" % (name, size, 1e3 * k, " | ".join(cells),
                                                         THESIS.get(("sbrc", size), "-")))
    out.append("")
    # Per view with counters (Tables 4.3-4.6).
    out.append("## Per view: times (ms) and counters (Tables 4.3-4.6)\n")
    out.append("P pixels with a ray, R ray segments, I ray-cell intersections; C cells "
               "activated and H spans created by SBRC; H-SBRC EA: share of intersections done "
               "with spans.\n")
    out.append("| dataset | size | view | P | R | I | Koy | SBRC | EA | BBA | MC | Auto | SBRC C | SBRC H | EA span share |")
    out.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        a = r["alg"]
        st = a["koyamada"]["stats"]
        sb = a["sbrc"]["stats"]
        ea = a["hsbrc-ea"]["stats"]
        share = ea["SpanCells"] / max(1, ea["SpanCells"] + ea["KoyamadaCells"])
        out.append("| %s | %s | %s | %d | %d | %d | %s | %d | %d | %.2f |" % (
            r["dataset"], r["size"], r["view"], st["Pixels"], st["RaySegments"],
            st["Intersections"], " | ".join("%.1f" % (1e3 * a[x]["median"]) for x in ALGORITHMS),
            sb["CellsActivated"], sb["SpansCreated"], share))
    out.append("")
    # Table 4.2 layout: memory beyond the core.
    out.append("## Memory (MB): core mesh and per-algorithm overhead at V1 (Table 4.2 layout)\n")
    out.append("Core = points (24 B) + packed cells (32 B) + boundary faces; the thesis's "
               "28N + 33C used floats. Overhead = projected vertices + Screen (+ SBRC's peak "
               "hash table and MainBuffer).\n")
    out.append("| dataset | size | core | Koyamada | SBRC | SBRC peak hash entries | SBRC peak MainBuffer |")
    out.append("|---|---|---|---|---|---|---|")
    for r in rows:
        if r["view"] != "V1":
            continue
        k = r["alg"]["koyamada"]["stats"]
        s = r["alg"]["sbrc"]["stats"]
        mb = 1.0 / (1 << 20)
        out.append("| %s | %s | %.1f | %.2f | %.2f | %d | %.2f |" % (
            r["dataset"], r["size"], k["CoreBytes"] * mb, (k["FrameBytes"] + k["ScreenBytes"]) * mb,
            (s["FrameBytes"] + s["ScreenBytes"] + s["PeakMainBuffer"]) * mb,
            s["PeakHashEntries"], s["PeakMainBuffer"] * mb))
    out.append("")
    with open(opts.out, "w") as f:
        f.write("\n".join(out) + "\n")
    print("wrote", opts.out)


if __name__ == "__main__":
    sys.exit(main())
