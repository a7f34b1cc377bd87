#!/usr/bin/env bash
# Runs every command on every shipped config and writes the outputs into OUT (one folder per run), so two
# builds can be compared file by file with scripts/compare_outputs.py (a refactoring must leave them
# unchanged apart from timings):
#   scripts/shipped_outputs.sh BINARY OUT [--quick]
# --quick leaves out the slow runs (the robust optimum and the bench).
set -euo pipefail
bin=$(realpath "$1"); out=$2; quick=${3:-}
cd "$(dirname "$0")/.."
mkdir -p "$out"
run() { local name=$1; shift; "$bin" "$@" --out "$out/$name" > "$out/$name.stdout" 2> "$out/$name.stderr" || echo "exit $? $name" >> "$out/exits.txt"; }
for c in configs/*.toml; do
  n=$(basename "$c" .toml)
  [ "$n" = best_known ] && continue  # the bench's best-known values, not a case
  run "geometry-$n" geometry "$c"
  run "ste-$n" ste "$c" --positions 32
done
for n in paper_case_b paper_case_c paper_case_d paper_case_e paper_case_d_load_range; do
  run "optimize-$n" optimize "configs/$n.toml" --threads 2
done
run optimize-paper_case_d-seed3-ga optimize configs/paper_case_d.toml --strategy ga --seed 3
run optimize-paper_case_d-seed2-surrogate optimize configs/paper_case_d.toml --strategy surrogate --seed 2
run reliability-paper_case_d reliability "$out/optimize-paper_case_d/result.json" --samples 200
run harris-paper_case_d harris configs/paper_case_d.toml --compare "$out/optimize-paper_case_d/result.json" --steps 5
run dynamics-paper_case_a dynamics configs/paper_case_a.toml --steps 30
run dynamics-paper_case_d dynamics configs/paper_case_d.toml --compare "$out/optimize-paper_case_d/result.json" --steps 30
run ste-paper_case_d-optimum ste configs/paper_case_d.toml --relief "$out/optimize-paper_case_d/result.json"
if [ "$quick" != "--quick" ]; then
  run optimize-paper_case_d_robust optimize configs/paper_case_d_robust.toml
  run bench-paper_case_d bench configs/paper_case_d.toml --quick
fi
echo "outputs in $out" >&2
