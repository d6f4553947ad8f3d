#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""readme_runs.py - the README runs as written (issue 26 item 5).

Extracts every command block of README.md in order: fenced ```sh (or bash, shell) blocks run with
bash -e -o pipefail, fenced ```python blocks with /usr/bin/python3 and PYTHONPATH=build/python
(what the README tells a reader to use); blocks of other languages (c, cmake, text) are not
commands. An indented code block is refused: a command could hide in it untested, so every block
says what it is. Each block runs in one scratch directory, in README order, where `build` and
`examples` are links to the built tree and the sources (the paths the README uses), so a later
block sees the files of earlier ones. The block right after `<!-- readme-test: skip (REASON) -->`
is not run (REASON must be given); the skipped blocks are listed with their reasons. Any block
that exits non-zero fails the test, with its stderr.

Usage: readme_runs.py README.md BUILD_DIR   (tests/readme_runs.sh, ctest's readme_runs)
"""
import os
import re
import subprocess
import sys
import tempfile
import time

SHELL = {"sh", "bash", "shell"}
SKIP = re.compile(r"^<!-- readme-test: skip \((.+)\) -->$")


def blocks(text):
    """(line, lang, code, skip_reason) of every fenced block; raises on an indented one."""
    out, lines = [], text.splitlines()
    q, skip, prev_blank = 0, None, True
    while q < len(lines):
        line = lines[q]
        m = SKIP.match(line.strip())
        if m:
            skip = m.group(1).strip()
        elif line.startswith("```"):
            lang, start, q = line[3:].strip(), q + 1, q + 1
            while q < len(lines) and not lines[q].startswith("```"):
                q += 1
            out.append((start, lang, "\n".join(lines[start:q]) + "\n", skip))
            skip = None
        elif line.startswith("    ") and prev_blank and line.strip():
            raise ValueError(f"README.md:{q + 1}: an indented code block; fence it as "
                             "```sh, ```python or ```text")
        elif line.strip() and not line.startswith("<!--"):
            if skip is not None:
                raise ValueError(f"README.md:{q + 1}: a skip marker not followed by a block")
        prev_blank = not line.strip()
        q += 1
    return out


def run(lang, code, cwd, env):
    if lang in SHELL:
        cmd = ["bash", "-e", "-o", "pipefail", "-c", code]
    else:
        cmd = ["/usr/bin/python3", "-c", code]
    return subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)


def main():
    readme, build = sys.argv[1], os.path.abspath(sys.argv[2])
    source = os.path.dirname(os.path.abspath(readme))
    try:
        found = blocks(open(readme).read())
    except ValueError as e:
        print(f"FAIL {e}\n0 passed, 1 failed")
        return 1
    passed = failed = 0
    with tempfile.TemporaryDirectory() as scratch:
        os.symlink(build, os.path.join(scratch, "build"))
        os.symlink(os.path.join(source, "examples"), os.path.join(scratch, "examples"))
        env = dict(os.environ, PYTHONPATH="build/python", MPLBACKEND="Agg")
        for line, lang, code, skip in found:
            if lang not in SHELL and lang != "python":
                continue
            first = code.strip().splitlines()[0][:70] if code.strip() else ""
            if skip is not None:
                print(f"skip README.md:{line} ({lang}) {first}: {skip}")
                continue
            t0 = time.monotonic()
            r = run(lang, code, scratch, env)
            took = time.monotonic() - t0
            if r.returncode == 0:
                passed += 1
                print(f"ok   README.md:{line} ({lang}, {took:.1f} s) {first}")
            else:
                failed += 1
                tail = (r.stderr or r.stdout).strip().splitlines()[-5:]
                print(f"FAIL README.md:{line} ({lang}) {first}: exit {r.returncode}: "
                      + " | ".join(tail))
    print(f"{passed} passed, {failed} failed")
    return 1 if failed or not passed else 0


if __name__ == "__main__":
    sys.exit(main())
