"""Effective-medium context: moduli and P speed of the paper's packings against coordination.

On doubly periodic cells of the column generator's packing (``study.paper.dispersion.make_cell``,
one per seed), for each bond cut-off and intact fraction:

* the relaxed (non-affine) moduli C22 and G = C33 of ``dem.bloch.periodic_moduli``: every
  disc's translation and rotation relaxes under a homogeneous strain;
* the affine (Voigt) bound from the same bonds (``relax=False``: every disc follows the
  strain, no rotation);
* the mean coordination z (all discs), that of the wrapping cluster and the mechanical
  coordination z_mech (the wrapping cluster pruned of dead ends, ``dem.topology.backbone``).

The rigidity law fitted is the linear rise of effective-medium theory above a threshold,
M = s (z - z_c) for z > z_c (Feng & Thorpe 1985; Garboczi & Thorpe 1985; review: van Hecke
2010, J. Phys.: Condens. Matter 22, 033101), with bootstrap intervals over the seeds. The
Maxwell count for Trent's bonds: 3 dof per disc (x, y, theta), 3 constraints per bond
(stretch, shear and roll: the rank of the 6 x 6 bond stiffness, whose null space is the
pair's rigid motion), so 3 N_b >= 3 N - 2 gives z_c = 2 (a connected bending-rigid network
is rigid); with central forces only (1 constraint per bond, 2 dof per disc) z_c = 4.
See docs/effective_medium.md.
"""
from __future__ import annotations

import math

import numpy as np

from study.tools.tables import mean_interval

CUTOFFS_R = (0.125, 0.25, 0.375, 0.5, 0.75)
INTACT = (1.0, 0.95, 0.8, 0.6)
Z_MAXWELL_BONDED = 2.0     # 3 constraints per bond, 3 dof per disc
Z_MAXWELL_CENTRAL = 4.0    # 1 constraint per bond, 2 dof per disc


def case(cell, cutoff_gap, alpha, intact_fraction, modulus, poisson, density) -> dict:
    """Coordination, relaxed and affine moduli and P speeds of one bond set on one cell.

    Speeds use the mass of all discs per cell area for both the relaxed and the affine
    modulus, so c / c_affine = sqrt(C22 / C22_affine). A network that does not wrap the cell
    in both directions carries no homogeneous stress: relaxed moduli NaN."""
    from dem import bloch, topology
    b = bloch.cell_bonds(cell, cutoff_gap, alpha, intact_fraction, modulus, poisson)
    n = cell.n
    rho_cell = density * math.pi * float((cell.radius ** 2).sum()) / cell.area
    Ca = bloch.periodic_moduli(cell, b, relax=False) if b.i.size else np.zeros((3, 3))
    rec = {"n_discs": n, "n_bonds": int(b.i.size), "z": 2.0 * b.i.size / n,
           "C22_affine": float(Ca[1, 1]), "G_affine": float(Ca[2, 2]), "rho_cell": rho_cell,
           "wraps": False, "n_cluster": 0, "z_cluster": math.nan, "z_mech": math.nan,
           "C22": math.nan, "G": math.nan}
    if b.i.size:
        keep, wx, wy = bloch.backbone(cell, b)
        sub, sb = bloch.subcell(cell, b, keep)
        rec.update(wraps=bool(wx and wy), n_cluster=int(keep.size), z_cluster=2.0 * sb.i.size / sub.n)
        mask = topology.backbone(sub.n, sb.i, sb.j, np.ones(sub.n, bool))
        rec["z_mech"] = topology.coordination_of(sub.n, sb.i, sb.j, mask)
        if rec["wraps"]:
            C = bloch.periodic_moduli(sub, sb)
            rec.update(C22=float(C[1, 1]), G=float(C[2, 2]))
    rec["c_P"] = math.sqrt(rec["C22"] / rho_cell) if rec["C22"] > 0 else math.nan
    rec["c_P_affine"] = math.sqrt(rec["C22_affine"] / rho_cell) if rec["C22_affine"] > 0 else math.nan
    rec["ratio_C22"] = rec["C22"] / rec["C22_affine"] if rec["C22_affine"] > 0 else math.nan
    rec["ratio_G"] = rec["G"] / rec["G_affine"] if rec["G_affine"] > 0 else math.nan
    return rec


def cases(cells: dict, alpha, density, modulus, poisson, radius, cutoffs_r=CUTOFFS_R,
          intact=INTACT, log=print) -> list:
    """One record per seed x cut-off (in radii) x intact fraction (``cells``: {seed: Cell})."""
    rows = []
    for seed, cell in cells.items():
        for cr in cutoffs_r:
            for f in intact:
                r = case(cell, cr * radius, alpha, f, modulus, poisson, density)
                r.update(seed=int(seed), cutoff_R=float(cr), intact_fraction=float(f))
                rows.append(r)
            log(f"seed {seed} cut-off {cr:g} R: z = {r['z']:.2f}, z_mech = {r['z_mech']:.2f}, "
                f"C22/affine = {r['ratio_C22']:.3f} (intact {f:g})")
    return rows


