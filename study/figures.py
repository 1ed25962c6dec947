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
from matplotlib.ticker import NullFormatter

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


def _ylim_from(values_lo, values_hi, floor=None, pad=0.05):
    """(low, high) bracketing the finite values with ``pad`` of their span either side;
    ``floor``: values below it are clipped to it first (a speed is not negative)."""
    lo = np.asarray([v for v in values_lo if math.isfinite(v)], float)
    hi = np.asarray([v for v in values_hi if math.isfinite(v)], float)
    if not lo.size or not hi.size:
        return None
    a, b = float(lo.min()), float(hi.max())
    if floor is not None:
        a = max(a, floor)
    span = b - a if b > a else max(abs(b), 1.0)
    return (a - pad * span if floor is None else max(floor, a - pad * span)), b + pad * span


def speed_vs_coordination(rows):
    """c against mechanical coordination: one series per E and intact fraction (own colour,
    marker per E), mean with its 95 % interval over seeds as error bars and a band. The interval
    is clipped at 0 (a speed is not negative; with 2-3 seeds Student's t makes it wide), and the
    y-range brackets the means and the clipped intervals."""
    fig, ax = _fig("wave speed against mechanical coordination", "mechanical coordination z_mech",
                   "c (m/s), mean and 95 % interval over seeds")
    markers, styles = "os^Dv", ("-", "--", ":", "-.")
    k = 0
    all_lo, all_hi = [], []
    for ke, (E, byE) in enumerate(_groups(rows, "modulus")):
        for frac, sub in _groups(byE, "intact_fraction"):
            sub = sorted(_finite(sub, "mechanical_coordination", "c_mean_m_s"),
                         key=lambda r: r["mechanical_coordination"])
            if not sub:
                continue
            z = np.array([r["mechanical_coordination"] for r in sub])
            m = np.array([r["c_mean_m_s"] for r in sub])
            lo = np.array([max(0.0, r["c_ci_low_m_s"]) if math.isfinite(r["c_ci_low_m_s"]) else r["c_mean_m_s"]
                           for r in sub])
            hi = np.array([r["c_ci_high_m_s"] if math.isfinite(r["c_ci_high_m_s"]) else r["c_mean_m_s"]
                           for r in sub])
            label = ", ".join(([f"E {E / 1e9:g} GPa"] if E is not None else []) +
                              ([f"intact {frac:g}"] if frac is not None else [])) or "all points"
            colour = f"C{k % 10}"
            ax.errorbar(z, m, yerr=[m - lo, hi - m], fmt=markers[ke % 5], ls=styles[ke % 4], color=colour,
                        ms=3.5, lw=1, elinewidth=0.9, capsize=2.5, label=label)
            ax.fill_between(z, lo, hi, color=colour, alpha=0.15, lw=0)
            all_lo += list(lo) + list(m)
            all_hi += list(hi) + list(m)
            k += 1
    lim = _ylim_from(all_lo, all_hi, floor=0.0)
    if lim is not None:
        ax.set_ylim(*lim)
    if k:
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


