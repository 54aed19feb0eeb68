#!/usr/bin/env python3
"""The manual against the binary's --help.

usage: help_manual_test.py CMGATLAS SOURCE_DIR

Checks, and exits 1 naming every miss:
1. every command of `cmgatlas --help` (and every subcommand: `mesh envelope`, `bench approx`, ...) has its section in
   docs/commands.md (a heading "`cmgatlas COMMAND`" or "`cmgatlas bench SUB`"), and every flag of that command's
   --help appears in its section;
2. every flag in the first column of a section's tables exists in that command's --help;
3. every `cmgatlas ...` command line of README.md and docs/*.md (fenced code blocks and inline code) names a known
   command and subcommand and only that command's flags, and each line without synopsis placeholders ([...], a|b,
   $VAR, {}, DIR, ...) parses: the line with --help appended exits 0;
4. every relative link of README.md and docs/*.md resolves (file and heading anchor), README.md links every page of
   docs/ and has at most 200 lines;
5. the checks themselves find a flag removed from docs/commands.md, an unknown flag in a table and in a command line,
   and an unknown command (a mutated copy of the manual, in memory).
"""
import concurrent.futures
import pathlib
import re
import shlex
import subprocess
import sys

FLAG = re.compile(r"(?<![\w-])--[a-z][a-z0-9-]*")
SECTION = re.compile(r"^(#{2,3}) `cmgatlas ([a-z][a-z0-9-]*)(?: ([a-z][a-z0-9-]*))?`\s*$")
GLOBAL_FLAGS = {"--help", "--version"}
SYNOPSIS_CHARS = ("[", "]", "|", "$", "{", "}", "...", "<", ">", "*")


def run(binary, args):
    p = subprocess.run([binary] + args, capture_output=True, text=True, timeout=60)
    return p.returncode, p.stdout + p.stderr


class Cli:
    """Commands, subcommands and flags as the binary's --help prints them."""

    def __init__(self, binary):
        self.binary = binary
        rc, top = run(binary, ["--help"])
        if rc != 0:
            raise SystemExit(f"cmgatlas --help exited {rc}")
        self.commands = []   # in --help order
        self.subcommands = {}  # command -> [sub, ...]
        in_commands = False
        for line in top.splitlines():
            if line.startswith("commands:"):
                in_commands = True
                continue
            m = re.match(r"^  ([a-z][a-z0-9-]*)(?: ([a-z][a-z0-9|-]*))?", line) if in_commands else None
            if not m:
                continue
            cmd = m.group(1)
            if cmd not in self.commands:
                self.commands.append(cmd)
            if m.group(2):
                subs = self.subcommands.setdefault(cmd, [])
                subs += [s for s in m.group(2).split("|") if s and s not in subs]
        if not self.commands:
            raise SystemExit("cmgatlas --help lists no commands")
        # bench names its benchmarks in its own usage line (cmgatlas bench --help)
        if "bench" in self.commands:
            rc, text = run(binary, ["bench", "--help"])
            m = re.search(r"cmgatlas bench ([a-z0-9|-]+)", text)
            if rc != 0 or not m:
                raise SystemExit(f"cmgatlas bench --help: no list of benchmarks (exit {rc})")
            subs = self.subcommands.setdefault("bench", [])
            subs += [s for s in m.group(1).split("|") if s not in subs]
        self.flags = {}  # (command, sub or None) -> set of flags
        for cmd in self.commands:
            keys = [(cmd, s) for s in self.subcommands[cmd]] if cmd == "bench" else [(cmd, None)]
            for key in keys:
                args = [a for a in key if a] + ["--help"]
                rc, text = run(binary, args)
                if rc != 0:
                    raise SystemExit(f"cmgatlas {' '.join(args)} exited {rc}")
                flags = {m.group(1) for m in re.finditer(r"^\s+(?:-\w, )?(--[a-z][a-z0-9-]*)", text, re.M)}
                self.flags[key] = flags - {"--help"}

    def keys(self):
        return list(self.flags)

    def flags_of(self, cmd, sub):
        return self.flags.get((cmd, sub if cmd == "bench" else None))


def sections(text):
    """(command, sub) -> the text of its section in commands.md, up to the next command heading or level-2 heading."""
    out, key, body = {}, None, []
    for line in text.splitlines():
        m = SECTION.match(line)
        if m or line.startswith("## "):
            if key:
                out[key] = "\n".join(body)
            key, body = ((m.group(2), m.group(3)) if m else None), []
            continue
        body.append(line)
    if key:
        out[key] = "\n".join(body)
    return out


def table_flags(section):
    """Flags in the first column of the section's table rows."""
    flags = set()
    for line in section.splitlines():
        if line.startswith("|") and not re.match(r"^\|[-| ]+\|$", line):
            first = re.split(r"(?<!\\)\|", line)[1]
            flags |= set(FLAG.findall(first))
    return flags


