#!/usr/bin/env bash
# Submits a report's maps to Slurm as an array job of shard tasks, and a job that runs after them (afterok) to merge
# the shards and build the report from them (`cmgatlas report --maps`). Everything of the run is in one folder, RUN:
#   run.env, maps.plan      what the jobs run (the settings below; `cmgatlas report --plan-maps`)
#   shards/NAME/K           shard K of map NAME (written whole, or not at all: a killed task leaves nothing half)
#   maps/NAME, report/      the merged maps and the report
#   logs/                   one log per task, per merge and of the report
#   jobs.env                the job ids of the last submission
#
#   scripts/slurm/submit.sh --run RUN --shards N [--cpus C] [--preset P] [--config F] [--time T]
#                           [--partition P] [--report-arg ARG]... [--cmgatlas BIN]
#   scripts/slurm/submit.sh --run RUN --rerun K[,K...]   a failed or timed-out task again, then the merge and report
#
# Task K of the array computes shard K/N of every map of the plan with C CPUs (--cpus-per-task=C, and the map's
# --jobs C --threads C). N is at most 16 (a shard holds whole continuation chains).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
run='' shards='' cpus=2 preset=paper config='' time_limit='' partition='' rerun=''
report_args=()
cmgatlas=$(cd "$here/../.." && pwd)/build/cmgatlas

usage() { sed -n '2,15p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2; exit 2; }
die() { echo "submit: $*" >&2; exit 2; }

while [ $# -gt 0 ]; do
  case $1 in
    --run) run=${2:?}; shift 2 ;;
    --shards) shards=${2:?}; shift 2 ;;
    --cpus) cpus=${2:?}; shift 2 ;;
    --preset) preset=${2:?}; shift 2 ;;
    --config) config=${2:?}; shift 2 ;;
    --time) time_limit=${2:?}; shift 2 ;;
    --partition) partition=${2:?}; shift 2 ;;
    --report-arg) report_args+=("${2?}"); shift 2 ;;
    --cmgatlas) cmgatlas=${2:?}; shift 2 ;;
    --rerun) rerun=${2:?}; shift 2 ;;
    -h | --help) usage ;;
    *) die "unknown option $1 (see --help)" ;;
  esac
done
[ -n "$run" ] || die "--run RUN: required (the run's folder, on a file system every node sees)"
command -v sbatch >/dev/null || die "sbatch not found: run this on a Slurm login node"
mkdir -p "$run"
run=$(cd "$run" && pwd)

# shellcheck disable=SC2153 # CPUS, SHARDS, TIME, PARTITION and REPORT_JOB come from run.env and jobs.env
submit_jobs() {  # $1: the --array spec; submits the tasks and the merge-and-report job after them
  local array=$1 maps_job report_job sbatch_common=()
  [ -n "$TIME" ] && sbatch_common+=(--time="$TIME")
  [ -n "$PARTITION" ] && sbatch_common+=(--partition="$PARTITION")
  maps_job=$(sbatch --parsable --array="$array" --cpus-per-task="$CPUS" --job-name=cmgatlas-maps \
    --output="$run/logs/map-%a-job%A.out" ${sbatch_common[@]+"${sbatch_common[@]}"} "$here/map_shard.sh" "$run")
  maps_job=${maps_job%%;*}
  report_job=$(sbatch --parsable --dependency="afterok:$maps_job" --kill-on-invalid-dep=yes --cpus-per-task="$CPUS" \
    --job-name=cmgatlas-report --output="$run/logs/report.out" ${sbatch_common[@]+"${sbatch_common[@]}"} \
    "$here/merge_report.sh" "$run")
  report_job=${report_job%%;*}
  printf 'MAPS_JOB=%s\nREPORT_JOB=%s\n' "$maps_job" "$report_job" >"$run/jobs.env"
  echo "submitted: shard tasks $maps_job (array $array), merge and report $report_job (after them)"
  echo "a task that failed or ran out of time: $0 --run $run --rerun K"
}

if [ -n "$rerun" ]; then
  [ -f "$run/run.env" ] || die "--rerun: $run/run.env is missing (not a submitted run)"
  # shellcheck source=/dev/null
  source "$run/run.env"
  [[ $rerun =~ ^[0-9]+(,[0-9]+)*$ ]] || die "--rerun = $rerun: task numbers, comma-separated"
  for k in ${rerun//,/ }; do [ "$k" -lt "$SHARDS" ] || die "--rerun: task $k is not one of 0..$((SHARDS - 1))"; done
  # The earlier merge-and-report job waits on a task that failed: it can never run. The earlier tasks must be done:
  # the new report job waits only on the tasks rerun.
  if [ -f "$run/jobs.env" ]; then
    # shellcheck source=/dev/null
    source "$run/jobs.env"
    if [ -n "$(squeue -h -j "$MAPS_JOB" -t PENDING,RUNNING,CONFIGURING -o %i 2>/dev/null)" ]; then
      die "--rerun: tasks of job $MAPS_JOB still run; rerun when they have ended (squeue -j $MAPS_JOB)"
    fi
    scancel "$REPORT_JOB" 2>/dev/null || true
  fi
  submit_jobs "$rerun"
  exit 0
fi

[ -n "$shards" ] || die "--shards N: required"
if ! [[ $shards =~ ^[0-9]+$ ]] || [ "$shards" -lt 1 ] || [ "$shards" -gt 16 ]; then
  die "--shards = $shards: must be in [1, 16]"
fi
if ! [[ $cpus =~ ^[0-9]+$ ]] || [ "$cpus" -lt 1 ]; then die "--cpus = $cpus: a whole number >= 1"; fi
[ -x "$cmgatlas" ] || die "--cmgatlas = $cmgatlas: not an executable (build it first: bash scripts/setup.sh)"
[ -e "$run/run.env" ] && die "--run = $run: already holds a run (use --rerun K, or a new folder)"
config_args=()
if [ -n "$config" ]; then
  [ -f "$config" ] || die "--config = $config: no such file"
  config=$(cd "$(dirname "$config")" && pwd)/$(basename "$config")
  config_args=(--config "$config")
fi
mkdir -p "$run/logs" "$run/shards" "$run/maps"
# The maps, as the report itself names and computes them: the same options, so that the report takes them.
"$cmgatlas" report --plan-maps --preset "$preset" ${config_args[@]+"${config_args[@]}"} >"$run/maps.plan"
# The settings the jobs read; the argument lists as bash arrays, each argument whole.
{
  printf 'CMGATLAS=%q\nPRESET=%q\nSHARDS=%q\nCPUS=%q\nTIME=%q\nPARTITION=%q\n' "$cmgatlas" "$preset" "$shards" "$cpus" \
    "$time_limit" "$partition"
  CONFIG_ARGS=(${config_args[@]+"${config_args[@]}"})
  REPORT_ARGS=(${report_args[@]+"${report_args[@]}"})
  declare -p CONFIG_ARGS REPORT_ARGS
} >"$run/run.env"
# shellcheck source=/dev/null
source "$run/run.env"
submit_jobs "0-$((shards - 1))"
