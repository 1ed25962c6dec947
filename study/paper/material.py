"""The material speed of a microstructure: relaxed moduli of doubly periodic square cells.

Definition (issue 26, docs/material_speed.md). The material speed of a microstructure is the
long-wavelength P speed along the deposit axis, c_P = sqrt(C22 / rho_wave), with C the relaxed
(non-affine) Voigt stiffness of a doubly periodic cell of the column generator's packing and
rho_wave the mass of the wrapping bonded backbone per cell area. Beside it: the S speed
sqrt(C33 / rho_wave) (a shear wave along y, polarised in x) and C11 (the P modulus across the
deposit axis; deposits are anisotropic).

Cells. A deposit is rained by ``dem.assembly.random_assembly`` (the columns' generator: its
g_min, g_max, p_stick, periodic in x at the cell width) and a square window of side S is cut
from it, ``margin`` radii above the floor. The window is closed in y (the seam): pairs that
come closer across the seam than the generator's g_min are given rest gaps as the generator
draws them and the discs within ``band`` radii of the seam are moved apart
(``dem.bloch._relax_seam``, run here on the discs near the seam only, so it scales with the
cell width, not its area); of ``n_windows`` windows (y0 stepped by R/8) the one whose seam is
crossed by the number of bonds closest to the cell's median line is kept (as
``dem.bloch.deposit_cell``). :func:`seam_strain_excess` measures what the seam does to C22.

A network that does not wrap the cell in x and y has no long-wavelength modulus: its speed is
0 ("measured, floppy"); NaN means "not measured".

Ladder: square cells of sides ``sizes`` (doubling), a fixed number of seeds per size (no
stopping rule), seeds from ``first_seed`` (disjoint from the paper's 0-19). A size S_k counts
as converged when the seed mean changes by less than ``tolerance`` from S_k to 2 S_k and
the 95 % intervals of both are within +-``tolerance`` (and so for every larger doubling of
the ladder): l_RVE = the smallest such S_k.
"""
from __future__ import annotations

import math
import time

import numpy as np

from study.tools.tables import mean_interval

PAPER_SEEDS = range(0, 20)          # the paper study's calibration and validation seeds
FIGURES = (8, 10, 11, 12)
QUANTITIES = ("c_P", "c_S", "c_P_x", "C11", "C22", "C33", "C12", "rho_wave")
UNITS = {"c_P": "m s-1", "c_S": "m s-1", "c_P_x": "m s-1", "C11": "Pa", "C22": "Pa", "C33": "Pa",
         "C12": "Pa", "rho_wave": "kg m-3"}
LONG_NAMES = {
    "c_P": "material P speed along the deposit axis sqrt(C22 / rho_wave)",
    "c_S": "material S speed along the deposit axis sqrt(C33 / rho_wave)",
    "c_P_x": "P speed across the deposit axis sqrt(C11 / rho_wave)",
    "C11": "relaxed periodic stiffness C11 (sxx per exx)",
    "C22": "relaxed periodic stiffness C22 (syy per eyy)",
    "C33": "relaxed periodic stiffness C33 (sxy per 2exy), the shear modulus",
    "C12": "relaxed periodic stiffness C12 (sxx per eyy)",
    "rho_wave": "mass of the wrapping bonded backbone per cell area",
}


class MaterialConfigError(ValueError):
    """A material block value that cannot give a ladder (named field and value)."""


