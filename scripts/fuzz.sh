#!/usr/bin/env bash
# Fuzzes each reader (fuzz/*_fuzz.cpp) for FUZZ_SECONDS (default 60) in the clang sanitizer build, which it builds when
# needed (scripts/asan_build.sh). New inputs go to a scratch corpus, FUZZ_WORK/corpus/NAME (default FUZZ_WORK is
# build-asan/fuzz-work), never into fuzz/corpus; crashes, leaks, timeouts and out-of-memory inputs go to
# FUZZ_WORK/crashes/NAME/. Exits 1 when any harness found one.
# Usage: bash scripts/fuzz.sh [HARNESS...]   e.g. FUZZ_SECONDS=600 bash scripts/fuzz.sh map_table_fuzz
# Reproduce a finding: source tests/sanitizers/env.sh && build-asan/fuzz/NAME FILE
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
asan_dir=${CMGATLAS_ASAN_BUILD_DIR:-"$here/build-asan"}
seconds=${FUZZ_SECONDS:-60}
work=${FUZZ_WORK:-"$asan_dir/fuzz-work"}
# Per input: 10 s and 2 GB under ASan are far beyond what any reader needs for a file of max_len bytes.
timeout_s=${FUZZ_TIMEOUT_S:-10}
rss_limit_mb=${FUZZ_RSS_LIMIT_MB:-2048}

all=(scenario_toml_fuzz csv_fuzz map_table_fuzz report_metrics_fuzz)
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=("${all[@]}")

# The longest input: a little over the largest seed (a map table with optimal columns, a quick report.json).
max_len() {
  case "$1" in
    map_table_fuzz | report_metrics_fuzz) echo 8192 ;;
    *) echo 4096 ;;
  esac
}

CMGATLAS_ASAN_BUILD_DIR=$asan_dir bash "$here/scripts/asan_build.sh"
source "$here/tests/sanitizers/env.sh"

failed=()
for name in "${harnesses[@]}"; do
  bin="$asan_dir/fuzz/$name"
  [ -x "$bin" ] || { echo "fuzz: no harness $bin (known: ${all[*]})" >&2; exit 2; }
  mkdir -p "$work/corpus/$name" "$work/crashes/$name"
  dict=()
  [ -f "$here/fuzz/dict/$name.dict" ] && dict=(-dict="$here/fuzz/dict/$name.dict")
  echo "fuzz: $name for $seconds s (log: $work/$name.log)"
  if "$bin" -max_total_time="$seconds" -max_len="$(max_len "$name")" -timeout="$timeout_s" \
      -rss_limit_mb="$rss_limit_mb" -print_final_stats=1 -artifact_prefix="$work/crashes/$name/" "${dict[@]}" \
      "$work/corpus/$name" "$here/fuzz/corpus/$name" >"$work/$name.log" 2>&1; then
    grep -E '^stat::(number_of_executed_units|new_units_added)|^Done ' "$work/$name.log" | sed "s/^/fuzz: $name: /" || true
  else
    failed+=("$name")
    echo "fuzz: $name FAILED; the report:" >&2
    grep -E -A40 '^==[0-9]+==ERROR|runtime error|^ALARM|^==[0-9]+== ERROR|InputError without|property failed|uncaught exception|deadly signal' "$work/$name.log" | head -80 >&2 || true
    ls -1 "$work/crashes/$name" >&2
  fi
done

if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: findings in ${failed[*]}; inputs in $work/crashes/" >&2
  exit 1
fi
echo "fuzz: no findings in ${harnesses[*]} ($seconds s each)"
