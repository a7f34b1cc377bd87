#!/usr/bin/env bash
# A sharded bench through a real engine on this machine, merged and compared with the unsharded run (CTest
# `shard_engine`, labels slow and engine; .ci/run). The campaign: case D (its surrogate decision pinned, below), pipeline
# and pagmo-cmaes, 4 seeds, budget 300 (8 runs), as shards 0/2 and 1/2 run side by side by GNU parallel
# (xargs -P 2 where parallel is missing), then `gearopt merge`, then scripts/compare_merged.py: the same
# per-run best values and points, the same medians, every other figure of bench.json, summary.csv and
# traces.csv equal, timings aside. Prints the engine it used. Usage: check_shards.sh [GEAROPT_BINARY]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
gearopt="$(realpath "${1:-$root/build/release/gearopt}")"
out="$(mktemp -d "${TMPDIR:-/tmp}/gearopt-shards-XXXXXX")"
trap 'rm -rf "$out"' EXIT
cd "$root"
# The pipeline's surrogate decision is pinned (surrogate = "off", as the rule decides for case D on a quiet
# machine): "auto" decides on measured wall time, and under the load of the shards running side by side a
# run can decide otherwise than the unsharded one (seen in CI: pipeline seed 2, 1.460077 against 1.469455 um).
sed 's/^\[optimizer\]$/[optimizer]\nsurrogate = "off"/' configs/paper_case_d.toml >"$out/paper_case_d.toml"
grep -q '^surrogate = "off"' "$out/paper_case_d.toml" || { echo "check_shards: could not pin the surrogate"; exit 1; }
campaign=(bench "$out/paper_case_d.toml" --best-known-file configs/best_known.toml --seeds 4 --budget 300
          --methods pipeline,pagmo-cmaes)

start=$(date +%s)
"$gearopt" "${campaign[@]}" --out "$out/whole" >"$out/whole.log" 2>&1 || { cat "$out/whole.log"; exit 1; }

if command -v parallel >/dev/null; then
  echo "check_shards: engine: GNU parallel $(parallel --version | head -1 | awk '{print $3}'), 2 jobs"
  parallel --will-cite --halt now,fail=1 -j 2 \
    "$gearopt" "${campaign[@]}" --shard {}/2 --out "$out/shard{}" '>' "$out/shard{}.log" '2>&1' ::: 0 1 ||
    { cat "$out"/shard*.log; exit 1; }
else
  echo "check_shards: engine: xargs -P 2 (GNU parallel is not installed)"
  printf '%s\n' 0 1 | xargs -P 2 -I{} sh -c '"$0" "$@" --shard {}/2 --out "'"$out"'/shard{}" >"'"$out"'/shard{}.log" 2>&1' \
    "$gearopt" "${campaign[@]}" || { cat "$out"/shard*.log; exit 1; }
fi
grep -h "done:" "$out"/shard*.log
"$gearopt" merge "$out/shard1" "$out/shard0" --out "$out/merged" >"$out/merge.log" 2>&1 || { cat "$out/merge.log"; exit 1; }
grep -A2 "^gearopt merge:" "$out/merge.log"
python3 scripts/compare_merged.py "$out/whole" "$out/merged"
echo "check_shards: the merged bench equals the unsharded one ($(($(date +%s) - start)) s)"
