#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Koyamada (TetSpan core) against VTK's Bunyk ray caster on the NASA Plot3D grids.

Renders Blunt Fin, Combustor and LOX Post at 300x300, 600x600 and 900x900, view (0,0,0), with
  koyamada-midpoint  TetSpan Koyamada walk, MidPoint sampling
  koyamada-exact     TetSpan Koyamada walk, Exact integration
  vtk-bunyk          vtkUnstructuredGridVolumeRayCastMapper, default integrator (pre-integration)
  vtk-bunyk-linear   the same with vtkUnstructuredGridLinearRayIntegrator
through build/bin/tetspan-render --stats, and reports the median of 5 timed renders after one
warm-up render (--repeat 6, first dropped; vtk-bunyk-linear at 900x900: --repeat 4, median of 3).

Error columns: RMSE and PSNR (rgba, peak 1) from tetspan-compare against a double-precision
Koyamada Exact render with early ray termination off (--ert 1.0) of the same scene, written as
float EXR. TetSpan images are written as EXR too; VTK images are 8-bit framebuffer reads and are
compared with a reference rendered with --vtk-pixel-convention (rays at pixel corners, as VTK
casts them); VTK also draws its ray-cast image as a bilinearly filtered texture, so its error
includes that resampling and the 8-bit quantization (about 60 dB on its own).

