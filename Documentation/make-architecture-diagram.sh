#!/usr/bin/env bash
# Draws Documentation/tetspan-targets.svg, the library and executable targets and their links,
# from CMake's own --graphviz output of a configured build tree (default build/), with the tests,
# the wrapping and ParaView's generated plugin glue left out. Needs Graphviz (dot).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cat > "$build/CMakeGraphVizOptions.cmake" <<'OPTIONS'
set(GRAPHVIZ_EXTERNAL_LIBS FALSE)
set(GRAPHVIZ_GENERATE_PER_TARGET FALSE)
set(GRAPHVIZ_GENERATE_DEPENDERS FALSE)
set(GRAPHVIZ_IGNORE_TARGETS "^Test" "^TetSpanFuzz" "^tetspan-bench" "Python" "CS$"
  "_client_server" "_server_manager" "TetSpanCoreInternal" "CxxTests")
OPTIONS
cmake --graphviz="$work/tetspan.dot" "$build" > /dev/null
dot -Tsvg "$work/tetspan.dot" -o "$root/Documentation/tetspan-targets.svg"
echo "wrote $root/Documentation/tetspan-targets.svg"
