#!/bin/bash
# The property harness can fail: each TEST_CASE of property_tests, run alone against a stand-in binary that exits 1
# for every command (CMGATLAS_TEST_BINARY), must fail. A case that passes would hold whatever the binary did.
#
# usage: property_harness_test.sh PROPERTY_TESTS STAND_IN TEST_TMP
set -u
tests=$1 stand_in=$2 tmp=$3

mapfile -t names < <("$tests" --list-test-cases --no-version | grep -v -e '^\[doctest\]' -e '^=\+$')
if [ "${#names[@]}" -eq 0 ]; then
  echo "no test case listed by $tests" >&2
  exit 1
fi

passed=0
for name in "${names[@]}"; do
  log=$(mktemp)
  # A doctest filter splits at commas: escape them, as doctest_discover_tests does.
  CMGATLAS_TEST_BINARY=$stand_in "$tests" "--test-case=${name//,/\\,}" >"$log" 2>&1 &
  pid=$!
  wait $pid
  status=$?
  summary=$(grep '^\[doctest\] test cases:' "$log")
  # The property harness names each case's folder by process: what the failed cases kept goes with the run.
  rm -rf "$tmp"/property/*."$pid"
  if [ "$status" -ne 0 ] && [[ $summary =~ test\ cases:\ +1\ \|\ +0\ passed\ \|\ +1\ failed ]]; then
    echo "fails as it should ($(grep -c 'PROPERTY FAILED' "$log") failed properties): $name"
  else
    echo "PASSES against a binary that always exits 1 (status $status; $summary): $name" >&2
    passed=$((passed + 1))
  fi
  rm -f "$log"
done
echo "${#names[@]} property cases, $passed passed against the stand-in"
[ "$passed" -eq 0 ]
