#!/usr/bin/python3
"""Two roam-eval runs with the same seed must agree (docs/results.md: the run repeats exactly).

    compare_eval_runs.py DIR_A DIR_B

Every CSV row and every summary figure must be identical, except wall-clock times (columns
and keys ending in "ms" or "seconds"), the command line and the thread count."""
import csv
import json
import os
import sys


def timing(key):
    return key.endswith("ms") or "ms_" in key or key.endswith("seconds") or key in ("command", "threads")


def strip(value):
    if isinstance(value, dict):
        return {k: strip(v) for k, v in value.items() if not timing(k)}
    if isinstance(value, list):
        return [strip(v) for v in value]
    return value


def main():
    a, b = sys.argv[1], sys.argv[2]
    for name in ("poses.csv", "goal_pe.csv", "shape_change.csv", "rotation.csv"):
        ra = list(csv.DictReader(open(os.path.join(a, name))))
        rb = list(csv.DictReader(open(os.path.join(b, name))))
        if len(ra) != len(rb):
            print(f"compare_eval_runs: {name}: {len(ra)} vs {len(rb)} rows")
            sys.exit(1)
        for i, (x, y) in enumerate(zip(ra, rb)):
            dx, dy = strip(x), strip(y)
            if dx != dy:
                diff = {k: (dx[k], dy[k]) for k in dx if dx[k] != dy.get(k)}
                print(f"compare_eval_runs: {name} row {i + 1} differs: {diff}")
                sys.exit(1)
    sa = strip(json.load(open(os.path.join(a, "summary.json"))))
    sb = strip(json.load(open(os.path.join(b, "summary.json"))))
    if sa != sb:
        print("compare_eval_runs: summary.json differs beyond timings")
        sys.exit(1)
    print(f"compare_eval_runs: {a} and {b} agree in every row and figure")


if __name__ == "__main__":
    main()
