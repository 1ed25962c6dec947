"""Static column check of the material speed (issue 26, section 2; docs/material_speed.md).

A column clamped at its base and free at its top, loaded by a uniform vertical body force
(the mass matrix times the uniform vertical translation r), has the compliance
r^T M K^-1 M r. For a uniform rod of length L, wave speed c and mass m this is m L^2 / (3 c^2)
exactly (u(y) = (rho g / E)(L y - y^2 / 2); also sum_n Gamma_n^2 / omega_n^2 over the modes), so

    c = L sqrt(m / (3 r^T M K^-1 M r)),

one sparse solve, no pulse, probe band or cut-off. K is the bonded stiffness of the column
(``dem.system.linear_stiffness``: periodic sides), the base discs held in x, y and rotation;
only the discs bonded (through any path) to the base count: a detached cluster carries no load
and its mass does not move with the wave (as rho_wave of the periodic cells). L is the acoustic
length, from the clamped discs' mean centre height to the top of the highest disc.

Oracles (tests/test_column_check.py): the discrete fixed-free chain in closed form, and the
triangular lattice column, whose rows move as a chain of row stiffness 2 (3 k_n + k_s) / 4 per
disc, against its closed form and against the exact lattice modulus.
"""
from __future__ import annotations

import math
import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla


def compliance_speed(K, dof_mass, r, free, length, solver="superlu"):
    """c = L sqrt(m / (3 r^T M K^-1 M r)) restricted to the ``free`` dofs: K (n_dof x n_dof)
    stiffness, ``dof_mass`` the diagonal of M, ``r`` the uniform translation (1 on the vertical
    dofs), m = r^T M r of the free dofs. Returns (c, compliance r^T M K^-1 M r, m)."""
    free = np.asarray(free, bool)
    K = sp.csc_matrix(K)[free][:, free].tocsc()
    f = (np.asarray(dof_mass, float) * np.asarray(r, float))[free]            # M r
    from dem.homogenise import periodic_solver      # (SPD: symmetric ordering, no pivoting)
    u = periodic_solver(K, solver)(f)
    comp = float(f @ u)
    m = float(f @ np.asarray(r, float)[free])
    return float(length) * math.sqrt(m / (3.0 * comp)), comp, m


def chain_speed(n, k, m, a, length=None):
    """Closed form of the check for a chain of n masses m joined by springs k (spacing a)
    above a clamped node: tension in spring i is m (n - i + 1), so r^T M K^-1 M r =
    (m^2 / k) n (n + 1)(2 n + 1) / 6 and c^2 = L^2 (k / m) 2 / ((n + 1)(2 n + 1)) with
    L = n a unless given. (c -> a sqrt(k / m) as n grows, with L = (n + 3/4) a to O(1/n^2).)"""
    L = n * a if length is None else float(length)
    return L * math.sqrt(k / m * 2.0 / ((n + 1) * (2 * n + 1)))


def bonded_to_base(n, i, j, base):
    """Boolean mask of the discs connected through bonds (i, j) to the ``base`` discs."""
    from scipy.sparse.csgraph import connected_components
    b = np.flatnonzero(base)
    # every base disc joined to one virtual node n: the base is one cluster
    ii = np.r_[np.asarray(i, np.int64), np.full(b.size, n)]
    jj = np.r_[np.asarray(j, np.int64), b]
    g = sp.coo_matrix((np.ones(ii.size), (ii, jj)), shape=(n + 1, n + 1))
    _, label = connected_components(g, directed=False)
    return label[:n] == label[n]


def column_speed(pos, radius, width, table, mass, inertia, base, solver="superlu"):
    """The static check of one column (SI): {speed (m/s), length (m), mass (kg per m depth),
    compliance, n_discs, n_load (discs bonded to the base), solve_s}.

    ``base``: boolean mask of the clamped discs (the driven layer)."""
    from dem import system as _sys
    t0 = time.perf_counter()
    n = pos.shape[0]
    base = np.asarray(base, bool)
    act = table.active.astype(bool)
    carry = bonded_to_base(n, table.i[act], table.j[act], base)
    K = _sys.linear_stiffness(pos, width, table)
    dof_m = np.column_stack([mass, mass, inertia]).ravel()
    keep = carry & ~base
    r = np.zeros(3 * n)
    r[1::3] = 1.0                                      # uniform vertical translation
    y_base = float(pos[base, 1].mean())
    length = float((pos[:, 1] + radius).max() - y_base)
    c, comp, m = compliance_speed(K, dof_m, r, np.repeat(keep, 3), length, solver)
    return {"speed": c, "length": length, "mass": m,
            "compliance": comp, "n_discs": int(n), "n_load": int(keep.sum()),
            "solve_s": time.perf_counter() - t0}


