"""What the thread benchmarks (benchmarks.ab, benchmarks.dem --scaling / --bond-loop) share:
their thread and output checks, one timing on a thread count, their summary of per-round
ratios, and their JSON output."""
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
    check_json(parser, json_path)
    os.environ.setdefault("NUMBA_NUM_THREADS", str(threads))
    import numba
    if numba.config.NUMBA_NUM_THREADS < threads:
        parser.error(f"--threads {threads}: NUMBA_NUM_THREADS is {numba.config.NUMBA_NUM_THREADS}")


def check_json(parser, json_path) -> None:
    """A named CLI error unless ``--json`` is None or a new file in an existing folder."""
    if json_path is None:
        return
    try:
        check_target(json_path)
    except OutputExistsError:
        parser.error(f"--json {json_path}: exists; give a new file (nothing is overwritten)")
    except OutputError as e:
        parser.error(f"--json: {e}")


def new_json_path(folder, stem: str):
    """folder/stem-<UTC time>.json, a name no earlier run took (-2, -3, ... if the second is)."""
    import datetime as _dt
    from pathlib import Path
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    base = f"{stem}-{_dt.datetime.now(_dt.timezone.utc).strftime('%Y%m%dT%H%M%SZ')}"
    path, k = folder / f"{base}.json", 1
    while path.exists():
        k += 1
        path = folder / f"{base}-{k}.json"
    return path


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
