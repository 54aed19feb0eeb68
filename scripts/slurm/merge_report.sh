#!/usr/bin/env bash
#SBATCH --job-name=cmgatlas-report
# The job after the shard tasks (scripts/slurm/submit.sh): merges the shards of every map of RUN/maps.plan into
# RUN/maps/NAME, then builds the report from them into RUN/report (`cmgatlas report --maps`).
set -euo pipefail
run=${1:?usage: merge_report.sh RUN}
# shellcheck source=/dev/null
source "$run/run.env"
cpus=${SLURM_CPUS_PER_TASK:-$CPUS}
while read -r name _; do
  parts=()
  for ((k = 0; k < SHARDS; k++)); do parts+=("$run/shards/$name/$k"); done
  "$CMGATLAS" merge --out "$run/maps/$name" "${parts[@]}" >"$run/logs/merge-$name.txt"
  tail -n 1 "$run/logs/merge-$name.txt"
done <"$run/maps.plan"
"$CMGATLAS" report --maps "$run/maps" --preset "$PRESET" ${CONFIG_ARGS[@]+"${CONFIG_ARGS[@]}"} --jobs "$cpus" \
  --out "$run/report" ${REPORT_ARGS[@]+"${REPORT_ARGS[@]}"}