The vtk-* renders need an X display: run under  xvfb-run -a /usr/bin/python3 bench_koyamada.py .
--quick: Blunt Fin at 300x300 only, 3 timed repeats. Writes RESULTS.md next to this script
(or --results FILE).
"""
import argparse
import json
import os
import platform
import re
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
DATA = os.path.join(ROOT, "Testing", "Data")

# LOX Post: its density is 1.0 everywhere in this copy, so the stagnation energy is rendered.
DATASETS = [
    ("Blunt Fin", "bluntfin", ["--xyz", "bluntfinxyz.bin", "--q", "bluntfinq.bin",
                               "--scalar", "Density"]),
    ("Combustor", "comb", ["--xyz", "combxyz.bin", "--q", "combq.bin", "--scalar", "Density"]),
    ("LOX Post", "post", ["--xyz", "postxyz.bin", "--q", "postq.bin", "--iblanking",
                          "--scalar", "StagnationEnergy"]),
]
METHODS = [
    ("koyamada-midpoint", ["--algorithm", "koyamada", "--sampling", "midpoint"], ".exr"),
    ("koyamada-exact", ["--algorithm", "koyamada", "--sampling", "exact"], ".exr"),
    ("vtk-bunyk", ["--algorithm", "vtk-bunyk"], ".png"),
    ("vtk-bunyk-linear", ["--algorithm", "vtk-bunyk-linear"], ".png"),
]


def data_args(args):
    return [os.path.join(DATA, a) if a.endswith(".bin") else a for a in args]


def run(command, log):
    log.write("$ " + " ".join(command) + "\n")
    log.flush()
    proc = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    # VTK's ray caster prints many "Undefined edge case" warnings on degenerate tets.
    lines = [l for l in proc.stdout.splitlines() if "Undefined edge case" not in l]
    log.write("\n".join(lines) + "\n")
    if proc.returncode != 0:
        sys.exit("command failed (%d): %s\n%s" % (proc.returncode, " ".join(command),
                                                 "\n".join(lines[-20:])))
    return proc.stdout


def render(bin_dir, scene, size, extra, out_image, stats_path, repeat, log):
    command = [os.path.join(bin_dir, "tetspan-render")] + scene + [
        "--size", "%dx%d" % (size, size), "--view", "0,0,0", "--repeat", str(repeat),
        "--out", out_image, "--stats", stats_path] + extra
    run(command, log)
    with open(stats_path) as f:
        return json.load(f)


def compare(bin_dir, a, b, log):
    out = run([os.path.join(bin_dir, "tetspan-compare"), "--json", a, b], log)
    return json.loads(out.strip().splitlines()[-1])


def machine_info(bin_dir):
    model, cpus = platform.processor() or "unknown", os.cpu_count()
    try:
        lscpu = subprocess.run(["lscpu"], stdout=subprocess.PIPE, text=True).stdout
        m = re.search(r"^Model name:\s*(.+)$", lscpu, re.M)
        model = m.group(1).strip() if m else model
        c = re.search(r"^CPU\(s\):\s*(\d+)", lscpu, re.M)
        cpus = int(c.group(1)) if c else cpus
    except OSError:
        pass
    version = subprocess.run([os.path.join(bin_dir, "tetspan-render"), "--version"],
                             stdout=subprocess.PIPE, text=True).stdout.strip()
    return model, cpus, version


def fmt_time(t):
    return "%.1f" % (1000.0 * t)


def fmt_psnr(c):
    return "inf" if c["psnr"] is None else "%.1f" % c["psnr"]


KEEP_MARKER = "<!-- Sections below are kept when the benchmark is re-run. -->"


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"),
                        help="build directory holding bin/tetspan-render (default: build)")
    parser.add_argument("--quick", action="store_true",
                        help="Blunt Fin at 300x300 only, 3 timed repeats")
    parser.add_argument("--threads", type=int, default=0, help="threads, 0 = all (default)")
    parser.add_argument("--workdir", default=None,
                        help="images and statistics (default: BUILD/bench-koyamada)")
    parser.add_argument("--results", default=os.path.join(HERE, "RESULTS.md"))
    opts = parser.parse_args()

    bin_dir = os.path.join(opts.build, "bin")
    for exe in ("tetspan-render", "tetspan-compare"):
        if not os.access(os.path.join(bin_dir, exe), os.X_OK):
            sys.exit("%s not found in %s (build it, or pass --build)" % (exe, bin_dir))
    if not os.environ.get("DISPLAY"):
        sys.exit("the vtk-* renders need an X display: run under xvfb-run -a")
    workdir = opts.workdir or os.path.join(opts.build, "bench-koyamada")
    os.makedirs(workdir, exist_ok=True)
    log = open(os.path.join(workdir, "bench.log"), "w")

    datasets = DATASETS[:1] if opts.quick else DATASETS
    sizes = [300] if opts.quick else [300, 600, 900]
    timed = 3 if opts.quick else 5
    threads = ["--threads", str(opts.threads)]
    started = time.time()
    load_before = os.getloadavg()
    rows = []
    for name, tag, scene_args in datasets:
        scene = data_args(scene_args)
        for size in sizes:
            base = os.path.join(workdir, "%s_%d" % (tag, size))
            ref = {}
            for conv, flag in (("centre", []), ("corner", ["--vtk-pixel-convention"])):
                ref[conv] = base + "_reference_%s.exr" % conv
                render(bin_dir, scene, size, ["--algorithm", "koyamada", "--sampling", "exact",
                                              "--ert", "1.0"] + flag + threads,
                       ref[conv], base + "_reference_%s.json" % conv, 1, log)
            row = {"dataset": name, "size": size, "methods": {}}
            for method, extra, ext in METHODS:
                n = timed
                if method == "vtk-bunyk-linear" and size >= 900 and not opts.quick:
                    n = 3  # about 8 s per frame and more: 3 timed repeats only
                image = "%s_%s%s" % (base, method, ext)
                stats = render(bin_dir, scene, size, extra + threads, image,
                               "%s_%s.json" % (base, method), n + 1, log)
                times = stats["times"][1:]  # the first render is the warm-up
                cmp = compare(bin_dir, ref["corner" if method.startswith("vtk") else "centre"],
                              image, log)
                row["methods"][method] = {"median": statistics.median(times), "min": min(times),
                                          "repeats": n, "compare": cmp}
                row["N"], row["C"] = stats["mesh"]["N"], stats["mesh"]["C"]
                print("%-10s %4d %-18s %8s ms  PSNR %6s dB  RMSE %.2e" %
                      (name, size, method, fmt_time(statistics.median(times)),
                       fmt_psnr(cmp), cmp["rmse"]), flush=True)
            rows.append(row)
    elapsed = time.time() - started
    load_after = os.getloadavg()

    model, cpus, version = machine_info(bin_dir)
    m = [x[0] for x in METHODS]
    lines = []
    lines.append("# Koyamada (TetSpan) vs. VTK Bunyk: render times and image error")
    lines.append("")
    lines.append("- Machine: %s, %d logical CPUs (lscpu); %s" % (model, cpus, platform.platform()))
    lines.append("- Software: %s" % version.replace("tetspan-render: ", ""))
    lines.append("- Run: `%s`, %s, %.0f s in all; threads: %s"
                 % ("xvfb-run -a /usr/bin/python3 Testing/Benchmarks/bench_koyamada.py" +
                    (" --quick" if opts.quick else ""), time.strftime("%Y-%m-%d %H:%M"),
                    elapsed, "all" if opts.threads == 0 else opts.threads))
    lines.append("- Load average (1/5/15 min) before: %.2f/%.2f/%.2f, after: %.2f/%.2f/%.2f. On a "
                 "shared machine other processes compete for the cores; the min column is then "
                 "the more robust figure." % (load_before + load_after))
    lines.append("")
    lines.append("Times: wall time of one full render in ms, median (min) of %d after one warm-up "
                 "render%s; ratios of the medians. TetSpan: `tetspan::Renderer::Render` "
                 "(vertex projection, ray generation, walk); VTK: `vtkRenderWindow::Render` + "
                 "`WaitForCompletion` of an offscreen 1-volume window (includes drawing the "
                 "image texture). Default transfer function of tetspan-render (blue-white-red, "
                 "linear opacity, tau = 40 a(s) / bbox diagonal); view (0,0,0), parallel "
                 "projection; ERT 0.99."
                 % (timed, "" if opts.quick else "; vtk-bunyk-linear at 900x900: median of 3"))
    lines.append("")
    lines.append("| dataset | size | N | C | Koyamada MidPoint | Koyamada Exact | Bunyk (default) "
                 "| Bunyk (linear) | Bunyk / Koy-MidPoint | Bunyk-linear / Koy-Exact |")
    lines.append("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        t = {k: r["methods"][k]["median"] for k in m}
        cells = ["%s (%s)" % (fmt_time(t[k]), fmt_time(r["methods"][k]["min"])) for k in m]
        lines.append("| %s | %d² | %d | %d | %s | %.1f× | %.1f× |" % (
            r["dataset"], r["size"], r["N"], r["C"], " | ".join(cells),
            t["vtk-bunyk"] / t["koyamada-midpoint"], t["vtk-bunyk-linear"] / t["koyamada-exact"]))
    lines.append("")
    lines.append("Image error against the double-precision Koyamada Exact reference (--ert 1.0, "
                 "float EXR), PSNR in dB / RMSE over RGBA. TetSpan images: float EXR, reference at "
                 "pixel centres. VTK images: 8-bit framebuffer, reference rendered with "
                 "`--vtk-pixel-convention` (rays at pixel corners); VTK's bilinear texture "
                 "display and 8-bit quantization are part of its error.")
    lines.append("")
    lines.append("| dataset | size | Koyamada MidPoint | Koyamada Exact | Bunyk (default) | "
                 "Bunyk (linear) |")
    lines.append("|---|---|---|---|---|---|")
    for r in rows:
        cells = []
        for k in m:
            c = r["methods"][k]["compare"]
            cells.append("%s / %.2e" % (fmt_psnr(c), c["rmse"]))
        lines.append("| %s | %d² | %s |" % (r["dataset"], r["size"], " | ".join(cells)))
    lines.append("")
    lines.append("Notes: LOX Post is rendered by StagnationEnergy with IBlanking (its density is "
                 "constant 1.0 in this copy); meshes are 5 tets per hexahedron "
                 "(vtkTetSpanStructuredToTetrahedra). Images and per-run JSON statistics are in "
                 "`%s`." % os.path.relpath(workdir, ROOT))
    lines.append("")
    # Hand-written sections after the marker (analysis, hard cases) survive a re-run.
    kept = ""
    if os.path.exists(opts.results):
        with open(opts.results) as f:
            old = f.read()
        if KEEP_MARKER in old:
            kept = "\n\n" + old[old.index(KEEP_MARKER):]
    with open(opts.results, "w") as f:
        f.write("\n".join(lines).rstrip("\n") + kept)
    print("\n".join(lines))
    print("wrote " + opts.results)


if __name__ == "__main__":
    main()