def check_spec(spec: dict, field="material") -> dict:
    """The ``material`` block checked: sizes doubling upwards, seeds disjoint from the paper's
    0-19, a positive tolerance; raises :class:`MaterialConfigError` naming the field."""
    sizes = [float(s) for s in spec["sizes"]]
    if not sizes or any(s <= 0 for s in sizes) or any(b <= a for a, b in zip(sizes, sizes[1:])):
        raise MaterialConfigError(f"config field {field}.sizes = {spec['sizes']!r}: must be increasing "
                                  "positive cell sides in m")
    seeds = spec["seeds"]
    counts = [int(seeds)] * len(sizes) if np.isscalar(seeds) else [int(s) for s in seeds]
    if len(counts) != len(sizes) or min(counts) < 2:
        raise MaterialConfigError(f"config field {field}.seeds = {seeds!r}: one count >= 2 for all sizes "
                                  f"or one per size ({len(sizes)})")
    first = int(spec["first_seed"])
    if first < max(PAPER_SEEDS) + 1:
        raise MaterialConfigError(f"config field {field}.first_seed = {first}: must be >= 20, disjoint "
                                  "from the paper's seeds 0-19")
    if not 0 < float(spec["tolerance"]) < 1:
        raise MaterialConfigError(f"config field {field}.tolerance = {spec['tolerance']!r}: must be in (0, 1)")
    return {**spec, "sizes": sizes, "seed_counts": counts, "first_seed": first}


def size_seeds(spec: dict, k: int) -> list:
    """The seeds of the ladder's size k: disjoint blocks of 1000 per size from first_seed."""
    return [spec["first_seed"] + 1000 * k + s for s in range(spec["seed_counts"][k])]


# --- cells -------------------------------------------------------------------------------
def _near_seam(pos, height, reach):
    return (pos[:, 1] < reach) | (pos[:, 1] >= height - reach)


def periodic_cut(asm, y0, height, rng, *, band=2.0, g_min=None, g_max=None, max_sweeps=400):
    """The window [y0, y0 + height) of the deposit ``asm`` closed periodically in y: a
    ``dem.bloch.Cell`` (width = the deposit's period), or None if the seam cannot be relaxed
    within ``band`` radii. Returns (cell, relaxed pairs)."""
    from dem import bloch
    from dem.assembly import G_MAX_R, G_MIN_R
    r0 = float(np.max(asm.radius))
    g_min = G_MIN_R * r0 if g_min is None else float(g_min)
    g_max = G_MAX_R * r0 if g_max is None else float(g_max)
    width = float(asm.width)
    pos = np.array(asm.pos)
    inside = (pos[:, 1] >= y0) & (pos[:, 1] < y0 + height)
    pos = pos[inside]
    pos[:, 1] -= y0
    rad = np.array(asm.radius)[inside]
    movable = _near_seam(pos, height, band * r0)
    # only the discs near the seam take part (band + a margin of 4 radii: the relaxation moves
    # a disc by a fraction of a radius); the rest of the cell is the generator's, untouched
    near = _near_seam(pos, height, (band + 4.0) * r0)
    idx = np.flatnonzero(near)
    try:
        sub, relaxed, _ = bloch._relax_seam(pos[idx].copy(), rad[idx], (width, height), movable[idx],
                                            g_min, g_max, rng, max_sweeps)
    except bloch._Jammed:
        return None, 0
    pos[idx] = sub
    cell = bloch.Cell(np.mod(pos, [width, height]), rad, (width, height))
    _, _, _, gap = bloch.cell_pairs(cell, g_min)
    if gap.size and gap.min() < g_min * (1 - 1e-6):   # a moved disc reached past the margin
        return None, 0                                 # pragma: no cover
    return cell, relaxed


