#!/usr/bin/env bash
# Before/after check for refactorings that must keep every result (docs/architecture.md):
#   tests/compare_outputs.sh write PSDR_RESTIR OUTDIR   renders and differentiates every bundled scene
#                                                       at fixed seeds with that binary into OUTDIR
#   tests/compare_outputs.sh compare OLDDIR NEWDIR      every image agrees per pixel to 1e-5 relative
#                                                       (or 1e-7 absolute, for values near zero)
# Typical use: build the commit before the change in a worktree, write its outputs, write the
# change's, compare. Exit status 1 when any image differs or is missing.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
scenes=$here/data/scenes

# scene file and the parameter its derivative images are taken of
jobs=(
  "cornell/cornell.json tall_box.translate.x"
  "painting/painting.json painting.translate.x"
  "occluded_lights/occluded_lights.json box.translate.x"
  "gltf_box/box.json box.translate.x"
  "cbox_json/cbox.json cbox_luminaire.radiance.r"
)
for bench in "$scenes"/paper/*/bench.json; do
  param=$(grep -o '"param": *"[^"]*"' "$bench" | head -n 1 | sed 's/.*: *"\(.*\)"/\1/')
  jobs+=("paper/$(basename "$(dirname "$bench")")/scene.json $param")
done

write() {
  local bin=$1 out=$2
  mkdir -p "$out"
  for job in "${jobs[@]}"; do
    read -r scene param <<<"$job"
    local name=${scene//\//_}
    name=${name%.json}
    echo "compare_outputs: $scene ($param)" >&2
    "$bin" render "$scenes/$scene" -o "$out/$name.ris.exr" --method ris --spp 4 --seed 3 >/dev/null
    "$bin" render "$scenes/$scene" -o "$out/$name.restir.exr" --method restir --frames 3 --spp 2 --seed 3 >/dev/null
    "$bin" grad "$scenes/$scene" -o "$out/$name.grad-ris.exr" --param "$param" --method ris --spp 4 --seed 3 >/dev/null
    "$bin" grad "$scenes/$scene" -o "$out/$name.grad-restir.exr" --param "$param" --method restir --frames 3 \
      --spp 2 --seed 3 >/dev/null
  done
}

compare() {
  local old=$1 new=$2 failed=0 count=0 exact=0
  for a in "$old"/*.exr; do
    local b=$new/$(basename "$a")
    count=$((count + 1))
    if [ ! -f "$b" ]; then
      echo "compare_outputs: $(basename "$a") is missing from $new" >&2
      failed=$((failed + 1))
    elif ! idiff -q -fail 1e-7 -failrelative 1e-5 -warn 1e30 "$a" "$b" >/dev/null; then
      echo "compare_outputs: $(basename "$a") differs: $(idiff -fail 1e-7 -failrelative 1e-5 "$a" "$b" | grep -E 'Max error|FAILURE' | tr '\n' ' ')" >&2
      failed=$((failed + 1))
    elif idiff -q -fail 0 -warn 0 "$a" "$b" >/dev/null; then
      exact=$((exact + 1))
    fi
  done
  [ "$count" -gt 0 ] || { echo "compare_outputs: no images in $old" >&2; exit 1; }
  echo "compare_outputs: $((count - failed)) of $count images agree ($exact with every pixel identical)"
  [ "$failed" -eq 0 ]
}

case "${1:-}" in
  write) [ $# -eq 3 ] || { echo "usage: $0 write PSDR_RESTIR OUTDIR" >&2; exit 1; }; write "$2" "$3" ;;
  compare) [ $# -eq 3 ] || { echo "usage: $0 compare OLDDIR NEWDIR" >&2; exit 1; }; compare "$2" "$3" ;;
  *) echo "usage: $0 write PSDR_RESTIR OUTDIR | compare OLDDIR NEWDIR" >&2; exit 1 ;;
esac
