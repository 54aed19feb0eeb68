#!/usr/bin/env python3
"""Functions short enough to read at once (issue 32, acceptance 2).

Lists every function definition in the C++ of src/, render/ and reports/ longer than --limit lines (60), counted from
the first line of its signature (a template header or a return type on the lines above the name included) to its
closing brace, lambdas and local classes inside counted with their function. With --app-limit N the functions of
src/app/ are held to N lines (the thin CLI of issue 32: 40); without it src/app/ is left out of the check and its
functions over --limit are only listed. Exits 1 listing file:line name length of every function over its limit.

The scanner is a small brace matcher: comments, string and character literals and preprocessor lines are blanked
first, then each '{' at namespace or class scope is read from what precedes it (a namespace, a class, a function's
body, a constructor's brace initialiser, or data such as an enum or a table). It checks itself first on a C++ sample
whose functions' lines and lengths are known, so that a scanner that finds nothing, or counts wrongly, fails too.

Usage: function_length_test.py SOURCE_ROOT [--limit 60] [--app-limit 40]
"""

import argparse
import pathlib
import re
import sys

DIRECTORIES = ("src", "render", "reports")
APP_DIRECTORY = "src/app"
SUFFIXES = (".cpp", ".h", ".hpp", ".cc")


def blanked(text):
    """The text with comments, the insides of string and character literals and preprocessor lines replaced by
    spaces, newlines kept, so that every brace and parenthesis left is code."""
    out, i, n = [], 0, len(text)
    line_start = True  # only whitespace since the last newline
    while i < n:
        c = text[i]
        if c == "\n":
            out.append(c)
            line_start = True
            i += 1
            continue
        if line_start and c == "#":
            j = i
            while True:  # a directive runs to a newline not escaped by a backslash
                k = text.find("\n", j)
                k = n if k < 0 else k
                if k > 0 and text[k - 1] == "\\" and k < n:
                    j = k + 1
                    continue
                break
            out.append(re.sub(r"[^\n]", " ", text[i:k]))
            i = k
            continue
        if text.startswith("//", i):
            k = text.find("\n", i)
            k = n if k < 0 else k
            out.append(" " * (k - i))
            i = k
            continue
        if text.startswith("/*", i):
            k = text.find("*/", i + 2)
            k = n if k < 0 else k + 2
            out.append(re.sub(r"[^\n]", " ", text[i:k]))
            i = k
            continue
        if c == "R" and text.startswith('R"', i) and not (i > 0 and (text[i - 1].isalnum() or text[i - 1] == "_")):
            open_paren = text.find("(", i + 2)
            delim = text[i + 2 : open_paren]
            k = text.find(")" + delim + '"', open_paren)
            k = n if k < 0 else k + len(delim) + 2
            out.append('"' + re.sub(r"[^\n]", " ", text[i + 1 : k - 1]) + '"')
            i = k
            line_start = False
            continue
        if c == "'" and i > 0 and text[i - 1].isalnum() and i + 1 < n and text[i + 1].isalnum():
            out.append(" ")  # a digit separator: 1'000'000
            i += 1
            continue
        if c in "\"'":
            k = i + 1
            while k < n and text[k] != c and text[k] != "\n":
                k += 2 if text[k] == "\\" else 1
            out.append(c + " " * (k - i - 1) + (c if k < n else ""))
            i = k + 1
            line_start = False
            continue
        out.append(c)
        if not c.isspace():
            line_start = False
        i += 1
    return "".join(out)


def matching(code, i, open_char, close_char):
    """The index of the bracket that closes the one at code[i]."""
    depth = 0
    for k in range(i, len(code)):
        if code[k] == open_char:
            depth += 1
        elif code[k] == close_char:
            depth -= 1
            if depth == 0:
                return k
    return len(code) - 1


def without_templates(head):
    """`head` without its leading `template <...>` headers."""
    while True:
        m = re.match(r"\s*template\s*<", head)
        if not m:
            return head
        depth, k = 0, m.end() - 1
        while k < len(head):
            depth += head[k] == "<"
            depth -= head[k] == ">"
            if depth == 0:
                break
            k += 1
        head = head[k + 1 :]


