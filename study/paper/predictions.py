"""The checks of the paper study, each marked by whether it could have failed.

A value that a fitted parameter was set to reproduce, or that holds in any linear model, is
listed but not counted. The counted checks use the headline route and estimator; speeds are
means over the validation seeds with the joint bootstrap interval (study.paper.validation), the
damped-case states and times are means over the dynamics runs' seeds with a seed bootstrap.
"""
from __future__ import annotations

import math

import numpy as np

from .cycle_convention import MOVING, PAPER_FIRST_EXTREMUM, TOLERANCE, first_extremum
from .facts import paper_table
from .validation import bootstrap, interval

SPEED_TOLERANCE = 0.10          # predicted speeds: within 10 % of the paper (issue 3's target)
RATIO_TOLERANCE = 0.03          # c12/c11: within 3 % of 1150/1440


def _row(check, could_fail, why, value, lo, hi, target, passed, unit="", independent=None):
    """One check; ``independent``: whether it counts as a datum of its own (default: could_fail)."""
    return {"check": check, "could_fail": could_fail,
            "independent": (could_fail == "yes") if independent is None else independent,
            "why": why, "value": value, "ci_low": lo, "ci_high": hi, "unit": unit, "target": target,
            "passed": bool(passed)}


def _seed_boot(x, n_boot, rng):
    x = np.asarray(x, float)
    x = x[np.isfinite(x)]
    if x.size == 0:
        return math.nan, math.nan, math.nan
    I = rng.integers(0, x.size, size=(n_boot, x.size))
    return interval(np.r_[x.mean(), x[I].mean(axis=1)])


def _snapshot(ds, t):
    k = int(np.argmin(np.abs(ds["snapshot_time"].values - t)))
    return ds["snapshot_vy"].values[k]


def speed_checks(cal, speeds, route, estimator, n_boot=2000, seed=0) -> list:
    """Rows of the speed checks from the mode-based speeds ({fig: Dataset}) of one route."""
    table = paper_table()
    b = bootstrap(cal, speeds, route, estimator, n_boot, seed)
    rows = []
    for f, fitted in ((8, True), (8, False), (11, False), (12, False)):
        if f not in speeds:
            continue
        role = "calibration" if fitted else "validation"
        m, lo, hi = interval(b["mean"][(f, role)])
        paper = table[f]["paper_m_s"]
        if fitted:
            rows.append(_row(f"Fig. {f} speed, calibration seeds", "no", "rho is fitted to it", m, lo, hi,
                             f"{paper:.0f}", abs(m / paper - 1) <= 1e-3, "m/s"))
        else:
            rows.append(_row(f"Fig. {f} speed, validation seeds", "yes",
                             "new seeds, the same paper datum as the fit" if f == 8 else "not used by the fit",
                             m, lo, hi, f"{paper:.0f} ± {100 * SPEED_TOLERANCE:.0f} %",
                             abs(m / paper - 1) <= SPEED_TOLERANCE, "m/s", independent=f != 8))
    if 10 in speeds:
        r = b["mean"][(8, "validation")] / b["mean"][(10, "validation")]
        m, lo, hi = interval(r)
        rows.append(_row("c(Fig. 8) / c(Fig. 10) = sqrt(2), validation seeds", "no",
                         "identity of any linear model (c ~ sqrt(E)); not a prediction", m, lo, hi,
                         "1.4142 (paper 1.39)", abs(m / math.sqrt(2) - 1) <= 1e-6))
    if b["ratio"]:
        m, lo, hi = interval(b["ratio"]["validation"])
        target = table[12]["paper_m_s"] / table[11]["paper_m_s"]
        fitted = "alpha" in cal[route].get("fitted", []) and route == "two_parameter"
        rows.append(_row("crack sensitivity c12/c11, validation seeds", "no" if fitted else "yes",
                         "alpha is fitted to it" if fitted else "rho-free; not independent of the Fig. 11 "
                         "and 12 speeds", m, lo, hi, f"{target:.4f} ± {100 * RATIO_TOLERANCE:.0f} %",
                         abs(m / target - 1) <= RATIO_TOLERANCE, independent=False))
    return rows


def run_pulse(ds) -> float:
    """Duration (s) of the first drive's history in a DEM run Dataset (its recorded config)."""
    import json
    return float(json.loads(ds.attrs["config_json"])["drive"][0]["history"]["duration"])