def best_cut(asm, height, seed, *, cutoff_gap, margin=4.0, band=2.0, n_windows=17, y_start=None):
    """:func:`periodic_cut` of ``n_windows`` windows (y0 = y_start + w R/8, y_start default
    ``margin`` radii above the floor); the one whose seam is crossed by the number of bonds at
    ``cutoff_gap`` closest to the median line's is kept. A window whose seam jams within
    ``band`` radii is retried with band + 1 and band + 2 radii (a wide seam jams somewhere more
    often: at 376 mm most cuts need 3 radii). (cell, record) or (None, record)."""
    from dem import bloch
    r0 = float(np.max(asm.radius))
    y_start = margin * r0 if y_start is None else float(y_start)
    best = None
    for w in range(n_windows):
        y0 = y_start + 0.125 * w * r0
        if y0 + height > asm.y_top - margin * r0:
            break
        for b in (band, band + 1.0, band + 2.0):     # a seam that jams gets a wider band
            cell, relaxed = periodic_cut(asm, y0, height, np.random.default_rng([seed, w]), band=b)
            if cell is not None:
                break
        if cell is None:
            continue
        cross = bloch.line_crossings(cell, cutoff_gap)
        score = abs(int(cross[0]) - float(np.median(cross)))
        if best is None or score < best[0]:
            best = (score, cell, {"window_bottom_m": y0, "seam_pairs_relaxed": int(relaxed), "band_radii": b,
                                  "seam_crossings": int(cross[0]),
                                  "median_crossings": float(np.median(cross))})
    if best is None:
        return None, {"window_bottom_m": math.nan, "seam_pairs_relaxed": 0, "band_radii": math.nan, "seam_crossings": 0,
                      "median_crossings": math.nan}
    return best[1], best[2]


def deposit(width, height, seed, *, radius=1e-3, margin=4.0, n_windows=17, **generator):
    """A deposit of the column generator, periodic in x at ``width``, tall enough for windows
    of ``height`` from ``margin`` radii above the floor to ``margin`` radii below its top."""
    from dem.assembly import default_width, random_assembly
    per_area = 270 / (32e-3 * default_width())         # the paper's packing: discs per m^2
    span = height + 2 * margin * radius + n_windows * 0.125 * radius + 2 * radius
    n = int(math.ceil(per_area * width * span * 1.15)) + 20
    return random_assembly(n=n, radius=radius, length=None, width=width, seed=int(seed), **generator)


def square_cell(size, seed, *, radius=1e-3, cutoff_gap=None, **kw):
    """A square doubly periodic cell of side ``size`` (m) cut from its own deposit: (cell, record)."""
    cutoff_gap = 0.25 * radius if cutoff_gap is None else cutoff_gap
    t0 = time.perf_counter()
    asm = deposit(size, size, seed, radius=radius, **{k: v for k, v in kw.items() if k in ("margin", "n_windows")})
    cell, rec = best_cut(asm, size, seed, cutoff_gap=cutoff_gap,
                         **{k: v for k, v in kw.items() if k in ("margin", "band", "n_windows")})
    rec["deposit_discs"] = int(asm.n)
    rec["cut_time_s"] = time.perf_counter() - t0
    return cell, rec


def cell_material(cell, bonds_cfg: dict, rho: float, solver="superlu", seam=False) -> dict:
    """The relaxed moduli and speeds of one cell under a figure's bonds (SI units).

    Returns {C (3x3, Pa), C11, C22, C33, C12, rho_wave (kg/m^3), c_P, c_S, c_P_x (m/s),
    wraps (1 if the backbone wraps in x and y), n_discs, n_backbone, n_bonds, solve_s} and,
    with ``seam``, the seam's strain excess (:func:`seam_strain_excess`). Floppy (not wrapping):
    every modulus and speed 0, rho_wave NaN."""
    from dem.homogenise import relaxed_periodic_moduli

    from .dispersion import cell_case
    t0 = time.perf_counter()
    sub, sb, rec = cell_case(cell, bonds_cfg)
    out = {"n_discs": int(cell.n), "n_backbone": int(rec["n_backbone"]), "n_bonds": int(rec["n_bonds"]),
           "wraps": int(rec["wraps_x"] and rec["wraps_y"])}
    if not out["wraps"]:
        z = np.zeros((3, 3))
        out.update(C=z, C11=0.0, C22=0.0, C33=0.0, C12=0.0, rho_wave=math.nan, c_P=0.0, c_S=0.0,
                   c_P_x=0.0, solve_s=time.perf_counter() - t0)
        if seam:
            out["seam_excess"] = math.nan
        return out
    fl = {}
    C = relaxed_periodic_moduli(sub, sb, solver=solver, fluctuations=fl if seam else None)
    rho_w = float(rho) * math.pi * float((sub.radius ** 2).sum()) / sub.area
    sq = lambda x: math.sqrt(x / rho_w) if x > 0 else 0.0
    out.update(C=C, C11=float(C[0, 0]), C22=float(C[1, 1]), C33=float(C[2, 2]), C12=float(C[0, 1]),
               rho_wave=rho_w, c_P=sq(C[1, 1]), c_S=sq(C[2, 2]), c_P_x=sq(C[0, 0]),
               solve_s=time.perf_counter() - t0)
    if seam:
        out["seam_excess"] = seam_strain_excess(sub, fl["u"][:, 1], fl["eps"])
    return out


