#!/usr/bin/env python3
"""layering_test.py ROOT: the include rules of docs/architecture.md.

1. src/app/ includes only the atlas parts' public headers (atlas/<part>.h), config/, errors/, io/ and its own app/
   headers, besides system and third-party headers in <...>.
2. Outside src/atlas/ (src/, render/, reports/, fuzz/) no file includes a header inside a part (atlas/<part>/...).
3. A header marked "Internal to atlas/<part>/" is included only from that part's folder (and tests).
4. Only src/io/environment.cpp calls getenv in src/, render/ and reports/ (io::Environment is the one reader).
5. No code in src/, render/ and reports/ outside src/cmg/ and src/maneuver/ tests what kind of CMG array it has: no
   CmgArray::analytic_roof() and no ArrayKind:: (the roof's closed forms are chosen inside the array's functions).
   src/config/ is the one exception for ArrayKind: it reads the [array] section and builds the array of its kind.
The checker first checks itself on small samples that break each rule.
"""
import pathlib
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
APP_ALLOWED = re.compile(r'^(atlas/[a-z_]+\.h|config/.*|errors/.*|io/.*|app/.*)$')
INTERNAL = re.compile(r'Internal to (atlas/[a-z_]+)/')
GETENV = re.compile(r'\b(std::)?(secure_)?getenv\s*\(')
KIND_TEST = re.compile(r'\banalytic_roof\s*\(|\bArrayKind::')
KIND_ALLOWED = ('src/cmg/', 'src/maneuver/')


def strip_comments(text):
    text = re.sub(r'/\*.*?\*/', '', text, flags=re.S)
    return re.sub(r'//[^\n]*', '', text)


def problems(files):
    """files: {relative path: text}. Every rule broken, as 'path: what'."""
    out = []
    internal = {}
    for path, text in files.items():
        if path.startswith('src/atlas/') and path.endswith('.h'):
            m = INTERNAL.search(text)
            if m:
                internal[path[len('src/'):]] = m.group(1) + '/'
    for path, text in files.items():
        if not path.endswith(('.h', '.cpp')):
            continue
        includes = INCLUDE.findall(text)
        for inc in includes:
            if path.startswith('src/app/') and not APP_ALLOWED.match(inc):
                out.append(f'{path}: includes "{inc}" (the CLI reaches the domain only through atlas/<part>.h)')
            if not path.startswith(('src/atlas/', 'tests/')) and re.match(r'^atlas/[a-z_]+/', inc):
                out.append(f'{path}: includes "{inc}", inside an atlas part (include its public header)')
            part = internal.get(inc)
            if part and not path.startswith(('src/' + part, 'tests/')):
                out.append(f'{path}: includes "{inc}", internal to {part}')
        if path.startswith(('src/', 'render/', 'reports/')) and path != 'src/io/environment.cpp':
            if GETENV.search(strip_comments(text)):
                out.append(f'{path}: calls getenv (read the environment through io::Environment)')
            m = KIND_TEST.search(strip_comments(text))
            if m and not path.startswith(KIND_ALLOWED) and not (path.startswith('src/config/') and 'ArrayKind' in m.group(0)):
                out.append(f'{path}: tests the array\'s kind ({m.group(0).strip()}); call the array\'s functions')
    return out


def self_test():
    good = {
        'src/app/x_command.cpp': '#include <vector>\n#include "atlas/maps.h"\n#include "config/scenario.h"\n',
        'src/atlas/report/report_internal.h': '// Internal to atlas/report/: shared.\n',
        'src/atlas/report/a.cpp': '#include "atlas/report/report_internal.h"\n',
        'src/io/environment.cpp': 'auto v = std::getenv("HOME");\n',
        'render/a.cpp': '// getenv( in a comment is no call\n',
        'tests/atlas/a_test.cpp': '#include "atlas/report/report_internal.h"\n#include "optimal/time_optimal.h"\n',
        'src/maneuver/m.cpp': 'if (sc.array.analytic_roof()) return;\n',
        'src/config/k.cpp': 'if (a.kind == ArrayKind::kPyramid) return;\n',
        'src/atlas/stages/n.cpp': '// analytic_roof() in a comment is no test\n',
    }
    assert problems(good) == [], problems(good)
    bad = {
        'src/app/y_command.cpp': '#include "optimal/time_optimal.h"\n',
        'src/app/z_command.cpp': '#include "atlas/maps/map_table.h"\n',
        'render/b.cpp': '#include "atlas/stages/figures.h"\n',
        'src/atlas/maps/b.cpp': '#include "atlas/report/report_internal.h"\n',
        'src/atlas/runner/c.cpp': 'const char* f = getenv("X");\n',
        'src/optimal/d.cpp': 'if (sc.array.analytic_roof()) pairs = 2;\n',
        'src/atlas/report/e.cpp': 'if (a.kind == ArrayKind::kRoof) return;\n',
        'src/config/f.cpp': 'if (array.analytic_roof()) return;\n',
    }
    found = problems({**good, **bad})
    for path in bad:
        assert any(p.startswith(path + ':') for p in found), (path, found)
    assert len(found) == 9, found  # z_command breaks rules 1 and 2


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else '.')
    self_test()
    files = {}
    for folder in ('src', 'render', 'reports', 'fuzz', 'tests'):
        for p in (root / folder).rglob('*'):
            if p.suffix in ('.h', '.cpp'):
                files[p.relative_to(root).as_posix()] = p.read_text(encoding='utf-8', errors='replace')
    found = problems(files)
    for p in found:
        print(p)
    print(f'{len(files)} files checked, {len(found)} problems')
    return 1 if found else 0


if __name__ == '__main__':
    sys.exit(main())
