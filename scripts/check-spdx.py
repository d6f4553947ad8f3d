#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""spdx.py [--fix] [REPO]: every tracked source file carries an SPDX licence line.

Sources are the tracked C files (.c, .h, .def), shell and Python scripts (.sh, .bash, .py, .pyi,
files whose first line is a #! line), CMake files and .ci/run. Without --fix it prints each file
without "SPDX-License-Identifier: BSD-3-Clause" in its first 120 lines and exits 1 if there is
one; with --fix it adds the line: inside a C file's opening comment (before its closing "*/"),
or as a comment after a script's #! line, or as the first line.
"""
import os
import subprocess
import sys

TAG = "SPDX-License-Identifier: BSD-3-Clause"
C_EXT = (".c", ".h", ".def")
HASH_EXT = (".sh", ".bash", ".py", ".pyi", ".cmake")
SKIP = ("fuzz/corpus/", "tests/golden", "tests/data/")


def sources(repo):
    out = subprocess.run(["git", "-C", repo, "ls-files"], check=True, capture_output=True,
                         text=True).stdout.split("\n")
    for f in out:
        if not f or f.startswith(SKIP) or not os.path.isfile(os.path.join(repo, f)):
            continue
        base = os.path.basename(f)
        if f.endswith(C_EXT):
            yield f, "c"
        elif f.endswith(HASH_EXT) or base == "CMakeLists.txt" or f == ".ci/run":
            yield f, "#"
        else:
            with open(os.path.join(repo, f), "rb") as fh:
                if fh.read(2) == b"#!":
                    yield f, "#"


def fixed(text, kind):
    lines = text.split("\n")
    if kind == "c":
        if lines[0].startswith("/*") and "*/" not in lines[0]:
            for k, line in enumerate(lines):
                if line.strip() == "*/":
                    return "\n".join(lines[:k] + [" *", " * " + TAG] + lines[k:])
        return "/* " + TAG + " */\n" + text
    if lines[0].startswith("#!"):
        return "\n".join(lines[:1] + ["# " + TAG] + lines[1:])
    return "# " + TAG + "\n" + text


def main(argv):
    fix = "--fix" in argv
    args = [a for a in argv if a != "--fix"]
    repo = args[0] if args else "."
    missing = []
    for f, kind in sources(repo):
        path = os.path.join(repo, f)
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
        if TAG in "\n".join(text.split("\n")[:120]):
            continue
        missing.append(f)
        if fix:
            with open(path, "w", encoding="utf-8") as fh:
                fh.write(fixed(text, kind))
    for f in missing:
        print(("added: " if fix else "no SPDX line: ") + f)
    if not fix and missing:
        return 1
    print(f"spdx: {len(missing)} file(s) {'fixed' if fix else 'missing'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