def seam_strain_excess(cell, u_eyy, eps, n_bins=16):
    """What the seam does to C22, from the relaxed eyy state of one cell.

    In a periodic cell under eyy the stress syy is the same through every horizontal line, so a
    soft (or stiff) seam shows as a jump of the mean vertical displacement across it larger
    (smaller) than across any other line. With ``n_bins`` horizontal bins, the mean total
    vertical displacement (affine eps y + fluctuation) of the discs per bin gives the strain
    between neighbouring bins; the excess of the step across the seam (between the top and
    the bottom bin) over the bulk's mean strain (first to last bin) times the step's height,
    divided by eps H, is the seam's excess share of the cell's compliance: C22 is low by about
    that fraction. Positive: a soft seam. Where the seam region is statistically like any
    other, its expectation is 0 (a mean, not a median: local strains are skewed)."""
    y = cell.pos[:, 1]
    H = cell.size[1]
    uy = u_eyy.reshape(cell.n, 3)[:, 1] + eps * y if u_eyy.size == 3 * cell.n else u_eyy + eps * y
    b = np.minimum((y / H * n_bins).astype(int), n_bins - 1)
    used = [k for k in range(n_bins) if np.any(b == k)]          # (a thin cell has empty bins)
    ybar = np.array([y[b == k].mean() for k in used])
    ubar = np.array([uy[b == k].mean() for k in used])
    bulk = (ubar[-1] - ubar[0]) / (ybar[-1] - ybar[0])             # mean strain of the bulk
    seam_gap = ybar[0] + H - ybar[-1]
    seam_strain = (ubar[0] + eps * H - ubar[-1]) / seam_gap         # across the seam (periodic)
    return float((seam_strain - bulk) * seam_gap / (eps * H))


# --- the ladder ---------------------------------------------------------------------------
def cell_records(bonds_by_fig: dict, rho: float, size: float, seeds, *, solver="superlu",
                 log=print, **cut) -> list:
    """One record per seed: {seed, cut record, {figure: cell_material}} (the cell is shared by
    the figures: the same packing under each figure's bonds)."""
    out = []
    for seed in seeds:
        cell, rec = square_cell(size, seed, **cut)
        res = {}
        for fig, b in bonds_by_fig.items():
            if cell is None:
                res[fig] = None
                continue
            m = cell_material(cell, b, rho, solver=solver, seam=True)
            m.pop("C")
            res[fig] = m
            log(f"cell {1e3 * size:.0f} mm seed {seed} fig {fig}: {cell.n} discs, c_P = {m['c_P']:.1f} m/s, "
                f"c_S = {m['c_S']:.1f} m/s, wraps {m['wraps']}, seam excess {m['seam_excess']:+.3f}")
        out.append({"seed": int(seed), "cut": rec, "figures": {str(f): v for f, v in res.items()}})
    return out


def interval(x, level=0.95):
    """(mean, low, high, n) of the finite values (Student t)."""
    return mean_interval(np.asarray(x, float), level)


