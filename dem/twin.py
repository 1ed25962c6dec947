"""Serial twins of parallel kernels: one source, two compiled variants, the same numbers.

Each hot loop is written once with ``prange`` and compiled with ``parallel=True``; its
serial twin is the same code compiled without it (``prange`` is then ``range``), for
small systems and one thread, where launching threads costs more than it saves. The
twin gets its own name so numba's on-disk cache keeps the two apart.

(Loop bodies are written in the loops, not in inlined helpers taking many arrays: each
array passed through an inlined call cost reference-count updates per iteration, which
made the bond loop ~4x slower.)
"""
from __future__ import annotations

import types

from numba import njit


def parallel_pair(fn):
    """(serial, parallel) compiled variants of ``fn``."""
    twin = types.FunctionType(fn.__code__, fn.__globals__, fn.__name__ + "_serial",
                              fn.__defaults__, fn.__closure__)
    twin.__qualname__ = fn.__qualname__ + "_serial"
    twin.__doc__ = fn.__doc__
    return njit(cache=True)(twin), njit(cache=True, parallel=True)(fn)


@njit(cache=True, inline="always")
def block_of(it, n_blocks):
    """Block handled by iteration ``it`` of a prange over the fixed blocks of discs.

    Numba hands thread t a contiguous run of about n_blocks / T iterations, thread 0 the
    first (and larger) run. Iteration 0 takes the short last block, so it goes with the
    larger share; the others take blocks 0, 1, ... in order, so the threads work from the
    bottom up as the bond loop's height chunks do (dem.system.partition). Where the numbering
    rises with height (the hex lattice row by row; a deposit roughly, in deposition order),
    each disc's data then stays on one core from kernel to kernel. At 10^5 hex discs (25
    blocks) the two threads get 50 704 and 49 152 discs.
    Each block's sums are its own: the order changes no bit."""
    return (it + n_blocks - 1) % n_blocks
