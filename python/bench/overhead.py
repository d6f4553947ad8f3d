# SPDX-License-Identifier: BSD-3-Clause
"""The Python overhead per call (docs/python.md, "Overhead"): Swarm.step() at N = 2 against
ds_swarm_step called in a C loop on the same swarm (delayswarm._core._time_c_steps), and a few
other calls. Run: PYTHONPATH=build/python python3 python/bench/overhead.py"""
import sys
import timeit

import delayswarm as ds
from delayswarm import _core


def best(stmt, number, repeat=7):
    return min(timeit.repeat(stmt, number=number, repeat=repeat)) / number


def main():
    s = ds.Swarm(n=2)
    s.step(1000)
    c = min(_core._time_c_steps(s, 200000) for _ in range(7))
    py = best(s.step, 200000)
    py_k = best(lambda: s.step(1), 200000)
    w = ds.Swarm(n=2, window_t1=0.0, window_t2=1e9)
    integ = best(lambda: w.integrate(w.t + 0.01), 100000)
    pos = best(lambda: s.positions, 200000)
    obs = best(s.observe, 100000)
    print(f"python {sys.version.split()[0]}, delayswarm {ds.version}")
    print(f"ds_swarm_step in C, N=2:        {c * 1e9:8.1f} ns per step")
    print(f"Swarm.step(), N=2:              {py * 1e9:8.1f} ns per call "
          f"(overhead {(py - c) * 1e9:.1f} ns)")
    print(f"Swarm.step(1), N=2:             {py_k * 1e9:8.1f} ns per call "
          f"(overhead {(py_k - c) * 1e9:.1f} ns)")
    print(f"Swarm.integrate(t + dt), N=2:   {integ * 1e9:8.1f} ns per call "
          f"(overhead {(integ - c) * 1e9:.1f} ns; releases the GIL)")
    print(f"Swarm.positions, N=2:           {pos * 1e9:8.1f} ns per call (a new array)")
    print(f"Swarm.observe(), N=2:           {obs * 1e9:8.1f} ns per call (a dataclass)")


if __name__ == "__main__":
    main()
