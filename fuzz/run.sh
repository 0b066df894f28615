#!/usr/bin/env bash
# Builds the libFuzzer targets (Clang, ASan+UBSan, build-fuzz/) and runs them on their seed corpora
# fuzz/corpus/<loader> in two lanes (one per core): mesh and gltf in one, scene_json, mitsuba_xml
# and optimize_config in the other, about 100 s per lane on the CI machine.
# A run is a fixed number of executions from a fixed seed (PSDR_FUZZ_SEED, default 1), not a
# time, with address randomisation off (setarch -R, where the system allows it): with randomised
# addresses two runs of one binary explore differently (392 and 397 new inputs in 20,000
# executions, measured; libFuzzer mutates with the operands of the code's comparisons, and
# pointers are among them), without they are identical on one machine. Another machine can still
# explore differently (its environment moves the stack), so a CI failure may need a longer hunt
# here to reproduce: PSDR_FUZZ_FACTOR (default 1) multiplies the executions, another seed explores
# elsewhere. A time cap of 5 × the nominal time stops a run that slows down; it is reported.
# A crash, sanitizer report, leak or timeout fails the run and leaves the input in
# build-fuzz/artifacts/: fix the bug, then move the input to fuzz/regressions/<loader>/ (replayed by
# ctest).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${PSDR_FUZZ_BUILD_DIR:-$here/build-fuzz}
seed=${PSDR_FUZZ_SEED:-1}
factor=${PSDR_FUZZ_FACTOR:-1}
lanes=("mesh gltf" "scene_json mitsuba_xml optimize_config")
loaders=(${lanes[@]})
# Executions per target (about 50, 50, 30, 35 and 35 s in CI).
declare -A runs=([mesh]=60000 [gltf]=30000 [scene_json]=20000 [mitsuba_xml]=50000 [optimize_config]=50000)
declare -A seconds=([mesh]=50 [gltf]=50 [scene_json]=30 [mitsuba_xml]=35 [optimize_config]=35)

CXX=${PSDR_FUZZ_CXX:-clang++} cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Debug -DPSDR_FUZZ=ON \
  -DPSDR_BUILD_TESTS=OFF -DPSDR_BUILD_BENCH=OFF -DPSDR_BUILD_APPS=OFF >/dev/null
cmake --build "$build" -j "$(nproc)" --target "${loaders[@]/#/fuzz_}"

export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$here/cmake/ubsan.supp"
export LSAN_OPTIONS="suppressions=$here/cmake/lsan.supp"
mkdir -p "$build/artifacts"
fixed_addresses=()
if setarch "$(uname -m)" -R true 2>/dev/null; then fixed_addresses=(setarch "$(uname -m)" -R); fi
fuzz() {
  local loader=$1 corpus="$build/corpus/$1" log="$build/fuzz_$1.log"
  local n=$((runs[$1] * factor)) cap=$((5 * seconds[$1] * factor))
  rm -rf "$corpus" && mkdir -p "$corpus"  # new inputs of this run only; the seeds stay untouched
  if "${fixed_addresses[@]}" "$build/fuzz/fuzz_$loader" -seed="$seed" -runs="$n" -max_total_time="$cap" -reload=0 -timeout=20 -rss_limit_mb=2048 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$build/artifacts/$loader-" "$corpus" "$here/fuzz/corpus/$loader" \
    >"$log" 2>&1; then
    local done_runs elapsed
    done_runs=$(grep -a -o 'stat::number_of_executed_units: [0-9]*' "$log" | grep -o '[0-9]*$')
    elapsed=$(grep -a -o 'Done [0-9]* runs in [0-9]* second' "$log" | grep -o 'in [0-9]*' | grep -o '[0-9]*')
    if [ "$done_runs" -lt "$n" ]; then
      echo "fuzz_$loader: stopped by the ${cap} s cap after $done_runs of $n executions (seed $seed), no failure"
    else
      echo "fuzz_$loader: $done_runs executions (seed $seed) in ${elapsed:-?} s, no failure"
    fi
  else
    echo "fuzz_$loader: FAILED (seed $seed, $n executions); inputs in $build/artifacts/" >&2
    tail -n 60 "$log" >&2
    return 1
  fi
}
# A lane runs its targets one after another; it fails when one of them does (and carries on).
lane() {
  local targets=($1) failed=0
  for loader in "${targets[@]}"; do fuzz "$loader" || failed=1; done
  return $failed
}
pids=()
for l in "${lanes[@]}"; do lane "$l" & pids+=($!); done
status=0
for pid in "${pids[@]}"; do wait "$pid" || status=1; done
exit $status
