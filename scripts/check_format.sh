#!/usr/bin/env bash
# Usage: scripts/check_format.sh [BASE]
# Checks with clang-format-14 and the repository's .clang-format that the .cpp and .h files changed between BASE and
# HEAD are formatted. BASE defaults to HEAD's first parent (the files of the last commit); when HEAD has no parent,
# every tracked .cpp and .h is checked. Deleted files are skipped. Each file is read as committed in HEAD, not from the
# working tree, so uncommitted edits neither fail nor pass the check.
# Exit status: 0 when every file is formatted (one summary line); 1 when one is not (each printed, then a count);
# 2 on a usage error or a missing clang-format-14.
set -euo pipefail

clang_format=clang-format-14
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"

if [ $# -gt 1 ]; then
  echo "usage: scripts/check_format.sh [BASE]   (BASE: a commit; default HEAD's parent)" >&2
  exit 2
fi
if ! command -v "$clang_format" >/dev/null 2>&1; then
  echo "check_format: $clang_format not found (scripts/setup.sh installs clang-format-14)" >&2
  exit 2
fi

files=()
if [ $# -eq 1 ]; then
  if ! base=$(git rev-parse --verify --quiet "$1^{commit}"); then
    echo "check_format: BASE = \"$1\": not a commit" >&2
    exit 2
  fi
  range="since $1"
elif base=$(git rev-parse --verify --quiet "HEAD^1"); then
  range="in the last commit"
else
  base=""
  range="tracked (HEAD has no parent)"
fi
if [ -n "$base" ]; then
  # --diff-filter=d: changed, added, renamed or copied files, not the deleted ones.
  mapfile -d '' files < <(git diff -z --name-only --no-renames --diff-filter=d "$base" HEAD -- '*.cpp' '*.h')
else
  # ls-tree takes path prefixes, not globs: filter the names here.
  while IFS= read -r -d '' f; do
    case $f in *.cpp | *.h) files+=("$f") ;; esac
  done < <(git ls-tree -z -r --name-only HEAD)
fi

bad=()
for f in "${files[@]}"; do
  if ! git show "HEAD:$f" | "$clang_format" --dry-run -Werror --style=file --assume-filename="$f" >/dev/null 2>&1; then
    bad+=("$f")
  fi
done

if [ ${#bad[@]} -gt 0 ]; then
  for f in "${bad[@]}"; do echo "check_format: not formatted: $f"; done
  echo "check_format: ${#bad[@]} of ${#files[@]} C++ files $range not formatted; fix with $clang_format -i FILE"
  exit 1
fi
echo "check_format: ${#files[@]} C++ files $range formatted ($clang_format)"
