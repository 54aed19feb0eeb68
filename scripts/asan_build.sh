#!/usr/bin/env bash
# Configures (once) and builds the clang sanitizer + fuzz build: ASan, UBSan and libstdc++ assertions at -O1 -g, and
# the libFuzzer harnesses of fuzz/. Used by scripts/test.sh and scripts/fuzz.sh; needs the packages of scripts/setup.sh.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# ccache keyed on paths relative to the checkout, so that a fresh clone elsewhere reuses the cache.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$here} CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-1}
build_dir=${CMGATLAS_ASAN_BUILD_DIR:-"$here/build-asan"}

if [ ! -f "$build_dir/build.ninja" ]; then
  cmake -S "$here" -B "$build_dir" -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMGATLAS_SANITIZE=ON -DCMGATLAS_FUZZ=ON >/dev/null
fi
cmake --build "$build_dir" -j2
