#!/usr/bin/env bash
# Usage: compile_tex.sh DIR
# Compiles every DIR/tables/*.tex (as reports::table_latex writes them) with pdflatex, each on its own inside a minimal
# article that loads booktabs. Exits 0 when every file gives a PDF; otherwise exits 1 at the first file that fails,
# naming it and printing pdflatex's error lines. Exits 2 on a usage error or when pdflatex is missing, 1 when DIR has
# no tables/*.tex (a report without tables is a failure to report, not a pass).
set -euo pipefail

if [ $# -ne 1 ]; then
  echo "usage: compile_tex.sh DIR   (compiles DIR/tables/*.tex)" >&2
  exit 2
fi
dir=$1
if ! command -v pdflatex >/dev/null 2>&1; then
  echo "compile_tex: pdflatex not found (scripts/setup.sh installs texlive-latex-base texlive-latex-recommended)" >&2
  exit 2
fi

shopt -s nullglob
files=("$dir"/tables/*.tex)
if [ ${#files[@]} -eq 0 ]; then
  echo "compile_tex: no $dir/tables/*.tex" >&2
  exit 1
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for f in "${files[@]}"; do
  # A copy under a fixed name: \input of a path with spaces or TeX specials would need its own escaping.
  cp "$f" "$work/table.tex"
  printf '%s\n' '\documentclass{article}' '\usepackage{booktabs}' '\begin{document}' '\input{table}' \
    '\end{document}' >"$work/doc.tex"
  rm -f "$work/doc.pdf"
  if ! (cd "$work" && pdflatex -interaction=nonstopmode -halt-on-error doc.tex </dev/null >/dev/null 2>&1) ||
    [ ! -s "$work/doc.pdf" ]; then
    echo "compile_tex: $f: pdflatex failed" >&2
    grep -A2 '^!' "$work/doc.log" >&2 || true
    exit 1
  fi
done
echo "compile_tex: ${#files[@]} files compiled"
