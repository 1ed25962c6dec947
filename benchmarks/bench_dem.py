"""DEM engine speed: 270 discs, ~400 bonds (Trent's Fig. 2), 200 us of simulated time.

Target (issue 2): under 1 s wall time after compilation on the project machine (2 cores).
Run: .venv/bin/python -m benchmarks.bench_dem   (rewrites its block of BENCHMARKS.md; --no-markdown not to)
"""
from __future__ import annotations

import platform
import resource
import time

from study.paper.cases import case_config
from study.paper.facts import figure_config
from dem.simulate import build, run

TARGET_S = 1.0


def case(density=2400.0, alpha=0.9, t_end=2e-4):
    cfg = case_config(figure_config(8), alpha, density, 0)
    cfg["time"]["t_end"] = t_end
    cfg["output"]["progress"] = False
    return cfg


def measure(cfg, repeats=3):
    model, state = build(cfg)
    run(model, state)                       # compile / load the cache
    best = float("inf")
    for _ in range(repeats):
        model, state = build(cfg)
        t0 = time.perf_counter()
        run(model, state)
        best = min(best, time.perf_counter() - t0)
    return best, model, state


def main(markdown=True):
    from benchmarks import markdown_block
    p = markdown_block.pace() if markdown else None
    rows = []
    for label, rho in (("rho = 2400 kg/m^3 (smallest dt)", 2400.0),):
        cfg = case(rho)
        wall, model, state = measure(cfg)
        n, nb = model.radius.size, model.bonds.n
        rows.append((label, n, nb, state.step, model.dt, wall))
        print(f"{label}: {n} discs, {nb} bonds, {state.step} steps of {model.dt:.3g} s "
              f"({cfg['time']['t_end'] * 1e6:.0f} us): {wall:.3f} s wall, "
              f"{1e6 * wall / state.step:.1f} us/step, {n * state.step / wall:.3g} particle-steps/s "
              f"[target < {TARGET_S} s: {'met' if wall < TARGET_S else 'MISSED'}]")
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"peak RSS {rss:.0f} MiB; {platform.processor() or platform.machine()}, "
          f"Python {platform.python_version()}")
    if markdown:
        lines = [markdown_block.pace_line(p, "python -m benchmarks.bench_dem"), "",
                 "| case | discs | bonds | steps | dt (s) | wall s | µs/step | particle-steps/s | target < 1 s |",
                 "|---|---|---|---|---|---|---|---|---|"]
        for label, n, nb, steps, dt, wall in rows:
            lines.append(f"| {label} | {n} | {nb} | {steps} | {dt:.3g} | {wall:.3f} | {1e6 * wall / steps:.1f} "
                         f"| {n * steps / wall:.3g} | {'met' if wall < TARGET_S else 'missed'} |")
        lines += ["", f"Peak RSS of the process, imports included: {rss:.0f} MiB."]
        markdown_block.replace("paper-size", lines)
    return rows


if __name__ == "__main__":
    import sys
    main(markdown="--no-markdown" not in sys.argv[1:])
