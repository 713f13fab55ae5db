#!/usr/bin/python3
"""The two layout measures of docs/architecture.md's code conventions, for a review:
the longest functions, and the places that parse numbers or JSON text by hand.

    /usr/bin/python3 tests/layering/code_measures.py [ROOT] [--top N]

Functions: every definition that starts at column 0 in the library folders and apps/
(a header line up to '{', then brace matching with strings and comments skipped); member
functions defined inside a class body are not counted on their own. Number parsing: calls
of the C and C++ conversions (stod, strtol, from_chars, ...); JSON: json::parse calls.
"""
import pathlib
import re
import sys

FOLDERS = ["core", "io", "geometry", "signal", "cohort", "analysis", "anatomy", "remesh", "coords", "forward", "apps", "modules"]
NUMBER = re.compile(r"\b(std::)?(stod|stof|stold|stoi|stol|stoll|stoul|stoull|strtod|strtof|strtol|strtoll|"
                    r"strtoul|strtoull|from_chars|atof|atoi|atol|sscanf)\s*\(")
JSON = re.compile(r"json::parse\s*\(|json::accept\s*\(", re.IGNORECASE)  # Json::parse in templates too
NOT_FUNCTION = re.compile(r"^(namespace|struct|class|enum|union|extern|using|typedef|template|static_assert)\b")


def code_of(line):
    line = re.sub(r'"(\\.|[^"\\])*"', '""', line)
    line = re.sub(r"'(\\.|[^'\\])*'", "''", line)
    return line.split("//")[0]


def functions(path, lines):
    i = 0
    while i < len(lines):
        head = None
        if re.match(r"^[A-Za-z_~]", lines[i]) and "(" in lines[i] and not NOT_FUNCTION.match(lines[i]):
            for k in range(i, min(i + 8, len(lines))):
                t = code_of(lines[k]).rstrip()
                if t.endswith("{"):
                    head = k
                    break
                if ";" in t or t.endswith("}"):
                    break
        if head is None:
            i += 1
            continue
        depth, j = 0, i
        for j in range(i, len(lines)):
            c = code_of(lines[j])
            depth += c.count("{") - c.count("}")
            if j >= head and depth <= 0:
                break
        name = re.search(r"([\w:~]+)\s*\(", lines[i])
        yield j - i + 1, name.group(1) if name else lines[i][:40], f"{path}:{i + 1}"
        i = j + 1


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    top = int(sys.argv[sys.argv.index("--top") + 1]) if "--top" in sys.argv else 15
    if "--top" in sys.argv:
        args.remove(str(top))
    root = pathlib.Path(args[0] if args else pathlib.Path(__file__).resolve().parents[2])
    found, numbers, jsons = [], {}, {}
    for folder in FOLDERS:
        for f in sorted((root / folder).rglob("*.cpp")) + sorted((root / folder).rglob("*.h")):
            rel = str(f.relative_to(root))
            lines = f.read_text(errors="replace").splitlines()
            found += functions(rel, lines)
            for pattern, where in ((NUMBER, numbers), (JSON, jsons)):
                n = sum(len(pattern.findall(code_of(line))) for line in lines)
                if n:
                    where[rel] = n
    found.sort(key=lambda t: (-t[0], t[2]))
    print(f"longest functions ({len(found)} in all, {sum(1 for f in found if f[0] > 80)} over 80 lines):")
    for n, name, where in found[:top]:
        print(f"  {n:4d}  {name}  {where}")
    for title, where in (("number parsing", numbers), ("JSON parsing", jsons)):
        print(f"{title}: {sum(where.values())} calls in {len(where)} files")
        for rel, n in sorted(where.items()):
            print(f"  {n:3d}  {rel}")


main()
