#!/usr/bin/env bash
# Installs the project's commit message template and commit-msg hook in this clone (idempotent).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
git -C "$root" config commit.template scripts/git/gitmessage
hooks=$(git -C "$root" rev-parse --git-path hooks)
mkdir -p "$root/$hooks" 2>/dev/null || mkdir -p "$hooks"
install -m 0755 "$root/scripts/git/commit-msg" "$(cd "$root" && cd "$hooks" && pwd)/commit-msg"
echo "installed: commit.template = scripts/git/gitmessage, hook $(cd "$root" && cd "$hooks" && pwd)/commit-msg"
