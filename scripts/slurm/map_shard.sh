#!/usr/bin/env bash
#SBATCH --job-name=cmgatlas-maps
# One task of the array that scripts/slurm/submit.sh submits: shard K/N (K = SLURM_ARRAY_TASK_ID) of every map of
# RUN/maps.plan, with the task's CPUs. A shard already there is complete (a map folder is written whole) and is kept.
set -euo pipefail
run=${1:?usage: map_shard.sh RUN}
# shellcheck source=/dev/null
source "$run/run.env"
k=${SLURM_ARRAY_TASK_ID:?map_shard.sh runs as a task of a Slurm array (sbatch --array)}
cpus=${SLURM_CPUS_PER_TASK:-$CPUS}
echo "task $k of $SHARDS on $(hostname) with $cpus CPUs"
while read -r name args; do
  out=$run/shards/$name/$k
  if [ -f "$out/summary.json" ]; then
    echo "$name: shard $k/$SHARDS is there already"
    continue
  fi
  start=$(date +%s%N)
  # shellcheck disable=SC2086 # the plan's arguments are words without spaces
  "$CMGATLAS" map $args ${CONFIG_ARGS[@]+"${CONFIG_ARGS[@]}"} --shard "$k/$SHARDS" --jobs "$cpus" \
    --threads "$cpus" --quiet --json --out "$out" >"$run/logs/map-$name-$k.json" </dev/null
  ms=$((($(date +%s%N) - start) / 1000000))
  printf '%s: shard %s/%s in %d.%03d s\n' "$name" "$k" "$SHARDS" $((ms / 1000)) $((ms % 1000))
done <"$run/maps.plan"
