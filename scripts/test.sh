#!/usr/bin/env bash
# The test entry point (CI runs `bash scripts/setup.sh && bash scripts/test.sh`): the format check of the last commit's
# C++ files, the test suite in build/, then the
# clang sanitizer build (build-asan, made by scripts/asan_build.sh) and its suite: the same tests under ASan and
# UBSan, and one replay of every fuzz corpus (fuzz/corpus/). Stops at the first failure; the last line printed is a
# CTest summary.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${CMGATLAS_BUILD_DIR:-"$here/build"}
asan_dir=${CMGATLAS_ASAN_BUILD_DIR:-"$here/build-asan"}

# The C++ files of the last commit are formatted as .clang-format says.
bash "$here/scripts/check_format.sh"

ctest --test-dir "$build_dir" --output-on-failure -j2 --no-tests=error

echo "test: building the sanitizer build in $asan_dir"
CMGATLAS_ASAN_BUILD_DIR=$asan_dir bash "$here/scripts/asan_build.sh"
source "$here/tests/sanitizers/env.sh"
# The unit tests and the corpus replays; the CLI, property and Slurm tests (labels app_tests, property_tests,
# slurm_tests) run the binary hundreds of times, or a cluster, and are covered by the normal build above.
ctest --test-dir "$asan_dir" --output-on-failure -j2 --no-tests=error -LE "^(app_tests|property_tests|slurm_tests)$"
