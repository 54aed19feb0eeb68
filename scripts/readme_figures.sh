#!/usr/bin/env bash
# Regenerates the README's figures (docs/figures/) from the current build: the paper's scenario and another
# spacecraft (J with products of inertia, hw 0.12 N*m*s, the standard pyramid). Run after a build:
#   scripts/readme_figures.sh [BUILD_DIR]         (WITH_REPORT=1: also the paper preset's side-by-side report figure)
# The maps go to a scratch folder; only docs/figures/ is written. Takes a few minutes (the paper's 146 optimal solves).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$root/build}/cmgatlas
figs=$root/docs/figures
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$figs"
cat >"$work/other.toml" <<'TOML'
[spacecraft]
J_kgm2 = [[120, 3, -2], [3, 95, 1.5], [-2, 1.5, 80]]
hw_Nms = 0.12

[array]
kind = "pyramid"

[maneuver]
axis = [1, 0, 1]
angle_deg = 60
TOML

echo "paper: map latlong:20 at 30 deg with the optimal solves" >&2
"$bin" map --grid latlong:20 --angles-deg 30 --optimal --jobs 2 --quiet --out "$work/paper_map"
"$bin" render singular --out "$figs/fig2_singular.png"
"$bin" render singular --out "$figs/fig2_singular.pdf"
"$bin" render envelope --out "$figs/envelope.png"
"$bin" render timemap --map "$work/paper_map" --kind approx --out "$figs/fig6_timemap_approx_30deg.png"
"$bin" render timemap --map "$work/paper_map" --kind optimal --out "$figs/fig7_timemap_optimal_30deg.png"
"$bin" render fig7 --map "$work/paper_map" --column double --out "$figs/fig7_30deg.png"
"$bin" plot heatmap --map "$work/paper_map" --kind ratio --out "$figs/heatmap_ratio_30deg.png"
"$bin" modify --out "$work/paper_modify" >/dev/null
"$bin" simulate --out "$work/paper_simulate" >/dev/null
"$bin" plot fig9 --dir "$work/paper_modify" --out "$figs/fig9_rates.png"
"$bin" plot fig10 --panel det --dir "$work/paper_simulate" --out "$figs/fig10_det.png"
"$bin" plot fig10 --panel error --dir "$work/paper_simulate" --out "$figs/fig10_error.png"

echo "paper: the agility model (approximate, latlong:3) and its envelope" >&2
"$bin" agility --quiet --out "$work/agility.h5" >/dev/null
"$bin" plot agility --model "$work/agility.h5" --T-s 5,10,20,30 --column double --out "$figs/agility_envelope.png"
"$bin" render agility --model "$work/agility.h5" --T-s 20 --out "$figs/agility_envelope_3d.png"

echo "another spacecraft: the standard pyramid, hw 0.12, J with products of inertia" >&2
"$bin" render singular --config "$work/other.toml" --out "$figs/pyramid_singular.png"
"$bin" render envelope --config "$work/other.toml" --out "$figs/pyramid_envelope.png"
sed 's/^kind = "pyramid"$/kind = "pyramid"\nskew_deg = 70/' "$work/other.toml" >"$work/pyramid70.toml"
"$bin" render singular --config "$work/pyramid70.toml" --out "$figs/pyramid70_singular.png"
"$bin" map --config "$work/other.toml" --grid latlong:20 --angles-deg 30 --quiet --out "$work/other_map"
"$bin" render timemap --config "$work/other.toml" --map "$work/other_map" --kind approx \
  --out "$figs/other_timemap_approx_30deg.png"
"$bin" modify --config "$work/other.toml" --out "$work/other_modify" >/dev/null
"$bin" simulate --config "$work/other.toml" --out "$work/other_simulate" >/dev/null
"$bin" plot fig9 --dir "$work/other_modify" --out "$figs/other_fig9_rates.png"
"$bin" plot fig10 --panel det --dir "$work/other_simulate" --out "$figs/other_fig10_det.png"
if [[ "${WITH_REPORT:-0}" == 1 ]]; then  # some 7 minutes more on 2 cores
  echo "the paper preset's report of the roof and the standard pyramid side by side" >&2
  "$bin" report --preset paper --arrays roof,pyramid:54.74 --quiet --cache "$work/cache" --out "$work/report"
  cp "$work/report/figures/compare_timemaps_30deg.png" "$figs/"
  echo "the paper preset's report with the steering laws flown over its optimal map" >&2
  "$bin" report --preset paper --laws pinv,sr,gsr,null --quiet --cache "$work/cache" --out "$work/laws"
  cp "$work/laws/figures/laws_settle_ratio_30deg.png" "$work/laws/figures/laws_worst_path_sr.png" "$figs/"
fi
echo "wrote $(ls "$figs" | wc -l) files in $figs" >&2
