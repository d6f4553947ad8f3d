#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""call-circles.py BUILD_DIR [--allow N]: the circles of mutual calls inside each source folder.

Reads the object files of a CMake build (src/<layer>/*.c.o and cli/**/*.c.o) whose sources exist
in this checkout, makes the graph
"file A uses a symbol that file B defines" (nm: A's undefined symbols against B's defined ones,
functions and data alike), and prints, per folder, the strongly connected components of more
than one file: each is a circle of files that call each other. Exits 1 when any folder has one,
0 otherwise; the graph's size is printed either way.
"""
import collections
import os
import subprocess
import sys


REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def objects(build):
    found = collections.defaultdict(list)
    for root, _dirs, files in os.walk(build):
        for f in files:
            if not f.endswith(".c.o"):
                continue
            path = os.path.join(root, f)
            rel = path.replace(os.sep, "/")
            for top in ("/src/", "/cli/"):
                k = rel.rfind(top)
                if k >= 0 and ".dir/" in rel[:k + 1]:
                    src = rel[k + 1:-2]  # e.g. src/model/swarm.c
                    # objects of sources since moved or removed stay in a build: skip them
                    if os.path.exists(os.path.join(REPO, src)):
                        found[os.path.dirname(src)].append((src, path))
                    break
    return found


def symbols(path):
    out = subprocess.run(["nm", "-P", path], check=True, capture_output=True, text=True).stdout
    defined, used = set(), set()
    for line in out.splitlines():
        parts = line.split()
        if len(parts) < 2:
            continue
        name, kind = parts[0], parts[1]
        if kind == "U":
            used.add(name)
        elif kind in "TDBRCGSVW":
            defined.add(name)
    return defined, used


def tarjan(nodes, edges):
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(edges[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(nodes):
        if v not in index:
            visit(v)
    return out


def main():
    if len(sys.argv) < 2:
        print("usage: call-circles.py BUILD_DIR", file=sys.stderr)
        return 2
    folders = objects(sys.argv[1])
    if not folders:
        print(f"call-circles: no object files of src/ or cli/ under {sys.argv[1]}", file=sys.stderr)
        return 2
    circles = 0
    for folder in sorted(folders):
        files = folders[folder]
        owner, uses = {}, {}
        for src, path in files:
            defined, used = symbols(path)
            uses[src] = used
            for name in defined:
                owner[name] = src
        edges = {src: set() for src, _ in files}
        for src, used in uses.items():
            for name in used:
                if name in owner and owner[name] != src:
                    edges[src].add(owner[name])
        n_edges = sum(len(e) for e in edges.values())
        comps = [c for c in tarjan(edges.keys(), edges) if len(c) > 1]
        print(f"{folder}: {len(files)} files, {n_edges} calls between files, "
              f"{len(comps)} circle(s)")
        for c in comps:
            circles += 1
            print("  circle of %d: %s" % (len(c), " ".join(os.path.basename(f) for f in c)))
    return 1 if circles else 0


if __name__ == "__main__":
    sys.exit(main())