def ladder_summary(sizes, values, tolerance=0.02, level=0.95) -> dict:
    """Convergence of a ladder: ``values`` a list (per size) of per-seed values.

    Returns {mean, low, high, n, half_width (relative), change (relative change of the mean
    from the previous size; NaN at the first), converged (per size: this size's and the next
    size's intervals within +-tolerance and the change to the next below tolerance, and so at
    every larger size), l_rve (the smallest converged size, NaN if none)}."""
    stats = [interval(v, level) for v in values]
    mean = np.array([s[0] for s in stats])
    low = np.array([s[1] for s in stats])
    high = np.array([s[2] for s in stats])
    n = np.array([s[3] for s in stats])
    with np.errstate(divide="ignore", invalid="ignore"):
        half = np.where(mean != 0, 0.5 * (high - low) / np.abs(mean), np.inf)
        change = np.r_[np.nan, mean[1:] / mean[:-1] - 1]
    k = len(sizes)
    ok = np.zeros(k, bool)
    for a in range(k - 1):
        ok[a] = (half[a] <= tolerance) and (half[a + 1] <= tolerance) and abs(change[a + 1]) < tolerance
    conv = np.array([ok[a:k - 1].all() and a < k - 1 for a in range(k)])
    first = np.flatnonzero(conv)
    return {"mean": mean, "low": low, "high": high, "n": n, "half_width": half, "change": change,
            "converged": conv, "l_rve": float(sizes[first[0]]) if first.size else math.nan}


def figure_bonds(figures, alpha, paper_configs=None) -> dict:
    """{figure: resolved bond settings} of the paper figures at bond half-width ``alpha``."""
    from .facts import PAPER_CONFIGS, figure_config
    from .size.cells import raw_bonds
    folder = PAPER_CONFIGS if paper_configs is None else paper_configs
    return {int(f): raw_bonds(figure_config(int(f), folder), alpha) for f in figures}


def alpha_rho(spec: dict, calibration=None, field="material"):
    """(alpha, rho, source): the block's fixed ``alpha`` and ``density`` if both are set, else the
    calibration route ``spec['calibration']`` of the calibration.json at ``calibration``."""
    from .calibration import fixed_or_route
    return fixed_or_route(spec, calibration, field, MaterialConfigError)


# --- tables --------------------------------------------------------------------------------
SPEED_COLUMNS = ("figure", "cell_size_m", "n_discs_mean", "n_seeds", "seeds_without_cell", "first_seed",
                 "c_P_m_s", "c_P_low_m_s", "c_P_high_m_s", "c_S_m_s", "c_S_low_m_s", "c_S_high_m_s",
                 "c_P_x_m_s", "C11_Pa", "C22_Pa", "C33_Pa", "C12_Pa", "rho_wave_kg_m3",
                 "wrapping_probability", "c_P_change_per_doubling", "c_P_half_width_rel",
                 "seam_excess_mean", "seam_excess_low", "seam_excess_high", "converged",
                 "l_rve_m", "status")


def _nanmean(x):
    x = np.asarray(x, float)
    return float(x[np.isfinite(x)].mean()) if np.isfinite(x).any() else math.nan


