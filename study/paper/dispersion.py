"""Dispersion of the paper's microstructures: Bloch analysis of doubly periodic cells.

For each figure (its bonds: cut-off, modulus, intact fraction, alpha) and seed, a periodic
cell of the column generator's packing (``dem.bloch.deposit_cell``, same width, 32 mm tall)
gives the P and S branches along the sample axis (y) and across it (x): the mode a plane
wave excites (``dem.bloch.plane_wave_branches``), its phase and group velocity, and the
k -> 0 limit beside the Christoffel speeds of the relaxed periodic moduli (the oracle,
recorded per case in ``oracle_rel_error``). The column's fundamental (wavelength 4 L) is
marked. Linear bonds only: contacts and damping do not enter. See docs/dispersion.md.
"""
from __future__ import annotations

import json
import math

import numpy as np
import xarray as xr

from common import provenance

BRANCHES = ("P", "S")
DIRECTIONS = {"y": (0.0, 1.0), "x": (1.0, 0.0)}
ORACLE_TOL = 0.005          # |speed_k0 / speed_christoffel - 1| allowed (issue 9, section 1)


def fundamental_k(length) -> float:
    """Wavenumber of the fixed-free column's fundamental, 2 pi / (4 L) (rad/m)."""
    return 2 * math.pi / (4 * float(length))


def wavenumbers(length=32e-3, n=6):
    """k from 1/4 of the column's fundamental 2 pi / (4 L) to 8 times it (wavelength L/2),
    geometric, with the fundamental and its third harmonic among them (rad/m). Shorter waves
    no longer travel as one mode in these packings (the plane-wave weight falls below ~0.2);
    longer ones travel at the k -> 0 speed (``speed_k0``, computed apart)."""
    k0 = fundamental_k(length)
    k = np.sort(np.r_[np.geomspace(0.25 * k0, 8 * k0, n), k0, 3 * k0])
    return k[np.r_[True, np.diff(k) > 1e-9 * k[1:]]]        # k0 may be on the grid already


def cell_case(cell, bonds_cfg: dict):
    """(subcell, bonds, record) for a figure's bond settings on a cell: the wrapping backbone."""
    from dem import bloch
    b = bloch.cell_bonds(cell, bonds_cfg["cutoff_gap"], bonds_cfg["alpha"],
                         bonds_cfg["intact_fraction"], bonds_cfg["modulus"], bonds_cfg["poisson"])
    keep, wx, wy = bloch.backbone(cell, b)
    sub, sb = bloch.subcell(cell, b, keep)
    return sub, sb, {"n_bonds": int(b.i.size), "n_backbone": int(keep.size), "wraps_x": wx,
                     "wraps_y": wy, "bonds": b}


# --- the periodic cell of a seed, as a file (made once, used by the dispersion and EMT rules) ---
def make_cell(raw_assembly: dict, seed: int):
    """``dem.bloch.deposit_cell`` with the paper's generator settings (``assembly.random``)."""
    from dem import bloch
    kw = {k: raw_assembly[k] for k in ("width", "g_min", "g_max") if raw_assembly.get(k) is not None}
    return bloch.deposit_cell(height=raw_assembly.get("length", 32e-3),
                              radius=raw_assembly.get("radius", 1e-3), seed=int(seed), **kw)


def cell_dataset(cell, info: dict, seed: int, source: dict) -> xr.Dataset:
    """A periodic cell as a Dataset (disc centres and radii; cell size and the cut's record)."""
    var = lambda x, ln: (("disc",), np.asarray(x, float), {"units": "m", "long_name": ln})
    ds = xr.Dataset({"x": var(cell.pos[:, 0], "disc centre x"), "y": var(cell.pos[:, 1], "disc centre y"),
                     "radius": var(cell.radius, "disc radius")},
                    coords={"disc": ("disc", np.arange(cell.n), {"units": "1", "long_name": "disc index"})})
    ds.attrs.update(provenance.attrs(source, method="dem.bloch.deposit_cell"))
    ds.attrs.update(seed=int(seed), size_x_m=float(cell.size[0]), size_y_m=float(cell.size[1]),
                    cut_json=json.dumps(info))
    return ds


def cell_from_dataset(ds):
    """(Cell, info) back from :func:`cell_dataset`."""
    from dem import bloch
    pos = np.column_stack([ds["x"].values, ds["y"].values])
    cell = bloch.Cell(pos, ds["radius"].values.copy(), (float(ds.attrs["size_x_m"]), float(ds.attrs["size_y_m"])))
    return cell, json.loads(ds.attrs["cut_json"])


