"""Benchmark: the default continuum run (W = 35 mm, L = 32 mm, h = 0.5 mm, t_end = 200 us).

    .venv/bin/python -m benchmarks.bench_continuum   (or: python benchmarks/bench_continuum.py)

Rewrites its block of BENCHMARKS.md (``--no-markdown`` not to).

Times ``continuum.run.run`` in memory (no file output) after one warm-up run,
and reports the setup (mesh, assembly, dt_crit) and time-loop parts separately.
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import tempfile  # noqa: E402

from continuum.run import run, setup, simulate, to_dataset  # noqa: E402

CONFIG = {
    "geometry": {"W": 35e-3, "L": 32e-3},
    "material": {"rho": 2400.0, "E": 20e9, "nu": 0.18},   # Trent's Eq. 3 case, c = 3008 m/s
    "mesh": {"h": 0.5e-3},
    "drive": {"shape": "square", "velocity": [0.0, -10.0], "duration": 10e-6},
    "time": {"t_end": 200e-6},
}


def bench(repeats: int = 3) -> dict:
    s = setup(CONFIG)
    to_dataset(s, simulate(s))                            # warm-up
    best = None
    for _ in range(repeats):
        t0 = time.perf_counter()
        s = setup(CONFIG)
        t1 = time.perf_counter()
        tr = simulate(s)
        t2 = time.perf_counter()
        to_dataset(s, tr)
        t3 = time.perf_counter()
        r = {"total": t3 - t0, "setup": t1 - t0, "loop": t2 - t1, "dataset": t3 - t2}
        if best is None or r["total"] < best["total"]:
            best = r
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        run(CONFIG, out=Path(d) / "FEM.nc")
        best["with_netcdf"] = time.perf_counter() - t0
    n_dof, n_steps = int(s.prob.m.size), int(s.n_steps)
    best.update(n_dof=n_dof, n_steps=n_steps, dt=s.dt,
                dof_steps_per_s=n_dof * (n_steps + 1) / best["loop"])
    return best


def main(markdown: bool = True) -> None:
    from benchmarks import markdown_block
    p = markdown_block.pace() if markdown else None
    r = bench()
    print("continuum default run (W=35 mm, L=32 mm, h=0.5 mm, t_end=200 us), best of 3 after warm-up")
    print(f"  wall time         {r['total']:.3f} s  (setup {r['setup']:.3f} s, time loop {r['loop']:.3f} s, "
          f"dataset {r['dataset']:.3f} s)")
    print(f"  incl. netCDF      {r['with_netcdf']:.3f} s  (run(config, out=...), one sample)")
    print(f"  DOFs              {r['n_dof']}")
    print(f"  steps             {r['n_steps']}  (dt = {r['dt']:.4g} s)")
    print(f"  DOF*steps/s       {r['dof_steps_per_s']:.3g}  (time loop)")
    if markdown:
        markdown_block.replace("continuum", [
            markdown_block.pace_line(p, "python -m benchmarks.bench_continuum"), "",
            "| quantity | value |", "|---|---|",
            f"| DOFs | {r['n_dof']} |",
            f"| steps | {r['n_steps']} of {r['dt']:.4g} s |",
            f"| wall time, best of 3 after warm-up | {r['total']:.2f} s (setup {r['setup']:.2f} s, time loop "
            f"{r['loop']:.2f} s, dataset {r['dataset']:.2f} s) |",
            f"| with the netCDF written | {r['with_netcdf']:.2f} s |",
            f"| DOF·steps / s (time loop) | {r['dof_steps_per_s']:.3g} |"])


if __name__ == "__main__":
    main(markdown="--no-markdown" not in sys.argv[1:])