# What may follow a function's parameter list before its body: qualifiers and a trailing return type.
QUALIFIERS = re.compile(r"\s*(?:\b(?:const|volatile|noexcept|override|final|mutable|try)\b|&&|&)\s*$")
NOEXCEPT_OF = re.compile(r"\s*\bnoexcept\s*\([^()]*\)\s*$")
# A ')' at the end of a line followed by a name on the next: a macro's invocation without a ';'
# (NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(...)), where a signature would go on with a qualifier, '->', ':' or '{'.
MACRO_END = re.compile(r"[ \t]*\n\s*([A-Za-z_]\w*)")
QUALIFIER_WORDS = {"const", "volatile", "noexcept", "override", "final", "mutable", "try", "requires"}
INIT_LIST = re.compile(r"\)\s*(?:\bnoexcept\b\s*)?:(?!:)")


def parameter_list_end(head):
    """For a function's head (what precedes its body's '{'), the index of its parameter list's ')', else -1."""
    init = INIT_LIST.search(head)
    if init:
        return init.start()
    arrow = re.search(r"\)[^()]*->", head)
    if arrow:
        head = head[: arrow.start() + 1]
    head = re.sub(r"\brequires\b[^{]*$", "", head) if re.search(r"\)\s*requires\b", head) else head
    while True:
        stripped = NOEXCEPT_OF.sub("", QUALIFIERS.sub("", head))
        if stripped == head:
            break
        head = stripped
    head = head.rstrip()
    return len(head) - 1 if head.endswith(")") else -1


def function_name(head, close):
    """The name of the function whose parameter list closes at head[close]."""
    depth, k = 0, close
    while k >= 0:
        depth += head[k] == ")"
        depth -= head[k] == "("
        if depth == 0:
            break
        k -= 1
    before = head[:k].rstrip()
    if before.endswith("]"):  # a lambda at namespace scope: the name of the variable that holds it
        m = re.search(r"(\w+)\s*=\s*\[[^\]]*\]$", before)
        return m.group(1) if m else "lambda"
    m = re.search(r"(?:[\w:~]*\boperator\s*(?:\(\s*\)|\[\s*\]|[^\w\s(]+|[\w:]+)|[\w:~]+)$", before)
    return m.group(0) if m else "?"


def classify(head):
    """What the '{' after `head` opens at namespace or class scope: 'scope', 'function', 'init' (a brace initialiser
    in a constructor's initialiser list) or 'data' (an enum, a table, a variable's braced initialiser)."""
    bare = without_templates(head).strip()
    if re.match(r"(?:inline\s+)?namespace\b", bare) or re.match(r'extern\s*"\s*"$', bare):
        return "scope"
    keyword = re.search(r"\b(class|struct|union|enum)\b", bare)
    paren = bare.find("(")
    if keyword and (paren < 0 or keyword.start() < paren):
        return "data" if keyword.group(1) == "enum" else "scope"
    if INIT_LIST.search(bare) and re.search(r"[\w>]\s*$", bare):
        return "init"
    return "function" if parameter_list_end(bare) >= 0 else "data"


def functions(text):
    """(name, first line, last line) of every function defined in C++ source `text`, lines counted from 1."""
    code = blanked(text)
    found, scopes = [], []
    head_start, i, n = 0, 0, len(code)
    while i < n:
        c = code[i]
        if c == "(":
            i = matching(code, i, "(", ")")
            after = MACRO_END.match(code, i + 1)
            if after and after.group(1) not in QUALIFIER_WORDS:
                head_start = i + 1  # a macro's invocation ended the line: a declaration of its own
        elif c == ";":
            head_start = i + 1
        elif c == "}":
            if scopes:
                scopes.pop()
            head_start = i + 1
        elif c == ":" and re.search(r"\b(?:public|private|protected)\s*$", code[head_start:i]):
            head_start = i + 1
        elif c == "{":
            head = code[head_start:i]
            kind = classify(head)
            if kind == "scope":
                scopes.append(i)
                head_start = i + 1
            elif kind in ("init", "data"):
                i = matching(code, i, "{", "}")
            else:
                end = matching(code, i, "{", "}")
                bare = without_templates(head)
                name = function_name(bare.strip(), parameter_list_end(bare.strip()))
                first = head_start + len(head) - len(head.lstrip())
                found.append((name, code.count("\n", 0, first) + 1, code.count("\n", 0, end) + 1))
                i = end
                head_start = end + 1
        i += 1
    return found


