#!/usr/bin/env bash
# Re-measures the figures quoted in docs/performance.md (all of them; the optimizer-benchmark tables of
# docs/optimizer.md come from `gearopt bench`, with their commands there) and prints each one under the
# command that produced it, one section per paragraph or table of docs/performance.md (the slow ones
# last), so the two are easy to compare.
#
# Usage (from anywhere; it works in the repository root): scripts/performance_figures.sh [--quick]
#   --quick  skips the slow sections (marked [slow]: the 10-seed GA runs, the 16-sample robust variant,
#            the fuzz run, bench_evaluator, the Kriging cross-check), about 1-2 min instead of about 5-15
#            (2-core machine; 99 s and 395 s in the latest runs, load average about 7-9).
# Needs build/release/gearopt (and, for the slow sections, build/release/bench_evaluator and
# build/release/bench_kriging_data; for the relief-units check build/release/gearopt_tests).
# Everything is written into a temporary folder that is removed at the end; the FE compliance cache is
# $GEAROPT_CACHE_DIR if set, else a folder inside that temporary one (the first FE build then takes a
# few seconds). Nothing is written into the repository.
# In the printed commands, gearopt is build/release/gearopt and OUT/ the temporary folder. CASE_D is the
# case D optimum of seed 1 run to its convergence stop (configs/paper_case_d.toml with `[optimizer]
# max_seconds = 0`: no time limit, so the run, its count of evaluations included, does not depend on the
# machine's load), the RESULT.json of the resolution, reliability, robust, dynamics and Harris figures; the
# script checks that it does not depend on --threads and that the default run (`gearopt optimize
# configs/paper_case_d.toml --seed 1`, stopped by its 10 s limit, so its count of evaluations varies with
# the load) reaches the same design. PAPER_D is the same converged run in the paper's design space
# (`[design_space] manufacturing_limits = false`), for the cost of the manufacturing limits.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

quick=0
for arg in "$@"; do
  case $arg in
    --quick) quick=1 ;;
    -h|--help) sed -n '2,23p' "$0"; exit 0 ;;
    *) echo "performance_figures.sh: unknown argument '$arg' (use --quick or --help)" >&2; exit 1 ;;
  esac
done

bin=build/release/gearopt
[[ -x $bin ]] || { echo "performance_figures.sh: $bin not found: build it first (cmake --build --preset release --target gearopt)" >&2; exit 1; }
W=$(mktemp -d "${TMPDIR:-/tmp}/readme-figures.XXXXXX")
trap 'rm -rf "$W"' EXIT
export GEAROPT_CACHE_DIR=${GEAROPT_CACHE_DIR:-$W/cache}

