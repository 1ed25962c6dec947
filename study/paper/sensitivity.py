"""Effect of the choices the paper does not state, and the calibration's alpha scan, read from
their sweeps (config/sweeps/sensitivity_*.yaml, alpha_scan_fig*.yaml; one job per batch).

Rows are (choice, value, unit, quantity, mean, std, n, quantity_unit): pulse length (Fig. 8,
the resonance, cycle-count and threshold time-of-flight speeds), probe band thickness (Fig. 8,
time of flight), damping ratio (Figs. 4 and 6: share of the input work dissipated by t_end),
contacts off/on (Fig. 8, the signal estimators), each over the seeds.
"""
from __future__ import annotations

import math

import numpy as np

# sweep name -> (choice, swept dimension, unit, [(quantity, variable, estimator or None, unit)])
SENSITIVITY = {
    "sensitivity_pulse": ("pulse_duration", "duration", "s",
                          [(f"c_{e}", "wave_speed", e, "m/s") for e in ("resonance", "cycle_count", "tof_threshold")]),
    "sensitivity_regions": ("region_thickness", "thickness", "m",
                            [(f"c_{e}", "wave_speed", e, "m/s") for e in ("tof_threshold", "tof_xcorr")]),
    "sensitivity_damping04": ("damping_ratio_fig04", "ratio", "1",
                              [("dissipated_fraction", "dissipated_fraction", None, "1")]),
    "sensitivity_damping06": ("damping_ratio_fig06", "ratio", "1",
                              [("dissipated_fraction", "dissipated_fraction", None, "1")]),
    "sensitivity_contacts": ("contacts_fig08", "enabled", "1 = on",
                             [(f"c_{e}", "wave_speed", e, "m/s")
                              for e in ("resonance", "cycle_count", "tof_threshold", "tof_xcorr")]),
}


def _stats(vals):
    vals = np.asarray(vals, float).ravel()
    ok = vals[np.isfinite(vals)]
    return (float(ok.mean()) if ok.size else math.nan,
            float(ok.std(ddof=1)) if ok.size > 1 else math.nan, int(ok.size))


def rows(datasets: dict) -> list:
    """Sensitivity rows from {sweep name: sweep Dataset} (the sweeps given)."""
    out = []
    for name, (choice, dim, unit, quantities) in SENSITIVITY.items():
        if name not in datasets:
            continue
        ds = datasets[name]
        for value in ds[dim].values:
            sub = ds.sel({dim: value})
            for quantity, var, est, qunit in quantities:
                v = sub[var].sel(estimator=est) if est else sub[var]
                mean, std, n = _stats(v.values)
                out.append({"choice": choice, "value": float(value), "unit": unit, "quantity": quantity,
                            "mean": mean, "std": std, "n": n, "quantity_unit": qunit})
    return out


def alpha_scan(fig8, fig11, fig12, estimator="modal") -> list:
    """Seed means of c12/c11 (the two-parameter target; rho-free) and of c(Fig. 8) at 2400 kg/m3
    (the one-parameter target) over alpha."""
    out = []
    for a in fig8["alpha"].values:
        c = {k: d["wave_speed"].sel(alpha=a, estimator=estimator).values for k, d in
             (("8", fig8), ("11", fig11), ("12", fig12))}
        out.append({"alpha": float(a), "ratio_12_11": float(np.nanmean(c["12"] / c["11"])),
                    "fig8_speed_rho2400": float(np.nanmean(c["8"]))})
    return out
