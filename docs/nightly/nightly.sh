#!/usr/bin/env bash
# The nightly report build: update the checkout, build, run the paper preset with the stage cache and the run
# history on a persistent path, and keep the report of the night. Its exit status is the report's:
#   0 ok, 1 a number moved beyond its tolerance against the last run, 2 bad input, 3 a stage failed.
# Run it from cron or from the systemd timer beside it; CMGATLAS_CHECKOUT, CMGATLAS_STATE and CMGATLAS_PRESET move it.
set -euo pipefail

checkout=${CMGATLAS_CHECKOUT:-/srv/cmgatlas/checkout}
state=${CMGATLAS_STATE:-/var/lib/cmgatlas}       # the cache and the history live here, across runs
preset=${CMGATLAS_PRESET:-paper}

git -C "$checkout" pull --ff-only --quiet
bash "$checkout/scripts/setup.sh" >/dev/null
mkdir -p "$state/reports"
night=$(date -u +%Y-%m-%d)
# --baseline last: the numbers against the previous night's run in the history; --quiet: one summary line.
set +e
"$checkout/build/cmgatlas" report --preset "$preset" --quiet \
  --cache "$state/cache" --history "$state/history.sqlite" --baseline last \
  --out "$state/reports/$night"
status=$?
set -e
ln -sfn "$state/reports/$night" "$state/reports/latest"
# Keep the cache to 20 GiB and to what was used in the last 60 days.
"$checkout/build/cmgatlas" cache --prune --cache "$state/cache" --older-than-days 60 --max-size-mb 20480 >/dev/null
exit "$status"
