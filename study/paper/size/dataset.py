"""The size study's dataset (figure x length x width x estimator x seed, and the periodic
cells), its summary rows (size_convergence.csv) and the c(L) = c_inf + a / L extrapolations."""
from __future__ import annotations

import math

import numpy as np

from study.tools.stats import fit_inverse_length
from study.tools.tables import mean_interval

COLUMN_ESTIMATORS = ("line_modes", "modal", "tof_threshold", "tof_xcorr")
CELL_ESTIMATOR = "c_inf_cell"
CSV_COLUMNS = ("figure", "length_m", "width_m", "n_seeds", "estimator", "mean_m_s",
               "ci_low_m_s", "ci_high_m_s")
COLUMN_DIAGNOSTICS = {
    "line_runner_up_ratio": ("1", "line_modes: amplitude of the second strongest line over the strongest"),
    "modal_dominant": ("m s-1", "4 L f of the mode of largest effective mass"),
    "span": ("m", "sample span L used in c = 4 L f"),
    "n_discs": ("1", "discs in the column"),
    "build_time": ("s", "wall time: assembly and model build"),
    "modes_time": ("s", "wall time: modal analysis (line and band mean)"),
    "tof_run_time": ("s", "wall time: the time-of-flight run (0: not run)"),
}


def study_dataset(columns, cells, spec, alpha, rho, provenance_cfg):
    """Per-seed values of the column and cell studies as one Dataset (SI units)."""
    import xarray as xr

    from common import provenance
    from dem.assembly import default_width
    figs = sorted({r["figure"] for r in columns} | {r["figure"] for r in cells})
    Ls = sorted({r["length"] for r in columns})
    wfs = sorted({r["width_factor"] for r in columns})
    Hs = sorted({r["height"] for r in cells})
    cwf = sorted({r["width_factor"] for r in cells})
    ns = max([len(r["seeds"]) for r in columns] + [1])
    nc = max([len(r["seeds"]) for r in cells] + [1])
    shp = (len(figs), len(Ls), len(wfs))
    speed = np.full(shp + (len(COLUMN_ESTIMATORS), ns), np.nan)
    seed = np.full(shp + (ns,), -1)
    diag = {k: np.full(shp + (ns,), np.nan) for k in COLUMN_DIAGNOSTICS}
    reached = np.zeros(shp, bool)
    skipped = np.zeros(shp, int)
    wall = np.full(shp, np.nan)
    for r in columns:
        ix = (figs.index(r["figure"]), Ls.index(r["length"]), wfs.index(r["width_factor"]))
        n = len(r["seeds"])
        seed[ix][:n] = r["seeds"]
        for e, name in enumerate(COLUMN_ESTIMATORS):
            speed[ix + (e,)][:n] = r["values"][name]
        for k in diag:
            diag[k][ix][:n] = r["values"][k]
        reached[ix], wall[ix] = r["reached"], r["wall"]
        skipped[ix] = len(r.get("skipped", []))
    cshp = (len(figs), len(Hs), len(cwf))
    cspeed = np.full(cshp + (nc,), np.nan)
    cseed = np.full(cshp + (nc,), -1)
    creached = np.zeros(cshp, bool)
    cwall = np.full(cshp, np.nan)
    for r in cells:
        ix = (figs.index(r["figure"]), Hs.index(r["height"]), cwf.index(r["width_factor"]))
        n = len(r["seeds"])
        cseed[ix][:n] = r["seeds"]
        cspeed[ix][:n] = r["values"][CELL_ESTIMATOR]
        creached[ix], cwall[ix] = r["reached"], r["wall"]
    col = ("figure", "length", "width_factor")
    cel = ("figure", "cell_height", "cell_width_factor")
    var = lambda d, x, u, ln: (d, x, {"units": u, "long_name": ln})
    data = {
        "speed": var(col + ("estimator", "sample"), speed, "m s-1", "column wave speed per seed"),
        "seed": var(col + ("sample",), seed, "1", "assembly seed of the sample (-1: not drawn)"),
        "target_reached": var(col, reached.astype(np.int8), "1",
                              "1 if every stop_on estimator reached the +-target interval"),
        "wall_time": var(col, wall, "s", "wall time of the (length, width) column study"),
        "seeds_skipped": var(col, skipped, "1", "seeds without a sample: the generator's height fit "
                             "found no deposit of the column's length (dem.assembly.HeightFitError)"),
        "cell_speed": var(cel + ("cell_sample",), cspeed, "m s-1",
                          "c_inf = sqrt(C22 / rho_wave) of a periodic deposit cell"),
        "cell_seed": var(cel + ("cell_sample",), cseed, "1", "seed of the cell (-1: not drawn)"),
        "cell_target_reached": var(cel, creached.astype(np.int8), "1",
                                   "1 if c_inf reached the +-target interval"),
        "cell_wall_time": var(cel, cwall, "s", "wall time of the cell study"),
    }
    for k, (u, ln) in COLUMN_DIAGNOSTICS.items():
        data[k] = var(col + ("sample",), diag[k], u, ln)
    w0 = default_width()
    ds = xr.Dataset(data, coords={
        "figure": ("figure", figs, {"units": "1", "long_name": "Trent (1989) figure"}),
        "length": ("length", Ls, {"units": "m", "long_name": "column length L (generator target)"}),
        "width_factor": ("width_factor", wfs, {"units": "1", "long_name": "width / paper width"}),
        "width": ("width_factor", [w0 * w for w in wfs], {"units": "m", "long_name": "column width"}),
        "estimator": ("estimator", list(COLUMN_ESTIMATORS), {"units": "1", "long_name": "estimator"}),
        "sample": ("sample", np.arange(ns), {"units": "1", "long_name": "sample index"}),
        "cell_height": ("cell_height", Hs, {"units": "m", "long_name": "periodic cell height"}),
        "cell_width_factor": ("cell_width_factor", cwf,
                              {"units": "1", "long_name": "cell width / paper width"}),
        "cell_width": ("cell_width_factor", [w0 * w for w in cwf],
                       {"units": "m", "long_name": "periodic cell width"}),
        "cell_sample": ("cell_sample", np.arange(nc), {"units": "1", "long_name": "cell sample index"}),
    })
    ds.attrs.update(provenance.attrs(provenance_cfg, method="size convergence (study.paper.size)",
                                     alpha=float(alpha), density=float(rho),
                                     target=float(spec["target"])))
    return ds


