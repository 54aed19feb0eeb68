#!/usr/bin/env bash
# The Slurm workflow of scripts/slurm on a real single-node cluster that this test starts itself (cluster.sh) and
# stops by process id when it ends, also on failure:
# 1. a single-machine report (`report --preset quick`, a spacecraft of the user's) as the reference;
# 2. scripts/slurm/submit.sh: an array of 2 shard tasks, then the merge-and-report job (afterok);
# 3. task 1 is cancelled while it solves its optimal map: it leaves no shard folder, not even half of one, and the
#    report job that waited on it goes with it;
# 4. `submit.sh --rerun 1` runs that task alone and the merge and report again;
# 5. the report built from the Slurm run's maps equals the single-machine one, every file but timings.js, and its
#    map stages were imported, not computed.
# Usage: slurm_test.sh CMGATLAS_BINARY
set -euo pipefail

binary=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)
# shellcheck source=tests/slurm/cluster.sh
source "$here/cluster.sh"

tmp=$(mktemp -d "${TMPDIR:-/tmp}/cmgatlas-slurm.XXXXXX")
finish() {
  local status=$?
  cluster_stop
  if [ "$status" -ne 0 ]; then
    echo "slurm_test: FAILED (status $status); the run's logs:" >&2
    for f in "$tmp"/run/logs/*; do [ -f "$f" ] && { echo "--- $f" >&2; tail -n 30 "$f" >&2; }; done
    cluster_log >&2
  fi
  rm -rf "$tmp"
}
trap finish EXIT
fail() { echo "slurm_test: $*" >&2; exit 1; }
# Waits up to $2 s for job $1 to leave the queue (done, failed or cancelled).
wait_job() {
  local t=0
  while [ -n "$(squeue -h -j "$1" -o %i 2>/dev/null)" ]; do
    sleep 0.5
    t=$((t + 1))
    [ "$t" -lt $(($2 * 2)) ] || fail "job $1 still in the queue after $2 s: $(squeue -j "$1")"
  done
}

export SOURCE_DATE_EPOCH=1800000000  # both reports carry the same date
cluster_start "$tmp/cluster"
echo "slurm_test: cluster up ($(sinfo -h -N -o '%N %c CPUs %T'))"

# A spacecraft of the user's, from a file whose path has a space in it.
config="$tmp/my scenario.toml"
printf '[spacecraft]\nhw_Nms = 0.08\nJ_kgm2 = [[1.1, 0.05, 0], [0.05, 0.9, 0], [0, 0, 1.3]]\n' >"$config"
"$binary" report --preset quick --config "$config" --out "$tmp/single" --no-cache --no-history --quiet

run=$tmp/run
bash "$repo/scripts/slurm/submit.sh" --run "$run" --shards 2 --cpus 1 --preset quick --config "$config" \
  --cmgatlas "$binary" \
  --report-arg --no-cache --report-arg --no-history --report-arg --quiet
# shellcheck source=/dev/null
source "$run/jobs.env"
first_report_job=$REPORT_JOB

# Task 1, killed in the middle of its first optimal map.
t=0
until pgrep -f -- "--shard 1/2 .*--out $run/shards/map_optimal_free/1" >/dev/null; do
  sleep 0.05
  t=$((t + 1))
  [ "$t" -lt 2400 ] || fail "task 1 never started its optimal map"
done
# Stopped at once (SIGSTOP, from this test: the process is its own cluster's), so that it cannot finish the map while
# the cancel travels through Slurm (seconds on a loaded machine); Slurm's SIGCONT, SIGTERM and SIGKILL then end it.
pkill -STOP -f -- "--shard 1/2 .*--out $run/shards/map_optimal_free/1" || true
[ ! -e "$run/shards/map_optimal_free/1" ] || fail "shard 1 of the free map is there before the task ended"
scancel "${MAPS_JOB}_1"
wait_job "${MAPS_JOB}_1" 60
wait_job "$MAPS_JOB" 300
for name in map_optimal_free map_optimal_initial; do
  [ ! -e "$run/shards/$name/1" ] || fail "the cancelled task left $run/shards/$name/1"
  for f in summary.json map.csv; do [ -f "$run/shards/$name/0/$f" ] || fail "task 0 left no $name/0/$f"; done
done
wait_job "$first_report_job" 60  # its dependency can no longer be met: Slurm removes it
[ ! -e "$run/report" ] || fail "a report was built without shard 1"
echo "slurm_test: task 1 cancelled mid-map; it left no shard, and the report job went with it"

bash "$repo/scripts/slurm/submit.sh" --run "$run" --rerun 1
# shellcheck source=/dev/null
source "$run/jobs.env"
wait_job "$MAPS_JOB" 300
wait_job "$REPORT_JOB" 300
[ -f "$run/report/index.html" ] || fail "no report after the rerun"
grep -q "^ok: " "$run/logs/report.out" || fail "the report did not end ok: $(tail -n 3 "$run/logs/report.out")"
left=$(find "$run/shards" -name '*.tmp-*')
[ -z "$left" ] || fail "temporary shard folders left: $left"
# The approximate shard was whole before the cancel and is kept; the optimal ones are computed again.
rerun_log=$(ls "$run"/logs/map-1-job"$MAPS_JOB".out)
grep -q "map_approx: shard 1/2 is there already" "$rerun_log" || fail "the rerun computed the approximate shard again"
if grep -q "map_optimal.*already" "$rerun_log"; then fail "the rerun kept an optimal shard of the cancelled task"; fi

# The same report, every file but the run's record of times.
if ! diff -r -x timings.js "$tmp/single" "$run/report" >"$tmp/diff.txt"; then
  head -n 40 "$tmp/diff.txt" >&2
  fail "the report from the Slurm run differs from the single-machine report"
fi
imported=$(grep -c '"cache": "imported"' "$run/report/timings.js" || true)
[ "$imported" -eq 3 ] || fail "expected the 3 map stages imported, timings.js has $imported"
files=$(find "$run/report" -type f | wc -l)
echo "slurm_test: ok: the report from the Slurm maps equals the single-machine report ($files files)"
