# SPDX-License-Identifier: BSD-3-Clause
"""Pass/fail bookkeeping shared by the pvpython tests: check() prints and records each
assertion, finish() reports and exits non-zero if any failed (ctest reads the exit status)."""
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
