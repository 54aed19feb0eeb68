#!/usr/bin/env bash
# No doctest TEST_CASE name holds a ';': CTest splits a discovered name there, and the halves then match no test.
set -euo pipefail
root=$1
bad=$(grep -rn 'TEST_CASE("[^"]*;' "$root/tests" --include='*.cpp' || true)
if [[ -n "$bad" ]]; then
  echo "TEST_CASE names with ';' (CTest splits them):" >&2
  echo "$bad" >&2
  exit 1
fi
echo "test names: $(grep -rh 'TEST_CASE("' "$root/tests" --include='*.cpp' | wc -l) TEST_CASE names, none with ';'"