def column_bonds(asm, bonds_cfg):
    """The Trent bond table of an assembly under a figure's resolved bond settings."""
    from dem import system as _sys
    from dem.assembly import find_pairs
    i, j, _ = find_pairs(asm, bonds_cfg["cutoff_gap"])
    alpha = float(bonds_cfg["alpha"])
    beta = alpha * (1.0 - float(bonds_cfg["intact_fraction"]))
    return _sys.make_bonds(np.asarray(asm.pos, float), np.asarray(asm.radius, float), asm.width, i, j,
                           alpha, beta, bonds_cfg["modulus"], bonds_cfg["poisson"])


def random_column(length, width_factor, seed, radius=1e-3):
    """One deposit of the column generator: about the paper's packing density times L x W
    (W = width_factor x 47 mm), one rain (no height fit: the check measures its own L)."""
    from dem.assembly import default_width, random_assembly

    from .size.columns import column_discs
    return random_assembly(n=column_discs(length, width_factor), radius=radius, length=None,
                           width=default_width() * float(width_factor), seed=int(seed))


def column_records(bonds_by_fig: dict, rho: float, length, width_factor, seeds, *, log=print) -> list:
    """Per seed: {seed, n_discs, build_s, figures: {fig: column_speed record}}; the driven layer
    (the lowest 20 x width_factor discs, the paper's bottom row) is clamped."""
    from dem.assembly import lowest

    from .size.columns import PAPER_DRIVEN
    out = []
    for seed in seeds:
        t0 = time.perf_counter()
        asm = random_column(length, width_factor, seed)
        base = np.zeros(asm.n, bool)
        base[lowest(asm, int(round(PAPER_DRIVEN * width_factor)))] = True
        pos, rad = np.asarray(asm.pos, float), np.asarray(asm.radius, float)
        mass = rho * math.pi * rad ** 2
        build = time.perf_counter() - t0
        res = {}
        for fig, b in bonds_by_fig.items():
            tb = column_bonds(asm, b)
            res[str(fig)] = column_speed(pos, rad, asm.width, tb, mass, 0.5 * mass * rad ** 2, base)
            log(f"column {1e3 * length:.0f} mm x {width_factor:g}W seed {seed} fig {fig}: "
                f"{asm.n} discs, c = {res[str(fig)]['speed']:.1f} m/s, L = {1e3 * res[str(fig)]['length']:.1f} mm")
        out.append({"seed": int(seed), "n_discs": int(asm.n), "build_s": build, "figures": res})
    return out


CHECK_COLUMNS = ("figure", "length_m", "width_factor", "width_m", "n_discs_mean", "n_seeds",
                 "c_static_m_s", "c_static_low_m_s", "c_static_high_m_s",
                 "cell_size_m", "c_cell_m_s", "c_cell_low_m_s", "c_cell_high_m_s",
                 "static_over_cell", "static_over_cell_low", "static_over_cell_high", "meets",
                 "c_cell_same_width_m_s", "static_over_same_width", "static_over_same_width_low",
                 "static_over_same_width_high", "excess_length_m")


def _ratio_interval(a, a_lo, a_hi, b, b_lo, b_hi):
    """a / b with an interval from the two relative half-widths added in quadrature."""
    if not (np.isfinite(a) and np.isfinite(b) and b != 0 and a != 0):
        return math.nan, math.nan, math.nan
    ha, hb = 0.5 * (a_hi - a_lo) / a, 0.5 * (b_hi - b_lo) / b
    r = a / b
    h = math.hypot(ha, hb) if np.isfinite(ha) and np.isfinite(hb) else math.nan
    return r, r * (1 - h), r * (1 + h)


