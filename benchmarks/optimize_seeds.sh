#!/usr/bin/env bash
# Issue-4 experiment: the paper's GA and the surrogate GA (each with and without the polish stage
# reported separately) on paper case D for seeds 1..N; prints median and quartiles of the final exact
# objective, the reduction against the unmodified pair and the exact-evaluation counts.
# Usage: benchmarks/optimize_seeds.sh [N=10] [CONFIG=configs/paper_case_d.toml]
set -euo pipefail
n=${1:-10}
cfg=${2:-configs/paper_case_d.toml}
bin=${GEAROPT:-./build/release/gearopt}
out=$(mktemp -d)
for strategy in ga surrogate; do
  for seed in $(seq 1 "$n"); do
    "$bin" optimize "$cfg" --strategy "$strategy" --seed "$seed" --out "$out/$strategy-$seed" >/dev/null 2>&1
  done
done
python3 - "$out" "$n" <<'PY'
import json, statistics, sys
out, n = sys.argv[1], int(sys.argv[2])
def q(v):
    v = sorted(v); qs = statistics.quantiles(v, n=4, method="inclusive")
    return f"median {statistics.median(v):.4f} [q25 {qs[0]:.4f}, q75 {qs[2]:.4f}]"
for s in ("ga", "surrogate"):
    r = [json.load(open(f"{out}/{s}-{i}/result.json")) for i in range(1, n + 1)]
    pre = [x["ga"]["best_um"] for x in r]; fin = [x["ste_peak_to_peak_um"] for x in r]
    red = [x["reduction_percent"] for x in r]; ev = [x["ga"]["evaluations"] for x in r]
    pol = [x["polish"]["evaluations"] for x in r]; tot = [x["exact_evaluations"] for x in r]
    base = r[0]["baseline_peak_to_peak_um"]
    print(f"{s:10s} seeds {n}: baseline p-p {base:.4f} um")
    print(f"  GA final p-p [um]        {q(pre)}  (GA exact evaluations median {statistics.median(ev):.0f})")
    print(f"  after polish p-p [um]    {q(fin)}  (polish evaluations median {statistics.median(pol):.0f}, max {max(pol)})")
    print(f"  reduction [%]            {q(red)}")
    print(f"  exact evaluations in all median {statistics.median(tot):.0f}, max {max(tot)}")
PY
rm -rf "$out"
