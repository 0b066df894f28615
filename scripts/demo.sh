#!/usr/bin/env bash
# The README's first command: set everything up, then run a short complete optimisation on a
# bundled scene (recover a 32x32 painting texture from grey with ReSTIR; docs/optimize.md).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/scripts/setup.sh"
mkdir -p "$here/out"
"$here/build/apps/psdr-restir" optimize "$here/data/optimize/texture_demo/config.json" -o "$here/out/texture_demo"
echo "demo: open $here/out/texture_demo/index.html (loss.csv, snapshots and the checkpoint are beside it)"
