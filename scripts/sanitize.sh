#!/usr/bin/env bash
# The quick tests again in an ASan+UBSan build (build-asan/, -O1 -g, asserts on, no benchmarks):
# any sanitizer report aborts its test, so the run fails. See docs/robustness.md.
#   PSDR_ASAN_BUILD_DIR=dir   build directory (default: build-asan)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${PSDR_ASAN_BUILD_DIR:-$here/build-asan}
# The build runs the test binaries too (GoogleTest discovery), so the options apply from here on.
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1:strict_string_checks=1:check_initialization_order=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$here/cmake/ubsan.supp"
export LSAN_OPTIONS="suppressions=$here/cmake/lsan.supp"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Debug -DPSDR_SANITIZE=ON -DPSDR_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j "$(nproc)"
ctest --test-dir "$build" -L quick --output-on-failure -j "$(nproc)" --timeout 900
