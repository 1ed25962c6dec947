"""Figures of a sweep (matplotlib object API, headless): speed against mechanical coordination
with one band per damage level, the c / sqrt(E / rho) collapse, DEM against FEM against Eq. 3,
and the modulus against coordination with the affine bound.

Each takes the rows of ``study.tables.sweep_rows`` (seed means with 95 % intervals) or the
per-seed frame of ``study.tables.sweep_frame``.
"""
from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure

SIZE = (4.6, 3.2)


def _groups(rows, key):
    vals = sorted({r.get(key) for r in rows}, key=lambda v: (v is None, v))
    return [(v, [r for r in rows if r.get(key) == v]) for v in vals]


def _fig(title, xlabel, ylabel):
    fig = Figure(figsize=SIZE, layout="constrained")
    ax = fig.add_subplot()
    ax.set_title(title, fontsize=8)
    ax.set_xlabel(xlabel, fontsize=7)
    ax.set_ylabel(ylabel, fontsize=7)
    ax.tick_params(labelsize=6)
    return fig, ax


def _finite(rows, *keys):
    return [r for r in rows if all(math.isfinite(r[k]) for k in keys)]


def speed_vs_coordination(rows):
    """c against mechanical coordination: one band (95 % interval) per intact fraction and E."""
    fig, ax = _fig("wave speed against mechanical coordination", "mechanical coordination z_mech",
                   "c (m/s), mean and 95 % interval over seeds")
    styles = ("-", "--", ":", "-.")
    for ke, (E, byE) in enumerate(_groups(rows, "modulus")):
        for kd, (frac, sub) in enumerate(_groups(byE, "intact_fraction")):
            sub = sorted(_finite(sub, "mechanical_coordination", "c_mean_m_s"),
                         key=lambda r: r["mechanical_coordination"])
            if not sub:
                continue
            z = [r["mechanical_coordination"] for r in sub]
            m = [r["c_mean_m_s"] for r in sub]
            lo = [r["c_ci_low_m_s"] if math.isfinite(r["c_ci_low_m_s"]) else r["c_mean_m_s"] for r in sub]
            hi = [r["c_ci_high_m_s"] if math.isfinite(r["c_ci_high_m_s"]) else r["c_mean_m_s"] for r in sub]
            label = (f"E {E / 1e9:g} GPa, " if E is not None else "") + \
                    (f"intact {frac:g}" if frac is not None else "")
            ax.plot(z, m, styles[ke % 4], color=f"C{kd}", marker="o", ms=3, lw=1, label=label)
            ax.fill_between(z, lo, hi, color=f"C{kd}", alpha=0.2, lw=0)
    ax.legend(fontsize=5, frameon=False)
    return fig


def collapse(rows):
    """c / sqrt(E / rho) against coordination: all moduli on one curve per damage level."""
    fig, ax = _fig("normalised speed: the c / sqrt(E/rho) collapse", "mechanical coordination z_mech",
                   "c / sqrt(E / rho)")
    markers = "os^Dv"
    for ke, (E, byE) in enumerate(_groups(rows, "modulus")):
        for kd, (frac, sub) in enumerate(_groups(byE, "intact_fraction")):
            sub = _finite(sub, "mechanical_coordination", "c_over_sqrt_E_rho")
            lo = [r["c_over_sqrt_E_rho"] - r["c_over_sqrt_E_rho_ci_low"] if math.isfinite(r["c_over_sqrt_E_rho_ci_low"]) else 0
                  for r in sub]
            hi = [r["c_over_sqrt_E_rho_ci_high"] - r["c_over_sqrt_E_rho"] if math.isfinite(r["c_over_sqrt_E_rho_ci_high"]) else 0
                  for r in sub]
            ax.errorbar([r["mechanical_coordination"] for r in sub], [r["c_over_sqrt_E_rho"] for r in sub],
                        yerr=[lo, hi], fmt=markers[ke % 5], color=f"C{kd}", ms=3, lw=0.7, capsize=1.5,
                        label=(f"E {E / 1e9:g} GPa" if E is not None else "") +
                              (f", intact {frac:g}" if frac is not None else ""))
    ax.legend(fontsize=5, frameon=False)
    return fig


def dem_fem_eq3(frame):
    """Per seed: the FEM twin's and Eq. 3's speeds against the DEM's (acoustic length), 1:1 line."""
    fig, ax = _fig("DEM against its FEM twin and Eq. 3", "DEM speed (m/s, acoustic length)",
                   "continuum speed (m/s)")
    ok = frame[frame["valid"] == 1]
    x = ok["dem_speed_acoustic"].to_numpy()
    ax.plot(x, ok["fem_speed"], "o", ms=2.5, color="C0", label="FEM twin (M = C22, resonance)")
    ax.plot(x, ok["static_speed"], "x", ms=2.5, color="C2", label="quasi-static sqrt(C22 / rho)")
    ax.plot(x, ok["eq3_speed_fitted"], "s", ms=2.5, mfc="none", color="C1", label="Eq. 3, fitted E, nu, rho")
    if x.size:
        lim = [np.nanmin(x) * 0.9, np.nanmax(x) * 1.1]
        ax.plot(lim, lim, "k-", lw=0.6, label="1:1")
    ax.legend(fontsize=5, frameon=False)
    return fig


def modulus_vs_coordination(frame):
    """C22 / E and its affine (Voigt) bound against mechanical coordination, per seed."""
    fig, ax = _fig("P-wave modulus against coordination, with the affine bound",
                   "mechanical coordination z_mech", "C22 / E")
    ok = frame[frame["valid"] == 1]
    for kd, frac in enumerate(sorted(ok["intact_fraction"].unique()) if "intact_fraction" in ok else [None]):
        sub = ok if frac is None else ok[ok["intact_fraction"] == frac]
        lab = "" if frac is None else f", intact {frac:g}"
        ax.plot(sub["mechanical_coordination"], sub["C22"] / sub["bond_modulus"], "o", ms=2.5,
                color=f"C{kd}", label="relaxed (non-affine)" + lab)
        ax.plot(sub["mechanical_coordination"], sub["C22_affine"] / sub["bond_modulus"], "^", ms=2.5,
                mfc="none", color=f"C{kd}", label="affine bound" + lab)
    ax.legend(fontsize=5, frameon=False, ncol=2)
    return fig


FIGURES = {"speed_vs_coordination": ("rows", speed_vs_coordination), "collapse": ("rows", collapse),
           "dem_fem_eq3": ("frame", dem_fem_eq3), "modulus_vs_coordination": ("frame", modulus_vs_coordination)}
