#!/usr/bin/env python3
"""The layering of the source tree (docs/ARCHITECTURE.md), checked from its #include lines.

- The engine (sim/) opens no file: none of its sources names a file API (streams, stdio's
  fopen, POSIX open, std::filesystem, HDF5), and it includes nothing of app/, analyzer/,
  sweep/ or python/; of checkpoints/ only the header-only value types it reports in
  (event.hpp) and the JSON writer of the configuration (json.hpp).
- checkpoints/ includes nothing of the folders above it.
- The analyzer includes nothing of the engine or the application.
- No two units include each other (a unit: NAME.hpp with its NAME.cpp), and every source file
  includes its own header first, or has none.

Run by ctest (architecture.layers); exits 1 naming each violation.
"""
import argparse
import pathlib
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
# What "opening a file" looks like in C++ source (comments are stripped first).
FILE_API = re.compile(r'\b(std::(i|o)?fstream|fopen|freopen|std::filesystem|H5[FDG][a-z]*\w*\(|::open\()|<fstream>|<filesystem>|<hdf5\.h>')
SOURCE_DIRS = ["sim", "app", "checkpoints", "analyzer", "sweep", "python", "benchmarks", "fuzz"]
# folder -> folders (prefixes) it may include from
ALLOWED = {
    "checkpoints": {"checkpoints/"},
    "sim": {"sim/", "checkpoints/event.hpp", "checkpoints/json.hpp"},
    "analyzer": {"analyzer/", "checkpoints/"},
}


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    text = re.sub(r"//[^\n]*", "", text)
    return re.sub(r'"(?:\\.|[^"\\])*"', '""', text)  # string literals may name anything


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--root", default=pathlib.Path(__file__).resolve().parent.parent, type=pathlib.Path,
                    help="the source tree (default: this file's project)")
    args = ap.parse_args()
    root = args.root
    problems = []
    includes = {}  # "sim/forces.cpp" -> ["sim/system.hpp", ...]
    for d in SOURCE_DIRS:
        for f in sorted((root / d).glob("*.[ch]pp")):
            rel = f.relative_to(root).as_posix()
            text = f.read_text(errors="replace")
            includes[rel] = INCLUDE.findall(text)
            folder = rel.split("/")[0]
            if folder in ALLOWED:
                for inc in includes[rel]:
                    if inc.startswith("gs/"):
                        continue  # the generated version header
                    if not any(inc == a or (a.endswith("/") and inc.startswith(a)) for a in ALLOWED[folder]):
                        problems.append(f"{rel}: includes {inc}, which {folder}/ may not include")
            if folder == "sim":
                code = strip_comments(text)
                for m in FILE_API.finditer(code):
                    line = code[: m.start()].count("\n") + 1
                    problems.append(f"{rel}:{line}: the engine opens no file, but this names {m.group(0)!r}")
            if rel.endswith(".cpp"):
                own = rel[:-4] + ".hpp"
                if (root / own).exists():
                    first = includes[rel][0] if includes[rel] else None
                    if first != own:
                        problems.append(f"{rel}: its first include is {first}, expected its own header {own}")
    # Units and the units they include.
    def unit(path):
        return path.rsplit(".", 1)[0]
    uses = {}
    for f, incs in includes.items():
        for inc in incs:
            if unit(inc) != unit(f) and inc in includes:
                uses.setdefault(unit(f), set()).add(unit(inc))
    for a in sorted(uses):
        for b in sorted(uses[a]):
            if a < b and a in uses.get(b, set()):
                problems.append(f"{a} and {b} include each other")
    for p in problems:
        print(p)
    print(f"{len(includes)} files checked, {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
