#!/bin/sh
# A stand-in for cmgatlas that fails every command the way a broken build might: a run-time error on stderr, exit 1.
# tests/app/property_harness_test.sh runs the property tests against it; every one of them must fail.
echo "cmgatlas: error: stand-in binary (tests/app/always_exit1.sh): every command fails" >&2
exit 1
