"""Process memory policy for large runs: big arrays go back to the OS when freed.

glibc serves an allocation above its mmap threshold with its own mapping, returned to the
OS by ``free``; but each such free raises the threshold (up to 32 MiB), so later arrays of
that size come from the heap, and freed heap memory mostly stays resident. A 10^6-disc
build frees many 8-48 MB temporaries (pair search, bond table blocks, critical step):
measured, the process then kept about 190 B/disc of freed memory resident through the run
(benchmarks.dem --full-run 1e6:1000). Fixing the threshold at LARGE bytes keeps every
array of that size or more in its own mapping; smaller ones are served as before. The
setting is process-wide, and a mapped array costs page faults each time it is allocated, so
``dem.simulate.build`` sets it only for runs of LARGE_RUN_DISCS discs or more. (Trimming the
heap once after the build instead was measured too: 652 B/disc at 10^6 against 559, since
freed memory also piles up during the run.) A no-op off glibc, or when the user set
MALLOC_MMAP_THRESHOLD_ themselves.
"""
from __future__ import annotations

import ctypes
import os
import sys

LARGE = 4 << 20          # bytes: arrays at least this large get their own mapping
# dem.simulate.build sets it from this many discs on: below, memory is not the limit, and the
# process (a study, the tests) keeps glibc's default reuse of large blocks
LARGE_RUN_DISCS = 1 << 18
_M_MMAP_THRESHOLD = -3   # glibc mallopt parameter
_done = False


def large_arrays_to_os() -> bool:
    """Fix glibc's mmap threshold at LARGE (once per process); True if it was set."""
    global _done
    if _done:
        return True
    if not sys.platform.startswith("linux") or "MALLOC_MMAP_THRESHOLD_" in os.environ:
        return False
    try:
        libc = ctypes.CDLL("libc.so.6")
        _done = bool(libc.mallopt(_M_MMAP_THRESHOLD, LARGE))
    except (OSError, AttributeError):      # not glibc
        return False
    return _done