def check_commands_page(cli, page):
    errors = []
    secs = sections(page)
    for cmd in cli.commands:
        if (cmd, None) not in secs:
            errors.append(f"docs/commands.md: no section `cmgatlas {cmd}`")
            continue
        for sub in cli.subcommands.get(cmd, []):
            if cmd == "bench":
                if (cmd, sub) not in secs:
                    errors.append(f"docs/commands.md: no section `cmgatlas bench {sub}`")
            elif not re.search(r"(?<![\w-])" + re.escape(sub) + r"(?![\w-])", secs[(cmd, None)]):
                errors.append(f"docs/commands.md: `cmgatlas {cmd}` does not name its subcommand {sub}")
    for (cmd, sub) in cli.keys():
        sec = secs.get((cmd, sub))
        if sec is None:
            continue
        for flag in sorted(cli.flags[(cmd, sub)]):
            if not re.search(r"(?<![\w-])" + re.escape(flag) + r"(?![\w-])", sec):
                name = f"{cmd} {sub}" if sub else cmd
                errors.append(f"docs/commands.md: `cmgatlas {name} --help` has {flag}, its section does not")
    for (cmd, sub), sec in secs.items():
        known = cli.flags_of(cmd, sub)
        if known is None:
            if cmd not in cli.commands or cmd != "bench" or sub is not None:
                errors.append(f"docs/commands.md: a section for `cmgatlas {cmd} {sub or ''}`, which --help lacks")
            continue
        for flag in sorted(table_flags(sec) - known):
            errors.append(f"docs/commands.md: `cmgatlas {cmd}{' ' + sub if sub else ''}` documents {flag}, "
                          "which its --help lacks")
    return errors


def command_lines(text):
    """Every `cmgatlas ...` line of the fenced code blocks (continued by lines starting with `[` or after a
    backslash) and every inline code span starting with `cmgatlas `."""
    lines, fence, prose = [], False, []
    cur = None
    for raw in text.splitlines():
        if raw.lstrip().startswith("```"):
            fence = not fence
            cur = None
            continue
        if not fence:
            prose.append(raw)
            continue
        s = raw.strip()
        if s.startswith("$ "):
            s = s[2:]
        if cur is not None and (s.startswith("[") or lines[cur].endswith("\\")):
            lines[cur] = lines[cur].rstrip("\\").rstrip() + " " + s
            continue
        if s.startswith("cmgatlas ") or s == "cmgatlas":
            s = re.sub(r"\s+#\s.*$", "", s)
            lines.append(s)
            cur = len(lines) - 1
        else:
            cur = None
    spans = re.findall(r"`(cmgatlas(?: [^`]*)?)`", "\n".join(prose).replace("\n", " "))
    return lines + [s.strip() for s in spans]


def tokens_of(line):
    try:
        toks = shlex.split(line)
    except ValueError:
        toks = line.split()
    synopsis = "[" in line
    for i, t in enumerate(toks):
        if t in (">", "<", "&&", ";", "2>", "||") or (t == "|" and not synopsis):
            return toks[:i]
    return toks


def check_line(cli, where, line, runs):
    """The static checks of one command line; the line's --help run, when it has no placeholders, goes to `runs`."""
    errors = []
    toks = tokens_of(line)
    rest = toks[1:]
    if not rest:
        return errors
    first = rest[0]
    if first.startswith("--"):
        for flag in FLAG.findall(" ".join(rest)):
            if flag not in GLOBAL_FLAGS:
                errors.append(f"{where}: `{line}`: {flag} is no flag of cmgatlas")
        return errors
    if first == "..." or first[0].isupper():
        return errors  # a placeholder: `cmgatlas COMMAND --help`
    if first != "help" and first not in cli.commands:
        return [f"{where}: `{line}`: {first} is no command of cmgatlas --help"]
    if first == "help":
        return errors
    sub = None
    if cli.subcommands.get(first) and len(rest) > 1 and not rest[1].startswith(("-", "[")):
        words = rest[1].split("|")
        bad = [w for w in words if w not in cli.subcommands[first]]
        if bad:
            errors.append(f"{where}: `{line}`: {'|'.join(bad)} is no subcommand of {first} "
                          f"({', '.join(cli.subcommands[first])})")
        sub = words[0]
    known = cli.flags_of(first, sub)
    if first == "bench" and known is None:
        if set(FLAG.findall(" ".join(rest))) - {"--help"}:
            errors.append(f"{where}: `{line}`: bench needs a benchmark ({', '.join(cli.subcommands['bench'])})")
        return errors
    for flag in FLAG.findall(" ".join(rest)):
        if flag != "--help" and flag not in known:
            name = f"{first} {sub}" if first == "bench" else first
            errors.append(f"{where}: `{line}`: {flag} is no flag of cmgatlas {name}")
    placeholder = any(t[0].isupper() for t in rest)  # DIR, FILE.png, X,Y,Z: a synopsis, not a command to run
    if runs is not None and not errors and not placeholder and not any(c in line for c in SYNOPSIS_CHARS):
        runs.setdefault(tuple(toks[1:] + ["--help"]), []).append(f"{where}: `{line} --help`")
    return errors


