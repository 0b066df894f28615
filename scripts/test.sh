#!/usr/bin/env bash
# The README's second command (and CI's): set everything up, then run the whole test suite.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/scripts/setup.sh"
cd "$here/build"
ctest --output-on-failure -j "$(nproc)" --timeout 900
# Reliability (docs/robustness.md): the quick tests under ASan+UBSan, then each fuzz target for a
# bounded time.
"$here/scripts/sanitize.sh"
"$here/fuzz/run.sh"
