#!/usr/bin/env bash
# A gearopt bench campaign as a Slurm job array: task K of the array runs shard K/N of the campaign (runs
# pair x method x seed, run i in shard i mod N), each into its own folder; a last job, started when every
# task has succeeded, merges them into the outputs of the unsharded run (docs/user_guide.md, Campaigns on a
# cluster). Submit from the gearopt source folder (or set GEAROPT and the config paths), with N tasks:
#
#   N=8 && jid=$(sbatch --parsable --array=0-$((N - 1)) examples/cluster/bench_array.sbatch) &&
#     sbatch --dependency=afterok:$jid --export=ALL,MERGE=1,N=$N examples/cluster/bench_array.sbatch
#
# Every task builds (or reads from the cache) the FE compliance of each pair it runs: point
# GEAROPT_CACHE_DIR at a shared folder so the tasks build it once. Edit CAMPAIGN and OUT to your campaign;
# the shards and the merge must see the same input files (the merge refuses a changed one).
#SBATCH --job-name=gearopt-bench
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --output=gearopt-bench-%A_%a.log
set -euo pipefail

GEAROPT=${GEAROPT:-build/release/gearopt}
CAMPAIGN=(bench --panel configs/panel --seeds 30 --budget 20000)
OUT=${OUT:-campaign-bench}
N=${N:-${SLURM_ARRAY_TASK_COUNT:?submit with --array=0-N-1, or set N for the merge}}
export GEAROPT_CACHE_DIR=${GEAROPT_CACHE_DIR:-$PWD/gearopt-cache}

if [ "${MERGE:-0}" = 1 ]; then
  shards=()
  for ((k = 0; k < N; k++)); do shards+=("$OUT/shard-$k"); done
  exec "$GEAROPT" merge "${shards[@]}" --out "$OUT/merged"
fi
exec "$GEAROPT" "${CAMPAIGN[@]}" --shard "$SLURM_ARRAY_TASK_ID/$N" --out "$OUT/shard-$SLURM_ARRAY_TASK_ID"
