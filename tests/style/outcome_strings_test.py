#!/usr/bin/env python3
"""No control flow reads its own messages (issue 32, acceptance 4).

Scans the C++ of src/, render/ and reports/ for the text of an outcome searched or compared: .find(, .rfind(,
.starts_with(, .ends_with( or .compare( applied to a name that holds a message, a status, an outcome, a reason or a
failure, and such a name compared with == or != against a string literal. Code branches on an enum and keeps the
message beside it (STYLE.md: `if (v.failure == VerificationFailure::kAttitude)`, not
`if (message.rfind("final attitude error", 0) == 0)`); a name read from a file goes through its name table
(to_string / parse_*). Exits 1 listing file:line of every finding.

First the scanner is run on lines it must flag (the branches that issue 32 removed) and on lines it must pass, so
that a scanner that finds nothing fails too.

Usage: outcome_strings_test.py SOURCE_ROOT
"""

import pathlib
import re
import sys

DIRECTORIES = ("src", "render", "reports")
# Names that hold an outcome in words: a variable, a field or a call's result.
OUTCOME_NAME = re.compile(r"message|status|outcome|reason|failure|^why$", re.IGNORECASE)
SEARCH = re.compile(r"(\.|->)\s*(r?find|starts_with|ends_with|compare)\s*\(")
# name == "..." / name() != "..." and "..." == name.
COMPARED_LEFT = re.compile(r"\b(\w+)\s*(?:\(\s*\))?\s*[!=]=\s*\"")
COMPARED_RIGHT = re.compile(r"\"\s*[!=]=\s*(?:\w+(?:\.|->))*(\w+)\b")
# Calls whose result stands for their receiver: the name before them is what is searched.
PASS_THROUGH = {"back", "front", "at", "value", "get", "str", "c_str", "data", "string"}
# What the scan may keep, each with why. (directory, the statement as written.)
ALLOWED = {
    # The CLI's translation of a library message's quantity to its flag ("map.grid = ..." -> "--grid = ..."): the
    # message is rewritten for printing, not branched on (STYLE.md: "the CLI maps quantities to its flags").
    ("src/app", 'if (message.rfind(name, 0) == 0 && message.size() > name.size() &&'),
}


def without_comments(text):
    """The text with // and /* */ comments blanked (newlines kept), string and character literals kept."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "R" and text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            delim = text[i + 2 : text.find("(", i + 2)]
            j = text.find(")" + delim + '"', i)
            j = n if j < 0 else j + len(delim) + 2
            out.append(text[i:j])
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(text[i : j + 1])
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def receiver(text, end):
    """The name of what is searched, for a search call whose '.' or '->' is at text[end]: the identifier before it,
    or for a call's result the called function's name (through accessors such as back())."""
    i = end - 1
    while True:
        while i >= 0 and text[i].isspace():
            i -= 1
        if i >= 0 and text[i] == ")":
            depth = 0
            while i >= 0:
                depth += text[i] == ")"
                depth -= text[i] == "("
                if depth == 0:
                    break
                i -= 1
            i -= 1
            while i >= 0 and text[i].isspace():
                i -= 1
        j = i
        while i >= 0 and (text[i].isalnum() or text[i] == "_"):
            i -= 1
        name = text[i + 1 : j + 1]
        if name in PASS_THROUGH and i >= 0 and text[i] in ".>":
            i -= 2 if text[i] == ">" else 1
            continue
        return name


def findings(text):
    """(line number, line) of every search or comparison of an outcome's text in C++ source `text`."""
    code = without_comments(text)
    lines = text.split("\n")
    hits = set()
    for m in SEARCH.finditer(code):
        if OUTCOME_NAME.search(receiver(code, m.start()) or ""):
            hits.add(code.count("\n", 0, m.start()))
    for number, line in enumerate(code.split("\n")):
        for pattern in (COMPARED_LEFT, COMPARED_RIGHT):
            if any(OUTCOME_NAME.search(m.group(1)) for m in pattern.finditer(line)):
                hits.add(number)
    return [(k + 1, lines[k].strip()) for k in sorted(hits)]


MUST_FLAG = [
    # The branches issue 32 names and the others it removed, as they were written.
    'while (best_.status == OptimalStatus::kUnverified &&\n'
    '       best_.verification_message.rfind("final attitude error", 0) == 0) {',
    "const bool attitude_only =\n"
    "    verification_failure(out.verification, accept, sc.hw_Nms, FinalGimbals::kInitial, rate)\n"
    '            .rfind("final attitude error", 0) == 0;',
    '(best_.outcomes.back().outcome.rfind("skipped", 0) == 0 ? "was skipped" : "did not converge");',
    'const bool reached = sol.message.rfind("IPOPT", 0) == 0;',
    'if (c && c->solver_status.rfind("worker_lost", 0) == 0) {',
    "return cell.start_outcomes.find(kAdoptedFreePath) != std::string::npos;",
    'if (why.rfind("history: ", 0) == 0) why = why.substr(9);',
    'if (r.ok) line += status == "cached" ? "" : " in " + seconds;',
    'if (run.result.message.starts_with("the time budget")) return;',
    'if ("verified" == o.outcome) ++verified;',
]
MUST_PASS = [
    'if (line.rfind("model name", 0) == 0) {',
    "const auto it = index_.find(name);",
    'if (kind == "pyramid") c.skew_deg = skew;',
    "if (best_.verification_failure == VerificationFailure::kAttitude) {",
    'const std::string label = "// not a comment"; // message.find("x")',
    '/* status == "ok" */ const int x = 1;',
    'throw InputError(field + " = \\"" + text + "\\": must be \\"free\\"");',
]


def self_test():
    """Problems of the scanner itself: a line it must flag that it passes, or one it must pass that it flags."""
    problems = [f"not flagged: {s!r}" for s in MUST_FLAG if not findings(s)]
    problems += [f"flagged: {s!r}" for s in MUST_PASS if findings(s)]
    return problems


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
    problems = self_test()
    scanned = 0
    for directory in DIRECTORIES:
        for path in sorted((root / directory).rglob("*")):
            if path.suffix not in (".cpp", ".h", ".hpp", ".cc"):
                continue
            scanned += 1
            rel = path.relative_to(root).as_posix()
            for number, line in findings(path.read_text(encoding="utf-8", errors="replace")):
                if not any(rel.startswith(d + "/") and line == kept for d, kept in ALLOWED):
                    problems.append(f"{rel}:{number}: {line}")
    if scanned < 50:
        problems.append(f"only {scanned} source files under {root}: not the source tree")
    if problems:
        print("Outcome text searched or compared (branch on an enum, keep the message beside it):")
        print("\n".join("  " + p for p in problems))
        return 1
    print(f"{scanned} files of {', '.join(DIRECTORIES)}: no control flow on a message, status or outcome string")
    return 0


if __name__ == "__main__":
    sys.exit(main())
