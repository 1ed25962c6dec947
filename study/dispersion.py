"""Dispersion of the paper's microstructures: Bloch analysis of doubly periodic cells.

For each figure (its bonds: cut-off, modulus, intact fraction, alpha) and seed, a periodic
cell of the column generator's packing (``dem.bloch.deposit_cell``, same width, 32 mm tall)
gives the P and S branches along the sample axis (y) and across it (x): the mode a plane
wave excites (``dem.bloch.plane_wave_branch``), its phase and group velocity, and the
k -> 0 limit beside the Christoffel speeds of the relaxed periodic moduli (the oracle).
The column's fundamental (wavelength 4 L) is marked. See docs/dispersion.md.
"""
from __future__ import annotations

import math

import numpy as np
import xarray as xr

from common import provenance

BRANCHES = ("P", "S")
DIRECTIONS = {"y": (0.0, 1.0), "x": (1.0, 0.0)}


def wavenumbers(length=32e-3, n=10):
    """k from 1/20 of the column's fundamental 2 pi / (4 L) to 8 times it (wavelength L/2),
    geometric, with the fundamental and its third harmonic among them (rad/m). Shorter waves
    no longer travel as one mode in these packings (the plane-wave weight falls below ~0.2)."""
    k0 = 2 * math.pi / (4 * length)
    k = np.geomspace(0.05 * k0, 8 * k0, n)
    return np.unique(np.r_[k, k0, 3 * k0])


def cell_case(cell, bonds_cfg: dict):
    """(subcell, bonds, record) for a figure's bond settings on a cell: the wrapping backbone."""
    from dem import bloch
    b = bloch.cell_bonds(cell, bonds_cfg["cutoff_gap"], bonds_cfg["alpha"],
                         bonds_cfg["intact_fraction"], bonds_cfg["modulus"], bonds_cfg["poisson"])
    keep, wx, wy = bloch.backbone(cell, b)
    sub, sb = bloch.subcell(cell, b, keep)
    return sub, sb, {"n_bonds": int(b.i.size), "n_backbone": int(keep.size), "wraps_x": wx,
                     "wraps_y": wy}


def dispersion_dataset(figs: dict, seeds, k=None, cells=None, log=print) -> xr.Dataset:
    """figure x seed x direction x branch x k dispersion of resolved run configs ``figs``
    ({figure number: cfg}; alpha, density and bonds are read from each cfg)."""
    from dem import bloch
    seeds = [int(s) for s in seeds]
    fig_ids = sorted(figs)
    k = wavenumbers() if k is None else np.asarray(k, float)
    shape = (len(fig_ids), len(seeds), len(DIRECTIONS), len(BRANCHES), k.size)
    omega, group, weight = (np.full(shape, np.nan) for _ in range(3))
    s2 = shape[:3] + (len(BRANCHES),)
    c0, christ = np.full(s2, np.nan), np.full(s2, np.nan)
    C = np.full(shape[:2] + (3, 3), np.nan)
    rho_w = np.full(shape[:2], np.nan)
    n_disc, n_bond, n_back, seam = (np.zeros(shape[:2], int) for _ in range(4))
    median = np.zeros(shape[:2])
    cells = {} if cells is None else cells
    for js, seed in enumerate(seeds):
        raw = figs[fig_ids[0]]["assembly"]["random"]
        if seed not in cells:
            cells[seed] = bloch.deposit_cell(height=raw.get("length", 32e-3),
                                             radius=raw.get("radius", 1e-3), seed=seed)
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
            Cm = bloch.periodic_moduli(sub, sb)
            C[jf, js] = Cm
            rho_w[jf, js] = rho * math.pi * float((sub.radius ** 2).sum()) / sub.area
            k_small = 1e-4 * 2 * math.pi / min(sub.size)
            for jd, (dname, dvec) in enumerate(DIRECTIONS.items()):
                cp, cs = bloch.acoustic_speeds(sub, sb, rho, dvec, k_small)
                c0[jf, js, jd] = (cp, cs)
                christ[jf, js, jd] = bloch.christoffel_speeds(Cm, rho_w[jf, js], dvec)
                for jb, br in enumerate(BRANCHES):
                    res = bloch.plane_wave_branch(sub, sb, rho, dvec, k, polarisation=br,
                                                  max_speed=2.0 * c0[jf, js, jd, jb])
                    omega[jf, js, jd, jb], group[jf, js, jd, jb] = res["omega"], res["group"]
                    weight[jf, js, jd, jb] = res["weight"]
            log(f"fig {fig} seed {seed}: c_P(y) = {c0[jf, js, 0, 0]:.0f} m/s, "
                f"Christoffel {christ[jf, js, 0, 0]:.0f} m/s")
    dims = ("figure", "seed", "direction", "branch", "k")
    var = lambda d, x, u, ln: (d, x, {"units": u, "long_name": ln})
    ds = xr.Dataset({
        "omega": var(dims, omega, "rad s-1", "angular frequency of the mode a plane wave excites most"),
        "phase_velocity": var(dims, omega / k, "m s-1", "phase velocity omega / k"),
        "group_velocity": var(dims, group, "m s-1", "group velocity d omega / d k (Hellmann-Feynman)"),
        "plane_wave_weight": var(dims, weight, "1", "share of the plane wave carried by that mode"),
        "speed_k0": var(dims[:4], c0, "m s-1", "acoustic phase speed at k -> 0 (Bloch)"),
        "speed_christoffel": var(dims[:4], christ, "m s-1",
                                 "Christoffel speed of the relaxed periodic moduli (oracle for speed_k0)"),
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
    ds.attrs["fundamental_k"] = 2 * math.pi / (4 * 32e-3)
    return ds
