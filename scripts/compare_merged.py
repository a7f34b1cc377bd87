#!/usr/bin/env python3
"""Compares the outputs of an unsharded run with those `gearopt merge` wrote from its shards.

Usage: compare_merged.py WHOLE_DIR MERGED_DIR
bench (bench.json): per run the best value and point, per method the median final value and the medians
of the error tables, the best-known value; then every other figure of bench.json, summary.csv and
traces.csv, timings aside (scripts/compare_outputs.py's rule). reliability (reliability.json): per sample
the p-p (samples.csv), the statistics, then every other figure. The merge's own key merged_from_shards is
not compared. Prints the figures and each difference; exits 1 if there is one.
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from compare_outputs import csv_rows, strip  # noqa: E402  (the one rule of what a timing is)


def load(path):
    with open(path, encoding="utf-8") as f:
        j = json.load(f)
    j.pop("merged_from_shards", None)
    return j


def compare_bench(a, b, diffs):
    ja, jb = load(os.path.join(a, "bench.json")), load(os.path.join(b, "bench.json"))
    runs = same_runs = methods = same_medians = 0
    for ma, mb in zip(ja["methods"], jb["methods"]):
        for ra, rb in zip(ma["runs"], mb["runs"]):
            runs += 1
            if ra == rb:
                same_runs += 1
            else:
                diffs.append(f"{ma['name']} seed {ra['seed']}: best {ra['best_um']} against {rb['best_um']}")
        methods += 1
        keys = ["median_final_value_um", "median_error_at_evals", "quartiles_error_at_evals"]
        if all(ma.get(k) == mb.get(k) for k in keys):
            same_medians += 1
        else:
            diffs.append(f"{ma['name']}: medians differ")
        print(f"  {ma['name']:<20} median final value {ma['median_final_value_um']!r} um (merged "
              f"{mb['median_final_value_um']!r})")
    if len(ja["methods"]) != len(jb["methods"]):
        diffs.append("not the same methods")
    print(f"per-run best values and points identical for {same_runs}/{runs} runs; medians identical for "
          f"{same_medians}/{methods} methods; best-known {ja['best_known']!r} (merged {jb['best_known']!r})")
    if ja["best_known"] != jb["best_known"]:
        diffs.append("best_known differs")
    return [("bench.json", strip(ja), strip(jb))]


def compare_reliability(a, b, diffs):
    ja, jb = load(os.path.join(a, "reliability.json")), load(os.path.join(b, "reliability.json"))
    ra, rb = csv_rows(os.path.join(a, "samples.csv")), csv_rows(os.path.join(b, "samples.csv"))
    same = sum(1 for x, y in zip(ra[1:], rb[1:]) if x == y)
    print(f"samples identical (errors, design, p-p): {same}/{len(ra) - 1}; mean {ja['mean_um']!r} um (merged "
          f"{jb['mean_um']!r}), std {ja['std_um']!r} (merged {jb['std_um']!r})")
    if ra != rb:
        diffs.append("samples.csv differs")
    return [("reliability.json", strip(ja), strip(jb))]


def main():
    a, b = sys.argv[1], sys.argv[2]
    diffs = []
    if os.path.exists(os.path.join(a, "bench.json")):
        figures = compare_bench(a, b, diffs)
        for name in ("summary.csv", "traces.csv"):
            if csv_rows(os.path.join(a, name)) != csv_rows(os.path.join(b, name)):
                diffs.append(f"{name} differs (timings aside)")
    else:
        figures = compare_reliability(a, b, diffs)
    for name, x, y in figures:
        if x != y:
            diffs.append(f"{name} differs (timings aside)")
    for d in diffs:
        print("difference:", d)
    print(f"{len(diffs)} difference(s)")
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main())