def check_rows(parts: list, cell_rows: list, level=0.95) -> list:
    """Rows of column_check.csv: per (figure, length, width) the static speed's seed mean and
    95 % interval, against the cell speed at l_RVE (or, not converged, at the largest size)."""
    from dem.assembly import default_width

    from study.tools.tables import mean_interval
    rows = []
    for p in sorted(parts, key=lambda p: (p["width_factor"], p["length"])):
        figs = sorted({int(f) for r in p["records"] for f in r["figures"]})
        for fig in figs:
            v = [r["figures"][str(fig)]["speed"] for r in p["records"] if str(fig) in r["figures"]]
            m, lo, hi, n = mean_interval(np.asarray(v, float), level)
            cr = [r for r in cell_rows if r["figure"] == fig]
            if cr:
                lrve = cr[0]["l_rve_m"]
                at = [r for r in cr if r["cell_size_m"] == lrve] if np.isfinite(lrve) else []
                c = at[0] if at else max(cr, key=lambda r: r["cell_size_m"])
                ratio = _ratio_interval(m, lo, hi, c["c_P_m_s"], c["c_P_low_m_s"], c["c_P_high_m_s"])
                cell = (c["cell_size_m"], c["c_P_m_s"], c["c_P_low_m_s"], c["c_P_high_m_s"])
            else:
                ratio, cell = (math.nan,) * 3, (math.nan,) * 4
            width = default_width() * p["width_factor"]
            same = [r for r in cr if abs(r["cell_size_m"] - width) < 1e-3 * width]
            if same:
                s = same[0]
                sratio = _ratio_interval(m, lo, hi, s["c_P_m_s"], s["c_P_low_m_s"], s["c_P_high_m_s"])
                same_c = s["c_P_m_s"]
            else:
                sratio, same_c = (math.nan,) * 3, math.nan
            rows.append({"figure": fig, "length_m": p["length"], "width_factor": p["width_factor"],
                         "width_m": default_width() * p["width_factor"],
                         "n_discs_mean": float(np.mean([r["n_discs"] for r in p["records"]])),
                         "n_seeds": int(n), "c_static_m_s": m, "c_static_low_m_s": lo, "c_static_high_m_s": hi,
                         "cell_size_m": cell[0], "c_cell_m_s": cell[1], "c_cell_low_m_s": cell[2],
                         "c_cell_high_m_s": cell[3], "static_over_cell": ratio[0],
                         "static_over_cell_low": ratio[1], "static_over_cell_high": ratio[2],
                         "meets": int(ratio[1] <= 1 <= ratio[2]) if np.isfinite(ratio[1]) else 0,
                         "c_cell_same_width_m_s": same_c, "static_over_same_width": sratio[0],
                         "static_over_same_width_low": sratio[1], "static_over_same_width_high": sratio[2],
                         "excess_length_m": (sratio[0] - 1) * float(np.mean(
                             [r["figures"][str(fig)]["length"] for r in p["records"] if str(fig) in r["figures"]]))})
    return rows


CHECK_LEGEND = {
    "figure": ("1", "Trent (1989) figure whose bonds the columns carry"),
    "length_m": ("m", "nominal column length (each column's own acoustic length enters its speed)"),
    "width_factor, width_m": ("1, m", "column width as a multiple of the paper's 47 mm, and in m (periodic sides)"),
    "n_discs_mean": ("1", "discs per column, seed mean"),
    "n_seeds": ("1", "columns (seeds) of this (length, width)"),
    "c_static_m_s, c_static_low_m_s, c_static_high_m_s": ("m s-1", "static check L sqrt(m / (3 r^T M K^-1 M r)), seed mean and 95 % t-interval"),
    "cell_size_m": ("m", "cell size whose material speed it is compared with: l_RVE, or the ladder's largest if not converged"),
    "c_cell_m_s, c_cell_low_m_s, c_cell_high_m_s": ("m s-1", "material P speed of those cells, mean and 95 % interval"),
    "static_over_cell, static_over_cell_low, static_over_cell_high": ("1", "ratio of the two, with an interval from both half-widths in quadrature"),
    "meets": ("1", "1 if that interval holds 1"),
    "c_cell_same_width_m_s": ("m s-1", "material P speed of the square cells whose side is the column's width (NaN: not on the ladder)"),
    "static_over_same_width, static_over_same_width_low, static_over_same_width_high": ("1", "the static speed over it, with its interval"),
    "excess_length_m": ("m", "(static_over_same_width - 1) x the mean acoustic length: the column reads as if it were this much longer than its elastic length (a boundary layer at the base gives a constant)"),
}
