#!/usr/bin/env python3
"""Compare the equal-time ratios of two psdr-bench runs (issue 9: "the numbers reproduce across
two runs within the stated noise").

    bench/compare_runs.py RUN_A RUN_B

RUN_A and RUN_B are psdr-bench output directories (their results.jsonl). For every suite and
variant present in both, prints the error at the common time over the anchor's in each run, their
ratio, and the spread of all ratios: the median and the largest |log| difference between the runs.
"""
import json
import math
import sys
from pathlib import Path


def ratios(run: Path) -> dict:
    found = {}
    for line in (run / "results.jsonl").read_text().splitlines():
        record = json.loads(line)
        if record.get("kind") == "equal_time" and record["variant"] != record["anchor"]:
            found[(record["suite"], record["variant"], record["anchor"])] = record["error_ratio_to_anchor"]
    return found


def main() -> int:
    if len(sys.argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    a, b = (ratios(Path(arg)) for arg in sys.argv[1:])
    common = sorted(set(a) & set(b))
    if not common:
        print("compare_runs: no suite/variant in both runs", file=sys.stderr)
        return 1
    print("| suite | variant / anchor | run A | run B | B / A |")
    print("|---|---|---|---|---|")
    logs = []
    for suite, variant, anchor in common:
        ra, rb = a[(suite, variant, anchor)], b[(suite, variant, anchor)]
        logs.append(abs(math.log(rb / ra)))
        print(f"| {suite} | {variant} / {anchor} | {ra:.2f} | {rb:.2f} | {rb / ra:.2f} |")
    logs.sort()
    median = logs[len(logs) // 2]
    print(f"\n{len(common)} ratios; run-to-run factor: median {math.exp(median):.2f}, "
          f"90th percentile {math.exp(logs[int(0.9 * (len(logs) - 1))]):.2f}, max {math.exp(logs[-1]):.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