def speed_rows(parts: list, tolerance=0.02, level=0.95) -> list:
    """Rows of material_speed.csv from the per-size parts ({size, seeds, records})."""
    parts = sorted(parts, key=lambda p: p["size"])
    sizes = [p["size"] for p in parts]
    figs = sorted({int(f) for p in parts for r in p["records"] for f in r["figures"]})
    rows = []
    for fig in figs:
        per = {q: [] for q in QUANTITIES + ("seam_excess", "wraps", "n_discs")}
        for p in parts:
            recs = [r["figures"].get(str(fig)) for r in p["records"]]
            recs = [r for r in recs if r is not None]
            for q in per:
                per[q].append([r[q] for r in recs])
        lad = ladder_summary(sizes, per["c_P"], tolerance, level)
        largest = sizes[-1]
        status = (f"converged at {1e3 * lad['l_rve']:g} mm" if np.isfinite(lad["l_rve"])
                  else f"not converged at the largest size ({1e3 * largest:g} mm)")
        for k, p in enumerate(parts):
            m = {q: interval(per[q][k], level) for q in ("c_P", "c_S", "seam_excess")}
            mean = lambda q: _nanmean(per[q][k])
            rows.append({"figure": fig, "cell_size_m": p["size"], "n_discs_mean": mean("n_discs"),
                         "n_seeds": len(per["c_P"][k]), "seeds_without_cell": len(p["seeds"]) - len(per["c_P"][k]),
                         "first_seed": int(min(p["seeds"])),
                         "c_P_m_s": m["c_P"][0], "c_P_low_m_s": m["c_P"][1], "c_P_high_m_s": m["c_P"][2],
                         "c_S_m_s": m["c_S"][0], "c_S_low_m_s": m["c_S"][1], "c_S_high_m_s": m["c_S"][2],
                         "c_P_x_m_s": mean("c_P_x"), "C11_Pa": mean("C11"), "C22_Pa": mean("C22"),
                         "C33_Pa": mean("C33"), "C12_Pa": mean("C12"), "rho_wave_kg_m3": mean("rho_wave"),
                         "wrapping_probability": mean("wraps"),
                         "c_P_change_per_doubling": float(lad["change"][k]),
                         "c_P_half_width_rel": float(lad["half_width"][k]),
                         "seam_excess_mean": m["seam_excess"][0], "seam_excess_low": m["seam_excess"][1],
                         "seam_excess_high": m["seam_excess"][2],
                         "converged": int(lad["converged"][k]), "l_rve_m": lad["l_rve"], "status": status})
    return rows


SPEED_LEGEND = {
    "figure": ("1", "Trent (1989) figure whose bonds (cut-off, E, intact fraction) the cells carry"),
    "cell_size_m": ("m", "side S of the square doubly periodic cell"),
    "n_discs_mean": ("1", "discs per cell, seed mean"),
    "n_seeds": ("1", "cells (seeds) at this size that could be cut"),
    "seeds_without_cell": ("1", "seeds whose deposit gave no cell (every window's seam jammed): not in the mean"),
    "first_seed": ("1", "first seed of this size (seeds are disjoint from the paper's 0-19)"),
    "c_P_m_s": ("m s-1", "material P speed sqrt(C22 / rho_wave), seed mean (floppy cells count as 0)"),
    "c_P_low_m_s / c_P_high_m_s": ("m s-1", "its 95 % Student-t interval"),
    "c_S_m_s, c_S_low_m_s, c_S_high_m_s": ("m s-1", "S speed sqrt(C33 / rho_wave), seed mean and 95 % interval"),
    "c_P_x_m_s": ("m s-1", "P speed across the deposit axis sqrt(C11 / rho_wave), seed mean"),
    "C11_Pa, C22_Pa, C33_Pa, C12_Pa": ("Pa", "relaxed periodic Voigt stiffness (per unit depth, plane strain), seed means"),
    "rho_wave_kg_m3": ("kg m-3", "mass of the wrapping backbone per cell area, seed mean"),
    "wrapping_probability": ("1", "share of the cells whose bonded backbone wraps in x and y"),
    "c_P_change_per_doubling": ("1", "relative change of the c_P mean from the previous (half) size"),
    "c_P_half_width_rel": ("1", "half-width of the c_P interval over the mean"),
    "seam_excess_mean, seam_excess_low, seam_excess_high": ("1", "seam's share of the cell's eyy compliance (C22 low by about it), mean and 95 % interval"),
    "converged": ("1", "1 if this size and every doubling above it meet the rule (change < tolerance, intervals within +-tolerance)"),
    "l_rve_m": ("m", "the smallest converged size (NaN: not converged on this ladder)"),
    "status": ("", "converged at l_RVE, or not converged at the largest size"),
}


