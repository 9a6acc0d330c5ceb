#!/usr/bin/env bash
# Takes Documentation/tetspan-paraview-gui.png: a genuine screenshot of the whole ParaView window
# under Xvfb. The GUI test script (Testing/Python/TestGUITetSpanRepresentation.py, with
# TETSPAN_GUI_KEEP=1 so that the GUI stays up) loads the plugin and shows the Blunt Fin with
# "TetSpan Volume"; tetspan-paraview-gui.xml then filters the Properties panel to the TetSpan
# group, and `xwd -root` dumps the screen once the event loop has painted it: Mesa's software GLX
# draws the render view into the X window, so the dump has its real pixels (+extension GLX only
# makes the requirement explicit; Debian's Xvfb enables GLX by default).
# Usage: Documentation/make-gui-screenshot.sh [build-dir] [out.png]   (needs paraview, xvfb-run, xwd)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$(cd "${1:-$root/build}" && pwd)"
out="$(realpath -m "${2:-$root/Documentation/tetspan-paraview-gui.png}")"
size=1400x900

if [ -z "${TETSPAN_IN_XVFB:-}" ]; then
  exec env TETSPAN_IN_XVFB=1 xvfb-run -a -s "-screen 0 ${size}x24 +extension GLX -noreset" \
    "$0" "$build" "$out"
fi

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
export TETSPAN_PLUGIN="$build/lib/paraview-5.11/plugins/TetSpan/TetSpan.so"
export TETSPAN_DATA="$root/Testing/Data"
export TETSPAN_BASELINE="$root/Testing/Data/Baseline/TestGUITetSpanRepresentation.png"
export TETSPAN_TEMP="$tmp" TETSPAN_GUI_KEEP=1
paraview --dr -geometry "$size+0+0" \
  "--script=$root/Testing/Python/TestGUITetSpanRepresentation.py" \
  "--test-script=$root/Documentation/tetspan-paraview-gui.xml" >"$tmp/paraview.log" 2>&1 &
pid=$!
log="$tmp/TestGUITetSpanRepresentation.log"
for _ in $(seq 120); do
  if grep -q "^result:" "$log" 2>/dev/null || ! kill -0 "$pid" 2>/dev/null; then break; fi
  sleep 1
done
# Let the event loop paint the window and play the XML event.
sleep 5
ok=0
grep -q "^result: ok" "$log" 2>/dev/null && ok=1
if ((ok)); then xwd -root -silent >"$tmp/screen.xwd"; fi
kill "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
if ! ((ok)); then
  echo "the GUI script failed:" >&2
  cat "$log" "$tmp/paraview.log" >&2 || true
  exit 1
fi
python3 "$root/Documentation/xwd2png.py" "$tmp/screen.xwd" "$out"
echo "wrote $out"
