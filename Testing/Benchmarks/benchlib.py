# SPDX-License-Identifier: BSD-3-Clause
"""Helpers of the benchmark driver tetspan_bench.py: running tetspan-render and tetspan-compare,
caching their results, the machine description, statistics, fits and Markdown tables."""
import hashlib
import json
import math
import os
import platform
import re
import shlex
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
DATA = os.path.join(ROOT, "Testing", "Data")

# Hand-written sections after this marker in RESULTS.md survive a re-run.
KEEP_MARKER = "<!-- Sections below are kept when the benchmark is re-run. -->"

TETSPAN_ALGORITHMS = ["koyamada", "sbrc", "hsbrc-ea", "hsbrc-bba", "mc", "auto"]
VTK_METHODS = ["vtk-bunyk", "vtk-bunyk-linear", "vtk-zsweep", "vtk-pt"]
LABELS = {
    "koyamada": "Koyamada", "sbrc": "SBRC", "hsbrc-ea": "H-SBRC EA", "hsbrc-bba": "H-SBRC BBA",
    "mc": "Melting Cells", "auto": "Auto",
    "vtk-bunyk": "VTK Bunyk (default)", "vtk-bunyk-linear": "VTK Bunyk (linear)",
    "vtk-zsweep": "VTK ZSweep", "vtk-pt": "VTK PT (approx., Mesa GL)",
}
SHORT = {"koyamada": "Koy", "sbrc": "SBRC", "hsbrc-ea": "EA", "hsbrc-bba": "BBA", "mc": "MC",
         "auto": "Auto", "vtk-bunyk": "Bunyk", "vtk-bunyk-linear": "Bunyk-lin",
         "vtk-zsweep": "ZSweep", "vtk-pt": "PT"}


def size_text(size):
    return "%dx%d" % size


def size_label(size):
    return "%d²" % size[0] if size[0] == size[1] else "%dx%d" % size


def parse_size(text):
    if "x" in text:
        w, h = text.split("x")
        return int(w), int(h)
    return int(text), int(text)


class Runner:
    """Runs tetspan-render / tetspan-compare, logs every command and caches results by command.

    Each render writes WORKDIR/runs/TAG.json (tetspan-render --stats) and, when an image is asked
    for, WORKDIR/images/TAG.exr|png; with resume=True a run whose statistics exist for the same
    command line is not repeated."""

    def __init__(self, build, workdir, resume=False, verbose=True):
        self.bin = os.path.join(build, "bin")
        self.workdir = workdir
        self.resume = resume
        self.verbose = verbose
        for exe in ("tetspan-render", "tetspan-compare"):
            if not os.access(os.path.join(self.bin, exe), os.X_OK):
                sys.exit("%s not found in %s (build it, or pass --build)" % (exe, self.bin))
        for sub in ("runs", "images"):
            os.makedirs(os.path.join(workdir, sub), exist_ok=True)
        self.log = open(os.path.join(workdir, "bench.log"), "a")
        self.log.write("\n# %s\n" % time.strftime("%Y-%m-%d %H:%M:%S"))
        self.compare_cache = {}
        self.renders = 0
        self.render_seconds = 0.0

    def _run(self, command):
        self.log.write("$ " + " ".join(shlex.quote(c) for c in command) + "\n")
        self.log.flush()
        proc = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        # VTK's ray caster prints many "Undefined edge case" warnings on degenerate tets.
        lines = [l for l in proc.stdout.splitlines() if "Undefined edge case" not in l]
        self.log.write("\n".join(lines[-40:]) + "\n")
        if proc.returncode != 0:
            raise RuntimeError("command failed (%d): %s\n%s" % (
                proc.returncode, " ".join(command), "\n".join(lines[-20:])))
        return "\n".join(lines)

    def render(self, tag, args, image_ext=None):
        """tetspan-render ARGS --stats runs/TAG.json [--out images/TAG.EXT]; returns the stats
        dict with "image" (path or None) and "wall" (seconds of the whole process) added."""
        stats_path = os.path.join(self.workdir, "runs", tag + ".json")
        image = os.path.join(self.workdir, "images", tag + image_ext) if image_ext else None
        command = [os.path.join(self.bin, "tetspan-render")] + [str(a) for a in args] + [
            "--stats", stats_path] + (["--out", image] if image else [])
        digest = hashlib.sha1(" ".join(command).encode()).hexdigest()
        meta_path = stats_path + ".cmd"
        if self.resume and os.path.exists(stats_path) and os.path.exists(meta_path) and (
                image is None or os.path.exists(image)):
            with open(meta_path) as f:
                meta = json.load(f)
            if meta.get("digest") == digest:
                with open(stats_path) as f:
                    stats = json.load(f)
                stats["image"], stats["wall"], stats["resumed"] = image, meta["wall"], True
                stats["load"] = meta.get("load")
                return stats
        load = os.getloadavg()[0]
        started = time.time()
        self._run(command)
        wall = time.time() - started
        self.renders += 1
        self.render_seconds += wall
        with open(stats_path) as f:
            stats = json.load(f)
        with open(meta_path, "w") as f:
            json.dump({"digest": digest, "wall": wall, "load": load}, f)
        stats["image"], stats["wall"], stats["resumed"], stats["load"] = image, wall, False, load
        return stats

    def compare(self, a, b):
        """RMSE, PSNR (None if identical) and max abs error over RGBA of two images."""
        key = (a, b)
        if key not in self.compare_cache:
            out = self._run([os.path.join(self.bin, "tetspan-compare"), "--json", a, b])
            self.compare_cache[key] = json.loads(out.strip().splitlines()[-1])
        return self.compare_cache[key]

    def version(self):
        out = subprocess.run([os.path.join(self.bin, "tetspan-render"), "--version"],
                             stdout=subprocess.PIPE, text=True).stdout.strip()
        return out.replace("tetspan-render: ", "")


