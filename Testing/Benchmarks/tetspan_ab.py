#!/usr/bin/env python3
"""Interleaved A/B of two tetspan-render builds: is one slower than the other?

  tetspan_ab.py --a OLD/bin/tetspan-render --b NEW/bin/tetspan-render [--label-a X --label-b Y]
                [--datasets bf,cc,op] [--variants koyamada,sbrc,...] [--rounds 4] [--repeat 5]
                [--tf PRESET.json] [--report FILE.md]

For every dataset and algorithm both binaries render the same scene (600x600, view V1, MidPoint,
all cores) in alternating order, A B then B A, for --rounds rounds; each run renders --repeat
frames and keeps its fastest. --tf gives both the same ParaView preset (tetspan-render --tf; default:
the tool's 3-node map). The table gives each build's fastest frame over all rounds, their
ratio B/A and the range of the per-round ratios, so drift of a shared machine shows up as spread
rather than as a difference. Separate binaries of the same source can time a few percent apart
(code layout): read a ratio within that spread as no difference.

--instructions counts instead of timing: each build renders one thread under valgrind's
cachegrind, once with one frame and once with two, and the difference is one frame's
instructions. The count does not depend on the machine's load, so it resolves the small
differences a shared machine's clock cannot (it does not see memory stalls).
"""
import argparse
import json
import os
import platform
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "Data")
DATASETS = {
    "bf": ("Blunt Fin", ["--xyz", "bluntfinxyz.bin", "--q", "bluntfinq.bin", "--scalar",
                         "Density"]),
    "cc": ("Combustor", ["--xyz", "combxyz.bin", "--q", "combq.bin", "--scalar", "Density"]),
    "op": ("LOX Post", ["--xyz", "postxyz.bin", "--q", "postq.bin", "--iblanking", "--scalar",
                        "StagnationEnergy"]),
}
VARIANTS = {
    "koyamada": ["--algorithm", "koyamada"],
    "sbrc": ["--algorithm", "sbrc"],
    "hsbrc-ea": ["--algorithm", "hsbrc-ea"],
    "hsbrc-bba": ["--algorithm", "hsbrc-bba"],
    "mc": ["--algorithm", "mc"],
    "mc-full": ["--algorithm", "mc", "--mc-no-cache"],
    "koyamada-exact": ["--algorithm", "koyamada", "--sampling", "exact"],
}


def machine():
    model = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return "%s, %d cores" % (model, os.cpu_count() or 1)


def scene_options(variant, args):
    """The sampling (MidPoint unless the variant names one) and the transfer function."""
    cmd = [] if "--sampling" in VARIANTS[variant] else ["--sampling", "midpoint"]
    return cmd + (["--tf", os.path.abspath(args.tf)] if args.tf else [])


def tf_label(args):
    return "transfer function %s" % os.path.basename(args.tf) if args.tf else "the 3-node map"


def fastest(binary, dataset, variant, args, work):
    stats = os.path.join(work, "stats.json")
    cmd = [binary] + [os.path.join(DATA, a) if a.endswith(".bin") else a
                      for a in DATASETS[dataset][1]]
    cmd += VARIANTS[variant] + ["--size", "%dx%d" % (args.size, args.size), "--view", args.view,
                                "--repeat", str(args.repeat), "--stats", stats]
    cmd += scene_options(variant, args)
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(stats) as f:
        return json.load(f)["min"]


