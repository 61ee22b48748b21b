#!/usr/bin/env python3
"""Markdown table of the Step() counters in Google Benchmark JSON files (bench/results/).

  scripts/bench_table.py bench/results/<machine>-<date>-kernel.json bench/results/...-variants.json
"""
import json
import sys

COLUMNS = [("taps", "taps", "{:.0f}"), ("ratio_to_limit", "ratio_to_limit", "{:.2f}"),
           ("speedup_vs_liquid", "vs liquid", "{:.2f}"),
           ("speedup_vs_plain_loop", "vs plain loop", "{:.2f}"),
           ("speedup_vs_direct", "vs direct", "{:.2f}"), ("ns_per_step", "ns/step", "{:.1f}"),
           ("median_ns", "median ns", "{:.0f}"), ("p999_ns", "p99.9 ns", "{:.0f}"),
           ("p999_over_median", "p99.9/median", "{:.2f}"),
           ("p999_over_median_grid", "same, on the grid", "{:.2f}"),
           ("all_p999_over_median", "all steps p99.9/median", "{:.2f}"),
           ("floor_dot_p999_over_median", "floor p99.9/median", "{:.2f}"),
           ("allocs_per_step", "allocs/step", "{:.0f}"), ("state_bytes", "state bytes", "{:.0f}")]


def main(paths):
    print("| benchmark | " + " | ".join(title for _, title, _ in COLUMNS) + " |")
    print("|---" * (len(COLUMNS) + 1) + "|")
    for path in paths:
        with open(path) as f:
            data = json.load(f)
        for b in data["benchmarks"]:
            if "ratio_to_limit" not in b and "speedup_vs_direct" not in b:
                continue
            cells = [fmt.format(b[key]) if key in b else "" for key, _, fmt in COLUMNS]
            print("| " + b["name"] + " | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
