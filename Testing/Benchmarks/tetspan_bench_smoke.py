#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""CI smoke test of the benchmark driver (ctest TetSpanBenchQuickSmoke): runs tetspan_bench.py
--quick on SPX at 64x64, view V1, synthetic grids of 8^3 and 12^3 points, one timed render, into
OUTDIR, and checks that it
finished and wrote its tables and both plots. Asserts nothing about speed. Without an X display
VTK's mappers are skipped (--no-vtk).

    tetspan_bench_smoke.py BUILD_DIR OUTDIR
"""
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))

TABLES = ["## Which algorithm when", "## Table 4.7", "## Table 4.8", "## Auto against the best",
          "### Table 4.3", "## Table 4.2", "## Against VTK's mappers",
          "### Threads", "### Cells", "| SPX | 64² |"]


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    build, out = sys.argv[1], sys.argv[2]
    results = os.path.join(out, "RESULTS.md")
    for name in ("RESULTS.md", "speed-vs-error.png", "scaling.png"):
        if os.path.exists(os.path.join(out, name)):
            os.remove(os.path.join(out, name))
    command = [sys.executable, os.path.join(HERE, "tetspan_bench.py"), "--quick",
               "--datasets", "spx", "--sizes", "64", "--views", "V1", "--synthetic", "8,12",
               "--repeats", "1",
               "--build", build, "--workdir", out, "--results", results]
    vtk = bool(os.environ.get("DISPLAY"))
    if not vtk:
        command.append("--no-vtk")
    print("running: " + " ".join(command), flush=True)
    proc = subprocess.run(command)
    if proc.returncode != 0:
        sys.exit("FAIL: tetspan_bench.py exited with %d" % proc.returncode)
    with open(results) as f:
        text = f.read()
    missing = [t for t in TABLES + (["VTK PT"] if vtk else []) if t not in text]
    if missing:
        sys.exit("FAIL: %s lacks %s" % (results, ", ".join(missing)))
    for name in ("speed-vs-error.png", "scaling.png"):
        path = os.path.join(out, name)
        with open(path, "rb") as f:
            if f.read(8) != b"\x89PNG\r\n\x1a\n":
                sys.exit("FAIL: %s is not a PNG" % path)
    print("OK: %s and both plots written (%d lines)" % (results, text.count("\n")))


if __name__ == "__main__":
    main()
