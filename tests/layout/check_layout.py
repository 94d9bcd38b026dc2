#!/usr/bin/python3
"""The layout rules of lib/ and app/ (doc/architecture.md), checked.

    tests/layout/check_layout.py SOURCE_DIR

1. Folders depend one way:
       common <- model <- control, estimation <- sim <- io <- experiment <- app
   a file in lib/stewart/F/ includes "stewart/G/..." only for G allowed for F:
   every folder may include common/, common/ includes only common/ (besides
   the standard library and Eigen), and control and estimation do not
   include each other.
2. Each third-party library's headers appear in one folder only: SUNDIALS in
   lib/stewart/sim/cvode/, HDF5 and zlib in lib/stewart/io/, yaml-cpp in
   lib/stewart/experiment/spec/, CLI11 in app/.
3. No file in lib/ or app/ is over 600 lines.
4. The Python binding, python/, may include anything in lib/; pybind11's
   headers appear in python/ only.

Prints one line per violation (file:line and the rule) and exits 1 if any.
"""
import pathlib
import re
import sys

ALLOWED = {
    "common": {"common"},
    "model": {"common", "model"},
    "control": {"common", "model", "control"},
    "estimation": {"common", "model", "estimation"},
    "sim": {"common", "model", "control", "estimation", "sim"},
    "io": {"common", "model", "control", "estimation", "sim", "io"},
    "experiment": {"common", "model", "control", "estimation", "sim", "io", "experiment"},
}
# header prefix -> the one folder (relative to the source dir) allowed to include it
THIRD_PARTY = [
    (re.compile(r"^(cvode|nvector|sundials|sunlinsol|sunmatrix|sunnonlinsol)/"), "lib/stewart/sim/cvode/"),
    (re.compile(r"^(H5[A-Za-z]*\.h|H5Cpp\.h|hdf5\.h|hdf5_hl\.h|zlib\.h)$"), "lib/stewart/io/"),
    (re.compile(r"^yaml-cpp/"), "lib/stewart/experiment/spec/"),
    (re.compile(r"^CLI/"), "app/"),
    (re.compile(r"^pybind11/"), "python/"),
]
MAX_LINES = 600
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def main():
    root = pathlib.Path(sys.argv[1]).resolve()
    problems = []
    files = sorted(p for d in ("lib", "app", "python") for p in (root / d).rglob("*")
                   if p.suffix in (".h", ".cc"))
    if not files:
        problems.append(f"{root}: no sources found under lib/ and app/")
    for path in files:
        rel = path.relative_to(root).as_posix()
        lines = path.read_text(encoding="utf-8").splitlines()
        if len(lines) > MAX_LINES:
            problems.append(f"{rel}: {len(lines)} lines (at most {MAX_LINES})")
        parts = rel.split("/")
        folder = parts[2] if parts[:2] == ["lib", "stewart"] and len(parts) > 3 else None
        for number, line in enumerate(lines, 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            header = m.group(2)
            if header.startswith("stewart/") and folder is not None:
                target = header.split("/")[1]
                if target not in ALLOWED.get(folder, set()):
                    problems.append(f"{rel}:{number}: {folder}/ includes {header} "
                                    f"(allowed: {', '.join(sorted(ALLOWED.get(folder, [])))})")
            for pattern, home in THIRD_PARTY:
                if pattern.search(header) and not rel.startswith(home):
                    problems.append(f"{rel}:{number}: <{header}> belongs in {home} only")
    for p in problems:
        print(p)
    print(f"{len(files)} files checked, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
