# SPDX-License-Identifier: BSD-3-Clause
"""pvpython test: "TetSpan Volume" under ParaView's MPI engine gives the one-rank image.

Runs tetspan_parallel_render.py (every algorithm on the Blunt Fin, the blanked LOX Post and SPX,
parallel and perspective cameras, and two opaque halves seen from both sides) with pvbatch on
one rank, with `mpiexec -np 2` (with and without --symmetric) and `-np 3 pvbatch`, and as a
pvpython client of `mpiexec -np 2 pvserver` (the plugin loaded on both sides), and compares each
multi-rank screenshot with the one-rank image: PSNR >= 50 dB against its screenshot, and no
channel further from its float image (the mapper's, before rounding) than its own rounding to 8
bits (half a level) plus 2 levels. Each rank's image is rounded to 8 bits (half a level in colour
and alpha) and IceT blends them in 8 bits, truncating (under a level per blend); the ranks round
the pixels that IceT blends under another rank's half a level up (the mapper's
CompensateTruncatingBlend), so that at 2 ranks the error beyond rounding is at most 1.5 levels
by arithmetic. At 3 ranks, where a pixel can pass two truncating blends, the bound holds as
measured, not by arithmetic (1.64 levels; 2.17 without the compensation). The one-rank
screenshot is checked to be its float image rounded, so that the float image is the one-rank
image.
Controls:
- the halves: the two views differ by far more than that bound in every run (red in front from
  -x, blue from +x), so compositing the ranks in the reverse order would fail the comparison;
- with Use Data Partitions on a tilted grid whose pieces' bounds overlap, a warning says so;
  without it (redistribution) there is none;
- a 2-rank run with TetSpanCropToRankCuts off (each cell on one rank, no cropping) must show the
  error the cropping removes: on the seam scene it is more than the bound (7.1 levels beyond
  rounding, measured), where the cropped run is within it.
At 3 ranks the kd-tree's cut boxes have edges inside the data, where ParaView 5.11's duplication
of boundary cells (vtkKdNode::IntersectsCell) misses cells that cross a box near an edge; the
representation adds them (TetSpanCutCells), and the seam scene, whose big turned cells cross
those edges, holds the 3-rank run to its bound (11 levels between the screenshots without them,
measured).

The MPI runs get OpenMPI's run-as-root and oversubscription variables in their own environment
(CI runs as root on 2 cores). Each run has a time limit, so a hang fails the test. Under a
virtual X server the ranks need Xvfb's -noreset (scripts/run-tests.sh): without it the server
resets when its last client disconnects, and a rank connecting at that moment fails with "bad X
server connection".

    pvpython TestPVTetSpanParallel.py --plugin <TetSpan.so> --data Testing/Data --temp <dir>
        [--pvbatch pvbatch] [--mpiexec mpiexec]
"""
import json
import os
import shutil
import socket
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tetspan_pvtest import check, child_env, finish, parse_args  # noqa: E402

args = parse_args(__doc__, lambda parser: (
    parser.add_argument("--pvbatch", default=shutil.which("pvbatch") or "pvbatch"),
    parser.add_argument("--mpiexec", default=shutil.which("mpiexec") or "mpiexec"),
    parser.add_argument("--pvserver", default=shutil.which("pvserver") or "pvserver"),
    parser.add_argument("--pvpython", default=shutil.which("pvpython") or "pvpython"),
    parser.add_argument("--run-timeout", type=float, default=240.0,
                        help="seconds one pvbatch run may take")))
from vtkmodules.vtkIOImage import vtkPNGReader  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

NAME = "TestPVTetSpanParallel"
MINIMUM_PSNR = 50.0
MAXIMUM_LEVELS = 2  # per channel, beyond the one-rank image's own rounding
RENDER = os.path.join(os.path.dirname(os.path.abspath(__file__)), "tetspan_parallel_render.py")
os.makedirs(args.temp, exist_ok=True)