# --- the dispersion dataset ---------------------------------------------------------------
def _one_case(sub, sb, rho, k):
    """speed_k0, Christoffel speeds (direction x branch), C, rho_wave and the branches."""
    from dem import bloch
    from dem.bloch import _element_matrices
    Cm = bloch.periodic_moduli(sub, sb)
    rho_w = rho * math.pi * float((sub.radius ** 2).sum()) / sub.area
    k_small = 1e-4 * 2 * math.pi / min(sub.size)
    Ke = _element_matrices(sub, sb)[0]
    c0 = np.full((len(DIRECTIONS), len(BRANCHES)), np.nan)
    christ = np.full_like(c0, np.nan)
    br = {}
    for jd, dvec in enumerate(DIRECTIONS.values()):
        c0[jd] = bloch.acoustic_speeds(sub, sb, rho, dvec, k_small)
        christ[jd] = bloch.christoffel_speeds(Cm, rho_w, dvec)
        # one eigen-decomposition per k for both polarisations; modes faster than twice the
        # P speed carry nothing of a plane wave that travels at or below it
        br[jd] = bloch.plane_wave_branches(sub, sb, rho, dvec, k, BRANCHES, max_speed=2.0 * c0[jd, 0], Ke=Ke)
    return Cm, rho_w, c0, christ, br


