# Sanitizer run-time options for the clang sanitizer build (build-asan); sourced by scripts/test.sh and scripts/fuzz.sh.
# To run its tests by hand: source tests/sanitizers/env.sh && ctest --test-dir build-asan
# The suppression files list system libraries only; a report in cmgatlas code is a bug to fix, never to suppress.
sanitizers_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1:check_initialization_order=1:strict_init_order=1"
export LSAN_OPTIONS="suppressions=$sanitizers_dir/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$sanitizers_dir/ubsan.supp"
if command -v llvm-symbolizer-14 >/dev/null 2>&1; then
  export ASAN_SYMBOLIZER_PATH=$(command -v llvm-symbolizer-14)
fi
