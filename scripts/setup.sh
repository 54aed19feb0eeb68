#!/usr/bin/env bash
# Installs what cmgatlas needs on Debian 12 (as root), then configures and builds it with Ninja.
# Safe to run again: it installs only missing packages and rebuilds incrementally.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# ccache keyed on paths relative to the checkout, so that a fresh clone elsewhere reuses the cache.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$here} CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-1}
build_dir=${CMGATLAS_BUILD_DIR:-"$here/build"}

packages=(
  build-essential cmake ninja-build ccache pkg-config git ca-certificates
  libeigen3-dev libcxxopts-dev doctest-dev libtomlplusplus-dev nlohmann-json3-dev libb64-dev
  # The report's stage cache (SHA-256 from libcrypto) and run history (SQLite; the tests read it with sqlite3).
  libssl-dev libsqlite3-dev sqlite3
  libtbb-dev libcgal-dev libassimp-dev coinor-libipopt-dev liblapack-dev libblas-dev
  libosmesa6-dev libimgui-dev libpng-dev fonts-dejavu-core libplplot-dev plplot-driver-cairo libcairo2-dev chromium
  # The sanitizer and fuzz build of scripts/test.sh; llvm-14 has the symbolizer for its reports.
  clang-14 libclang-rt-14-dev libfuzzer-14-dev llvm-14
  # The report-writer tests: pdflatex with booktabs compiles the LaTeX tables; Python's csv module reads the CSV back.
  texlive-latex-base texlive-latex-recommended python3
  # The mesh tests read the VTK and PLY files back with VTK itself (tests/mesh/vtk_arrays.py).
  python3-vtk9
  # The PDF test reads 3-D figures back with poppler (pdftotext, pdfimages, pdfinfo).
  poppler-utils
  # The Slurm integration test (tests/slurm): a single-node cluster of its own; procps has its pgrep.
  slurm-wlm munge procps
  # scripts/check_format.sh: the C++ files a commit changed against .clang-format.
  clang-format-14
  # The agility model's HDF5 files (libhdf5-dev), its Python module (python/: pybind11 for the system Python) and the
  # module's test (numpy, and h5py reading the file).
  libhdf5-dev pybind11-dev python3-dev python3-numpy python3-h5py
)

# Node runs the glTF validator in the tests; Debian's nodejs and npm unless a Node is already there.
command -v npm >/dev/null 2>&1 || packages+=(nodejs npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: missing packages and not root; run as root or install: ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

if [ ! -f "$here/tools/js/node_modules/gltf-validator/package.json" ] || [ ! -f "$here/tools/js/node_modules/html-validate/package.json" ]; then
  echo "setup: installing the Node tools (npm)"
  (cd "$here/tools/js" && npm install --no-audit --no-fund --loglevel=error)
fi

cmake -S "$here" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build_dir"

# The system Python imports the module (import cmgatlas) from the build's python folder, named in a .pth file.
python_dir=$(cd "$build_dir" && pwd)/python
site_dir=$(/usr/bin/python3 -c 'import site; print(site.getsitepackages()[0])')
if [ "$(id -u)" -eq 0 ]; then
  mkdir -p "$site_dir" && echo "$python_dir" >"$site_dir/cmgatlas.pth"
  echo "setup: /usr/bin/python3 imports cmgatlas from $python_dir ($site_dir/cmgatlas.pth)"
else
  echo "setup: not root, so no $site_dir/cmgatlas.pth; for import cmgatlas: export PYTHONPATH=$python_dir"
fi
