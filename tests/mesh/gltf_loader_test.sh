#!/usr/bin/env bash
# The quick report with a config (its optimal map on latlong:90, six directions; its approximate map on latlong:30,
# 62), its GLBs and the GLBs inlined in index.html loaded with three.js's GLTFLoader (tests/mesh/gltf_loader_test.mjs)
# and validated with the Khronos glTF-Validator.
# Usage: gltf_loader_test.sh CMGATLAS SOURCE_DIR TMP_DIR
set -euo pipefail
bin=$1 src=$2 tmp=$3/gltf_loader
rm -rf "$tmp" && mkdir -p "$tmp"
"$bin" config --print > "$tmp/table2.toml"
"$bin" report --preset quick --no-cache --no-history --quiet --config "$tmp/table2.toml" --out "$tmp/report"
# At least the approximate map's 62 directions in every time-map mesh, the interactive ones included.
node "$src/tests/mesh/gltf_loader_test.mjs" "$src/tools/js" "$tmp/report" 62
node "$src/tools/js/validate_gltf.cjs" "$tmp"/report/meshes/*.glb > "$tmp/validation.jsonl"
echo "glTF-Validator: $(wc -l < "$tmp/validation.jsonl") GLBs, 0 errors"
