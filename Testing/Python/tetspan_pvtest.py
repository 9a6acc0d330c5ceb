# SPDX-License-Identifier: BSD-3-Clause
"""What the pvpython tests share: check() prints and records each assertion, finish() reports
and exits non-zero if any failed (ctest reads the exit status), bluntfin_reader() opens the
Blunt Fin with ParaView's Plot3D reader and the settings its binary files need."""
import os
import sys

failures = []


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


def bluntfin_reader(data_dir):
    from paraview.simple import PLOT3DReader
    return PLOT3DReader(FileName=os.path.join(data_dir, "bluntfinxyz.bin"),
                        QFileName=[os.path.join(data_dir, "bluntfinq.bin")], AutoDetectFormat=0,
                        BinaryFile=1, MultiGrid=0, HasByteCount=0, ByteOrder="BigEndian",
                        IBlanking=0, TwoDimensionalGeometry=0, ForceRead=1,
                        # Density is always read from the Q file; no derived function needed.
                        Functions=[])