def markdown_table(rows, columns, legend, title, note="", fmt=None) -> str:
    """A Markdown table with a title, a note and a column legend."""
    fmt = fmt or {}

    def cell(k, v):
        if isinstance(v, str):
            return v
        if v is None or (isinstance(v, float) and not np.isfinite(v)):
            return "NaN"
        f = fmt.get(k)
        if f:
            return format(v, f)
        if isinstance(v, (int, np.integer)):
            return str(v)
        return f"{v:.4g}"
    out = [f"# {title}", ""]
    if note:
        out += [note, ""]
    out += ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    out += ["| " + " | ".join(cell(k, r[k]) for k in columns) + " |" for r in rows]
    out += ["", "Columns:", ""]
    out += [f"- `{k}` ({u or 'text'}): {d}" for k, (u, d) in legend.items()]
    return "\n".join(out) + "\n"


def write_csv(rows, columns, path, title=None, legend=None, notes=()):
    """The rows as CSV, values as Python prints them (full precision), after ``#`` comment
    lines with the title, the legend {column: (unit, meaning)} and notes (study.tools.tables.read_rows
    reads it back; pandas ``comment="#"``)."""
    import csv

    from study.tools.tables import _comment_lines
    leg = {k: f"{d} ({u or 'text'})" for k, (u, d) in (legend or {}).items()}
    with open(path, "w", newline="") as fh:
        for line in _comment_lines(title, leg, notes):
            fh.write("# " + " ".join(str(line).split()) + "\n")
        w = csv.DictWriter(fh, fieldnames=list(columns))
        w.writeheader()
        for r in rows:
            w.writerow({k: r[k] for k in columns})


def speed_dataset(parts: list, spec: dict):
    """Per-seed cell values of the ladder as a Dataset (figure x cell_size x sample; SI units)."""
    import xarray as xr

    from common import provenance
    parts = sorted(parts, key=lambda p: p["size"])
    figs = sorted({int(f) for p in parts for r in p["records"] for f in r["figures"]})
    ns = max(len(p["records"]) for p in parts)
    names = QUANTITIES + ("seam_excess", "wraps", "n_discs", "n_backbone")
    arr = {q: np.full((len(figs), len(parts), ns), np.nan) for q in names}
    seed = np.full((len(parts), ns), -1, np.int64)
    for k, p in enumerate(parts):
        for s, r in enumerate(p["records"]):
            seed[k, s] = r["seed"]
            for a, f in enumerate(figs):
                v = r["figures"].get(str(f))
                if v is not None:
                    for q in names:
                        arr[q][a, k, s] = v[q]
    units = {**UNITS, "seam_excess": "1", "wraps": "1", "n_discs": "1", "n_backbone": "1"}
    long = {**LONG_NAMES, "seam_excess": "seam's share of the cell's eyy compliance (study.paper.material.seam_strain_excess)",
            "wraps": "1 if the bonded backbone wraps the cell in x and y (else floppy: moduli 0)",
            "n_discs": "discs in the cell", "n_backbone": "discs in the wrapping bonded cluster"}
    dims = ("figure", "cell_size", "sample")
    ds = xr.Dataset({q: (dims, arr[q], {"units": units[q], "long_name": long[q]}) for q in names})
    ds["seed"] = (("cell_size", "sample"), seed, {"units": "1", "long_name": "cell seed (-1: none)"})
    ds = ds.assign_coords(
        figure=("figure", figs, {"units": "1", "long_name": "Trent (1989) figure"}),
        cell_size=("cell_size", [p["size"] for p in parts], {"units": "m", "long_name": "side of the square periodic cell"}),
        sample=("sample", np.arange(ns), {"units": "1", "long_name": "cell sample index"}))
    ds.attrs.update(provenance.attrs({"material": spec}, method="relaxed moduli of doubly periodic square cells"))
    p0 = parts[0]
    ds.attrs.update(alpha=p0["alpha"], density=p0["density"], alpha_density_source=p0["alpha_density_source"])
    return ds


