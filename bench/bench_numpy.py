#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""bench_numpy.py - the delayed pair sum in vectorised NumPy, for comparison with bench_kernel.

The same algorithm as the C kernel (src/model/pairs.c): per agent a ring of L slots of (x, y) written
twice so a stencil never wraps, per pair s = tau/dt, m = floor(s), f = s - m, quadratic Lagrange
weights on the nodes k-m-2, k-m-1, k-m, and the sum over sources j != i. Everything is
whole-array NumPy (fancy indexing and reductions), no Python loop over pairs. Two variants: one
sum per step, and the C kernel's time blocks (all pairs' 16 steps at once from each stencil's 18
consecutive slots, valid for delays >= 16 dt, which these are); the faster one is NumPy's figure.
Run with Debian's interpreter (/usr/bin/python3, python3-numpy). Usage: bench_numpy.py [N ...]
(default 150); prints ns per pair-step (one unordered pair per evaluation, both directions).
"""
import sys
import time

import numpy as np

B = 16  # steps per time block, as DS__BLOCK in src/model/internal.h


def setup(n, dt=0.01, seed=1):
    rng = np.random.default_rng(seed)
    # Delays 2 +- 0.5 as in bench_kernel, at least 0.2 (20 steps) so every pair is "long".
    tau = np.clip(np.abs(2.0 + 0.5 * rng.standard_normal((n, n))), 0.2, None)
    tau = np.triu(tau, 1)
    tau = tau + tau.T  # symmetric, zero diagonal (masked below)
    s = tau / dt
    m = np.floor(s)
    f = s - m
    L = int(m.max()) + 3 + B  # as in the C library: room for a block of B steps
    w0 = -0.5 * f * (1.0 - f)
    w1 = f * (2.0 - f)
    w2 = 0.5 * (1.0 - f) * (2.0 - f)
    off = (L - 2 - m).astype(np.int64)
    mask = ~np.eye(n, dtype=bool)
    hist = np.sin(np.arange(n * 2 * L * 2, dtype=np.float64)).reshape(n, 2 * L, 2)
    hist[:, L:, :] = hist[:, :L, :]
    # Receiver i (rows), source j (columns): the flat index of node -2 of each stencil.
    src = np.broadcast_to(np.arange(n)[None, :], (n, n))
    return dict(n=n, L=L, w=(w0 * mask, w1 * mask, w2 * mask), off=off, src=src, hist=hist)


def pairsum(st, head):
    h = st["hist"]
    idx = head + st["off"]
    w0, w1, w2 = st["w"]
    a0 = h[st["src"], idx]
    a1 = h[st["src"], idx + 1]
    a2 = h[st["src"], idx + 2]
    return (w0[..., None] * a0 + w1[..., None] * a1 + w2[..., None] * a2).sum(axis=1)


def pairsum_block(st, head):
    """The sums at the B indices head .. head + B - 1 (ring positions), shape (n, B, 2)."""
    h = st["hist"]
    idx = (head + st["off"])[..., None] + np.arange(B + 2)  # (n, n, B + 2) slots per stencil
    a = h[st["src"][..., None], idx]  # (n, n, B + 2, 2)
    w0, w1, w2 = (w[..., None, None] for w in st["w"])
    return (w0 * a[:, :, :B] + w1 * a[:, :, 1 : B + 1] + w2 * a[:, :, 2:]).sum(axis=1)


def timed(fn, st, steps_per_call, pairs, reps):
    best = []
    for _ in range(3):
        t0 = time.perf_counter()
        for r in range(reps):
            fn(st, (r * steps_per_call) % st["L"])
        best.append((time.perf_counter() - t0) / (reps * steps_per_call) / pairs * 1e9)
    return sorted(best)[1]


def bench(n):
    st = setup(n)
    pairs = n * (n - 1) / 2.0
    reps = max(3, int(2e7 / pairs / 40))
    step = timed(pairsum, st, 1, pairs, reps)
    block = timed(pairsum_block, st, B, pairs, max(3, reps // B))
    return step, block


def main():
    ns = [int(a) for a in sys.argv[1:]] or [150]
    print("# numpy %s, python %s" % (np.__version__, sys.version.split()[0]))
    print("#     N  numpy ns/pair-step (best variant)  per-step variant  time-block variant")
    print("#        (median of 3 each)")
    for n in ns:
        step, block = bench(n)
        print("%7d  %10.3f  %10.3f  %10.3f" % (n, min(step, block), step, block))


if __name__ == "__main__":
    main()
