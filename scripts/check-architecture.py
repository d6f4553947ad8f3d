#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""check-architecture.py [REPO]: docs/architecture.md names every file of src/ and cli/ once.

The section "## Files" of docs/architecture.md has one "### ... (`FOLDER/`)" heading per folder
and, under it, one bullet per file: "- `name.c`: its job". This check fails (exit 1, one line per
problem) when a tracked source file of src/ or cli/ (.c, .h, .html, .def) has no bullet (missing),
a bullet names a file that does not exist (stale), or a file has two bullets; else it prints the
count and exits 0.
"""
import os
import re
import subprocess
import sys

EXTS = (".c", ".h", ".html", ".def")


def tracked(repo):
    out = subprocess.run(["git", "-C", repo, "ls-files", "src", "cli"], check=True,
                         capture_output=True, text=True).stdout.split()
    return {f for f in out if f.endswith(EXTS)}


def named(doc):
    """(folder/name, line number) for every file bullet of the "## Files" section."""
    found, folder, inside = [], None, False
    for no, line in enumerate(doc.splitlines(), 1):
        if line.startswith("## "):
            inside = line.strip() == "## Files"
            continue
        if not inside:
            continue
        if line.startswith("### "):
            m = re.search(r"`((?:src|cli)/[\w/]*?)/?`", line)
            folder = m.group(1).rstrip("/") if m else None
            if folder is None:
                found.append((None, no))
            continue
        m = re.match(r"- `([\w.\-]+)`", line)
        if m:
            found.append((f"{folder}/{m.group(1)}" if folder else None, no))
    return found


def main():
    repo = sys.argv[1] if len(sys.argv) > 1 else "."
    path = os.path.join(repo, "docs", "architecture.md")
    with open(path, encoding="utf-8") as f:
        doc = f.read()
    files = tracked(repo)
    problems, seen = [], {}
    for name, no in named(doc):
        if name is None:
            problems.append(f"docs/architecture.md:{no}: a heading or bullet outside a "
                            "folder heading (### ... (`src/LAYER/`))")
            continue
        if name in seen:
            problems.append(f"docs/architecture.md:{no}: {name} named again (line {seen[name]})")
            continue
        seen[name] = no
        if name not in files:
            problems.append(f"docs/architecture.md:{no}: {name} does not exist (stale)")
    for name in sorted(files - set(seen)):
        problems.append(f"docs/architecture.md: {name} is not named (missing)")
    for p in problems:
        print(p)
    if problems:
        return 1
    print(f"check-architecture: {len(files)} files of src/ and cli/, each named once")
    return 0


if __name__ == "__main__":
    sys.exit(main())