def check_lines(cli, files, run_it=True):
    errors, count, runs = [], 0, {}
    for name, text in files.items():
        for line in command_lines(text):
            count += 1
            errors += check_line(cli, name, line, runs if run_it else None)
    with concurrent.futures.ThreadPoolExecutor(max_workers=4) as pool:
        results = pool.map(lambda args: run(cli.binary, list(args)), runs)
        for (args, wheres), (rc, out) in zip(runs.items(), results):
            if rc != 0:
                errors += [f"{w} exited {rc}: {out.strip()[:200]}" for w in wheres]
    return errors, count


def slug(heading):
    s = heading.strip().lower()
    s = re.sub(r"[^\w\- ]", "", s)
    return s.replace(" ", "-")


def anchors(text):
    seen, out = {}, set()
    fence = False
    for line in text.splitlines():
        if line.lstrip().startswith("```"):
            fence = not fence
        m = None if fence else re.match(r"^#{1,6} (.*)$", line)
        if m:
            base = slug(m.group(1))
            n = seen.get(base, 0)
            out.add(base if n == 0 else f"{base}-{n}")
            seen[base] = n + 1
    return out


def check_links(root, files):
    errors = []
    linked_from_readme = set()
    for name, text in files.items():
        here = (root / name).parent
        body = re.sub(r"```.*?```", "", text, flags=re.S)
        for target in re.findall(r"\]\(([^)\s]+)\)", body):
            if re.match(r"^[a-z]+:", target):
                continue
            path, _, anchor = target.partition("#")
            dest = (here / path).resolve() if path else (root / name).resolve()
            if not dest.exists():
                errors.append(f"{name}: link {target}: {dest.relative_to(root.resolve())} does not exist")
                continue
            if name == "README.md":
                linked_from_readme.add(dest)
            if anchor and dest.suffix == ".md" and anchor not in anchors(dest.read_text(encoding="utf-8")):
                errors.append(f"{name}: link {target}: no heading #{anchor} in {dest.name}")
    for page in sorted((root / "docs").glob("*.md")):
        if page.resolve() not in linked_from_readme:
            errors.append(f"README.md links no docs/{page.name}")
    n = files["README.md"].count("\n")
    if n > 200:
        errors.append(f"README.md has {n} lines, more than 200")
    return errors


def self_test(cli, page):
    """The checks find what they are for, on a mutated copy of docs/commands.md."""
    errors = []
    secs = sections(page)
    cmd = next(k for k in cli.keys() if k[1] is None and cli.flags[k] and k in secs)
    flag = sorted(cli.flags[cmd])[-1]
    start = page.index(f"`cmgatlas {cmd[0]}`")
    end = page.find("\n## ", start)
    end = len(page) if end < 0 else end
    removed = page[:start] + re.sub(r"(?<![\w-])" + re.escape(flag) + r"(?![\w-])", "", page[start:end]) + page[end:]
    if not any(flag in e for e in check_commands_page(cli, removed)):
        errors.append(f"self-test: {flag} removed from `cmgatlas {cmd[0]}` went unnoticed")
    added = page[:end] + "\n| `--no-such-flag-xyz` | nothing |\n" + page[end:]
    if not any("--no-such-flag-xyz" in e for e in check_commands_page(cli, added)):
        errors.append("self-test: an unknown flag in a table went unnoticed")
    for bad in (f"cmgatlas {cmd[0]} --no-such-flag-xyz", "cmgatlas no-such-command-xyz"):
        found, _ = check_lines(cli, {"mutated.md": f"```sh\n{bad}\n```\n"}, run_it=False)
        if not found:
            errors.append(f"self-test: `{bad}` went unnoticed")
    found, _ = check_lines(cli, {"mutated.md": f"```sh\ncmgatlas {cmd[0]} {flag}\n```\n"}, False)
    if found:
        errors.append(f"self-test: `cmgatlas {cmd[0]} {flag}` refused: {found}")
    return errors


def main():
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    binary, root = sys.argv[1], pathlib.Path(sys.argv[2])
    cli = Cli(binary)
    names = ["README.md"] + sorted(f"docs/{p.name}" for p in (root / "docs").glob("*.md"))
    files = {n: (root / n).read_text(encoding="utf-8") for n in names}
    page = files.get("docs/commands.md")
    if page is None:
        raise SystemExit("docs/commands.md is missing")
    errors = check_commands_page(cli, page)
    line_errors, count = check_lines(cli, files)
    errors += line_errors + check_links(root, files) + self_test(cli, page)
    nflags = sum(len(f) for f in cli.flags.values())
    print(f"help_manual_test: {len(cli.commands)} commands, {sum(len(v) for v in cli.subcommands.values())} "
          f"subcommands, {nflags} flags of --help; {count} command lines in {len(files)} files")
    for e in errors:
        print("  " + e)
    if errors:
        print(f"help_manual_test: {len(errors)} problems")
        return 1
    print("help_manual_test: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
