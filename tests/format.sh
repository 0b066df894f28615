#!/usr/bin/env bash
# Every C++ source file git tracks is formatted as .clang-format says (clang-format 14, the
# Debian 12 version: other versions lay out some constructs differently). Prints the files that
# are not and the command that fixes them. Usage: format.sh SOURCE_DIR. Exit 77 (skipped) without
# clang-format-14 or outside a git checkout.
set -euo pipefail
cd "$1"
if ! command -v clang-format-14 >/dev/null; then
  echo "clang-format-14 is not installed (scripts/setup.sh installs it); skipped"
  exit 77
fi
if ! git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  echo "not a git checkout; skipped"
  exit 77
fi
mapfile -t files < <(git ls-files '*.h' '*.cpp')
if ! report=$(clang-format-14 --dry-run --Werror "${files[@]}" 2>&1); then
  mapfile -t unformatted < <(grep -o '^[^:]*:[0-9]*:[0-9]*: error' <<<"$report" | cut -d: -f1 | sort -u)
  printf 'not formatted: %s\n' "${unformatted[@]}"
  echo "fix: clang-format-14 -i ${unformatted[*]}"
  exit 1
fi
echo "${#files[@]} files formatted as .clang-format says"