def run(prefix, ranks, extra=(), server=None, symmetric=False):
    """One run of the render script, by pvbatch on `ranks` ranks (every rank running the script
    with symmetric) or, with server (HOST:PORT), by a pvpython client of that pvserver; returns
    its list of images (None on failure)."""
    command = [args.pvpython if server else args.pvbatch] + (["--symmetric"] if symmetric else [])
    command += [RENDER, "--plugin", args.plugin, "--data", args.data, "--temp", args.temp,
                "--prefix", prefix] + list(extra)
    if server:
        command += ["--server", server]
    elif ranks > 1:
        command = [args.mpiexec, "-np", str(ranks)] + command
    env = child_env(ranks > 1 and not server)
    report_path = os.path.join(args.temp, prefix + ".json")
    if os.path.exists(report_path):  # an earlier run's report must not stand in for this one's
        os.remove(report_path)
    try:
        done = subprocess.run(command, env=env, capture_output=True, text=True,
                              timeout=args.run_timeout)
    except subprocess.TimeoutExpired:
        check(False, "%s: %d rank(s) finished within %.0f s" % (prefix, ranks, args.run_timeout))
        return None
    if done.returncode != 0:
        sys.stderr.write(done.stdout[-4000:] + done.stderr[-4000:])
    check(done.returncode == 0, "%s: pvbatch on %d rank(s) exits with 0 (%d)" % (
        prefix, ranks, done.returncode))
    try:
        with open(report_path) as f:
            report = json.load(f)
    except (OSError, ValueError):
        check(False, "%s: the render script wrote its report" % prefix)
        return None
    check(report["ranks"] == ranks, "%s: ParaView ran on %d rank(s)" % (prefix, report["ranks"]))
    return report["images"]


PARTITIONS = """
import sys
from paraview.simple import *
LoadPlugin(sys.argv[1], ns=globals())
tilted = Transform(Input=Wavelet(WholeExtent=[-10, 10, -10, 10, -10, 10]))
tilted.Transform.Rotate = [30.0, 0.0, 0.0]
view = CreateView("RenderView")
view.ViewSize = [120, 120]
disp = Show(StructuredToTetrahedra(Input=tilted), view)
disp.SetRepresentationType("TetSpan Volume")
disp.UseDataPartitions = int(sys.argv[2])
Render(view)
print("rendered")
"""


def check_data_partitions():
    """Use Data Partitions on a tilted wavelet (each rank keeps the slab the source gave it, whose
    bounds overlap the other's): a warning that names the overlap, and none when ParaView
    redistributes the same data into disjoint boxes."""
    script = os.path.join(args.temp, NAME + "_partitions.py")
    with open(script, "w") as f:
        f.write(PARTITIONS)
    for use in (1, 0):
        done = subprocess.run([args.mpiexec, "-np", "2", args.pvbatch, script, args.plugin,
                               str(use)], env=child_env(True), capture_output=True, text=True,
                              timeout=args.run_timeout)
        text = done.stdout + done.stderr
        warned = "partition overlap" in text
        check(done.returncode == 0 and "rendered" in text and warned == bool(use),
              "Use Data Partitions %s: %s" % ("on" if use else "off", "a warning that the "
              "partitions overlap" if use else "no warning (redistributed, disjoint)"))


