#!/usr/bin/env bash
# Builds the libFuzzer targets (Clang, ASan+UBSan, build-fuzz/) and runs them on their seed corpora
# fuzz/corpus/<loader> in two lanes (one per core), each lane 2 × PSDR_FUZZ_SECONDS (default 60)
# long and shared evenly by its targets: mesh and gltf get S each, scene_json, mitsuba_xml and
# optimize_config 2S/3 each, so the stage takes 2S whatever the number of targets. Runs use
# -seed=1, so a longer local run with the same seed explores what CI explores first. A crash,
# sanitizer report, leak or timeout fails the run and leaves the input in build-fuzz/artifacts/:
# fix the bug, then move the input to fuzz/regressions/<loader>/ (replayed by ctest).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${PSDR_FUZZ_BUILD_DIR:-$here/build-fuzz}
seconds=${PSDR_FUZZ_SECONDS:-60}
lanes=("mesh gltf" "scene_json mitsuba_xml optimize_config")
loaders=(${lanes[@]})

CXX=${PSDR_FUZZ_CXX:-clang++} cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Debug -DPSDR_FUZZ=ON \
  -DPSDR_BUILD_TESTS=OFF -DPSDR_BUILD_BENCH=OFF -DPSDR_BUILD_APPS=OFF >/dev/null
cmake --build "$build" -j "$(nproc)" --target "${loaders[@]/#/fuzz_}"

export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$here/cmake/ubsan.supp"
export LSAN_OPTIONS="suppressions=$here/cmake/lsan.supp"
mkdir -p "$build/artifacts"
fuzz() {
  local loader=$1 time=$2 corpus="$build/corpus/$1"
  rm -rf "$corpus" && mkdir -p "$corpus"  # new inputs of this run only; the seeds stay untouched
  if "$build/fuzz/fuzz_$loader" -seed=1 -max_total_time="$time" -timeout=20 -rss_limit_mb=2048 -max_len=65536 \
    -print_final_stats=1 -artifact_prefix="$build/artifacts/$loader-" "$corpus" "$here/fuzz/corpus/$loader" \
    >"$build/fuzz_$loader.log" 2>&1; then
    echo "fuzz_$loader: $(grep -a -o 'stat::number_of_executed_units: [0-9]*' "$build/fuzz_$loader.log" | grep -o '[0-9]*$') executions in $time s, no failure"
  else
    echo "fuzz_$loader: FAILED; inputs in $build/artifacts/" >&2
    tail -n 60 "$build/fuzz_$loader.log" >&2
    return 1
  fi
}
# A lane runs its targets one after another; it fails when one of them does (and carries on).
lane() {
  local targets=($1) failed=0
  for loader in "${targets[@]}"; do fuzz "$loader" $((2 * seconds / ${#targets[@]})) || failed=1; done
  return $failed
}
pids=()
for l in "${lanes[@]}"; do lane "$l" & pids+=($!); done
status=0
for pid in "${pids[@]}"; do wait "$pid" || status=1; done
exit $status