def frame_instructions(binary, dataset, variant, args, work):
    """Instructions of one frame (one thread): two frames' run minus one frame's."""
    counts = []
    for repeat in (1, 2):
        cmd = ["valgrind", "--tool=cachegrind", "--cache-sim=no",
               "--cachegrind-out-file=/dev/null", binary]
        cmd += [os.path.join(DATA, a) if a.endswith(".bin") else a
                for a in DATASETS[dataset][1]]
        cmd += VARIANTS[variant] + ["--size", "%dx%d" % (args.size, args.size), "--view",
                                    args.view, "--threads", "1", "--repeat", str(repeat)]
        cmd += scene_options(variant, args)
        r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                           check=True)
        m = re.search(r"I\s+refs:\s+([\d,]+)", r.stderr)
        counts.append(int(m.group(1).replace(",", "")))
    return counts[1] - counts[0]


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--a", required=True)
    p.add_argument("--b", required=True)
    p.add_argument("--label-a", default="A")
    p.add_argument("--label-b", default="B")
    p.add_argument("--datasets", default="bf,cc,op")
    p.add_argument("--variants", default="koyamada,sbrc,hsbrc-ea,hsbrc-bba,mc,mc-full")
    p.add_argument("--rounds", type=int, default=4)
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--size", type=int, default=600)
    p.add_argument("--view", default="0,0,0")
    p.add_argument("--tf", help="ParaView colour-map preset JSON for both (tetspan-render --tf)")
    p.add_argument("--instructions", action="store_true",
                   help="count one frame's instructions (cachegrind, one thread) instead")
    p.add_argument("--report")
    args = p.parse_args()
    if args.instructions:
        return count_instructions(args)
    rows = []
    with tempfile.TemporaryDirectory() as work:
        for ds in args.datasets.split(","):
            for variant in args.variants.split(","):
                best = {"a": float("inf"), "b": float("inf")}
                ratios = []
                for r in range(args.rounds):
                    order = ("a", "b") if r % 2 == 0 else ("b", "a")
                    t = {}
                    for which in order:
                        t[which] = fastest(getattr(args, which), ds, variant, args, work)
                        best[which] = min(best[which], t[which])
                    ratios.append(t["b"] / t["a"])
                rows.append((DATASETS[ds][0], variant, best["a"], best["b"], min(ratios),
                             max(ratios)))
                print("%-10s %-15s %s %.4f s  %s %.4f s  B/A %.3f (rounds %.3f-%.3f)" % (
                    rows[-1][0], variant, args.label_a, best["a"], args.label_b, best["b"],
                    best["b"] / best["a"], min(ratios), max(ratios)), flush=True)
    lines = [
        "Interleaved A/B: A = %s, B = %s; %s; %dx%d, view %s, MidPoint unless named, %s, all "
        "cores; %d rounds (A B, B A, ...) of %d frames each, fastest frame." % (
            args.label_a, args.label_b, machine(), args.size, args.size, args.view,
            tf_label(args), args.rounds, args.repeat),
        "",
        "| dataset | algorithm | A (s) | B (s) | B / A | per-round B / A |",
        "|---|---|---|---|---|---|",
    ]
    for name, variant, a, b, lo, hi in rows:
        lines.append("| %s | %s | %.4f | %.4f | %.3f | %.3f-%.3f |" % (
            name, variant, a, b, b / a, lo, hi))
    text = "\n".join(lines) + "\n"
    if args.report:
        with open(args.report, "w") as f:
            f.write(text)
    print(text)
    return 0


def count_instructions(args):
    rows = []
    with tempfile.TemporaryDirectory() as work:
        for ds in args.datasets.split(","):
            for variant in args.variants.split(","):
                a = frame_instructions(args.a, ds, variant, args, work)
                b = frame_instructions(args.b, ds, variant, args, work)
                rows.append((DATASETS[ds][0], variant, a, b))
                print("%-10s %-15s %s %.1fM  %s %.1fM  B/A %.4f" % (
                    DATASETS[ds][0], variant, args.label_a, a / 1e6, args.label_b, b / 1e6,
                    b / a), flush=True)
    lines = [
        "Instructions of one frame: A = %s, B = %s; valgrind cachegrind, one thread, a run of "
        "two frames minus a run of one; %dx%d, view %s, MidPoint unless named, %s." % (
            args.label_a, args.label_b, args.size, args.size, args.view, tf_label(args)),
        "",
        "| dataset | algorithm | A (M instructions) | B (M instructions) | B / A |",
        "|---|---|---|---|---|",
    ]
    for name, variant, a, b in rows:
        lines.append("| %s | %s | %.1f | %.1f | %.4f |" % (name, variant, a / 1e6, b / 1e6,
                                                          b / a))
    text = "\n".join(lines) + "\n"
    if args.report:
        with open(args.report, "a") as f:
            f.write("\n" + text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
