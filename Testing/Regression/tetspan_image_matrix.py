#!/usr/bin/env python3
"""Renders the standard scenes with every algorithm, sampling mode and memory variant, or
compares two such renderings: the check that a change leaves every image as it was.

  tetspan_image_matrix.py render --bin build/bin/tetspan-render --out DIR [--jobs N]
  tetspan_image_matrix.py compare --compare build/bin/tetspan-compare DIR_A DIR_B [--tol 1e-6]
  tetspan_image_matrix.py check --bin tetspan-render --compare tetspan-compare --refs DIR --out D

check renders every variant of each stored reference (DIR/<dataset>-<view>-<size>-<sampling>.exr)
and fails where one differs from it by more than the tolerance (the suite's
TestTetSpanReferenceImages).

The scenes: the Blunt Fin, the Combustor, the LOX Post (the thesis's datasets) and SPX, views
V1 (0,0,0) and V4 (45,45,45), 240x240 and 600x600; MidPoint, Equidistant (1/200 of the
bounding-box diagonal) and Exact; Koyamada, SBRC, H-SBRC EA and BBA, Melting Cells, and the
memory variants (scanline Screen for Koyamada and SBRC; Melting Cells' 3.6.2 variant, LIFO
queue, scalar steps, four-lane AVX2 steps where the CPU has AVX-512, and redone preprocessing).
Images are raw float EXRs; compare prints the largest per-channel difference of each pair and
fails above the tolerance.
"""
import argparse
import concurrent.futures
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "Data")

DATASETS = {
    "bf": ["--xyz", "bluntfinxyz.bin", "--q", "bluntfinq.bin", "--scalar", "Density"],
    "cc": ["--xyz", "combxyz.bin", "--q", "combq.bin", "--scalar", "Density"],
    "op": ["--xyz", "postxyz.bin", "--q", "postq.bin", "--iblanking", "--scalar",
           "StagnationEnergy"],
    "spx": ["--input", "spx.vtk"],
}
VIEWS = {"V1": "0,0,0", "V4": "45,45,45"}
SIZES = [240, 600]
VARIANTS = {
    "koyamada": ["--algorithm", "koyamada"],
    "koyamada-scanline": ["--algorithm", "koyamada", "--scanline-screen"],
    "sbrc": ["--algorithm", "sbrc"],
    "sbrc-scanline": ["--algorithm", "sbrc", "--scanline-screen"],
    "hsbrc-ea": ["--algorithm", "hsbrc-ea"],
    "hsbrc-bba": ["--algorithm", "hsbrc-bba"],
    "mc": ["--algorithm", "mc"],
    "mc-sec": ["--algorithm", "mc", "--mc-sec"],
    "mc-lifo": ["--algorithm", "mc", "--mc-lifo"],
    "mc-scalar": ["--algorithm", "mc", "--mc-scalar"],
    "mc-avx2": ["--algorithm", "mc", "--mc-avx2"],
    "mc-no-cache": ["--algorithm", "mc", "--mc-no-cache"],
}
SAMPLINGS = ["midpoint", "equidistant", "exact"]


def data_args(key):
    args = DATASETS[key]
    return [os.path.join(DATA, a) if a.endswith((".bin", ".vtk")) else a for a in args]


def diagonal(binary, key, out):
    """The dataset's bounding-box diagonal, from one small render's statistics."""
    stats = os.path.join(out, key + "-bounds.json")
    subprocess.run([binary] + data_args(key) + ["--size", "16x16", "--stats", stats],
                   check=True, stdout=subprocess.DEVNULL)
    with open(stats) as f:
        b = json.load(f)["mesh"]["bounds"]
    return math.sqrt(sum((b[2 * k + 1] - b[2 * k]) ** 2 for k in range(3)))


def scene_command(args, key, view, size, sampling, variant, dt, image):
    mode = "equidistant:%.17g" % dt if sampling == "equidistant" else sampling
    return [args.bin] + data_args(key) + VARIANTS[variant] + [
        "--sampling", mode, "--view", VIEWS[view], "--size", "%dx%d" % (size, size),
        "--threads", str(args.threads), "--out", image]


def run_all(args, jobs):
    failed = 0
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        for cmd, rc in zip(jobs, pool.map(lambda c: subprocess.run(
                c, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE).returncode, jobs)):
            if rc != 0:
                failed += 1
                print("failed (%d): %s" % (rc, " ".join(cmd)), file=sys.stderr)
    return failed


