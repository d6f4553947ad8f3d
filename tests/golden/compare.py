# SPDX-License-Identifier: BSD-3-Clause
# compare.py RECORDED NEW - tests/golden_outputs.sh's comparison of one JSON-lines or CSV output
# with its recording. Prints why they differ (nothing when they agree); exit 1 when they differ.
#
# Everything is compared bit for bit (JSON numbers as the doubles they denote, which %.17g
# round-trips; keys added since the recording are allowed), except what comes from LAPACK's
# eigen-solver (issue 26, item 6; docs/testing.md "Bit-exact or within a tolerance"): the roots
# of `stability` (stability.json) and the rightmost real parts of `stability-map`
# (stability_map.csv). The eigenvalues only start Newton on the exact D; the refined roots depend
# on the LAPACK build through those starting points, so they are compared within the tolerance
# derived below and, for the root list, as sets in a region.
#
# The tolerance. Newton stops when its step is <= 1e-14 (1 + |z|) (src/analysis/stability.c,
# newton_root); convergence is quadratic, so the step before the last one bounds the error of the
# point it started from and the returned root is within 1e-14 (1 + |z|) of the root of the
# computed D, whose own rounding floor (|D|'s error over |D'|, about 16 eps |z|^2 / (2 |z|) for
# the list's |z| <= 30) is below that again. Two builds that start Newton from different
# eigenvalues of the same root thus end within 2 (1e-14 + 1e-14) (1 + |z|) = 4e-14 (1 + |z|).
# Nothing here is fitted to the differences seen (at most 2.2e-14 between reference LAPACK 3.11
# and OpenBLAS 0.3.21 on these files).
#
# The sets. The rounds agree only on the roots in the disc |z| <= root_bound with Re >= -1;
# roots outside it (the list goes on to the 24 rightmost) are Newton limits of eigenvalues that
# approximate nothing in particular, so a build may list one more or one fewer there (OpenBLAS:
# 20 roots instead of 22, the pair at -9.6 +- 27.4i missing). Inside the region the two lists
# must be the same set within the tolerance; outside it, every root of one list to the right of
# the other list's leftmost root must be in the other one.
import csv
import json
import math
import sys

TOL = 4e-14


def close(z, w):
    return abs(z - w) <= TOL * (1.0 + max(abs(z), abs(w)))


def exact(old, new, path):
    """The first difference of the recorded keys of old in new, bit for bit; None if none."""
    if isinstance(old, dict):
        if not isinstance(new, dict):
            return path + " is no longer an object"
        for k in old:
            if k not in new:
                return path + "." + k + " is missing"
            w = exact(old[k], new[k], path + "." + k)
            if w:
                return w
        return None
    if isinstance(old, list):
        if not isinstance(new, list) or len(new) != len(old):
            return path + " changed length"
        for i, (a, b) in enumerate(zip(old, new)):
            w = exact(a, b, "%s[%d]" % (path, i))
            if w:
                return w
        return None
    return None if type(old) == type(new) and old == new else "%s: %r became %r" % (path, old, new)


def roots_differ(old, new, bound):
    """The roots of two `stability` lists as sets (see the header); None when they agree."""
    zo = [complex(r["re"], r["im"]) for r in old]
    zn = [complex(r["re"], r["im"]) for r in new]
    inside = lambda z: abs(z) <= bound and z.real >= -1.0
    for a, b, what in ((zo, zn, "recorded"), (zn, zo, "new")):
        if not a or not b:
            return "an empty root list"
        left = min(z.real for z in b)
        for z in a:
            if (inside(z) or z.real >= left) and not any(close(z, w) for w in b):
                return "the %s root %r has no match within %g (1 + |z|)" % (what, z, TOL)
    return None


def stability_differ(old, new):
    """stability.json: the roots within the tolerance, the rest bit for bit."""
    for key in ("rightmost", "trivial_root"):
        if key not in new:
            return key + " is missing"
    w = roots_differ(old["rightmost"], new["rightmost"], old["root_bound"])
    if w:
        return "rightmost: " + w
    # lambda = 0 solves D exactly: both computed trivial roots lie within the tolerance of 0.
    for rec in (old, new):
        t = complex(rec["trivial_root"]["re"], rec["trivial_root"]["im"])
        if not close(t, 0.0):
            return "trivial_root %r is not 0 within %g" % (t, TOL)
    rest = lambda r: {k: v for k, v in r.items() if k not in ("rightmost", "trivial_root")}
    return exact(rest(old), rest(new), "")


def modulus_bound(a, x, tau_max):
    """A bound on |z| for a root z of D with Re z = x: |z^2 - z + a| = a |L(z)| <=
    a E[e^{-x tau}] <= a e^{max(0, -x) tau_max}, so |z|^2 - |z| - a <= that."""
    m = math.exp(max(0.0, -x) * tau_max)
    return 0.5 * (1.0 + math.sqrt(1.0 + 4.0 * a * (1.0 + m)))


def map_differ(old_path, new_path):
    """stability_map.csv: every column bit for bit but max_re, within the tolerance of the
    rightmost root (its modulus bounded from its real part: the CSV has no imaginary part)."""
    old = list(csv.DictReader(open(old_path)))
    new = list(csv.DictReader(open(new_path)))
    if len(old) != len(new):
        return "row count changed"
    for i, (o, n) in enumerate(zip(old, new)):
        for k in o:
            if k != "max_re" and o[k] != n.get(k):
                return "row %d: %s %r became %r" % (i + 1, k, o[k], n.get(k))
        x, y = float(o["max_re"]), float(n["max_re"])
        # the Gaussian cut at its 1 - 1e-13 quantile, mu + 7.35 sigma (the default tail)
        tau_max = float(o["mu"]) + 7.35 * float(o["sigma"])
        z = modulus_bound(float(o["a"]), min(x, y), tau_max)
        if abs(x - y) > TOL * (1.0 + z):
            return "row %d: max_re %r became %r (more than %g (1 + %.3g))" % (i + 1, x, y, TOL, z)
    return None


def main():
    old_path, new_path = sys.argv[1], sys.argv[2]
    try:
        if old_path.endswith(".csv"):
            w = map_differ(old_path, new_path)
        else:
            old = [json.loads(l) for l in open(old_path) if l.strip()]
            new = [json.loads(l) for l in open(new_path) if l.strip()]
            w = "line count changed" if len(old) != len(new) else None
            for a, b in zip(old, new):
                if w:
                    break
                w = stability_differ(a, b) if "rightmost" in a else exact(a, b, "")
    except (OSError, ValueError, KeyError) as e:
        w = "%s: %s" % (type(e).__name__, e)
    print(w or "")
    sys.exit(1 if w else 0)


if __name__ == "__main__":
    main()