# --- the threshold law -----------------------------------------------------------------------
def fit_threshold(z, m):
    """Least-squares line m = s (z - z_c) through the points with m > 0: (z_c, s, r2)."""
    z, m = np.asarray(z, float), np.asarray(m, float)
    ok = np.isfinite(z) & np.isfinite(m) & (m > 0)
    if np.count_nonzero(ok) < 2 or np.ptp(z[ok]) == 0:
        return math.nan, math.nan, math.nan
    s, c = np.polyfit(z[ok], m[ok], 1)
    pred = s * z[ok] + c
    ss = float(((m[ok] - m[ok].mean()) ** 2).sum())
    r2 = 1.0 - float(((m[ok] - pred) ** 2).sum()) / ss if ss > 0 else math.nan
    return float(-c / s), float(s), r2


def bootstrap_fit(groups, n_boot=2000, seed=0):
    """(z_c, s, r2) of all points and 95 % percentile intervals of z_c and s, resampling the
    groups (seeds) with replacement. ``groups``: [(z array, m array)] per seed."""
    z = np.concatenate([g[0] for g in groups])
    m = np.concatenate([g[1] for g in groups])
    zc, s, r2 = fit_threshold(z, m)
    rng = np.random.default_rng(seed)
    draws = []
    for _ in range(n_boot):
        pick = rng.integers(0, len(groups), len(groups))
        draws.append(fit_threshold(np.concatenate([groups[p][0] for p in pick]),
                                   np.concatenate([groups[p][1] for p in pick]))[:2])
    d = np.array(draws)
    d = d[np.isfinite(d).all(axis=1)]
    lo, hi = (np.percentile(d, [2.5, 97.5], axis=0) if d.shape[0] >= 20 else
              np.full((2, 2), math.nan))
    return {"z_c": zc, "z_c_ci_low": float(lo[0]), "z_c_ci_high": float(hi[0]),
            "slope": s, "slope_ci_low": float(lo[1]), "slope_ci_high": float(hi[1]), "r2": r2,
            "n_points": int(np.count_nonzero(np.isfinite(z) & np.isfinite(m) & (m > 0))),
            "n_groups": len(groups)}


def fits(rows, modulus, z_key="z_mech") -> list:
    """The threshold law for C22 / E and G / E against ``z_key``, per intact fraction."""
    out = []
    for f in sorted({r["intact_fraction"] for r in rows}, reverse=True):
        sub = [r for r in rows if r["intact_fraction"] == f]
        seeds = sorted({r["seed"] for r in sub})
        for name in ("C22", "G"):
            groups = [(np.array([r[z_key] for r in sub if r["seed"] == s]),
                       np.array([r[name] for r in sub if r["seed"] == s]) / modulus) for s in seeds]
            out.append({"intact_fraction": f, "modulus": f"{name}/E", "coordination": z_key,
                        **bootstrap_fit(groups)})
    return out


SUMMARY = ("z", "z_cluster", "z_mech", "C22", "C22_affine", "G", "G_affine", "ratio_C22",
           "ratio_G", "c_P", "c_P_affine")


def summary(rows, modulus) -> list:
    """Per cut-off x intact fraction: seed means with 95 % intervals (Student t)."""
    out = []
    keys = sorted({(r["cutoff_R"], r["intact_fraction"]) for r in rows}, key=lambda k: (-k[1], k[0]))
    for cr, f in keys:
        sub = [r for r in rows if r["cutoff_R"] == cr and r["intact_fraction"] == f]
        o = {"cutoff_R": cr, "intact_fraction": f, "n_seeds": len(sub),
             "n_wrapping": sum(r["wraps"] for r in sub), "bond_modulus_Pa": float(modulus)}
        for k in SUMMARY:
            m, lo, hi, _ = mean_interval([r[k] for r in sub])
            o[k] = m
            if k in ("ratio_C22", "ratio_G", "c_P", "c_P_affine", "C22", "G"):
                o[f"{k}_ci_low"], o[f"{k}_ci_high"] = lo, hi
        out.append(o)
    return out


