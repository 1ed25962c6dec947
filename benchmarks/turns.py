"""How far a run turns its bonds: the distribution behind the bond loop's atan2-free turn.

    python -m benchmarks.turns                                   # the paper's Fig. 8 run
    python -m benchmarks.turns config/paper/fig11.yaml --json results/turns.json
    python -m benchmarks.turns config/paper/fig08.yaml --steps 500

``geometry.chord_rotation`` gives a bond's turn since bonding, atan2(d0 x d, d0 . d), by the
series of atan(z), z = cross / dot, while |cross| < k dot (k = CHORD_SERIES = 1/8, a turn
below atan(1/8) = 7.1 deg), and by atan2 above. Whether a bound pays depends on the turns a
run makes: a 1 m/s pulse hardly turns a bond, the paper's 10 m/s pulse does. This runs a
config step by step on one thread and, after every step, takes each intact bond's turn from
the positions (numpy's arctan2, not the kernel's path), over all intact bond-steps. It
prints the quantiles of |turn| and, for k = 1/128 (0.45 deg, the first form's bound), 1/64,
1/32, 1/16 and 1/8, the share of intact bond-steps that fall outside the series (|cross| >=
k dot, or dot <= 0): the share that pays for atan2. Statistics, not timings: the figures
depend only on the config, not on the machine.
"""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_CONFIG = ROOT / "config/paper/fig08.yaml"
BOUNDS = (1 / 128, 1 / 64, 1 / 32, 1 / 16, 1 / 8)     # k: the series while |cross| < k dot
QUANTILES = (0.5, 0.9, 0.99, 1.0)


def turn_terms(pos, width, bi, bj, bp):
    """(cross, dot) of each bond's reference branch d0 with its branch d now: (n,), (n,)."""
    from dem import geometry, kernels
    d = geometry.branch(pos, width, bi, bj)
    dx0, dy0 = bp[:, kernels.DX0], bp[:, kernels.DY0]
    return dx0 * d[:, 1] - dy0 * d[:, 0], dx0 * d[:, 0] + dy0 * d[:, 1]


def outside_series(cross, dot, k):
    """True where a bond's turn is outside the series bound k (the kernel's test, negated)."""
    return ~(np.abs(cross) < k * dot)


def summary(turns, outside: dict) -> dict:
    """Quantiles of |turn| (rad) and the share outside each bound, from all bond-steps."""
    a = np.abs(np.asarray(turns, float))
    if a.size == 0:
        raise ValueError("no intact bond-steps: the run has no bonds, or every bond broke")
    q = np.quantile(a, QUANTILES)
    return {"bond_steps": int(a.size),
            "turn_quantiles_rad": {f"{p:g}": float(v) for p, v in zip(QUANTILES, q)},
            "share_outside_series": {f"1/{round(1 / k)}": float(n) / a.size
                                     for k, n in outside.items()}}


def measure(cfg: dict, steps: int | None = None) -> dict:
    """Run ``cfg`` step by step (``steps`` of them, default the whole run); the turn statistics."""
    from dem import simulate
    cfg = {**cfg, "threads": 1, "output": {**cfg.get("output", {}), "progress": False}}
    model, state = simulate.build(cfg)
    total = simulate.n_steps(model.cfg["time"]["t_end"], model.dt)
    steps = total if steps is None else min(steps, total)
    b = state.bonds
    turns, outside = [], {k: 0 for k in BOUNDS}
    for _ in range(steps):
        simulate.advance(model, state, 1)
        on = np.asarray(b.active, bool)
        cross, dot = turn_terms(state.particles.pos, model.width, b.i[on], b.j[on], b.bp[on])
        turns.append(np.arctan2(cross, dot))
        for k in BOUNDS:
            outside[k] += int(outside_series(cross, dot, k).sum())
    out = summary(np.concatenate(turns) if turns else [], outside)
    out.update(steps=int(steps), steps_in_run=int(total), n_discs=int(model.radius.size),
               n_bonds=int(b.i.size), dt_s=float(model.dt))
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m benchmarks.turns", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("config", nargs="?", type=Path, default=DEFAULT_CONFIG,
                   help="a DEM run config (default: config/paper/fig08.yaml)")
    p.add_argument("--steps", type=int, default=None,
                   help="steps to run (default: the config's whole run)")
    p.add_argument("--json", type=Path, default=None, help="also write the figures here (a new file)")
    args = p.parse_args(argv)
    if args.steps is not None and args.steps < 1:
        p.error(f"--steps {args.steps}: at least 1")
    if not args.config.is_file():
        p.error(f"config {args.config}: no such file")
    if args.json is not None:
        from common.io import OutputError, OutputExistsError, check_target
        try:
            check_target(args.json)
        except OutputExistsError:
            p.error(f"--json {args.json}: exists; give a new file (nothing is overwritten)")
        except OutputError as e:
            p.error(f"--json: {e}")
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    from common.provenance import code_version
    from dem.config import load
    from dem.geometry import CHORD_SERIES
    res = measure(load(args.config), args.steps)
    res.update(config=str(args.config), code_version=code_version(),
               engine_bound=f"1/{round(1 / CHORD_SERIES)}")
    q = res["turn_quantiles_rad"]
    print(f"{args.config}: {res['steps']} of {res['steps_in_run']} steps, {res['n_bonds']} bonds, "
          f"{res['bond_steps']} intact bond-steps")
    print(f"|turn| (rad): median {q['0.5']:.3g}, 90 % {q['0.9']:.3g}, 99 % {q['0.99']:.3g}, "
          f"max {q['1']:.3g}")
    print("bound k (series while |cross| < k dot) | share of bond-steps outside (atan2)")
    for name, share in res["share_outside_series"].items():
        mark = "  <- the engine's bound" if name == res["engine_bound"] else ""
        print(f"  {name:>6s} ({np.degrees(np.arctan(1 / float(name[2:]))):5.2f} deg) | "
              f"{100 * share:6.2f} %{mark}")
    if args.json is not None:
        from benchmarks._cli import write_json
        write_json(res, args.json)
    return 0


if __name__ == "__main__":
    sys.exit(main())
