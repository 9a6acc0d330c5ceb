#!/usr/bin/env bash
# README command 1: set up, build, and render the embedded NASA Blunt Fin (tetrahedralized) to
# out/bluntfin.png with TetSpan's renderer, printing the render time.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
scripts/setup.sh
mkdir -p out
build/bin/tetspan-render \
  --xyz Testing/Data/bluntfinxyz.bin --q Testing/Data/bluntfinq.bin --scalar Density \
  --algorithm koyamada --sampling exact --size 600x600 --view 0,0,0 --repeat 5 \
  --out out/bluntfin.png --stats out/bluntfin.json
