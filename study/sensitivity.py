"""Effect of the choices the paper does not state: pulse length, probe bands, damping."""
from __future__ import annotations

import math

import numpy as np

from common.config import merge

from .cases import case_config
from .measure import measure
from .paper import figure_config


def _dissipated_fraction(ds):
    """Share of the work put in by the driven base that damping has dissipated by t_end."""
    w = float(ds["energy_work_boundary"].values[-1])
    return float(ds["energy_dissipated_damping"].values[-1]) / w if w > 0 else math.nan


def sensitivity(folder, cal: dict, seeds, assemblies=None, log=print) -> list:
    """Effect of the choices the paper does not state, one row per (choice, value, quantity).

    pulse length (Fig. 8), probe band thickness (Fig. 8, time of flight), damping ratio
    (Figs. 4 and 6: share of the input work dissipated by t_end), each over ``seeds``.
    """
    from dem.simulate import simulate
    rows = []
    alpha, rho = cal["alpha"], cal["density"]

    def runs(fig, over):
        out = []
        for s in seeds:
            cfg = case_config(merge(figure_config(fig, folder), over), alpha, rho, s,
                              assemblies.get(s) if assemblies else None)
            cfg["output"]["progress"] = False
            out.append(simulate(cfg))
        return out

    def add(choice, value, unit, quantity, vals, qunit):
        vals = np.asarray(vals, float)
        ok = vals[np.isfinite(vals)]
        rows.append({"choice": choice, "value": value, "unit": unit, "quantity": quantity,
                     "mean": float(ok.mean()) if ok.size else math.nan,
                     "std": float(ok.std(ddof=1)) if ok.size > 1 else math.nan,
                     "n": int(ok.size), "quantity_unit": qunit})
        log(f"  {choice} = {value} {unit}: {quantity} = {rows[-1]['mean']:.4g} {qunit}")

    for tau in (1e-5, 2.5e-5, 5e-5, 1e-4):
        dss = runs(8, {"drive": [{"name": "bottom", "select": {"lowest": 20},
                                  "history": {"shape": "square", "velocity": [0.0, -10.0],
                                              "duration": tau}}]})
        for est in ("resonance", "cycle_count", "tof_threshold"):
            add("pulse_duration", tau, "s", f"c_{est}", [measure(d, (est,))[est].value for d in dss],
                "m/s")
    for h in (2e-3, 4e-3, 5e-3):
        dss = runs(8, {"output": {"regions": {"n": 6, "thickness": h}}})
        for est in ("tof_threshold", "tof_xcorr"):
            add("region_thickness", h, "m", f"c_{est}", [measure(d, (est,))[est].value for d in dss],
                "m/s")
    for fig in (4, 6):
        for xi in (0.05, 0.1, 0.2):
            dss = runs(fig, {"damping": {"type": "rayleigh", "mode": "both", "ratio": xi,
                                         "frequency": 2.0e4}, "output": {"snapshots": []}})
            add(f"damping_ratio_fig{fig:02d}", xi, "1", "dissipated_fraction",
                [_dissipated_fraction(d) for d in dss], "1")
    return rows
