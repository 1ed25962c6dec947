"""Which cycle convention fits the paper's absolute times?

Trent reads c from "three complete cycles between 26 and 158 us" with 64 mm (2L) of travel per
cycle. For a fixed-free column the top velocity changes sign every 2L/c and repeats every 4L/c,
so a "cycle" could also be 4L/c (c twice as large, rho about a quarter). For each reading, at the
admissible alpha, contacts off (the paper reports none) and with its own density identified on
the calibration seeds (``calibration.json`` ``cycle_readings``):

1. the pulse length is fitted so that at its end half of the discs of Fig. 7c (1 GPa, damped)
   move faster than ``threshold`` ("one half of the particles are not yet moving");
2. Fig. 5c (55 GPa) is then checked: the share of discs moving down faster than the boundary
   ("most of the particles are now moving downward faster than the boundary");
3. Fig. 8's first top-velocity (region 6) extremum is predicted; the paper has it at 26 us.

A reading fits when both 2 and 3 agree with the paper (:data:`TOLERANCE` on the time).
``python -m study.paper.cycle_convention --calibration results/paper/calibration.json --seeds 0 1 2``.
"""
from __future__ import annotations

import argparse
import json
import math

import numpy as np
from scipy.optimize import brentq

from study.paper import facts as paper
from study.paper.cases import case_config

PAPER_FIRST_EXTREMUM = 26e-6     # s, Fig. 8: "(158 - 26) us"
TOLERANCE = 0.15                 # relative, on the first-extremum time (a plot read by eye)
MOVING = 0.5                     # m/s: a disc "moves" above this |v_y| (5 % of the drive)


def _run(raw, rho, alpha, tp, seed, assembly=None, snapshots=None, t_end=None):
    from dem.simulate import simulate
    raw = json.loads(json.dumps(raw))
    raw["drive"][0]["history"]["duration"] = float(tp)
    raw.setdefault("contacts", {})["enabled"] = False
    raw.setdefault("output", {})["progress"] = False
    raw["output"]["snapshots"] = list(snapshots or [])
    if t_end is not None:
        raw.setdefault("time", {})["t_end"] = float(t_end)
    return simulate(case_config(raw, alpha, rho, seed, assembly))


def first_extremum(ds, region=6, floor=0.2):
    """Time (s) of the first local extremum of |v_y| in ``region`` above floor x its maximum."""
    v = ds.vy.sel(region=region).values
    a = np.abs(v)
    k = int(np.argmax(a > floor * a.max()))
    while k + 1 < a.size and a[k + 1] >= a[k]:
        k += 1
    return float(ds.time.values[k])


def moving_share(ds, threshold=MOVING):
    """Share of the discs with |v_y| > threshold in the last snapshot."""
    return float(np.mean(np.abs(ds.snapshot_vy.values[-1]) > threshold))


def faster_share(ds, boundary=10.0):
    """Share of the discs moving down faster than the boundary in the last snapshot."""
    return float(np.mean(ds.snapshot_vy.values[-1] < -boundary))


def reading(figs, rho, alpha, seed, assembly=None, threshold=MOVING):
    """(pulse length s, Fig. 5c share faster than the boundary, Fig. 8 first top extremum s)."""
    def moving(tp):
        ds = _run(figs[6], rho, alpha, tp, seed, assembly, snapshots=[tp], t_end=tp + 1e-6)
        return moving_share(ds, threshold) - 0.5
    tp = brentq(moving, 3e-6, 120e-6, xtol=2e-7)
    d5 = _run(figs[4], rho, alpha, tp, seed, assembly, snapshots=[tp], t_end=tp + 1e-6)
    d8 = _run(figs[8], rho, alpha, tp, seed, assembly, t_end=2e-4)
    return tp, faster_share(d5), first_extremum(d8)


def study(cal: dict, seeds, folder=paper.PAPER_CONFIGS, assemblies=None, log=print) -> list:
    """One row per reading and seed."""
    figs = {f: paper.figure_config(f, folder) for f in (4, 6, 8)}
    rows = []
    for name, r in cal["cycle_readings"].items():
        for s in seeds:
            tp, f5, t8 = reading(figs, r["density"], r["alpha"], int(s), (assemblies or {}).get(int(s)))
            rows.append({"reading": name, "seed": int(s), "alpha": float(r["alpha"]),
                         "density_kg_m3": float(r["density"]), "speed_4Lf_m_s": float(r["speed_4Lf_m_s"]),
                         "pulse_s": tp, "fig5c_faster_share": f5, "fig8_first_extremum_s": t8})
            log(f"{name:5s} seed {s}: pulse {tp * 1e6:.1f} us, Fig. 5c faster {f5:.2f}, "
                f"Fig. 8 first top extremum {t8 * 1e6:.1f} us (paper 26)")
    return rows


def summary(rows) -> list:
    """Per reading: means over seeds, the misfit of the time and whether the reading fits."""
    out = []
    for name in dict.fromkeys(r["reading"] for r in rows):
        sub = [r for r in rows if r["reading"] == name]
        t = np.array([r["fig8_first_extremum_s"] for r in sub])
        f5 = np.array([r["fig5c_faster_share"] for r in sub])
        tp = np.array([r["pulse_s"] for r in sub])
        sd = lambda x: float(x.std(ddof=1)) if x.size > 1 else math.nan
        err = float(t.mean()) / PAPER_FIRST_EXTREMUM - 1
        ok_t = abs(err) <= TOLERANCE
        ok_5 = bool(f5.mean() > 0.5)
        out.append({"reading": name, "n_seeds": len(sub), "density_kg_m3": sub[0]["density_kg_m3"],
                    "pulse_us": 1e6 * float(tp.mean()), "pulse_std_us": 1e6 * sd(tp),
                    "fig5c_faster_share": float(f5.mean()), "fig5c_most_faster": ok_5,
                    "fig8_first_extremum_us": 1e6 * float(t.mean()), "fig8_first_extremum_std_us": 1e6 * sd(t),
                    "fig8_vs_paper_26us": err, "fits": bool(ok_t and ok_5)})
    return out


def verdict(summ) -> str:
    fit = [s["reading"] for s in summ if s["fits"]]
    parts = [f"{s['reading']}: first top extremum {s['fig8_first_extremum_us']:.1f} us "
             f"({100 * s['fig8_vs_paper_26us']:+.0f} % against 26 us), Fig. 5c share faster than the "
             f"boundary {s['fig5c_faster_share']:.2f}, pulse {s['pulse_us']:.1f} us, "
             f"rho {s['density_kg_m3']:.0f} kg/m3" for s in summ]
    if len(fit) == 1:
        head = f"The {fit[0]} reading fits the paper's absolute times; the other does not."
    elif fit:
        head = "Both readings fit the paper's absolute times: they do not decide the convention."
    else:
        head = "Neither reading fits the paper's absolute times."
    return head + " " + "; ".join(parts) + "."


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m study.paper.cycle_convention", description=__doc__.split("\n")[0])
    p.add_argument("--calibration", default="results/paper/calibration.json")
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    a = p.parse_args(argv)
    cal = json.load(open(a.calibration))
    rows = study(cal, a.seeds)
    print(verdict(summary(rows)))


if __name__ == "__main__":
    main()
