#!/usr/bin/env python3
# one_validation.py - one validation for every front end (issue 30, deliverable 3): for each
# parameter id of the registry (DS_PARAM_REGISTRY, read from include/delayswarm_params.h), the same
# bad values are given to the CLI (`delayswarm simulate ... OPTION VALUE`) and to Python
# (Swarm(**{keyword: value}), or summary() and integrate() for the thresholds and t_end). Both
# must refuse alike: exit 2 with one line naming the id's option, and a ValueError (TypeError for
# a float given as an integer) naming the id's keyword; a value one accepts the other accepts.
# Every id gets at least one refused value, so a check missing from either front end fails here.
# Run by one_validation.sh: one_validation.py CLI SOURCE_DIR (PYTHONPATH holds the package).
#
# SPDX-License-Identifier: BSD-3-Clause
import math
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

import delayswarm as ds

CLI, SRC = sys.argv[1], sys.argv[2]
BASE = ["simulate", "--quiet", "-N", "6", "--t-end", "0.05"]


def registry():
    """[(TAG, ID, name words, option)] of DS_PARAM_REGISTRY's rows, in row order."""
    text = open(os.path.join(SRC, "include", "delayswarm_params.h")).read()
    rows = re.findall(r'X\((ID|IDF|FLD),\s*(\w+),\s*\(([\w, ]+)\),\s*(NULL|""|"[\w-]+"|_),', text)
    out = []
    for tag, ident, words, opt in rows:
        words = [w.strip() for w in words.split(",")]
        name = "-".join(words)
        option = None if opt in ("NULL", "_") else "--" + name if opt == '""' else opt[1:-1]
        out.append((tag, ident, words, option))
    return out


ROWS = registry()
# The ids in enum order (the ID and IDF rows), with their dashed names and options.
REG = [(ident, "-".join(words), option) for tag, ident, words, option in ROWS if tag != "FLD"]
OPTION = {ident: opt for ident, _, opt in REG}
# The CLI's options that set a field of an id with another option (--noise-kind: NOISE's kind).
OPTION_OF = {opt: opt for opt in OPTION.values() if opt}
OPTION_OF["--noise-kind"] = "--noise"
# Every Python keyword (a row's words joined by '_') to the id its checks report under: the
# field rows name theirs (window_t1: WINDOW, shape: DELAY_LAW, noise_kind: NOISE, ...).
BY_NAME = {"_".join(words): ident for _, ident, words, _ in ROWS}
assert len(REG) > 30 and BY_NAME["window_t1"] == "WINDOW" and BY_NAME["delay_min"] == "DELAY_MIN"

tmp = tempfile.mkdtemp()


def csv(name, rows):
    path = os.path.join(tmp, name)
    with open(path, "w") as f:
        for r in rows:
            f.write(",".join(repr(float(x)) for x in r) + "\n")
    return path


FLOATS = [math.nan, math.inf, -math.inf, -1.0, 0.0, 1e308, -1e308]
INTS = [-1, 0, 1, 2**40]


def scalar(kw, option, values):
    return [({kw: v}, [option, repr(v) if isinstance(v, float) else str(v)]) for v in values]