# --- dispersion (study/dispersion.py) -------------------------------------------------------
def dispersion(ds, figure):
    """Phase speed and omega against k for P and S along y (sample axis) and x, one figure:
    the median over seeds with the seed range as a band, the continuum line omega = c k of the
    Christoffel speeds of the relaxed moduli (seed mean), and the column's fundamental."""
    sub = ds.sel(figure=figure)
    k = ds["k"].values
    k0 = float(sub["fundamental_k"])
    fig = Figure(figsize=(7.0, 5.0), layout="constrained")
    axes = fig.subplots(2, 2, sharex=True)
    colours = {"P": "C0", "S": "C3"}
    for col, d in enumerate(ds["direction"].values):
        for b in ds["branch"].values:
            sel = sub.sel(direction=d, branch=b)
            c_cont = float(np.nanmean(sel["speed_christoffel"].values))
            for row, var in enumerate(("phase_velocity", "omega")):
                ax = axes[row, col]
                v = sel[var].values                               # seed x k
                if not np.isfinite(v).any():
                    continue
                ax.fill_between(k, np.nanmin(v, axis=0), np.nanmax(v, axis=0), color=colours[b],
                                alpha=0.25, lw=0, label=f"{b}: seed range ({v.shape[0]} seeds)")
                med = np.nanmedian(v, axis=0)
                mixed = np.nanmedian(sel["plane_wave_weight"].values, axis=0) < 0.5
                ax.plot(k, med, "-", color=colours[b], lw=1)
                ax.plot(k[~mixed], med[~mixed], "o", color=colours[b], ms=2.5,
                        label=f"{b}: Bloch, median over seeds")
                ax.plot(k[mixed], med[mixed], "o", mfc="none", color=colours[b], ms=2.5,
                        label=f"{b}: plane wave spread over modes (weight < 0.5)")
                cont = np.full_like(k, c_cont) if row == 0 else c_cont * k
                ax.plot(k, cont, "--", color=colours[b], lw=0.8,
                        label=f"{b}: continuum, c = {c_cont:.0f} m/s (relaxed moduli)")
        for row in range(2):
            ax = axes[row, col]
            ax.axvline(k0, color="k", lw=0.6, ls=":", label="column fundamental 2 pi / 4L")
            ax.set_xscale("log")
            ax.xaxis.set_minor_formatter(NullFormatter())
            ax.tick_params(which="both", labelsize=6)
        axes[1, col].set_yscale("log")
        axes[0, col].set_title(f"Fig. {int(figure)}: waves along {d}"
                               + (" (sample axis)" if d == "y" else " (across)"), fontsize=8)
        axes[1, col].set_xlabel("k (rad/m)", fontsize=7)
    axes[0, 0].set_ylabel("phase speed omega / k (m/s)", fontsize=7)
    axes[1, 0].set_ylabel("omega (rad/s)", fontsize=7)
    axes[0, 0].set_ylim(bottom=0)
    axes[0, 1].set_ylim(bottom=0)
    axes[1, 1].legend(fontsize=5, frameon=False, loc="upper left")
    return fig


# --- effective medium (study/emt.py) ---------------------------------------------------------
def effective_medium(rows, fit_rows, modulus):
    """C22 / E and G / E against z_mech (relaxed: filled, affine: open), the fitted threshold
    law per intact fraction, and the relaxed / affine ratio."""
    fig = Figure(figsize=(7.0, 3.0), layout="constrained")
    ax, ax2 = fig.subplots(1, 2)
    fracs = sorted({r["intact_fraction"] for r in rows}, reverse=True)
    for kd, f in enumerate(fracs):
        sub = [r for r in rows if r["intact_fraction"] == f]
        z = np.array([r["z_mech"] for r in sub])
        for name, mk in (("C22", "o"), ("G", "s")):
            m = np.array([r[name] for r in sub]) / modulus
            a = np.array([r[f"{name}_affine"] for r in sub]) / modulus
            ax.plot(z, m, mk, color=f"C{kd}", ms=2.5, label=f"{name} relaxed, intact {f:g}")
            ax.plot(z, a, mk, mfc="none", color=f"C{kd}", ms=2.5, alpha=0.6,
                    label=f"{name} affine" if kd == 0 else None)
            fit = [q for q in fit_rows if q["intact_fraction"] == f and q["modulus"] == f"{name}/E"
                   and q["coordination"] == "z_mech"]
            if fit and math.isfinite(fit[0]["z_c"]):
                zz = np.linspace(fit[0]["z_c"], np.nanmax(z), 20)
                ax.plot(zz, fit[0]["slope"] * (zz - fit[0]["z_c"]), "-", color=f"C{kd}", lw=0.7)
        ax2.plot(z, [r["ratio_C22"] for r in sub], "o", color=f"C{kd}", ms=2.5, label=f"C22, intact {f:g}")
        ax2.plot(z, [r["ratio_G"] for r in sub], "s", mfc="none", color=f"C{kd}", ms=2.5,
                 label=f"G, intact {f:g}")
    for a_, ttl, yl in ((ax, "moduli against coordination (lines: M/E = s (z - z_c))", "modulus / E"),
                        (ax2, "non-affinity: relaxed / affine", "relaxed / affine")):
        a_.axvline(2.0, color="k", ls=":", lw=0.6)
        a_.axvline(4.0, color="k", ls="--", lw=0.6)
        a_.set_title(ttl, fontsize=8)
        a_.set_xlabel("mechanical coordination z_mech (dotted: 2, Maxwell count of the bonds; "
                      "dashed: 4, central forces)", fontsize=6)
        a_.set_ylabel(yl, fontsize=7)
        a_.tick_params(labelsize=6)
    ax.set_ylim(bottom=0)
    ax2.set_ylim(0, 1)
    ax.legend(fontsize=4.5, frameon=False, ncol=2)
    ax2.legend(fontsize=4.5, frameon=False, ncol=2)
    return fig