def timing(stats, warmup=1):
    """Median, min, max and count of the timed renders (the first `warmup` dropped)."""
    times = stats["times"][warmup:] or stats["times"]
    return {"median": statistics.median(times), "min": min(times), "max": max(times),
            "n": len(times)}


def fit_exponent(xs, ys):
    """k of y ~ x^k, least squares in log-log; None with fewer than two distinct x."""
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x > 0 and y > 0]
    if len(set(p[0] for p in pts)) < 2:
        return None
    mx = statistics.mean(p[0] for p in pts)
    my = statistics.mean(p[1] for p in pts)
    return sum((a - mx) * (b - my) for a, b in pts) / sum((a - mx) ** 2 for a, _ in pts)


def source_commit():
    """The commit of the source tree that measures ("-modified" when it has local changes; the
    benchmark reports and their plots, which a run rewrites, do not count)."""
    try:
        head = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"],
                              stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
                              check=True).stdout.strip()
        status = subprocess.run(["git", "-C", ROOT, "status", "--porcelain",
                                 "--untracked-files=no"], stdout=subprocess.PIPE,
                                stderr=subprocess.DEVNULL, text=True).stdout.splitlines()
        outputs = re.compile(r"Testing/Benchmarks/([^/]+\.md|[^/]+\.png|bench-runs\.csv)$")
        dirty = [line for line in status if not outputs.match(line[3:].strip())]
        return head + ("-modified" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def machine_info(runner):
    """CPU model, logical CPUs, memory, OS, the source commit, and the tool's VTK/ParaView/compiler
    versions (`runner.version()`, or `runner --version` where runner is a program's path)."""
    info = {"cpu": platform.processor() or "unknown", "cpus": os.cpu_count() or 1,
            "os": platform.platform(), "memory_gb": None, "cores": None, "gl": None,
            "commit": source_commit()}
    try:
        lscpu = subprocess.run(["lscpu"], stdout=subprocess.PIPE, text=True).stdout
        m = re.search(r"^Model name:\s*(.+)$", lscpu, re.M)
        if m:
            info["cpu"] = m.group(1).strip()
        cores = re.search(r"^Core\(s\) per socket:\s*(\d+)", lscpu, re.M)
        sockets = re.search(r"^Socket\(s\):\s*(\d+)", lscpu, re.M)
        if cores and sockets:
            info["cores"] = int(cores.group(1)) * int(sockets.group(1))
    except OSError:
        pass
    try:
        with open("/proc/meminfo") as f:
            kb = int(re.search(r"MemTotal:\s+(\d+)", f.read()).group(1))
        info["memory_gb"] = kb / 1024.0 ** 2
    except (OSError, AttributeError):
        pass
    info["software"] = (subprocess.run([runner, "--version"], capture_output=True, text=True)
                        .stdout.strip() if isinstance(runner, str) else runner.version())
    if os.environ.get("DISPLAY"):
        try:
            out = subprocess.run(["glxinfo", "-B"], stdout=subprocess.PIPE,
                                 stderr=subprocess.DEVNULL, text=True, timeout=20).stdout
            m = re.search(r"OpenGL renderer string:\s*(.+)", out)
            v = re.search(r"OpenGL version string:\s*(.+)", out)
            if m:
                info["gl"] = m.group(1).strip() + ((", " + v.group(1).strip()) if v else "")
        except (OSError, subprocess.SubprocessError):
            pass
    return info


def table(header, rows, align=None):
    """A Markdown table; header and rows are lists of cell strings."""
    out = ["| " + " | ".join(header) + " |",
           "|" + "|".join(align or ["---"] * len(header)) + "|"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return out


def ms(seconds):
    """Milliseconds with a sensible number of digits."""
    v = 1000.0 * seconds
    return "%.0f" % v if v >= 1000 else ("%.1f" % v if v >= 10 else "%.2f" % v)


def time_cell(t):
    """median (min-max) in ms."""
    return "%s (%s-%s)" % (ms(t["median"]), ms(t["min"]), ms(t["max"]))


def psnr_text(c):
    return "inf" if c["psnr"] is None else "%.1f" % c["psnr"]


def mb(nbytes):
    return nbytes / float(1 << 20)
