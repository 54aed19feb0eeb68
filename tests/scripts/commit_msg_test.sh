#!/usr/bin/env bash
# scripts/git/commit-msg accepts "area: what changed" subjects of at most 72 characters followed by a blank line, and
# refuses each way of breaking that; the installer sets the template and the hook in a scratch clone.
set -euo pipefail
root=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
hook=$root/scripts/git/commit-msg
check() {  # check EXPECTED MESSAGE
  printf '%s\n' "$2" >"$tmp/msg"
  if bash "$hook" "$tmp/msg" 2>"$tmp/err"; then got=accept; else got=refuse; fi
  if [[ $got != "$1" ]]; then
    echo "FAIL: expected $1, got $got: $(head -1 "$tmp/msg")" >&2
    cat "$tmp/err" >&2
    exit 1
  fi
}
long=$(printf 'x%.0s' $(seq 1 65))
check accept "render: measured text that wraps"
check accept "report, mesh: any array's surfaces computed"
check accept "tests: a subject

and a body after a blank line, of any length: $long $long"
check accept "$(printf 'render: %s' "${long:0:64}")"           # 72 characters
check refuse "$(printf 'render: %s' "${long:0:65}")"           # 73
check refuse "Render: an upper-case area"
check refuse "no area at all"
check refuse "render:no space"
check refuse ""
check refuse "render: a subject
with the body on its second line"
check accept "render: φ_f typeset, $(printf 'é%.0s' $(seq 1 40))"  # characters, not bytes
# The installer, in a scratch clone: the template and an executable hook.
git init -q "$tmp/clone"
mkdir -p "$tmp/clone/scripts/git"
cp "$root"/scripts/git/* "$tmp/clone/scripts/git/"
bash "$tmp/clone/scripts/git/install.sh" >/dev/null
[[ $(git -C "$tmp/clone" config commit.template) == scripts/git/gitmessage ]]
[[ -x "$tmp/clone/.git/hooks/commit-msg" ]]
git -C "$tmp/clone" -c user.email=t@example.org -c user.name=t commit -q --allow-empty -m "Bad subject" 2>/dev/null &&
  { echo "FAIL: the installed hook let a bad subject through" >&2; exit 1; }
git -C "$tmp/clone" -c user.email=t@example.org -c user.name=t commit -q --allow-empty -m "tests: a good subject"
echo "commit-msg: 11 messages judged as expected; the installed hook refuses a bad subject and takes a good one"
