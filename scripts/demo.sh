#!/usr/bin/env bash
# The README's first command: set everything up, then run the main job on a bundled scene.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/scripts/setup.sh"
mkdir -p "$here/out"
"$here/build/apps/psdr-restir" render "$here/data/scenes/cornell/cornell.json" \
  -o "$here/out/cornell.png" --spp 64 --method ris --candidates 8 --stats "$here/out/cornell-stats.json"
echo "demo: wrote $here/out/cornell.png (timings in out/cornell-stats.json)"