# A sample with known functions: (name, first line, length) of each, the lines numbered from 1 below.
SAMPLE = r"""#include <array>
#define OPEN_BRACE {
DEFINE_SOMETHING(Point, x)
namespace cmgatlas {
namespace {
// A comment with a brace { and a signature f() {
constexpr std::array<int, 3> kTable = {1, 2, 3};
enum class Kind : int { kA, kB };
std::string
two_line(int a,
         int b) {
  const char* s = "}{";
  const char c = '{';
  return std::to_string(a + b) + s + c;
}
template <typename T>
T twice(T x) {
  auto f = [](T y) {
    return y;
  };
  return f(x) * 2;
}
}  // namespace
struct Point {
  double x = 0;
  std::vector<int> v{1, 2};
  Point() = default;
  Point(double a, std::vector<int> w)
      : x(a),
        v{w} {
    if (x < 0) { x = 0; }
  }
  double norm() const { return x; }
 public:
  bool operator()(int k) const noexcept {
    return k > 0;
  }
};
auto kSquare = [](int k) {
  return k * k;
};
int with_default(Point p = {}, int n = 1'000) { return n; }
auto trailing(int k) -> int {
  const char* raw = R"x(a } b)x";
  return k;
}
}  // namespace cmgatlas
"""
SAMPLE_FUNCTIONS = [
    ("two_line", 9, 7),
    ("twice", 16, 7),
    ("Point", 28, 5),
    ("norm", 33, 1),
    ("operator()", 35, 3),
    ("kSquare", 39, 3),
    ("with_default", 42, 1),
    ("trailing", 43, 4),
]


def self_test():
    """Problems of the scanner itself on SAMPLE: a function missed, found where there is none, or counted wrongly."""
    got = [(name, first, last - first + 1) for name, first, last in functions(SAMPLE)]
    if got == SAMPLE_FUNCTIONS:
        return []
    return [f"self-test: expected {SAMPLE_FUNCTIONS}", f"self-test: found    {got}"]


def sources(root):
    """(path relative to root, path) of every C++ file of DIRECTORIES."""
    for directory in DIRECTORIES:
        for path in sorted((root / directory).rglob("*")):
            if path.suffix in SUFFIXES:
                yield path.relative_to(root).as_posix(), path


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("root", nargs="?", default=".")
    parser.add_argument("--limit", type=int, default=60, help="lines a function may have (default 60)")
    parser.add_argument("--app-limit", type=int, help="lines a function of src/app/ may have (not checked if unset)")
    args = parser.parse_args()
    root = pathlib.Path(args.root)
    problems, unchecked = self_test(), []
    files = count = 0
    for rel, path in sources(root):
        files += 1
        in_app = rel.startswith(APP_DIRECTORY + "/")
        limit = (args.app_limit if args.app_limit is not None else args.limit) if in_app else args.limit
        for name, first, last in functions(path.read_text(encoding="utf-8", errors="replace")):
            count += 1
            length = last - first + 1
            if length > limit:
                entry = f"{rel}:{first} {name} {length}"
                (unchecked if in_app and args.app_limit is None else problems).append(entry)
    if files < 50 or count < 500:
        problems.append(f"only {files} source files and {count} functions under {root}: not the source tree")
    if unchecked:
        print(f"Not checked ({APP_DIRECTORY}/ without --app-limit), over {args.limit} lines:")
        print("\n".join("  " + p for p in unchecked))
    if problems:
        app = f", {APP_DIRECTORY}/ {args.app_limit}" if args.app_limit is not None else ""
        print(f"Functions over their limit ({args.limit} lines{app}; file:line name length):")
        print("\n".join("  " + p for p in problems))
        return 1
    app = f", {APP_DIRECTORY}/ at most {args.app_limit}" if args.app_limit is not None else ""
    print(f"{count} functions in {files} files of {', '.join(DIRECTORIES)}: at most {args.limit} lines{app}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
