"""What the thread benchmarks (benchmarks.ab, benchmarks.patterns, benchmarks.dem --scaling /
--bond-loop) share: their thread and output checks, one timing on a thread count, their
summary of per-round ratios, and their JSON output."""
from __future__ import annotations

import json
import os
import time

from common.io import OutputError, OutputExistsError, check_target, write_bytes_atomic


def check_threads_and_output(parser, threads: int, json_path) -> None:
    """Named CLI errors for ``--threads`` (at least 2, within NUMBA_NUM_THREADS) and ``--json``
    (a new file in an existing folder: nothing is overwritten); sets NUMBA_NUM_THREADS."""
    if threads < 2:
        parser.error(f"--threads {threads}: at least 2 (1 thread is always timed)")
    if json_path is not None:
        try:
            check_target(json_path)
        except OutputExistsError:
            parser.error(f"--json {json_path}: exists; give a new file (nothing is overwritten)")
        except OutputError as e:
            parser.error(f"--json: {e}")
    os.environ.setdefault("NUMBA_NUM_THREADS", str(threads))
    import numba
    if numba.config.NUMBA_NUM_THREADS < threads:
        parser.error(f"--threads {threads}: NUMBA_NUM_THREADS is {numba.config.NUMBA_NUM_THREADS}")


def timed(threads: int, fn) -> float:
    """Wall seconds of fn() on ``threads`` numba threads."""
    import numba
    numba.set_num_threads(threads)
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def spread(x) -> dict:
    """Median and quartiles of per-round ratios."""
    import numpy as np
    q1, q3 = np.percentile(x, [25, 75])
    return {"median": float(np.median(x)), "quartiles": [float(q1), float(q3)]}


def write_json(res: dict, path) -> None:
    """``res`` as indented JSON at ``path``, published whole or not at all (common.io)."""
    write_bytes_atomic(json.dumps(res, indent=1).encode(), path)
