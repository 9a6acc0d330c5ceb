# SPDX-License-Identifier: BSD-3-Clause
"""What the pvpython tests share: parse_args() reads the options CMake passes them,
import_wrapped_modules() makes TetSpan's wrapped classes known, check() prints and records each
assertion, finish() reports and exits non-zero if any failed (ctest reads the exit status),
plot3d_reader() and bluntfin_reader() open the thesis's Plot3D files with ParaView's reader and
the settings their binary files need, child_env() is the environment of a ParaView process that
a test or benchmark starts, end_all_ranks_on_error() makes an error on one rank of a symmetric
job end the job."""
import argparse
import os
import sys

failures = []


def parse_args(description, extra=None):
    """The options CMake gives every pvpython test, plus the test's own.

    --plugin (TetSpan.so) and --data (Testing/Data) are required; --temp (where the test writes,
    default the current folder), --baseline (the baseline images' folder) and --python-dir (the
    wrapped 'tetspan' package, default next to the plugin) are optional. extra, when given, is
    called with the parser to add the test's own options. Options the parser does not know are
    ignored, so that CMake can pass the same command line to every test."""
    parser = argparse.ArgumentParser(description=description,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--plugin", required=True, help="the TetSpan plugin (TetSpan.so)")
    parser.add_argument("--data", required=True, help="the test data folder (Testing/Data)")
    parser.add_argument("--temp", default=".", help="folder for the test's output files")
    parser.add_argument("--baseline", default="", help="folder of the baseline images")
    parser.add_argument("--python-dir", default="", help="folder of the wrapped 'tetspan' "
                        "package (default: the build tree's, next to the plugin)")
    if extra is not None:
        extra(parser)
    args, _ = parser.parse_known_args()
    return args


def import_wrapped_modules(args):
    """Puts the wrapped 'tetspan' package (args.python_dir, or the build tree's site-packages next
    to args.plugin) first on sys.path and imports its modules, so that the plugin's client-side
    objects show their own API (GetTetSpanMapper and the mapper's methods). Returns the folder."""
    plugin_dir = os.path.dirname(os.path.abspath(args.plugin))
    pydir = args.python_dir or os.path.normpath(
        os.path.join(plugin_dir, "..", "..", "..", "python3", "site-packages"))
    sys.path.insert(0, pydir)
    import tetspan.TetSpanRenderers  # noqa: F401
    import tetspan.TetSpanRepresentations  # noqa: F401
    return pydir


def check(cond, what, quiet=False):
    if not quiet:
        print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)
        if quiet:
            print("FAIL " + what, file=sys.stderr)


def finish(name):
    if failures:
        print("%s: %d failure(s)" % (name, len(failures)), file=sys.stderr)
        sys.exit(1)
    print("%s: all checks passed" % name)


def end_all_ranks_on_error():
    """For a script that every rank runs (pvbatch --symmetric): an uncaught exception on one rank
    ends that process without MPI_Finalize, so that mpiexec stops the whole job. Otherwise pvbatch
    prints the traceback and finalizes, while the other ranks wait in the next collective call
    (a render's compositing, a data-information gather); OpenMPI's progress engine polls while it
    waits, so the job spins at 100% CPU instead of failing."""
    def hook(kind, value, traceback):
        sys.__excepthook__(kind, value, traceback)
        sys.stderr.flush()
        sys.stdout.flush()
        os._exit(1)
    sys.excepthook = hook


def child_env(mpiexec):
    """The environment of a child ParaView process (pvbatch, pvserver, pvpython), started by
    mpiexec when `mpiexec` is true. pvpython itself runs as an MPI singleton: its launcher's
    variables (OMPI_*, PMIX_*) would make a nested mpiexec or pvbatch take it for their own job.
    Under mpiexec, OpenMPI's run-as-root and oversubscription switches are set (CI runs as root
    on 2 cores), in the child's environment only."""
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("OMPI_", "PMIX_", "PMI_", "HYDRA_", "MPI_LOCAL"))}
    if mpiexec:
        env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
                   OMPI_MCA_rmaps_base_oversubscribe="1")
    return env


def plot3d_reader(data_dir, stem, iblanking=False):
    """ParaView's PLOT3D reader on <stem>xyz.bin and <stem>q.bin (Testing/Data/README.md)."""
    from paraview.simple import PLOT3DReader
    return PLOT3DReader(FileName=os.path.join(data_dir, stem + "xyz.bin"),
                        QFileName=[os.path.join(data_dir, stem + "q.bin")], AutoDetectFormat=0,
                        BinaryFile=1, MultiGrid=0, HasByteCount=0, ByteOrder="BigEndian",
                        IBlanking=int(iblanking), TwoDimensionalGeometry=0, ForceRead=1,
                        # Density is always read from the Q file; no derived function needed.
                        Functions=[])


def bluntfin_reader(data_dir):
    return plot3d_reader(data_dir, "bluntfin")
