#!/usr/bin/env python3
"""Checks that the parts' dependencies point one way: every #include "sqe/..." in a part's headers
and sources names a header of that part or of a part it depends on (framework/CMakeLists.txt).

    check_part_includes.py SOURCE_DIR

Prints each include that points up (file:line: part includes header of part) and exits 1 when
there is one, or when an included sqe/ header is in no part.
"""
import pathlib
import re
import sys

# Each part: its folder, and the parts its headers and sources may include directly.
PARTS = {
    "mesh": ("framework/mesh", []),
    "operators": ("framework/operators", ["mesh"]),
    "solve": ("framework/solve", ["operators"]),
    "core": ("framework/core", ["mesh", "operators", "solve"]),
    "backend_petsc": ("backends/petsc", ["solve"]),
    "backends": ("backends", ["solve", "backend_petsc"]),
    "energies": ("energies", ["solve"]),
    "io": ("framework/io", ["mesh"]),
    "apps": ("framework/apps", ["core", "backends", "energies"]),
    "render": ("framework/render", ["io"]),
    "references": ("framework/references", ["solve", "energies"]),
    "editor": ("framework/editor", ["apps", "io", "render"]),
    "sqe": ("framework", ["core", "io", "backends", "energies", "apps", "render"]),
}

# Generated in the build folder (cmake/sqeVersion.cmake), for any part that adds it.
GENERATED = {"sqe/version.h"}

INCLUDE = re.compile(r'^\s*#\s*include\s+[<"](sqe/[^">]+)[">]')


def reachable(part):
    """The part and every part it depends on, directly or not."""
    seen, todo = set(), [part]
    while todo:
        p = todo.pop()
        if p not in seen:
            seen.add(p)
            todo.extend(PARTS[p][1])
    return seen


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    root = pathlib.Path(sys.argv[1])
    owner = {}  # "sqe/x.h" -> part
    for part, (folder, _) in PARTS.items():
        include = root / folder / "include"
        for header in include.rglob("*.h"):
            owner[header.relative_to(include).as_posix()] = part
    problems = []
    for part, (folder, _) in PARTS.items():
        allowed = reachable(part)
        base = root / folder
        files = list((base / "include").rglob("*.h")) + list((base / "src").rglob("*.[ch]*")) if part != "sqe" \
            else list((base / "include").rglob("*.h"))
        for path in sorted(files):
            for number, line in enumerate(path.read_text().splitlines(), 1):
                match = INCLUDE.match(line)
                if not match:
                    continue
                header = match.group(1)
                if header in GENERATED:
                    continue
                where = f"{path.relative_to(root)}:{number}"
                if header not in owner:
                    problems.append(f"{where}: {header} is in no part")
                elif owner[header] not in allowed:
                    problems.append(f"{where}: {part} includes {header} of {owner[header]}")
    print("\n".join(problems) if problems else f"part_includes: {len(PARTS)} parts, every include points down")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
