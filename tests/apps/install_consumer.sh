#!/usr/bin/env bash
# Installs the library from BUILD into a temporary prefix, builds examples/render_scene against it
# with find_package(psdr_restir), and runs it on the bundled Cornell box.
set -euo pipefail
build=$1; source=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$source/examples/render_scene" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/build" -j 2 >/dev/null
output=$("$work/build/render_scene" "$source/data/scenes/cornell/cornell.json")
echo "$output"
[[ "$output" == "128x128 mean "* ]]
