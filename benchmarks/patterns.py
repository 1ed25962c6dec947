"""How the machine's threads scale on plain access patterns: what an engine step is made of.

    python -m benchmarks.patterns                  # 2 threads against 1, 30 rounds
    python -m benchmarks.patterns --threads 2 --rounds 50

Each pattern streams over one float64 array split into contiguous halves (one per thread):
a read (a sum), a write (a fill) and a read-modify-write (a[k] = c a[k] + d, as the move
updates positions and velocities and the bond loop adds loads), at sizes that sit in L2
(0.5 MB), in L3 (4 MB) and in memory (128 MB); plus a pure-compute loop with no memory
traffic (the ceiling of ``benchmarks.dem --scaling``). Every round times each pattern on 1
thread and then on ``--threads``, so each ratio is taken within seconds; the figures are the
medians and quartiles of the per-round ratios (ideal: the thread count).

Then, one core's own speed with its neighbour idle, computing or reading memory: a compute
loop and a 128 MB read timed on one thread while a second thread runs a fixed, longer piece
of the other work (ideal: 1 of the idle speed). If two busy cores ran at a lower clock than
one, the compute loop would slow down while its neighbour computes.
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import time
from pathlib import Path

from benchmarks._cli import check_threads_and_output, spread, timed, write_json

MB = 1 << 20


def _kernels():
    from numba import njit, prange

    @njit(parallel=True, cache=True)
    def read(a, reps, parts, out):
        for c in prange(parts):
            lo, hi = c * a.size // parts, (c + 1) * a.size // parts
            s = 0.0
            for _ in range(reps):
                for k in range(lo, hi):
                    s += a[k]
            out[c] = s

    @njit(parallel=True, cache=True)
    def write(a, reps, parts, out):
        for c in prange(parts):
            lo, hi = c * a.size // parts, (c + 1) * a.size // parts
            for r in range(reps):
                for k in range(lo, hi):
                    a[k] = r + 1e-9 * k
            out[c] = a[lo]

    @njit(parallel=True, cache=True)
    def update(a, reps, parts, out):
        for c in prange(parts):
            lo, hi = c * a.size // parts, (c + 1) * a.size // parts
            for _ in range(reps):
                for k in range(lo, hi):
                    a[k] = a[k] * 0.999999 + 1e-9
            out[c] = a[lo]

    @njit(parallel=True, cache=True)
    def compute(n, parts, out):
        for c in prange(parts):
            s = 0.0
            for k in range(n // parts):
                s += math.sin(k * 1e-3 + c)
            out[c] = s

    return read, write, update, compute


def neighbour(rounds: int) -> dict:
    """Median speed of one core's compute loop and memory read, relative to an idle
    neighbour, while the neighbour computes or reads memory (see the module docstring)."""
    import threading
    import numpy as np
    from numba import njit

    @njit(nogil=True, cache=True)
    def sines(n):
        s = 0.0
        for k in range(n):
            s += math.sin(k * 1e-3)
        return s

    @njit(nogil=True, cache=True)
    def total(a, reps):
        s = 0.0
        for _ in range(reps):
            for k in range(a.size):
                s += a[k]
        return s

    big = np.ones(128 * MB // 8)
    sines(10)
    total(big[:10], 1)
    times = {mode: [] for mode in ("idle", "computes", "reads memory")}
    for _ in range(rounds):
        for mode in times:
            other = {"computes": (sines, (40_000_000,)),
                     "reads memory": (total, (big, 40))}.get(mode)
            th = threading.Thread(target=other[0], args=other[1]) if other else None
            if th:
                th.start()
                time.sleep(0.02)
            t0 = time.perf_counter()
            sines(3_000_000)
            t1 = time.perf_counter()
            total(big, 1)
            t2 = time.perf_counter()
            if th:
                th.join()
            times[mode].append((t1 - t0, t2 - t1))
    idle = np.array(times["idle"])
    return {f"neighbour {mode}": {"compute": float(np.median(idle[:, 0] / np.array(v)[:, 0])),
                                  "memory read": float(np.median(idle[:, 1] / np.array(v)[:, 1]))}
            for mode, v in times.items() if mode != "idle"}


def measure(threads: int, rounds: int) -> dict:
    import numba
    import numpy as np
    read, write, update, compute = _kernels()
    cases = {}
    for label, nbytes, reps in (("L2", MB // 2, 400), ("L3", 4 * MB, 50), ("memory", 128 * MB, 2)):
        a = np.ones(nbytes // 8)
        for name, fn in (("read", read), ("write", write), ("read-modify-write", update)):
            cases[f"{name} {label} ({nbytes / MB:g} MB)"] = (fn, a, reps)
    out = np.zeros(threads)

    def runner(fn, a, reps, parts):
        return lambda: fn(a, reps, parts, out)

    comp = lambda parts: (lambda: compute(4_000_000, parts, out))
    for k in (1, threads):                      # compile or load, both thread counts
        timed(k, comp(k))
        for fn, a, _ in cases.values():
            timed(k, runner(fn, a, 1, k))
    ratios = {name: [] for name in list(cases) + ["compute (no memory traffic)"]}
    for _ in range(rounds):
        for name, (fn, a, reps) in cases.items():
            ratios[name].append(timed(1, runner(fn, a, reps, 1))
                                / timed(threads, runner(fn, a, reps, threads)))
        ratios["compute (no memory traffic)"].append(timed(1, comp(1)) / timed(threads, comp(threads)))
    res = {"threads": threads, "rounds": rounds, "load_average": os.getloadavg(), "patterns": {}}
    for name, v in ratios.items():
        res["patterns"][name] = spread(np.array(v))
    return res


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m benchmarks.patterns", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--threads", type=int, default=2, help="default %(default)s")
    p.add_argument("--rounds", type=int, default=30, help="default %(default)s")
    p.add_argument("--json", type=Path, help="also write the figures here (must not exist)")
    args = p.parse_args(argv)
    if args.rounds < 2:
        p.error(f"--rounds {args.rounds}: at least 2")
    check_threads_and_output(p, args.threads, args.json)
    res = measure(args.threads, args.rounds)
    print(f"{args.threads} threads against 1, {args.rounds} rounds (speed-up median [quartiles]; "
          f"ideal {args.threads}); load {res['load_average'][0]:.2f}")
    for name, s in res["patterns"].items():
        print(f"  {name:34s} {s['median']:.3f} [{s['quartiles'][0]:.3f}, {s['quartiles'][1]:.3f}]")
    res["one_core"] = neighbour(max(5, args.rounds // 3))
    print("one core's speed, of that with an idle neighbour (median; ideal 1):")
    for mode, v in res["one_core"].items():
        print(f"  {mode:34s} compute {v['compute']:.3f}, memory read {v['memory read']:.3f}")
    if args.json is not None:
        write_json(res, args.json)
    return 0


if __name__ == "__main__":
    sys.exit(main())