def bond_count_effect(rows, a=0.25, b=0.5, intact=1.0) -> dict:
    """C22(b R) / C22(a R), relaxed and affine, per seed mean: how much more the extra bonds
    stiffen than the affine count of them says."""
    def mean(cr, key):
        return float(np.nanmean([r[key] for r in rows if r["cutoff_R"] == cr and r["intact_fraction"] == intact]))
    rel = mean(b, "C22") / mean(a, "C22")
    aff = mean(b, "C22_affine") / mean(a, "C22_affine")
    return {"from_R": a, "to_R": b, "intact_fraction": intact, "relaxed": rel, "affine": aff,
            "speed_relaxed": math.sqrt(rel), "speed_affine": math.sqrt(aff)}


# --- report ----------------------------------------------------------------------------------
def markdown(summ, fit_rows, effect, params: dict) -> str:
    """effective_medium.md: what was computed, the table, the threshold fits, the bond-count effect."""
    from study.tools.tables import human
    ci = lambda r, k: ("" if not math.isfinite(r[k]) else human(r[k]) if not math.isfinite(r[f"{k}_ci_low"])
                       else f"{human(r[k])} [{human(r[f'{k}_ci_low'])}, {human(r[f'{k}_ci_high'])}]")
    E = params["modulus"]
    out = ["# Effective-medium context: modulus and P speed against coordination", "",
           f"Doubly periodic cells of the paper's packings (seeds {params['seeds']}), bonds of Fig. "
           f"{params['figure']} (E = {human(E / 1e9)} GPa, nu = {human(params['poisson'])}) with alpha = "
           f"{human(params['alpha'])} and rho = {human(params['density'])} kg/m3 (calibration route "
           f"`{params['route']}`). Relaxed: `dem.bloch.periodic_moduli` (every disc relaxes, rotations "
           "included); affine: the same bonds with every disc following the strain (Voigt bound). "
           "Speeds: sqrt(C22 / rho_cell), rho_cell = disc mass per cell area, for both. "
           "z: bonds per disc over all discs; z_mech: on the wrapping cluster pruned of dead ends. "
           "Mean over seeds with the 95 % Student-t interval. See docs/effective_medium.md.", "",
           "| cut-off (R) | intact | wrapping seeds | z | z_mech | C22/E relaxed | C22/E affine | "
           "C22 relaxed/affine | G relaxed/affine | c_P (m/s) | c_P affine (m/s) |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in summ:
        out.append(f"| {human(r['cutoff_R'])} | {human(r['intact_fraction'])} | {r['n_wrapping']}/{r['n_seeds']} | "
                   f"{human(r['z'])} | {human(r['z_mech'])} | {human(r['C22'] / E)} | {human(r['C22_affine'] / E)} | "
                   f"{ci(r, 'ratio_C22')} | {ci(r, 'ratio_G')} | {ci(r, 'c_P')} | {human(r['c_P_affine'])} |")
    out += ["", "## Threshold law M / E = s (z - z_c), least squares, 95 % bootstrap over seeds", "",
            f"Maxwell count: 3 dof per disc, 3 constraints per bond (stretch, shear, roll) give "
            f"z_c = {Z_MAXWELL_BONDED:g}; central forces alone (1 constraint, 2 dof) give "
            f"z_c = {Z_MAXWELL_CENTRAL:g}. A cut-off whose network does not wrap the cell (NaN) is left "
            "out of the fit.", "",
            "| modulus | coordination | intact | z_c [95 %] | slope s [95 %] | R^2 | points |",
            "|---|---|---|---|---|---|---|"]
    for f in fit_rows:
        out.append(f"| {f['modulus']} | {f['coordination']} | {human(f['intact_fraction'])} | "
                   f"{human(f['z_c'])} [{human(f['z_c_ci_low'])}, {human(f['z_c_ci_high'])}] | "
                   f"{human(f['slope'])} [{human(f['slope_ci_low'])}, {human(f['slope_ci_high'])}] | "
                   f"{human(f['r2'])} | {f['n_points']} |")
    out += ["", "## The bond-count effect is non-affine", ""]
    if math.isfinite(effect["relaxed"]):
        out.append(f"From {human(effect['from_R'])} R to {human(effect['to_R'])} R bonds (intact "
                   f"{human(effect['intact_fraction'])}), C22 grows by x{human(effect['relaxed'])} relaxed but "
                   f"only x{human(effect['affine'])} affinely (speed x{human(effect['speed_relaxed'])} against "
                   f"x{human(effect['speed_affine'])}): the added bonds stiffen the network mostly by "
                   "suppressing non-affine relaxation, not by their own stiffness.")
    else:
        out.append(f"No relaxed C22 at {human(effect['from_R'])} R or {human(effect['to_R'])} R (the bonds "
                   "do not wrap the cells): no comparison with the affine x"
                   f"{human(effect['affine'])}.")
    out.append("")
    return "\n".join(out) + "\n"