def dispersion_dataset(figs: dict, seeds, k=None, cells=None, log=print) -> xr.Dataset:
    """figure x seed x direction x branch x k dispersion of the run configs ``figs``
    ({figure number: cfg}; alpha, density and bonds are read from each cfg). ``cells``:
    {seed: (Cell, info)} made beforehand (else made here from the first figure's assembly)."""
    seeds = [int(s) for s in seeds]
    fig_ids = sorted(figs)
    lengths = [float(figs[f]["assembly"]["random"].get("length", 32e-3)) for f in fig_ids]
    k = wavenumbers(lengths[0]) if k is None else np.asarray(k, float)
    shape = (len(fig_ids), len(seeds), len(DIRECTIONS), len(BRANCHES), k.size)
    omega, group, weight = (np.full(shape, np.nan) for _ in range(3))
    c0, christ = np.full(shape[:4], np.nan), np.full(shape[:4], np.nan)
    C = np.full(shape[:2] + (3, 3), np.nan)
    rho_w = np.full(shape[:2], np.nan)
    n_disc, n_bond, n_back, seam = (np.zeros(shape[:2], int) for _ in range(4))
    median = np.zeros(shape[:2])
    cells = {} if cells is None else cells
    for js, seed in enumerate(seeds):
        if seed not in cells:
            cells[seed] = make_cell(figs[fig_ids[0]]["assembly"]["random"], seed)
        cell, info = cells[seed]
        for jf, fig in enumerate(fig_ids):
            cfg = figs[fig]
            rho = float(cfg["material"]["density"])
            sub, sb, rec = cell_case(cell, cfg["bonds"])
            n_disc[jf, js], n_bond[jf, js], n_back[jf, js] = cell.n, rec["n_bonds"], rec["n_backbone"]
            seam[jf, js], median[jf, js] = info["seam_crossings"], info["median_crossings"]
            if not (rec["wraps_x"] and rec["wraps_y"]):
                log(f"fig {fig} seed {seed}: the bonded network does not wrap the cell; NaN")
                continue
            C[jf, js], rho_w[jf, js], c0[jf, js], christ[jf, js], br = _one_case(sub, sb, rho, k)
            for jd in range(len(DIRECTIONS)):
                for jb, b in enumerate(BRANCHES):
                    res = br[jd][b]
                    omega[jf, js, jd, jb], group[jf, js, jd, jb] = res["omega"], res["group"]
                    weight[jf, js, jd, jb] = res["weight"]
            err = c0[jf, js] / christ[jf, js] - 1
            log(f"fig {fig} seed {seed}: c_P(y) = {c0[jf, js, 0, 0]:.0f} m/s, Christoffel "
                f"{christ[jf, js, 0, 0]:.0f} m/s; largest oracle error {np.abs(err).max():.2e}")
    rel = c0 / christ - 1
    dims = ("figure", "seed", "direction", "branch", "k")
    var = lambda d, x, u, ln: (d, x, {"units": u, "long_name": ln})
    worst = np.nanmax(np.abs(rel), axis=(1, 2, 3)) if np.isfinite(rel).any() else np.full(len(fig_ids), np.nan)
    ds = xr.Dataset({
        "omega": var(dims, omega, "rad s-1", "angular frequency of the mode a plane wave excites most"),
        "phase_velocity": var(dims, omega / k, "m s-1", "phase velocity omega / k"),
        "group_velocity": var(dims, group, "m s-1", "group velocity d omega / d k (Hellmann-Feynman)"),
        "plane_wave_weight": var(dims, weight, "1", "share of the plane wave carried by that mode"),
        "speed_k0": var(dims[:4], c0, "m s-1", "acoustic phase speed at k -> 0 (Bloch)"),
        "speed_christoffel": var(dims[:4], christ, "m s-1",
                                 "Christoffel speed of the relaxed periodic moduli (oracle for speed_k0)"),
        "oracle_rel_error": var(dims[:4], rel, "1", "speed_k0 / speed_christoffel - 1"),
        "oracle_max_abs_rel_error": var(("figure",), worst, "1",
                                        "largest |speed_k0 / speed_christoffel - 1| over seeds, directions, branches"),
        "oracle_pass": var(("figure",), (worst <= ORACLE_TOL).astype(np.int8), "1",
                           f"1 if every |speed_k0 / speed_christoffel - 1| <= {ORACLE_TOL}"),
        "fundamental_k": var(("figure",), np.array([fundamental_k(L) for L in lengths]), "rad m-1",
                             "the column's fundamental 2 pi / (4 L)"),
        "C": var(("figure", "seed", "voigt_row", "voigt_col"), C, "Pa",
                 "relaxed periodic Voigt stiffness [sxx, syy, sxy] = C [exx, eyy, 2exy]"),
        "rho_wave": var(("figure", "seed"), rho_w, "kg m-3", "mass of the wrapping backbone per cell area"),
        "n_discs": var(("figure", "seed"), n_disc, "1", "discs in the periodic cell"),
        "n_bonds": var(("figure", "seed"), n_bond, "1", "bonds in the periodic cell"),
        "n_backbone": var(("figure", "seed"), n_back, "1", "discs in the wrapping bonded cluster"),
        "seam_crossings": var(("figure", "seed"), seam, "1", "R/4-bonds crossing the cell's seam"),
        "median_crossings": var(("figure", "seed"), median, "1",
                                "median R/4-bonds crossing a horizontal line of the cell"),
    }, coords={
        "figure": ("figure", fig_ids, {"units": "1", "long_name": "Trent (1989) figure"}),
        "seed": ("seed", seeds, {"units": "1", "long_name": "assembly seed"}),
        "direction": ("direction", list(DIRECTIONS), {"units": "1", "long_name": "wave direction (y: sample axis)"}),
        "branch": ("branch", list(BRANCHES), {"units": "1", "long_name": "polarisation"}),
        "k": ("k", k, {"units": "rad m-1", "long_name": "wavenumber"}),
        "voigt_row": ("voigt_row", ["xx", "yy", "xy"], {"units": "1", "long_name": "stress component"}),
        "voigt_col": ("voigt_col", ["xx", "yy", "2xy"], {"units": "1", "long_name": "strain component"}),
    })
    ds.attrs.update(provenance.attrs({str(f): figs[f] for f in fig_ids},
                                     method="Bloch analysis of doubly periodic deposit cells (dem.bloch)"))
    ds.attrs["fundamental_k"] = fundamental_k(lengths[0])
    ds.attrs["oracle_tolerance"] = ORACLE_TOL
    return ds


def combine(parts) -> xr.Dataset:
    """Per-seed datasets (same figures and k) into one, seeds in order; the oracle summary
    is recomputed over all seeds."""
    parts = sorted(parts, key=lambda d: int(d["seed"].values[0]))
    per_seed = [v for v in parts[0].data_vars if "seed" in parts[0][v].dims]
    ds = xr.concat([p[per_seed] for p in parts], dim="seed", combine_attrs="override")
    for v in parts[0].data_vars:
        if v not in per_seed:
            ds[v] = parts[0][v]
    rel = ds["oracle_rel_error"].values
    worst = np.nanmax(np.abs(rel), axis=(1, 2, 3))
    ds["oracle_max_abs_rel_error"].values = worst
    ds["oracle_pass"].values = (worst <= ORACLE_TOL).astype(np.int8)
    ds.attrs.update(parts[0].attrs)
    ds.attrs["seeds"] = json.dumps([int(s) for s in ds["seed"].values])
    return ds
