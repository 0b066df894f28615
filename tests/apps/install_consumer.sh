#!/usr/bin/env bash
# Installs the library from BUILD into a temporary prefix, builds examples/consumer against it
# with find_package(psdr_restir), and runs both programs on bundled scenes.
set -euo pipefail
build=$1; source=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$source/examples/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/build" -j 2 >/dev/null
render=$("$work/build/render_scene" "$source/data/scenes/cornell/cornell.json")
echo "$render"
[[ "$render" == "128x128 mean "* ]]
gradient=$("$work/build/gradient_step" "$source/data/scenes/painting/painting.json" canvas.albedo)
echo "$gradient"
[[ "$gradient" == "loss "*", 49152 parameters, "* ]]
shape=$("$work/build/gradient_step" "$source/data/scenes/gltf_box/box.json" box.translate)
echo "$shape"
[[ "$shape" == "loss "*", 3 parameters, "* ]]
