# swarm.py - the Python case of the fault injection (tests/fault/run.sh): a Swarm made, stepped,
# checkpointed to c.ckpt, restarted from it and stepped on, its state written to stdout. The
# shim is armed only after the imports (DS_FAULT_ARM=manual) and counts only the calls made by
# delayswarm's own code (DS_FAULT_SCOPE=lib: the extension and libdelayswarm.so), so that k
# walks through the library's allocations and writes, not the interpreter's.
#
# A failure must be an exception (MemoryError, OSError, ...), never a crash: it is printed as one
# line on stderr, exit 1, as the CLI does.
#
# SPDX-License-Identifier: BSD-3-Clause
import ctypes
import sys

import delayswarm as ds

ctypes.CDLL(None).ds_fault_arm()
try:
    s = ds.Swarm(n=6, a=1.5, mu=1.0, sigma=0.2, dt=0.05, seed=3, threads=1)
    s.step(20)
    s.checkpoint("c.ckpt")
    r = ds.Swarm.restart("c.ckpt")
    r.step(20)
    print(repr(r.t), repr(r.positions.tolist()), repr(r.velocities.tolist()))
except Exception as e:  # every failure, reported as the CLI reports one
    msg = "out of memory" if isinstance(e, MemoryError) else str(e) or type(e).__name__
    print("delayswarm: %s: %s" % (type(e).__name__, msg.splitlines()[0]), file=sys.stderr)
    sys.exit(1)