# Each section ends with its wall time (the machine is shared: noisy).
t0=$SECONDS; open=0
took() { if ((open)); then printf '    (section wall time %d s)\n' $((SECONDS - t0)); fi; t0=$SECONDS; open=1; }
section() { took; printf '\n=== %s\n' "$*"; }
# run NAME CMD...: prints the command (gearopt for the binary, OUT/ for the temporary folder) and runs it,
# stdout and stderr into OUT/NAME.log; a failing command stops the script with its log.
run() {
  local name=$1; shift
  local shown="$*"; shown=${shown//$bin/gearopt}; shown=${shown//$W\//OUT/}
  printf '$ %s\n' "$shown"
  if ! "$@" >"$W/$name.log" 2>&1; then
    echo "performance_figures.sh: the command failed; its output:" >&2; cat "$W/$name.log" >&2; exit 1
  fi
}
# pick NAME REGEX: the lines of OUT/NAME.log that match (extended regex), indented.
pick() { grep -E -- "$2" "$W/$1.log" | sed "s|$W/|OUT/|g; s/^/    /" || true; }
slow() { if ((quick)); then took; open=0; printf '\n=== [slow, skipped with --quick] %s\n' "$*"; return 1; fi; section "[slow] $*"; }
py() { python3 - "$W" "$@"; }

section "Model notes: geometry of the paper's pair and of FZG C"
run geo_a "$bin" geometry configs/paper_case_a.toml --out "$W/geo_a"
pick geo_a 'contact ratio|line of action 2b'
run geo_c "$bin" geometry configs/fzg_c14.toml --out "$W/geo_c"
pick geo_c 'contact ratio|path A[BCDE]'

section "Results table: case A (the unmodified pair)"
run ste_a "$bin" ste configs/paper_case_a.toml --out "$W/ste_a"
pick ste_a 'peak-to-peak|^  mean  |mean mesh stiffness (k0|per)|omega_n'

section "Validity limits: the largest torque of the paper pair (delta <= 0.25 m)"
printf '$ gearopt ste configs/paper_case_a.toml --torque-Nmm 1.1e7   (expected: exit 2 naming the limit)\n'
if "$bin" ste configs/paper_case_a.toml --torque-Nmm 1.1e7 --out "$W/ste_big" >"$W/ste_big.log" 2>&1; then
  echo "    exit 0: NOT refused"
else
  echo "    exit $?:"; pick ste_big 'torque'
fi

section "Results table: case D (seed 1) run to its convergence stop (CASE_D), and the default run"
sed 's/^\[optimizer\]$/[optimizer]\nmax_seconds = 0/' configs/paper_case_d.toml >"$W/case_d.toml"
grep -q '^max_seconds = 0$' "$W/case_d.toml" || { echo "performance_figures.sh: could not set max_seconds = 0" >&2; exit 1; }
printf '    (OUT/case_d.toml: configs/paper_case_d.toml with [optimizer] max_seconds = 0)\n'
run opt_d "$bin" optimize "$W/case_d.toml" --seed 1 --out "$W/CASE_D"
pick opt_d '^pipeline:|p-p \[um\]|objective '
run opt_d_t1 "$bin" optimize "$W/case_d.toml" --seed 1 --threads 1 --out "$W/CASE_D_T1"
pick opt_d_t1 'objective '
run opt_d_def "$bin" optimize configs/paper_case_d.toml --seed 1 --out "$W/DEFAULT_D"
pick opt_d_def '^pipeline:|p-p \[um\]|objective '
# same A B [KEYS]: the largest difference of the design parameters of two result.json (all of them, or
# those whose name matches the regex KEYS), their objectives and their counts of exact evaluations.
same() {
  py "$@" <<'PY'
import json, re, sys
w, a, b = sys.argv[1:4]
keys = re.compile(sys.argv[4] if len(sys.argv) > 4 else ".")
x, y = (json.load(open(f"{w}/{n}/result.json")) for n in (a, b))
px, py_ = x["parameters"], y["parameters"]
d = max(abs(px[k] - py_[k]) for k in px if keys.search(k))
print(f"    {a} vs {b}: largest parameter difference {d:.3g} ({'the same design' if d < 1e-6 else 'DIFFERENT designs'}"
      f"{'' if keys.pattern == '.' else ', parameters matching ' + keys.pattern}); objective "
      f"{x['objective']['value']:.6f} / {y['objective']['value']:.6f} um; exact evaluations "
      f"{x['exact_evaluations']} / {y['exact_evaluations']}; stop: {x['pipeline']['stop_reason']} / {y['pipeline']['stop_reason']}")
PY
}
same CASE_D CASE_D_T1
same CASE_D DEFAULT_D

section "Paper design space (PAPER_D: OUT/case_d.toml with [design_space] manufacturing_limits = false)"
printf '\n[design_space]\nmanufacturing_limits = false\n' | cat "$W/case_d.toml" - >"$W/paper_d.toml"
run opt_paper "$bin" optimize "$W/paper_d.toml" --seed 1 --out "$W/PAPER_D"
pick opt_paper '^pipeline: basin search|p-p \[um\]|objective '
same CASE_D PAPER_D 'mag|root_start'

if slow "Results: 10 seeds per strategy (the GA table)"; then
  printf '$ benchmarks/optimize_seeds.sh 10\n'
  GEAROPT=$bin benchmarks/optimize_seeds.sh 10 | sed 's/^/    /'
fi

section "Resolution: the case D optimum at N positions"
for n in 64 128 256 512 1024; do
  run "res_$n" "$bin" ste configs/paper_case_d.toml --relief "$W/CASE_D/result.json" --positions "$n" --out "$W/res_$n"
  pick "res_$n" 'peak-to-peak \(of the curve\)'
done

section "Reliability of CASE_D (100 samples) and its band table"
run rel "$bin" reliability "$W/CASE_D/result.json" --samples 100 --out "$W/rel"
pick rel 'sigma|p-p \[um\]|better than nominal|^  (<0|[0-9]+-[0-9]+|>100) |^  [a-z]+\.[a-z_]+ +[0-9.]+ |most sensitive parameter'

# paired NAME_A NAME_B: mean of the per-sample difference of two reliability runs with the same draws.
paired() {
  py "$1" "$2" <<'PY'
import csv, math, statistics, sys
w, a, b = sys.argv[1:4]
def pp(n): return [float(r["peak_to_peak_um"]) for r in csv.DictReader(open(f"{w}/{n}/samples.csv")) if r["ok"] == "1"]
x, y = pp(a), pp(b)
for n, v in ((a, x), (b, y)):
    print(f"    {n}: mean {statistics.mean(v):.4f} +- {statistics.stdev(v) / math.sqrt(len(v)):.4f} um (s.e.), std {statistics.stdev(v):.3f} um, {len(v)} samples")
d = [q - p for p, q in zip(x, y)]
print(f"    paired difference of the means ({b} - {a}): {statistics.mean(d):+.4f} +- {statistics.stdev(d) / math.sqrt(len(d)):.4f} um; "
      f"std ratio {statistics.stdev(y) / statistics.stdev(x):.3f}")
PY
}

section "Robust design (32 samples) checked with 400 fresh draws"
run rob "$bin" optimize configs/paper_case_d_robust.toml --out "$W/ROBUST"
pick rob 'p-p \[um\]|objective '
for s in 2000 3000; do
  run "rel_d_$s" "$bin" reliability "$W/CASE_D/result.json" --samples 400 --seed "$s" --out "$W/nominal_$s"
  run "rel_r_$s" "$bin" reliability "$W/ROBUST/result.json" --samples 400 --seed "$s" --out "$W/robust_$s"
  paired "nominal_$s" "robust_$s"
done

if slow "Robust design with 16 samples (configs/paper_case_d_robust.toml with [robust] samples = 16)"; then
  sed 's/^samples = 32 /samples = 16 /' configs/paper_case_d_robust.toml >"$W/robust16.toml"
  grep -q '^samples = 16 ' "$W/robust16.toml" || { echo "performance_figures.sh: could not set samples = 16" >&2; exit 1; }
  run rob16 "$bin" optimize "$W/robust16.toml" --out "$W/ROBUST16"
  pick rob16 'p-p \[um\]|objective '
  for s in 2000 3000; do
    run "rel_r16_$s" "$bin" reliability "$W/ROBUST16/result.json" --samples 400 --seed "$s" --out "$W/robust16_$s"
    paired "nominal_$s" "robust16_$s"
  done
fi

section "Dynamic check: case A against CASE_D"
run dyn "$bin" dynamics configs/paper_case_a.toml --compare "$W/CASE_D/result.json" --out "$W/dyn"
pick dyn 'sweeps done|omega_n|period doubling|contact loss|back-side impact|largest|compare vs'

section "Harris map: case A and CASE_D, 10 % to 150 %"
run harris "$bin" harris configs/paper_case_a.toml --compare "$W/CASE_D/result.json" --out "$W/harris"
pick harris 'torque|^ +[0-9.]+ +[0-9.]+ +[0-9.]+ +[0-9.]+$|min .* max|loads in'

section "Load range (LOAD_RANGE below) against CASE_D"
run opt_lr "$bin" optimize configs/paper_case_d_load_range.toml --out "$W/LOAD_RANGE"
pick opt_lr 'objective '
run harris_lr "$bin" harris configs/paper_case_a.toml --compare "$W/CASE_D/result.json" --compare "$W/LOAD_RANGE/result.json" --from 0.5 --to 1.0 --steps 11 --out "$W/harris_lr"
pick harris_lr 'torque|^ +[0-9.]+ +[0-9.]+ +[0-9.]+ +[0-9.]+ +[0-9.]+$|min .* max'
py <<'PY'
import json, sys
h = json.load(open(f"{sys.argv[1]}/harris_lr/harris.json"))
d = h["designs"]
# designs: the unmodified pair first, then the --compare files in order (CASE_D, LOAD_RANGE).
worst = [max(x["peak_to_peak_um"]) for x in d]
print(f"    worst p-p over 50-100 %: CASE_D {worst[1]:.3f} um, LOAD_RANGE {worst[2]:.3f} um: ratio {100 * worst[2] / worst[1]:.1f} % (target <= 70 %)")
PY
run harris_lr2 "$bin" harris configs/paper_case_a.toml --compare "$W/CASE_D/result.json" --compare "$W/LOAD_RANGE/result.json" --out "$W/harris_lr2"
pick harris_lr2 '^ +(470|705)\.00 '

section "Relief units (test)"
if [[ -x build/release/gearopt_tests ]]; then
  printf '$ build/release/gearopt_tests "[relief]"\n'
  build/release/gearopt_tests "[relief]" 2>&1 | tail -n 3 | sed 's/^/    /'
else
  echo "    build/release/gearopt_tests not built: not checked"
fi

section "Tooth-pair stiffness (N/(mm um) per face width)"
run ste_c "$bin" ste configs/fzg_c14.toml --out "$W/ste_c"
for c in ste_c ste_a; do
  py "$c" <<'PY'
import json, sys
w, n = sys.argv[1:3]
t = json.load(open(f"{w}/{n}/ste.json"))["tooth_pair_stiffness"]
m, i = t["model"], t["iso_6336_1_method_b"]
cfg = "configs/fzg_c14.toml" if n == "ste_c" else "configs/paper_case_a.toml"
print(f"    {cfg} ({m['torque_Nmm'] / 1000:.0f} N m): c' bodies {m['c_prime_with_body']:.3f}, no body {m['c_prime_without_body']:.3f}, "
      f"ISO c'_th*C_B {i['c_prime_th_C_B']:.3f} ({i['c_prime']:.3f}); c_ga bodies/no body {m['c_gamma_alpha_with_body']:.3f} / "
      f"{m['c_gamma_alpha_without_body']:.3f}, ISO c_ga th {i['c_gamma_alpha_th']:.3f} ({i['c_gamma_alpha']:.3f})")
print(f"      body share of the single-pair deflection {100 * m['body_share_of_single_pair_deflection']:.1f} %; "
      f"model vs ISO c'_th*C_B: bodies {100 * (m['c_prime_with_body'] / i['c_prime_th_C_B'] - 1):+.1f} %, "
      f"no body {100 * (m['c_prime_without_body'] / i['c_prime_th_C_B'] - 1):+.1f} %")
PY
done
printf '    (the same ste run of configs/fzg_c14.toml gives the Results-table row "FZG C single-pair stiffness")\n'

if slow "Fuzzing (a few minutes on 2 cores)"; then
  printf '$ python3 benchmarks/fuzz_configs.py --count 1000 --seed 1\n'
  # The fuzz run's failure exit (1) is a figure, not an error of this script.
  python3 benchmarks/fuzz_configs.py --binary "$bin" --count 1000 --seed 1 --keep "$W/fuzz-failures" 2>&1 \
    | sed "s|$W/|OUT/|g; s/^/    /" || true
fi

if slow "Exact evaluator (bench_evaluator, all sections)"; then
  printf '$ build/release/bench_evaluator\n'
  build/release/bench_evaluator 2>&1 | sed 's/^/    /'
fi

if slow "Kriging cross-check"; then
  printf '$ /usr/bin/python3 benchmarks/kriging_vs_sklearn.py\n'
  /usr/bin/python3 benchmarks/kriging_vs_sklearn.py "$W/kriging" 2>&1 | sed 's/^/    /'
fi

section "Not re-measured by this script"
open=0
cat <<'EOF'
    the optimizer-benchmark tables of docs/optimizer.md (gearopt bench; their commands are quoted
    there); the build figures of docs/performance.md (clean builds, measured at the commits it names);
    the historical figures it marks as earlier (the sampled optimum before the extremes were located);
    the CI time of the first 60 fuzz cases (.ci/run).
EOF