def summary_rows(ds, level=0.95):
    """size_convergence.csv rows: every (figure, length, width, estimator) seed mean with
    its t-interval, and the periodic cells' c_inf (estimator ``c_inf_cell``, length = cell
    height)."""
    rows = []
    for f in ds["figure"].values:
        for wf in ds["width_factor"].values:
            w = float(ds["width"].sel(width_factor=wf))
            for L in ds["length"].values:
                for e in ds["estimator"].values:
                    x = ds["speed"].sel(figure=f, length=L, width_factor=wf, estimator=e).values
                    m, lo, hi, n = mean_interval(x, level)
                    if n:
                        rows.append({"figure": int(f), "length_m": float(L), "width_m": w,
                                     "n_seeds": n, "estimator": str(e), "mean_m_s": m,
                                     "ci_low_m_s": lo, "ci_high_m_s": hi})
        for wf in ds["cell_width_factor"].values:
            w = float(ds["cell_width"].sel(cell_width_factor=wf))
            for H in ds["cell_height"].values:
                x = ds["cell_speed"].sel(figure=f, cell_height=H, cell_width_factor=wf).values
                m, lo, hi, n = mean_interval(x, level)
                if n:
                    rows.append({"figure": int(f), "length_m": float(H), "width_m": w,
                                 "n_seeds": n, "estimator": CELL_ESTIMATOR, "mean_m_s": m,
                                 "ci_low_m_s": lo, "ci_high_m_s": hi})
    return rows


def extrapolations(ds, level=0.95):
    """Fits c(L) = c_inf + a / L per (figure, width, estimator) through the seed means,
    each weighted by its standard error; with the cells' pooled c_inf for comparison."""
    out = []
    for f in ds["figure"].values:
        cell = ds["cell_speed"].sel(figure=f).values.ravel()
        cm, clo, chi, cn = mean_interval(cell, level)
        for wf in ds["width_factor"].values:
            for e in ds["estimator"].values:
                x = ds["speed"].sel(figure=f, width_factor=wf, estimator=e).values
                L = ds["length"].values
                mean = np.array([np.nanmean(r) if np.isfinite(r).any() else np.nan for r in x])
                n = np.isfinite(x).sum(axis=1)
                se = np.array([np.nanstd(r, ddof=1) / math.sqrt(k) if k > 1 else np.nan
                               for r, k in zip(x, n)])
                fit = fit_inverse_length(L, mean, se, level)
                have = np.flatnonzero(np.isfinite(mean))
                first = float(mean[have[0]]) if have.size else math.nan
                L0 = float(L[have[0]]) if have.size else math.nan
                out.append({"figure": int(f), "width_factor": float(wf), "estimator": str(e),
                            **fit, "shortest_length": L0, "shortest_mean": first,
                            "cell_c_inf": cm, "cell_c_inf_low": clo, "cell_c_inf_high": chi,
                            "shortest_over_cell": float(first / cm) if cm else math.nan})
    return out
