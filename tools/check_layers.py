#!/usr/bin/env python3
"""Dependencies point one way: no source file includes a header from a folder above its own.

The folders, lowest first (README.md, "Layout"). A file may include its own folder and any folder
of a lower layer; folders that share a layer do not include each other. tests/ may include
anything. Exit 0 when the tree keeps the order, 1 with one line per offending include otherwise.
Run from anywhere: `python3 tools/check_layers.py` (CI runs it in .ci/run).
"""
import pathlib
import re
import subprocess
import sys

# One entry per layer, lowest first.
LAYERS = [
    ["core"],
    ["analysis"],
    ["robots/steve"],
    ["objectives"],
    ["optimisers"],
    ["benchmarks"],
    ["driver"],
    ["studies"],
    ["apps", "python", "perf", "examples/cpp_problem"],
]
RANK = {folder: rank for rank, layer in enumerate(LAYERS) for folder in layer}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def folder_of(path):
    """The layer folder a path lies in (the longest listed prefix), or None."""
    best = None
    for folder in RANK:
        if path == folder or path.startswith(folder + "/"):
            if best is None or len(folder) > len(best):
                best = folder
    return best


def main():
    root = pathlib.Path(__file__).resolve().parent.parent
    listed = subprocess.run(["git", "-C", str(root), "ls-files", "*.cpp", "*.hpp"],
                            capture_output=True, text=True, check=True).stdout.split()
    problems = []
    unplaced = []
    for name in listed:
        if name.startswith("tests/"):
            continue
        own = folder_of(name)
        if own is None:
            unplaced.append(name)
            continue
        for number, line in enumerate((root / name).read_text(encoding="utf-8").splitlines(), 1):
            match = INCLUDE.match(line)
            if not match:
                continue
            target = folder_of(match.group(1))
            if target is None or target == own:
                continue  # a generated header or the file's own folder
            if RANK[target] >= RANK[own]:
                problems.append(f"{name}:{number}: {own}/ (layer {RANK[own]}) includes "
                                f"{match.group(1)} from {target}/ (layer {RANK[target]})")
    for name in unplaced:
        problems.append(f"{name}: in no folder of tools/check_layers.py's LAYERS (add it)")
    for line in problems:
        print(line)
    if problems:
        print(f"check_layers: {len(problems)} include(s) against the layer order", file=sys.stderr)
        return 1
    print(f"check_layers: {len(listed)} files, every include points down")
    return 0


if __name__ == "__main__":
    sys.exit(main())