def run_client_server(prefix, ranks):
    """`mpiexec -np ranks pvserver` and a pvpython client that renders on it."""
    with socket.socket() as s:
        s.bind(("localhost", 0))
        port = s.getsockname()[1]
    server = subprocess.Popen(
        [args.mpiexec, "-np", str(ranks), args.pvserver, "--server-port=%d" % port],
        env=child_env(True), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        # The server prints "Accepting connection(s): host:port" once it listens.
        deadline = time.time() + 60
        listening = False
        while time.time() < deadline and server.poll() is None:
            line = server.stdout.readline()
            if "Accepting connection" in line:
                listening = True
                break
        check(listening, "%s: pvserver on %d ranks listens on port %d" % (prefix, ranks, port))
        return run(prefix, ranks, server="localhost:%d" % port) if listening else None
    finally:
        server.terminate()
        try:
            server.wait(timeout=30)
        except subprocess.TimeoutExpired:
            server.kill()


def read_float(prefix, name):
    return np.load(os.path.join(args.temp, "%s_%s.npy" % (prefix, name)))


def read(prefix, name):
    r = vtkPNGReader()
    r.SetFileName(os.path.join(args.temp, "%s_%s.png" % (prefix, name)))
    r.Update()
    img = r.GetOutput()
    w, h, _ = img.GetDimensions()
    return vtk_to_numpy(img.GetPointData().GetScalars()).reshape(h, w, -1)[:, :, :3].astype(float)


def compare(a, b):
    d = np.abs(a - b)
    mse = float(np.mean((d / 255.0) ** 2))
    return (float("inf") if mse == 0 else -10.0 * np.log10(mse)), float(d.max())


def beyond_rounding(reference, image):
    """Levels by which an 8-bit image is further from the float reference (x 255) than the
    reference's own rounding to 8 bits (half a level) takes it."""
    return max(0.0, float(np.abs(image - reference).max()) - 0.5)


serial = run(NAME + "_1", 1, ("--float",))
if serial:
    reference = {image: read_float(NAME + "_1", image) for image in serial}
    one_rank = {image: read(NAME + "_1", image) for image in serial}
    for image in serial:
        covered = float(np.mean(one_rank[image].max(axis=2) > 0))
        check(covered > 0.02, "%s: the volume covers %.1f%% of the view" % (image, 100 * covered),
              quiet=True)
        # The float reference is what one rank displays: its screenshot is the rounded image.
        check(beyond_rounding(reference[image], one_rank[image]) <= 1e-3,
              "%s: the one-rank screenshot is its float image rounded" % image, quiet=True)
    front = {side: one_rank["halves_Koyamada_" + side] for side in ("plusx", "minusx")}
    _, apart = compare(front["plusx"], front["minusx"])
    red, blue = (float(front[s][:, :, c].sum()) for s, c in (("minusx", 0), ("plusx", 2)))
    check(apart > 50 * MAXIMUM_LEVELS and red > 0 and blue > 0,
          "halves: the two sides differ by %d levels (red in front from -x, blue from +x): a "
          "reversed compositing order would fail" % apart)
    # (ranks, prefix, how, the render script's options, held to the bound)
    for ranks, prefix, how, extra, strict in (
            (2, NAME + "_2", "pvbatch", (), True),
            (2, NAME + "_2_symmetric", "symmetric", (), True),
            (3, NAME + "_3", "pvbatch", (), True),
            (2, NAME + "_2_nocrop", "pvbatch", ("--no-crop",), False),
            (2, NAME + "_cs2", "pvserver", (), True)):
        images = (run_client_server(prefix, ranks) if how == "pvserver" else
                  run(prefix, ranks, extra, symmetric=how == "symmetric"))
        if not images:
            continue
        check(images == serial, "%s: the same %d scenes" % (prefix, len(serial)))
        multi = {image: read(prefix, image) for image in serial}
        worst_psnr, worst_levels = float("inf"), 0.0
        for image in serial:
            p, _ = compare(one_rank[image], multi[image])
            levels = beyond_rounding(reference[image], multi[image])
            worst_psnr, worst_levels = min(worst_psnr, p), max(worst_levels, levels)
            if strict:
                check(p >= MINIMUM_PSNR and levels <= MAXIMUM_LEVELS,
                      "%s %s: %.1f dB, %.2f levels beyond rounding" % (prefix, image, p, levels),
                      quiet=True)
        print("%s (%d ranks%s): against one rank, lowest %.1f dB, largest %.2f levels beyond "
              "the one-rank image's rounding over %d images" % (
                  prefix, ranks, ", cropping off" if not strict else "", worst_psnr,
                  worst_levels, len(serial)))
        if strict:
            check(worst_psnr >= MINIMUM_PSNR and worst_levels <= MAXIMUM_LEVELS,
                  "%s: every image within %.0f dB of one rank's and %d levels beyond its "
                  "rounding" % (prefix, MINIMUM_PSNR, MAXIMUM_LEVELS))
        else:
            seam = "seam_Koyamada"
            p, _ = compare(one_rank[seam], multi[seam])
            levels = beyond_rounding(reference[seam], multi[seam])
            check(levels > MAXIMUM_LEVELS, "%s: without cropping the seam is %.2f levels "
                  "beyond rounding (%.1f dB): the control fails where cropping passes" % (
                      prefix, levels, p))
check_data_partitions()
finish(NAME)
