#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Smoke-test driver for tetspan-render and tetspan-compare (run by ctest with /usr/bin/python3).

  tetspan_tools_check.py render STATS_JSON [--min-intersections N] [--vtk] -- COMMAND...
      runs COMMAND (a tetspan-render call writing STATS_JSON and its --out image) and checks the
      exit status, that the image and the statistics exist and that the statistics make sense
      (with --interleave: the second algorithm's times too).
  tetspan_tools_check.py compare-self COMPARE_EXE IMAGE
      an image against itself: RMSE 0, PSNR inf (null in JSON), identical.
  tetspan_tools_check.py compare-close COMPARE_EXE A B MIN_PSNR
      two renders of one scene: finite PSNR of at least MIN_PSNR dB.
  tetspan_tools_check.py compare-size COMPARE_EXE A B
      images of different sizes: exit status 2.
  tetspan_tools_check.py compare-within COMPARE_EXE A B MAX_ABS
      two renders of one view by two routes: largest channel difference at most MAX_ABS.
  tetspan_tools_check.py compare-apart COMPARE_EXE A B MIN_ABS
      two renders of different views: largest channel difference above MIN_ABS.
"""
import json
import os
import subprocess
import sys


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def run(command):
    print("running: " + " ".join(command), flush=True)
    proc = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(proc.stdout, end="")
    return proc


def option(command, name):
    for i, arg in enumerate(command):
        if arg == name and i + 1 < len(command):
            return command[i + 1]
        if arg.startswith(name + "="):
            return arg[len(name) + 1:]
    return None


def check_render(args):
    stats_path = args[0]
    min_intersections = 0
    vtk = False
    i = 1
    while args[i] != "--":
        if args[i] == "--min-intersections":
            min_intersections = int(args[i + 1])
            i += 2
        elif args[i] == "--vtk":
            vtk = True
            i += 1
        else:
            fail("unknown check option " + args[i])
    command = args[i + 1:]
    if os.path.exists(stats_path):
        os.remove(stats_path)
    image = option(command, "--out")
    if image and os.path.exists(image):
        os.remove(image)
    proc = run(command)
    if proc.returncode != 0:
        fail("tetspan-render exited with %d" % proc.returncode)
    if not os.path.isfile(stats_path):
        fail("no statistics written to " + stats_path)
    with open(stats_path) as f:
        stats = json.load(f)
    if image and (not os.path.isfile(image) or os.path.getsize(image) == 0):
        fail("no image written to " + image)
    width, height = (int(v) for v in option(command, "--size").split("x"))
    if stats["image"]["width"] != width or stats["image"]["height"] != height:
        fail("image size in the statistics is not %dx%d" % (width, height))
    repeat = int(option(command, "--repeat") or 1)
    if len(stats["times"]) != repeat or not all(t > 0 for t in stats["times"]):
        fail("expected %d positive times, got %s" % (repeat, stats["times"]))
    if not (stats["min"] <= stats["median"] <= stats["max"]):
        fail("median outside [min, max]")
    if option(command, "--interleave"):
        other = stats.get("interleave")
        if not other or len(other["times"]) != repeat or not all(t > 0 for t in other["times"]):
            fail("expected %d positive interleaved times, got %s" % (repeat, other))
        if not other["algorithm_used"]:
            fail("the interleaved algorithm is not named")
    if float(option(command, "--orbit") or 0) != stats["orbit"]:
        fail("the statistics give orbit %s, the command %s" % (stats["orbit"],
                                                               option(command, "--orbit")))
    if stats["mesh"]["N"] <= 0 or stats["mesh"]["C"] <= 0:
        fail("empty mesh in the statistics")
    if stats["image"]["covered_pixels"] <= 0:
        fail("the image is empty")
    if vtk:
        if stats["renderer"] != "vtk" or stats["statistics"] is not None:
            fail("a vtk-* render should report renderer vtk and no core statistics")
    else:
        core = stats["statistics"]
        if core is None:
            fail("no core statistics")
        if core["Intersections"] < max(1, min_intersections):
            fail("Intersections = %d, expected at least %d" %
                 (core["Intersections"], max(1, min_intersections)))
        # Every pixel with a fragment starts a segment, unless --crop stops its ray before the
        # first one (the fragment lies beyond the box).
        cropped = option(command, "--crop") is not None
        if core["Pixels"] <= 0 or (core["RaySegments"] < core["Pixels"] and not cropped):
            fail("implausible P = %d, R = %d" % (core["Pixels"], core["RaySegments"]))
    print("ok: %s" % stats_path)


def compare(exe, a, b, as_json):
    command = [exe] + (["--json"] if as_json else []) + [a, b]
    return run(command)


def check_compare_self(args):
    exe, image = args
    proc = compare(exe, image, image, True)
    if proc.returncode != 0:
        fail("tetspan-compare exited with %d" % proc.returncode)
    result = json.loads(proc.stdout)
    if result["rmse"] != 0 or result["max_abs_error"] != 0:
        fail("an image differs from itself: RMSE %s" % result["rmse"])
    if result["psnr"] is not None or result["identical"] is not True:
        fail("PSNR of identical images should be inf (null in JSON)")
    proc = compare(exe, image, image, False)
    if proc.returncode != 0 or "PSNR inf" not in proc.stdout or "RMSE 0 " not in proc.stdout:
        fail("text output should say RMSE 0 and PSNR inf")
    print("ok")


def check_compare_close(args):
    exe, a, b, min_psnr = args
    proc = compare(exe, a, b, True)
    if proc.returncode != 0:
        fail("tetspan-compare exited with %d" % proc.returncode)
    result = json.loads(proc.stdout)
    if result["psnr"] is None or result["rmse"] <= 0:
        fail("the two renders are expected to differ slightly")
    if result["psnr"] < float(min_psnr):
        fail("PSNR %.2f dB below %s dB" % (result["psnr"], min_psnr))
    print("ok: PSNR %.2f dB" % result["psnr"])


def max_abs_error(exe, a, b):
    proc = compare(exe, a, b, True)
    if proc.returncode != 0:
        fail("tetspan-compare exited with %d" % proc.returncode)
    return json.loads(proc.stdout)["max_abs_error"]


def check_compare_within(args):
    exe, a, b, bound = args
    worst = max_abs_error(exe, a, b)
    if not worst <= float(bound):
        fail("largest difference %g above %s" % (worst, bound))
    print("ok: largest difference %g" % worst)


def check_compare_apart(args):
    exe, a, b, bound = args
    worst = max_abs_error(exe, a, b)
    if not worst > float(bound):
        fail("largest difference %g, expected above %s" % (worst, bound))
    print("ok: largest difference %g" % worst)


def check_compare_size(args):
    exe, a, b = args
    proc = compare(exe, a, b, False)
    if proc.returncode != 2:
        fail("images of different sizes should give exit status 2, got %d" % proc.returncode)
    print("ok")


def main():
    if len(sys.argv) < 2:
        fail(__doc__)
    mode, args = sys.argv[1], sys.argv[2:]
    checks = {"render": check_render, "compare-self": check_compare_self,
              "compare-close": check_compare_close, "compare-size": check_compare_size,
              "compare-within": check_compare_within, "compare-apart": check_compare_apart}
    if mode not in checks:
        fail("unknown mode " + mode)
    checks[mode](args)


if __name__ == "__main__":
    main()
