#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""check-sizes.py [ROOT]: the size limits of the C sources of src/ and cli/ (docs/architecture.md).

A file (.c or .h) may have at most MAX_FILE lines; a function fewer than MAX_FUNCTION lines. A
function is counted as clang-format lays it out in this project (.clang-format: LLVM style, the
opening brace at the end of the signature): from its first line, starting at column 0, to the
closing "}" alone at column 0, both included. static inline functions of headers count alike.

The files are those git tracks under ROOT/src and ROOT/cli (ROOT defaults to this checkout); when
ROOT is no git work tree (a source tarball, the self-test's temporary folder), every file there.
Exits 1 with one line per finding (path:line: what), else prints the counts and exits 0.
"""
import os
import re
import subprocess
import sys

MAX_FILE = 700
MAX_FUNCTION = 100
FOLDERS = ("src", "cli")

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def sources(root):
    """The .c and .h files of FOLDERS under root, as paths relative to root, sorted."""
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "-z", "--", *FOLDERS],
                             capture_output=True, check=True, text=True).stdout
        top = subprocess.run(["git", "-C", root, "rev-parse", "--show-toplevel"],
                             capture_output=True, check=True, text=True).stdout.strip()
        in_git = os.path.realpath(top) == os.path.realpath(root)
    except (OSError, subprocess.CalledProcessError):
        in_git = False
    if in_git:
        files = [f for f in out.split("\0") if f]
    else:
        files = []
        for folder in FOLDERS:
            for dirpath, _dirs, names in os.walk(os.path.join(root, folder)):
                files += [os.path.relpath(os.path.join(dirpath, n), root) for n in names]
    return sorted(f for f in files if f.endswith((".c", ".h")) and
                  os.path.isfile(os.path.join(root, f)))


COMMENT = re.compile(r"/\*.*?\*/|//.*$")
NAME = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)\s*\($")


def functions(lines):
    """(name, first line, last line) of each function definition, 1-based and inclusive.

    A definition starts at a line beginning at column 0 with an identifier character (not a
    preprocessor line, comment or brace); its header runs to the line that ends with "{" (or
    "{}", an empty body on one line). A header ending in ";" first is a declaration; one without
    "(" or with "=" before its first "(" is a struct, enum, union or an initialised object, no
    function. The body ends at the first line that is "}" alone."""
    found = []
    i, n = 0, len(lines)
    while i < n:
        line = lines[i]
        if not re.match(r"[A-Za-z_]", line):
            i += 1
            continue
        start, header = i, ""
        while i < n and (i == start or lines[i][:1].isspace() or lines[i][:1] == ")"):
            text = COMMENT.sub("", lines[i]).rstrip()
            header += " " + text
            if text.endswith(("{", "{}", ";")):
                break
            i += 1
        head = header.strip()
        paren = head.find("(")
        if i >= n or not head.endswith(("{", "{}")) or paren < 0 or "=" in head[:paren]:
            i = max(i, start + 1)
            continue
        name = NAME.search(head[:paren + 1].rstrip())
        name = name.group(1) if name else head[:paren].split()[-1]
        if head.endswith("{}"):
            found.append((name, start + 1, i + 1))
            i += 1
            continue
        end = i + 1
        while end < n and lines[end].rstrip() != "}":
            end += 1
        found.append((name, start + 1, end + 1))
        i = end + 1
    return found


def main(argv):
    root = os.path.abspath(argv[1]) if len(argv) > 1 else REPO
    findings, nfunc, longest = [], 0, (0, "", "")
    files = sources(root)
    for rel in files:
        with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
            lines = f.read().split("\n")
        if lines and lines[-1] == "":
            lines.pop()
        if len(lines) > MAX_FILE:
            findings.append(f"{rel}:1: {len(lines)} lines (at most {MAX_FILE})")
        for name, first, last in functions(lines):
            nfunc += 1
            length = last - first + 1
            if length >= MAX_FUNCTION:
                findings.append(f"{rel}:{first}: function {name} has {length} lines "
                                f"(fewer than {MAX_FUNCTION})")
            if length > longest[0]:
                longest = (length, name, f"{rel}:{first}")
    if findings:
        for line in findings:
            print("check-sizes: " + line)
        return 1
    print(f"check-sizes: {len(files)} files of {'/ and '.join(FOLDERS)}/ (at most {MAX_FILE} "
          f"lines each), {nfunc} functions (fewer than {MAX_FUNCTION} lines each); the longest: "
          f"{longest[1]} ({longest[2]}), {longest[0]} lines")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