# --- the seam check: a cell twice as tall, cut from the same deposit --------------------------
def seam_pair_records(bonds_by_fig: dict, rho: float, size: float, seeds, *, solver="superlu",
                      radius=1e-3, log=print) -> list:
    """Per seed, one deposit of width ``size`` and two cells cut from it, of height ``size`` and
    2 ``size`` (both from ``margin`` radii above the floor, so the short one is the lower half of
    the tall one's region): the tall cell has half the seams per height. Per figure the two
    c_P, their ratio short / tall and both seam excesses; a seam that biased the moduli would
    make the ratio differ from 1 by about the short cell's seam share."""
    out = []
    for seed in seeds:
        asm = deposit(size, 2 * size, seed, radius=radius)
        cells = {h: best_cut(asm, h * size, seed, cutoff_gap=0.25 * radius)[0] for h in (1, 2)}
        res = {}
        for fig, b in bonds_by_fig.items():
            if cells[1] is None or cells[2] is None:
                res[str(fig)] = None
                continue
            m1 = cell_material(cells[1], b, rho, solver=solver, seam=True)
            m2 = cell_material(cells[2], b, rho, solver=solver, seam=True)
            ratio = m1["c_P"] / m2["c_P"] if m2["c_P"] > 0 else math.nan
            res[str(fig)] = {"c_P_short": m1["c_P"], "c_P_tall": m2["c_P"], "ratio": ratio,
                             "seam_excess_short": m1["seam_excess"], "seam_excess_tall": m2["seam_excess"]}
            log(f"seam pair {1e3 * size:g} mm seed {seed} fig {fig}: c_P {m1['c_P']:.0f} (S x S) / "
                f"{m2['c_P']:.0f} (S x 2S) = {ratio:.4f}")
        out.append({"seed": int(seed), "figures": res})
    return out


SEAM_COLUMNS = ("figure", "cell_size_m", "n_seeds", "c_P_short_m_s", "c_P_tall_m_s", "ratio",
                "ratio_low", "ratio_high", "seam_excess_short", "seam_excess_tall", "agrees")
SEAM_LEGEND = {
    "figure": ("1", "Trent (1989) figure"),
    "cell_size_m": ("m", "width S of both cells; the short cell is S x S, the tall one S x 2S"),
    "n_seeds": ("1", "deposits (seeds) with both cells"),
    "c_P_short_m_s, c_P_tall_m_s": ("m s-1", "seed means of sqrt(C22 / rho_wave) of the two cells"),
    "ratio, ratio_low, ratio_high": ("1", "seed mean of the paired ratio short / tall and its 95 % t-interval"),
    "seam_excess_short, _tall": ("1", "seed means of the seam's compliance share in each cell"),
    "agrees": ("1", "1 if the ratio's interval holds 1"),
}


def seam_rows(part: dict, level=0.95) -> list:
    """Rows of the seam check from one :func:`seam_pair_records` part ({size, records})."""
    rows = []
    figs = sorted({int(f) for r in part["records"] for f in r["figures"]})
    for fig in figs:
        recs = [r["figures"][str(fig)] for r in part["records"] if r["figures"].get(str(fig))]
        m, lo, hi, n = interval([r["ratio"] for r in recs], level)
        rows.append({"figure": fig, "cell_size_m": part["size"], "n_seeds": int(n),
                     "c_P_short_m_s": _nanmean([r["c_P_short"] for r in recs]),
                     "c_P_tall_m_s": _nanmean([r["c_P_tall"] for r in recs]),
                     "ratio": m, "ratio_low": lo, "ratio_high": hi,
                     "seam_excess_short": _nanmean([r["seam_excess_short"] for r in recs]),
                     "seam_excess_tall": _nanmean([r["seam_excess_tall"] for r in recs]),
                     "agrees": int(lo <= 1 <= hi) if np.isfinite(lo) else 0})
    return rows
