#!/usr/bin/env bash
# Sanitizer and fuzz job: configures a second, core-only build (no VTK) with
# AddressSanitizer + UndefinedBehaviorSanitizer, builds it, runs its ctest (core tests, the
# hard-case suite, the soak test, the fuzz-corpus replay) and then the libFuzzer harness for a
# bounded time. Exits non-zero on any failure, sanitizer report or fuzzer finding.
#
# Environment:
#   TETSPAN_ASAN_BUILD    build folder (default: <repo>/build-asan)
#   TETSPAN_FUZZ_SECONDS  fuzzing time in seconds (default 60; 0 skips fuzzing)
#   TETSPAN_JOBS          parallel build/test jobs (default: nproc)
# The fuzzer needs clang with libFuzzer (Debian: clang, libclang-rt-14-dev in scripts/packages.txt).
# Without clang the sanitizer build uses the default compiler and fuzzing is skipped, which fails
# the job under CI (CI=true) and only warns otherwise.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TETSPAN_ASAN_BUILD:-$root/build-asan}"
fuzz_seconds="${TETSPAN_FUZZ_SECONDS:-60}"
jobs="${TETSPAN_JOBS:-$(nproc)}"

compiler_args=()
have_clang=0
if command -v clang++ >/dev/null 2>&1 && command -v clang >/dev/null 2>&1; then
  have_clang=1
  compiler_args=(-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++)
  # A cache made with another compiler cannot be switched in place.
  if [ -f "$build/CMakeCache.txt" ] &&
    ! grep -q '^CMAKE_CXX_COMPILER:[A-Z]*=.*clang++' "$build/CMakeCache.txt"; then
    echo "[sanitizers] $build was configured with another compiler: starting afresh"
    rm -rf "$build"
  fi
else
  echo "[sanitizers] WARNING: clang++ not found: sanitizer build with the default compiler," \
    "no fuzzing" >&2
fi

echo "[sanitizers] configuring $build (core only, ASan + UBSan)"
cmake -S "$root" -B "$build" -G Ninja \
  -DTETSPAN_CORE_ONLY=ON -DTETSPAN_ENABLE_SANITIZERS=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "${compiler_args[@]}"
cmake --build "$build" -j "$jobs"

asan_defaults=detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=1
asan_defaults=$asan_defaults:strict_init_order=1:check_initialization_order=1
export ASAN_OPTIONS="${ASAN_OPTIONS:-$asan_defaults}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

echo "[sanitizers] running ctest"
(cd "$build" && ctest --output-on-failure --no-tests=error --timeout 900 -j "$jobs")

if [ "$fuzz_seconds" -le 0 ]; then
  echo "[sanitizers] fuzzing skipped (TETSPAN_FUZZ_SECONDS=$fuzz_seconds)"
  exit 0
fi
if [ "$have_clang" -ne 1 ] || [ ! -x "$build/bin/TetSpanFuzzRenderer" ]; then
  echo "[sanitizers] no libFuzzer binary (needs clang++ and libclang-rt-14-dev)" >&2
  if [ "${CI:-}" = "true" ]; then
    exit 1
  fi
  exit 0
fi
# New inputs go to a working corpus kept in the build folder (reused by later runs); the seed
# corpus in the source tree is only read. Findings land in fuzz-artifacts/.
work="$build/fuzz-corpus"
artifacts="$build/fuzz-artifacts"
mkdir -p "$work" "$artifacts"
echo "[sanitizers] fuzzing for ${fuzz_seconds}s (corpus: $work + Testing/Fuzz/corpus)"
set +e
"$build/bin/TetSpanFuzzRenderer" -max_total_time="$fuzz_seconds" -timeout=30 -rss_limit_mb=4096 \
  -max_len=512 -print_final_stats=1 -artifact_prefix="$artifacts/" \
  "$work" "$root/Testing/Fuzz/corpus"
rc=$?
set -e
if [ "$rc" -ne 0 ]; then
  echo "[sanitizers] the fuzzer found a failing input (rc $rc): see $artifacts;" \
    "reproduce with $build/bin/TetSpanFuzzReplay <file>" \
    "(TETSPAN_FUZZ_VERBOSE=1 prints the case)" >&2
  exit "$rc"
fi
echo "[sanitizers] clean"
