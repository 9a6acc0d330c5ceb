#!/usr/bin/env bash
# README command 2: set up, build, and run the whole test suite with ctest under a virtual X
# server. Fails when ctest finds no tests.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
scripts/setup.sh
ntests=$(cd build && ctest -N | sed -n 's/^Total Tests: *//p')
if [ -z "$ntests" ] || [ "$ntests" -eq 0 ]; then
  echo "[tests] ctest found no tests: failing" >&2
  exit 1
fi
echo "[tests] running $ntests tests"
# -noreset: Xvfb otherwise resets whenever its last client leaves, and a test that connects
# during the reset (tests run in parallel) fails with "bad X server connection".
(cd build && xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" \
  ctest --output-on-failure --no-tests=error --timeout 900 -j "$(nproc)" "$@")
# The core and the hard-case suite under AddressSanitizer/UBSan, then a bounded libFuzzer run.
"$root/scripts/run-sanitizers.sh"
