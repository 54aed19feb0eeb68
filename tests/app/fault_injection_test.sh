#!/usr/bin/env bash
# Usage: tests/app/fault_injection_test.sh CMGATLAS_BINARY
# The report run onto outputs that fail under it, and interrupted, as issue 30 lists. Each case checks that the
# previous report, the cache and the history are as they were, that no temporary is left, and how the run ended:
#   1. a full file system (a 3 MB tmpfs: the cache's copy-out fails with ENOSPC): exit 1 naming the output, every
#      cache entry kept and none called corrupt;
#   2. a read-only output file system: exit 1 before any work;
#   3. a read-only cache: the report is written, the results are "not stored", none is "corrupt";
#   4. an output folder that vanishes mid-run: exit 1, no crash;
#   5. SIGTERM and SIGINT mid-run: exit 143 and 130, no temporary left (output or cache);
#   6. SIGKILL late in a run (while the History section is drawn): no history row, and the next run removes what the
#      killed one left;
#   7. a cache entry whose file is a link to a file outside the cache, with a forged manifest: the report never
#      carries the file.
# Mounts (tmpfs) need root; they are undone on exit, also on failure. Prints "N passed, M failed".
set -uo pipefail

binary=${1:?usage: fault_injection_test.sh CMGATLAS_BINARY}
work=$(mktemp -d /tmp/cmgatlas-fault.XXXXXX)
mounts=()
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done
  for m in "${mounts[@]}"; do umount -l "$m" 2>/dev/null; done
  rm -rf "$work"
}
trap cleanup EXIT

passed=0
failed=0
check() {  # check NAME COMMAND...: one assertion
  local name=$1
  shift
  if "$@"; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAILED: $name" >&2
  fi
}

export SOURCE_DATE_EPOCH=1800000000
report() {  # report OUT CACHE HISTORY [extra args]: the quick preset; status in $status, stderr in $work/err
  local out=$1 cache=$2 history=$3
  shift 3
  timeout 600 "$binary" report --preset quick --out "$out" --cache "$cache" --history "$history" "$@" \
    >"$work/out.txt" 2>"$work/err"
  status=$?
}

tree_hash() { (cd "$1" && find . -type f -print0 | sort -z | xargs -0 sha256sum | sha256sum | cut -d' ' -f1); }
entry_count() { find "$1/entries" -mindepth 1 -maxdepth 1 | wc -l; }
cache_hash() { tree_hash "$1/entries"; }
history_rows() { sqlite3 "$1" "SELECT count(*) FROM runs"; }
no_temporaries() {  # no OUT.tmp-* beside the output, nothing in the cache's tmp/
  local out=$1 cache=$2
  [ -z "$(find "$(dirname "$out")" -maxdepth 1 -name "$(basename "$out").tmp-*" -print -quit)" ] &&
    [ -z "$(find "$cache/tmp" -mindepth 1 -print -quit 2>/dev/null)" ]
}
is() { [ "$1" = "$2" ] || { echo "  expected '$2', got '$1'" >&2; return 1; }; }
holds() { grep -q -- "$2" "$1" || { echo "  '$2' not in $1:" >&2; head -c 2000 "$1" >&2; return 1; }; }
lacks() { ! grep -q -- "$2" "$1" || { echo "  '$2' in $1" >&2; return 1; }; }
wait_for_temporary() {  # wait_for_temporary DIR: until a report.tmp-* folder appears in DIR (10 s at most)
  for _ in $(seq 200); do
    [ -n "$(find "$1" -maxdepth 1 -name 'report.tmp-*' -print -quit)" ] && return
    sleep 0.05
  done
}
mount_tmpfs() {  # mount_tmpfs DIR SIZE
  mkdir -p "$1"
  mount -t tmpfs -o "size=$2" tmpfs "$1" || { echo "fault_injection_test: cannot mount a tmpfs (root?)" >&2; exit 1; }
  mounts+=("$1")
}

# The previous report, on a tmpfs with room, and its cache and history on the ordinary disk.
cache=$work/cache
history=$work/cache/history.sqlite
small=$work/small
mount_tmpfs "$small" 256m
report "$small/report" "$cache" "$history"
check "the first report succeeds" is "$status" 0
before_out=$(tree_hash "$small/report")
before_cache=$(cache_hash "$cache")
before_entries=$(entry_count "$cache")
before_rows=$(history_rows "$history")
check "the cache has entries" test "$before_entries" -gt 10
check "one history row" is "$before_rows" 1
intact() {  # the previous report, the cache and the history as they were
  check "$1: previous report intact" is "$(tree_hash "$small/report")" "$before_out"
  check "$1: cache intact" is "$(cache_hash "$cache")" "$before_cache"
  check "$1: history unchanged" is "$(history_rows "$history")" "$before_rows"
  check "$1: no temporary left" no_temporaries "$small/report" "$cache"
}

# 1. Full: leave about 1 MB free on the output's file system; every stage is cached, so the copies out fail.
used_kb=$(df -k --output=used "$small" | tail -1)
remount_size_kb=$((used_kb + 1024))
mount -o remount,size=${remount_size_kb}k "$small"
report "$small/report" "$cache" "$history"
check "full: exit 1" is "$status" 1
check "full: says the output has no space" holds "$work/err" "No space left on device"
check "full: no entry called corrupt" lacks "$work/out.txt" "corrupt"
check "full: no entry called corrupt (stderr)" lacks "$work/err" "corrupt"
check "full: every entry kept" is "$(entry_count "$cache")" "$before_entries"
intact "full"
mount -o remount,size=256m "$small"

# 2. A read-only output file system.
mount -o remount,ro "$small"
report "$small/report" "$cache" "$history"
check "read-only output: exit 1" is "$status" 1
check "read-only output: names it" holds "$work/err" "Read-only file system"
intact "read-only output"
mount -o remount,rw "$small"

