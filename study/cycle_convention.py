"""Which cycle convention fits the paper's absolute times? (prototype for the material-speed issue)

Trent reads c from "three complete cycles between 26 and 158 us" with 64 mm (2L) of travel
per cycle. For a fixed-free column the top velocity changes sign every 2L/c and repeats every
4L/c, so the cycle could also be 4L/c (c twice as large, rho a quarter). For each reading, with
its own density (rho_A from the calibration, rho_B = rho_A / 4):

1. the pulse length is fitted so that at its end half of the discs of Fig. 7c (1 GPa, damped)
   move faster than ``threshold`` ("one half of the particles are not yet moving");
2. Fig. 5c (55 GPa) is then checked: the share of discs moving down faster than the boundary;
3. Fig. 8's first top-velocity (region 6) extremum is predicted; the paper has it at 26 us.

Contacts off (the paper reports none). ``python -m study.cycle_convention --seeds 0 1 2``.
Not yet wired into the workflow; its numbers are quoted in the README with this command.
"""
from __future__ import annotations

import argparse

import numpy as np
from scipy.optimize import brentq

from study import paper
from study.cases import case_config


def _run(fig, rho, alpha, tp, seed, snapshots=None, t_end=None):
    from dem.simulate import simulate
    raw = paper.figure_config(fig)
    raw["drive"][0]["history"]["duration"] = float(tp)
    raw.setdefault("contacts", {})["enabled"] = False
    raw.setdefault("output", {})["progress"] = False
    if snapshots is not None:
        raw["output"]["snapshots"] = list(snapshots)
    if t_end is not None:
        raw.setdefault("time", {})["t_end"] = float(t_end)
    return simulate(case_config(raw, alpha, rho, seed))


def first_extremum(ds, region=6, floor=0.2):
    """Time (s) of the first local extremum of |v_y| in ``region`` above floor x its maximum."""
    v = ds.vy.sel(region=region).values
    a = np.abs(v)
    k = int(np.argmax(a > floor * a.max()))
    while k + 1 < a.size and a[k + 1] >= a[k]:
        k += 1
    return float(ds.time.values[k])


def reading(rho, alpha, seed, threshold=0.5):
    """(pulse length, Fig. 5c share faster than the boundary, Fig. 8 first top extremum)."""
    def moving(tp):
        ds = _run(6, rho, alpha, tp, seed, snapshots=[tp], t_end=tp + 1e-6)
        return float(np.mean(np.abs(ds.snapshot_vy.values[-1]) > threshold)) - 0.5
    tp = brentq(moving, 3e-6, 90e-6, xtol=2e-7)
    d5 = _run(4, rho, alpha, tp, seed, snapshots=[tp], t_end=tp + 1e-6)
    d8 = _run(8, rho, alpha, tp, seed, t_end=2e-4)
    return tp, float(np.mean(d5.snapshot_vy.values[-1] < -10.0)), first_extremum(d8)


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m study.cycle_convention", description=__doc__.split("\n")[0])
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    p.add_argument("--alpha", type=float, default=0.9825)
    p.add_argument("--rho", type=float, default=27381.0, help="density of reading 2L/c, kg/m3")
    p.add_argument("--threshold", type=float, default=0.5, help="'moving' above this |v_y|, m/s")
    a = p.parse_args(argv)
    print("reading  seed  pulse_us  fig5c_faster  fig8_first_top_extremum_us (paper 26)")
    for name, rho in (("2L/c", a.rho), ("4L/c", a.rho / 4)):
        for seed in a.seeds:
            tp, f5, t8 = reading(rho, a.alpha, seed, a.threshold)
            print(f"{name:7s}  {seed:4d}  {tp * 1e6:8.1f}  {f5:12.2f}  {t8 * 1e6:8.1f}", flush=True)


if __name__ == "__main__":
    main()