def render(args):
    os.makedirs(args.out, exist_ok=True)
    jobs = []
    for key in DATASETS:
        dt = diagonal(args.bin, key, args.out) / 200.0
        for view in VIEWS:
            for size in SIZES:
                for sampling in SAMPLINGS:
                    for name in VARIANTS:
                        image = os.path.join(args.out, "%s-%s-%d-%s-%s.exr" % (
                            key, view, size, sampling, name))
                        jobs.append(scene_command(args, key, view, size, sampling, name, dt,
                                                  image))
    print("%d renders into %s" % (len(jobs), args.out), flush=True)
    return 1 if run_all(args, jobs) else 0


def max_difference(compare, a, b):
    r = subprocess.run([compare, "--json", a, b], capture_output=True, text=True)
    if r.returncode != 0:
        return None, r.stderr.strip()
    return json.loads(r.stdout)["max_abs_error"], ""


def check(args):
    os.makedirs(args.out, exist_ok=True)
    refs = sorted(n for n in os.listdir(args.refs) if n.endswith(".exr"))
    if not refs:
        print("no reference images in %s" % args.refs, file=sys.stderr)
        return 1
    diagonals, jobs, pairs = {}, [], []
    for n in refs:
        key, view, size, sampling = n[:-4].split("-")
        if key not in diagonals:
            diagonals[key] = diagonal(args.bin, key, args.out)
        for variant in VARIANTS:
            image = os.path.join(args.out, "%s-%s.exr" % (n[:-4], variant))
            jobs.append(scene_command(args, key, view, int(size), sampling, variant,
                                      diagonals[key] / 200.0, image))
            pairs.append((os.path.join(args.refs, n), image))
    bad = run_all(args, jobs)
    worst = 0.0
    for ref, image in pairs:
        err, why = max_difference(args.compare, ref, image)
        if err is None:
            print("cannot compare %s: %s" % (image, why))
            bad += 1
            continue
        worst = max(worst, err)
        if err > args.tol:
            print("%s: max abs difference %.3g from %s > %.3g" % (image, err, ref, args.tol))
            bad += 1
    print("%d renders of %d reference scenes, largest difference %.3g (tolerance %.3g)" % (
        len(pairs), len(refs), worst, args.tol))
    print("%d passed, %d failed" % (len(pairs) - bad, bad))
    return 1 if bad else 0


def compare(args):
    names = sorted(n for n in os.listdir(args.a) if n.endswith(".exr"))
    if not names:
        print("no images in %s" % args.a, file=sys.stderr)
        return 1
    worst, bad = 0.0, 0
    for n in names:
        other = os.path.join(args.b, n)
        if not os.path.exists(other):
            print("missing in %s: %s" % (args.b, n))
            bad += 1
            continue
        err, why = max_difference(args.compare, os.path.join(args.a, n), other)
        if err is None:
            print("cannot compare %s: %s" % (n, why))
            bad += 1
            continue
        worst = max(worst, err)
        if err > args.tol:
            print("%s: max abs difference %.3g > %.3g" % (n, err, args.tol))
            bad += 1
    print("%d images compared, largest difference %.3g, %d over %.3g" % (
        len(names), worst, bad, args.tol))
    return 1 if bad else 0


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("render")
    r.add_argument("--bin", required=True)
    r.add_argument("--out", required=True)
    r.add_argument("--jobs", type=int, default=1)
    r.add_argument("--threads", type=int, default=1)
    c = sub.add_parser("compare")
    c.add_argument("--compare", required=True, help="tetspan-compare")
    c.add_argument("--tol", type=float, default=1e-6)
    c.add_argument("a")
    c.add_argument("b")
    k = sub.add_parser("check")
    k.add_argument("--bin", required=True)
    k.add_argument("--compare", required=True)
    k.add_argument("--refs", required=True)
    k.add_argument("--out", required=True)
    k.add_argument("--tol", type=float, default=1e-6)
    k.add_argument("--jobs", type=int, default=2)
    k.add_argument("--threads", type=int, default=1)
    args = p.parse_args()
    return {"render": render, "compare": compare, "check": check}[args.cmd](args)


if __name__ == "__main__":
    sys.exit(main())