def cases(ident, name, option):
    """[(python kwargs, cli args)] of bad (or borderline) values for one id."""
    kw = name.replace("-", "_")
    if ident == "NONE":
        return []
    if ident in ("N", "THREADS"):
        return scalar(kw if ident == "THREADS" else "n", option, INTS + [1.5])
    if ident == "DELAY_KIND":
        return [({"delay_kind": "bogus"}, ["--delay-law", "bogus"])]
    if ident == "DELAY_MATRIX":
        m = [[0, 1, 1, 1, 1, 1]] * 6
        bad = [[0, -1, 1, 1, 1, 1]] + m[1:]
        nan = [[0, math.nan, 1, 1, 1, 1]] + m[1:]
        return [({"delays": np.array(b)}, ["--delays", csv(f"d{i}.csv", b)]) for i, b in enumerate([bad, nan])]
    if ident == "INITIAL":
        good = [[i, 0.5 * i, 0, 0] for i in range(6)]
        nan = [[math.nan, 0, 0, 0]] + good[1:]
        big = [[1e308, 0, 0, 0]] + good[1:]
        return [({"initial": np.array(b)}, ["--initial", csv(f"i{i}.csv", b)]) for i, b in enumerate([nan, big])]
    if ident in ("HISTORY", "NORMALIZE", "INITIAL_VELOCITY", "STENCILS"):
        return [({kw: "bogus"}, [option, "bogus"])]
    if ident == "WINDOW":
        pairs = [(math.nan, math.nan), (5.0, 1.0), (0.0, math.inf), (-1.0, 2.0)]
        return [({"window_t1": a, "window_t2": b}, ["--window", f"{a!r}:{b!r}"]) for a, b in pairs]
    if ident == "T_END":
        return [({"t_end": v}, ["--t-end", repr(v)]) for v in FLOATS]
    if ident == "DELAY_LAW":
        return [
            ({"delay_kind": "gamma", "shape": v}, ["--delay-law", f"gamma:shape={v!r}"])
            for v in FLOATS
        ]
    if ident == "ASYMMETRIC_DRAWS":
        return [({kw: v}, ["--delay-draws", str(v)]) for v in (-1, 3)]
    if ident == "GRAPH":
        return [({"graph": "er", "graph_p": v}, ["--graph", f"er:p={v!r}"]) for v in FLOATS]
    if ident == "MODULATION":
        return [
            ({"modulation_eps": e, "modulation_omega": 1.0}, ["--modulation", f"{e!r}:1"])
            for e in FLOATS
        ]
    if ident == "NOISE":
        return scalar(kw, option, FLOATS) + [({"noise_kind": "bogus"}, ["--noise-kind", "bogus"])]
    if ident == "DT":
        # Not 1e308: the CLI's run of 0.05 is then shorter than half a step (its run check,
        # --t-end), while Python's integrate(0.05) from t = 0 is a continuation of no step.
        return scalar(kw, option, [v for v in FLOATS if v != 1e308])
    return scalar(kw, option, FLOATS)


def python_verdict(kwargs):
    """None (accepted) or the option of the id the refusal names."""
    kwargs = dict(kwargs)
    thresholds = {k: kwargs.pop(k) for k in ("ring_fraction", "speed_tol", "alignment") if k in kwargs}
    t_end = kwargs.pop("t_end", 0.05)
    try:
        s = ds.Swarm(n=6, **kwargs) if "n" not in kwargs else ds.Swarm(**kwargs)
        s.integrate(t_end)
        s.summary(**thresholds)
    except (ValueError, TypeError) as e:
        field = getattr(e, "field", None) or str(e).split(":", 1)[0]
        ident = BY_NAME.get(field)
        return OPTION.get(ident) if ident else "?" + field
    return None  # accepted (a run that diverged too: a stop reason, not a refusal)


def cli_verdict(args):
    """None (exit 0, or the run diverged), the option the one line names (exit 2), or a failure
    string."""
    r = subprocess.run([CLI] + BASE + args, capture_output=True, text=True, timeout=60)
    if r.returncode == 0 or (r.returncode == 1 and "the run diverged" in r.stderr):
        return None
    lines = r.stderr.strip().splitlines()
    m = re.match(r"delayswarm: (--[\w-]+)", lines[0]) if lines else None
    if r.returncode != 2 or len(lines) != 1 or not m:
        return f"!exit {r.returncode}: {r.stderr.strip()[:200]}"
    return OPTION_OF.get(m.group(1), "?" + m.group(1))


fails = 0
tried = 0
for ident, name, option in REG:
    refused = 0
    for kwargs, args in cases(ident, name, option):
        tried += 1
        py, cli = python_verdict(kwargs), cli_verdict(args)
        if py != cli:
            fails += 1
            print(f"not ok {ident}: python {kwargs!r} -> {py}, cli {args!r} -> {cli}")
            continue
        refused += py is not None
        print(f"ok {ident} {args!r}: {'refused, ' + py if py else 'accepted by both'}")
    if ident != "NONE" and refused == 0:
        fails += 1
        print(f"not ok {ident}: no bad value refused by either front end")
print(f"# {tried} values tried, {fails} failed")
sys.exit(1 if fails else 0)