def damped_checks(fig4, fig6, t_end=2e-4, n_boot=2000, seed=0, pulse_fit=None) -> list:
    """Figs. 5c, 7c and 7f from the headline runs of Figs. 4 and 6 (lists of run Datasets),
    each read at the end of the run's own pulse. ``pulse_fit``: (mean, sd) s of the pulse
    fitted to Fig. 7c (cycle_convention), quoted in the Fig. 7c row."""
    rng = np.random.default_rng(seed)
    rows = []
    pulses = {run_pulse(d) for d in (fig4 or []) + (fig6 or [])}
    if len(pulses) > 1:
        raise ValueError(f"damped_checks: the runs of Figs. 4 and 6 have different pulses {sorted(pulses)} s")
    pulse = pulses.pop() if pulses else math.nan
    if fig4:
        share = [float(np.mean(_snapshot(d, pulse) < -10.0)) for d in fig4]
        m, lo, hi = _seed_boot(share, n_boot, rng)
        rows.append(_row("Fig. 5c: most discs faster than the boundary at the end of the pulse", "yes",
                         "55 GPa: needs the reflection back before the pulse ends", m, lo, hi, "> 0.5",
                         m > 0.5))
    if fig6:
        share = [float(np.mean(np.abs(_snapshot(d, pulse)) > MOVING)) for d in fig6]
        m, lo, hi = _seed_boot(share, n_boot, rng)
        fit = (f" (cycle_convention.md: {1e6 * pulse_fit[0]:.1f} ± {1e6 * pulse_fit[1]:.1f} us)"
               if pulse_fit else "")
        rows.append(_row("Fig. 7c: half of the discs not yet moving at the end of the pulse", "no",
                         f"the {1e6 * pulse:.0f} us pulse was fitted to it{fit}", m, lo, hi,
                         "0.5 ± 0.15", abs(m - 0.5) <= 0.15, independent=False))
        share = [float(np.mean(_snapshot(d, t_end) < -MOVING)) for d in fig6]
        m, lo, hi = _seed_boot(share, n_boot, rng)
        rows.append(_row("Fig. 7f: most discs still moving downward at 200 us", "yes",
                         "1 GPa with the same damping coefficients", m, lo, hi, "> 0.5", m > 0.5))
    return rows


def time_checks(fig8, cycle_summary=None, n_boot=2000, seed=0) -> list:
    """Fig. 8's first top-velocity extremum of the headline runs, and the cycle-convention verdict."""
    rng = np.random.default_rng(seed)
    rows = []
    if fig8:
        t = [1e6 * first_extremum(d) for d in fig8]
        m, lo, hi = _seed_boot(t, n_boot, rng)
        ref = 1e6 * PAPER_FIRST_EXTREMUM
        tau = sorted({f"{1e6 * run_pulse(d):.0f}" for d in fig8})
        rows.append(_row(f"Fig. 8: time of the first top-velocity extremum ({'/'.join(tau)} us pulse)", "yes",
                         "absolute time; rho was fitted to a frequency only", m, lo, hi,
                         f"{ref:.0f} us ± {100 * TOLERANCE:.0f} %", abs(m / ref - 1) <= TOLERANCE, "us"))
    if cycle_summary:
        ours = {s["reading"]: s for s in cycle_summary}
        a = ours.get("2L/c")
        rows.append(_row("cycle convention: the study's 2L/c reading fits, 4L/c does not", "yes",
                         "each reading with its own rho and pulse length (cycle_convention.md)",
                         a["fig8_first_extremum_us"] if a else math.nan, math.nan, math.nan,
                         "2L/c fits, 4L/c does not",
                         bool(a and a["fits"] and not ours.get("4L/c", {}).get("fits", False)), "us",
                         independent=False))
    return rows


def count(rows, fitted) -> str:
    """'free parameters fitted: N against M independent data', with the outcome of the checks.
    M counts the paper's data: the ones the fit used and the independent checks (a check of the
    same datum on new seeds, or a combination of two checked data, is not a datum of its own)."""
    counted = [r for r in rows if r["independent"]]
    passed = sum(r["passed"] for r in counted)
    failing = [r["check"] for r in rows if r["could_fail"] != "no" and not r["passed"]]
    n = len(fitted)
    return (f"free parameters fitted: {n} ({', '.join(fitted)}) against {n + len(counted)} independent data "
            f"({n} used by the fit, {len(counted)} independent checks that could have failed: {passed} passed, "
            f"{len(counted) - passed} failed). Failed checks: {'; '.join(failing) or 'none'}.")