# 3. A read-only cache (a copy on its own tmpfs): the report is written and nothing is called corrupt.
rocache=$work/rocache
mount_tmpfs "$rocache" 256m
cp -a "$cache/." "$rocache/"
sqlite3 "$rocache/history.sqlite" "SELECT 1" >/dev/null
ro_before=$(cache_hash "$rocache")
mount -o remount,ro "$rocache"
# Another wheel momentum: every stage misses, computes, and cannot be stored.
printf '[spacecraft]\nhw_Nms = 0.06\n' >"$work/hw006.toml"
report "$work/ro_out" "$rocache" "$work/ro_history.sqlite" --config "$work/hw006.toml"
check "read-only cache: report written" is "$status" 0
check "read-only cache: no entry called corrupt" lacks "$work/out.txt" "corrupt"
check "read-only cache: results not stored are said so" holds "$work/out.txt" "not stored in the cache"
check "read-only cache: unchanged" is "$(cache_hash "$rocache")" "$ro_before"

# 4. The output folder's parent vanishes mid-run.
vanish=$work/vanish
mkdir -p "$vanish"
"$binary" report --preset quick --no-cache --out "$vanish/report" --history "$history" >"$work/out.txt" 2>"$work/err" &
pid=$!
pids+=("$pid")
wait_for_temporary "$vanish"
sleep 1
rm -rf "$vanish"
wait "$pid"
status=$?
check "vanished: exit 1, no crash" is "$status" 1
check "vanished: history unchanged" is "$(history_rows "$history")" "$before_rows"
check "vanished: cache intact" is "$(cache_hash "$cache")" "$before_cache"

# 5. SIGTERM and SIGINT mid-run (no cache: the run computes, and stores nothing; then with the cache, mid-store).
for sig in TERM INT; do
  code=$([ $sig = TERM ] && echo 143 || echo 130)
  for with_cache in no yes; do
    sigdir=$work/sig_${sig}_$with_cache
    mkdir -p "$sigdir"
    args=(--no-cache)
    [ $with_cache = yes ] && args=(--cache "$sigdir/cache")
    "$binary" report --preset quick "${args[@]}" --out "$sigdir/report" --history "$history" \
      >"$work/out.txt" 2>"$work/err" &
    pid=$!
    pids+=("$pid")
    wait_for_temporary "$sigdir"
    sleep 2
    kill -s $sig "$pid"
    wait "$pid"
    status=$?
    check "SIG$sig ($with_cache cache): exit $code" is "$status" "$code"
    check "SIG$sig ($with_cache cache): no temporary" no_temporaries "$sigdir/report" "$sigdir/cache"
    check "SIG$sig ($with_cache cache): no report" test ! -e "$sigdir/report"
    check "SIG$sig ($with_cache cache): history unchanged" is "$(history_rows "$history")" "$before_rows"
  done
done

# 6. SIGKILL while the History section is drawn (after the run was recorded, before its report is in place).
kill_out=$small/report
# (the binary itself, not under timeout: SIGKILL must reach the report, not a wrapper)
"$binary" report --preset quick --out "$kill_out" --cache "$cache" --history "$history" >"$work/out.txt" 2>"$work/err" &
pid=$!
pids+=("$pid")
for _ in $(seq 1200); do
  grep -q "plot: history" "$work/err" && break
  sleep 0.05
done
kill -9 "$pid"
wait "$pid" 2>/dev/null
check "SIGKILL: it reached the History section" holds "$work/err" "plot: history"
check "SIGKILL: no history row" is "$(history_rows "$history")" "$before_rows"
check "SIGKILL: previous report intact" is "$(tree_hash "$kill_out")" "$before_out"
report "$kill_out" "$cache" "$history"
check "after SIGKILL: the next run succeeds" is "$status" 0
check "after SIGKILL: its row, one more" is "$(history_rows "$history")" "$((before_rows + 1))"
check "after SIGKILL: what the killed run left is gone" no_temporaries "$kill_out" "$cache"

# 7. A cache entry's file replaced by a link to a file outside the cache, its manifest forged to match.
secret=$work/secret.txt
printf 'root:$6$not-a-real-hash:19000:0:99999:7:::\n' >"$secret"
entry=$(grep -l '"stage": "figure: envelope"' "$cache"/entries/*/manifest.json | head -1 | xargs dirname)
check "the envelope figure's entry is there" test -d "$entry"
file=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["entry"]["files"][0]["path"])' \
  "$entry/manifest.json")
rm -f "$entry/$file"
ln -s "$secret" "$entry/$file"
python3 - "$entry/manifest.json" "$secret" <<'EOF'
import hashlib, json, sys
path, secret = sys.argv[1], sys.argv[2]
m = json.load(open(path))
data = open(secret, "rb").read()
m["entry"]["files"][0]["size"] = len(data)
m["entry"]["files"][0]["sha256"] = hashlib.sha256(data).hexdigest()
# The checksum as cmgatlas computes it: the entry object dumped compactly with sorted keys.
m["sha256"] = hashlib.sha256(json.dumps(m["entry"], sort_keys=True, separators=(",", ":"),
                                        ensure_ascii=False).encode()).hexdigest()
json.dump(m, open(path, "w"))
EOF
link_out=$work/link_report
report "$link_out" "$cache" "$history"
check "link: report written" is "$status" 0
check "link: the entry was found corrupt" holds "$work/out.txt" "is a symbolic link"
check "link: no file of the report is the outside file" \
  test -z "$(find "$link_out" -type f -exec cmp -s "$secret" {} \; -print -quit)"
check "link: the outside file is untouched" holds "$secret" "not-a-real-hash"

echo "fault injection: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
