"""The paper study: Trent's six experiments as configs, wave-speed measurement, and the
identification of the two parameters the paper does not give (bond half-width alpha,
particle density rho).

Speeds use the paper's length convention: L = sample length (bottom of the lowest disc to
the top of the highest, 32 mm), as in "the wave must travel 64 mm for a complete cycle".
The fixed end is really the driven layer's centre line about one radius higher, so the
acoustic length is ~3 % shorter; ``length_acoustic`` is recorded beside it.

The DEM is linear in the paper's runs (no fracture, small strains), so c scales exactly as
sqrt(E / rho): rho is identified from one set of runs by c(rho) = c(rho_ref) sqrt(rho_ref / rho).
"""
from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from common.config import merge

from . import wavespeed
from .config import resolve

PAPER_CSV = Path(__file__).resolve().parent.parent / "config" / "paper_results.csv"
RHO_EQ3 = 2400.0           # kg/m^3, the paper's Eq. 3 density
NU_EQ3 = 0.18
CALIBRATIONS = ("two_parameter", "one_parameter")


def paper_table(path=PAPER_CSV) -> dict:
    """{figure: row} from the paper's experiments table (SI units)."""
    rows = {}
    with open(path, newline="") as fh:
        for r in csv.DictReader(fh):
            rows[int(r["figure"])] = {
                "figure": int(r["figure"]), "assembly_figure": int(r["assembly_figure"]),
                "cutoff_gap": float(r["bond_cutoff_gap_m"]), "bond_count": int(r["bond_count"]),
                "modulus": float(r["bond_modulus_Pa"]), "intact_fraction": float(r["intact_fraction"]),
                "damped": r["damping"].strip() == "damped",
                "paper_m_s": float(r["wave_speed_m_s"]) if r["wave_speed_m_s"].strip() else math.nan,
                "note": r["note"]}
    return rows


def figure_config(fig: int, folder="config/paper") -> dict:
    """The raw (unresolved) run config of a paper figure, config/paper/figNN.yaml."""
    from .config import load_raw
    return load_raw(Path(folder) / f"fig{fig:02d}.yaml")


def case_config(raw: dict, alpha: float, rho: float, seed: int,
                assembly_csv: str | None = None) -> dict:
    """A resolved run config: a figure's config with the calibrated alpha, rho and a seed."""
    over = {"name": f"{raw.get('name', 'run')}_seed{seed}", "seed": int(seed),
            "material": {"density": float(rho)}, "bonds": {"alpha": float(alpha)}}
    cfg = merge(raw, over)
    if assembly_csv is not None:
        cfg["assembly"] = {"source": "csv", "csv": {"path": str(assembly_csv)}}
    return resolve(cfg)


def sample_length(ds) -> float:
    from .system import span
    return span(ds["y0"].values, ds["radius"].values)


def acoustic_length(ds) -> float:
    y, r = ds["y0"].values, ds["radius"].values
    driven = ds["driven_set"].values >= 0
    return float((y + r).max() - y[driven].mean())


# The paper's reading of Fig. 8: three complete cycles from the first extremum.
ESTIMATOR_OPTIONS = {"cycle_count": {"n_cycles": 3}}


def measure(ds, estimators=wavespeed.ESTIMATORS, options=None) -> dict:
    """All wave-speed estimates of one run: {name: Estimate}. Heights are measured from the
    driven layer's centre line; the free-surface band is the last region. ``options``
    default to ESTIMATOR_OPTIONS (cycle count over 3 cycles, as the paper)."""
    t = ds["time"].values
    V = ds["vy"].values
    driven = ds["driven_set"].values >= 0
    y_drive = float(ds["y0"].values[driven].mean()) if driven.any() else 0.0
    heights = ds["region_height"].values - y_drive
    est = wavespeed.all_estimates(t, V, heights, sample_length(ds),
                                  options=ESTIMATOR_OPTIONS if options is None else options)
    return {k: est[k] for k in estimators}


def run_case(cfg: dict):
    """Build, take the modal resonance of the linearised column, run; one Dataset."""
    from . import modal
    from .simulate import build, run
    model, state = build(cfg)
    m = modal.column_speed(model, state)
    ds = run(model, state)
    scalar = lambda v, u, ln: ((), float(v), {"units": u, "long_name": ln})
    ds["modal_speed"] = scalar(m["speed"], "m s-1", "modal resonance speed 4 L f of the fixed-free column")
    ds["modal_speed_uncertainty"] = scalar(m["uncertainty"], "m s-1",
                                           "effective-mass-weighted spread of the fundamental band, times 4 L")
    ds["modal_frequency"] = scalar(m["frequency"], "Hz", "fundamental frequency (effective-mass-weighted band)")
    ds["modal_mass_fraction"] = scalar(m["mass_fraction"], "1",
                                       "share of the vertical mass in the fundamental band")
    return ds


def _speeds(raw, alpha, rho, seeds, estimator, assemblies):
    """Seed speeds of one case. ``modal`` needs no time integration (linear model)."""
    from . import modal
    from .simulate import build, simulate
    out = []
    for s in seeds:
        cfg = case_config(raw, alpha, rho, s, assemblies.get(s) if assemblies else None)
        cfg["output"]["progress"] = False
        if estimator == "modal":
            out.append(modal.column_speed(*build(cfg))["speed"])
        else:
            out.append(measure(simulate(cfg), (estimator,))[estimator].value)
    return np.array(out)


def _root(fn, lo, hi):
    """brentq on [lo, hi], or the better end when the target is not bracketed."""
    f_lo, f_hi = fn(lo), fn(hi)
    if f_lo * f_hi > 0:
        return (lo if abs(f_lo) < abs(f_hi) else hi), False
    return brentq(fn, lo, hi, xtol=1e-3), True


def calibrate(figs: dict, seeds, estimator="modal", assemblies=None,
              alpha_bounds=(0.05, 1.0), alpha0=0.9, log=print) -> dict:
    """Both calibrations of the paper's missing parameters; ``figs`` = {8, 11, 12: raw config}.

    two_parameter: alpha from c(Fig 12)/c(Fig 11) = 1150/1440, then rho so that Fig 8
    averages 1460 m/s. The ratio does not depend on rho for a linear model, but the
    pulse length and record are fixed in seconds, so the ratio is evaluated at a density
    that already gives paper-like speeds (one Fig 8 pass at ``alpha0``).
    one_parameter: rho = 2400 kg/m^3 and alpha so that Fig 8 averages 1460 m/s.
    Seed averages skip estimates that failed (NaN); c ~ rho^-1/2 exactly, so each rho
    step is one evaluation.
    """
    table = paper_table()
    target_ratio = table[12]["paper_m_s"] / table[11]["paper_m_s"]
    target8 = table[8]["paper_m_s"]
    history = []

    def mean_speed(fig, alpha, rho):
        c = _speeds(figs[fig], alpha, rho, seeds, estimator, assemblies)
        if not np.isfinite(c).any():
            raise RuntimeError(f"calibration: every seed's {estimator} estimate failed for "
                               f"Fig. {fig} at alpha = {alpha}, rho = {rho}")
        return float(np.nanmean(c)), c

    c8, _ = mean_speed(8, alpha0, RHO_EQ3)
    rho_ref = RHO_EQ3 * (c8 / target8) ** 2
    history.append({"what": "fig8_speed", "alpha": alpha0, "density": RHO_EQ3, "value": c8})
    log(f"  alpha0 = {alpha0}: c(Fig 8, rho = 2400) = {c8:.1f} m/s -> reference rho {rho_ref:.0f}")

    def ratio(alpha):
        _, c11 = mean_speed(11, alpha, rho_ref)
        _, c12 = mean_speed(12, alpha, rho_ref)
        r = float(np.nanmean(c12 / c11))
        history.append({"what": "ratio_12_11", "alpha": alpha, "density": rho_ref, "value": r})
        log(f"  alpha = {alpha:.4f}: c12/c11 = {r:.4f} (target {target_ratio:.4f})")
        return r - target_ratio

    def speed8(alpha):
        c, _ = mean_speed(8, alpha, RHO_EQ3)
        history.append({"what": "fig8_speed", "alpha": alpha, "density": RHO_EQ3, "value": c})
        log(f"  alpha = {alpha:.4f}: c(Fig 8, rho = 2400) = {c:.1f} m/s (target {target8:.0f})")
        return c - target8

    lo, hi = alpha_bounds
    alpha2, matched2 = _root(ratio, lo, hi)
    c8b, _ = mean_speed(8, alpha2, rho_ref)
    rho2 = rho_ref * (c8b / target8) ** 2
    log(f"  two_parameter: alpha = {alpha2:.4f}, rho = {rho2:.0f} kg/m^3")
    alpha1, matched1 = _root(speed8, lo, hi)
    log(f"  one_parameter: alpha = {alpha1:.4f}, rho = 2400 kg/m^3")
    # the sensitivity of both targets to alpha, for the record (docs/calibration.md)
    scan = []
    for a in np.linspace(lo, hi, 8):
        _, c11 = mean_speed(11, a, rho2)
        _, c12 = mean_speed(12, a, rho2)
        c8a, _ = mean_speed(8, a, RHO_EQ3)
        scan.append({"alpha": float(a), "ratio_12_11": float(np.nanmean(c12 / c11)),
                     "fig8_speed_rho2400": c8a})
    return {
        "estimator": estimator, "seeds": [int(s) for s in seeds],
        "two_parameter": {"alpha": float(alpha2), "density": float(rho2),
                          "ratio_target": target_ratio, "matched": matched2,
                          "reference_density": float(rho_ref)},
        "one_parameter": {"alpha": float(alpha1), "density": RHO_EQ3, "matched": matched1},
        "history": history, "alpha_scan": scan,
    }


# --- per-run speeds and the collected dataset -------------------------------------------
def speed_dataset(run) -> "xr.Dataset":
    """Wave speeds (every estimator) and topology of one run, as a small Dataset."""
    import xarray as xr

    from . import topology
    est = measure(run)
    if "modal_speed" in run:
        est["modal"] = wavespeed.Estimate(float(run["modal_speed"]), float(run["modal_speed_uncertainty"]),
                                          "modal", {"mass_fraction": float(run["modal_mass_fraction"])})
    names = list(est)
    n = run.sizes["particle"]
    i, j = run["bond_i"].values, run["bond_j"].values
    topo = topology.report(n, i, j)
    length = sample_length(run)
    width = float(run.attrs["width"])
    rho_eff = float(run["mass"].values.sum() / (width * length)) if width > 0 else math.nan
    scalar = lambda v, u, ln: ((), float(v), {"units": u, "long_name": ln})
    ds = xr.Dataset(
        {"wave_speed": ("estimator", [est[k].value for k in names],
                        {"units": "m s-1", "long_name": "macroscopic longitudinal wave speed"}),
         "wave_speed_uncertainty": ("estimator", [est[k].uncertainty for k in names],
                                    {"units": "m s-1", "long_name": "one-sigma uncertainty of the wave speed"}),
         "bond_count": scalar(len(i), "1", "number of bonds"),
         "coordination": scalar(2.0 * len(i) / n, "1", "mean coordination number 2 B / N"),
         "detached": scalar(len(topo["detached"]), "1", "particles with no bond"),
         "small_clusters": scalar(len(topo["cluster_sizes"]), "1",
                                  "bonded clusters not connected to the largest one"),
         "sample_length": scalar(length, "m", "sample length L used by the estimators"),
         "acoustic_length": scalar(acoustic_length(run), "m",
                                   "free surface to driven-layer centre line"),
         "rho_eff": scalar(rho_eff, "kg m-3", "particle mass per sample area"),
         "density": scalar(run.attrs["param.material.density"], "kg m-3", "disc density"),
         "alpha": scalar(run.attrs["param.bonds.alpha"], "1", "bond half-width alpha")},
        coords={"estimator": ("estimator", names, {"units": "1", "long_name": "wave-speed estimator"})},
        attrs={k: run.attrs[k] for k in ("code_version", "calibration", "figure", "seed")
               if k in run.attrs})
    ds.attrs["estimator_errors"] = "; ".join(f"{k}: {est[k].info['error']}" for k in names
                                             if "error" in est[k].info)
    return ds


def collect(files: dict, cals, figs, seeds) -> "xr.Dataset":
    """Stack per-figure speed datasets {(cal, fig): path} (dims seed x estimator) into one
    Dataset with dims calibration x figure x seed x estimator, plus the paper's values."""
    import xarray as xr

    from continuum.elastic import eq3_speed
    from common.io import read_netcdf
    figs = [int(f) for f in figs]
    parts = {(c, int(f)): read_netcdf(p).sel(seed=list(seeds)) for (c, f), p in files.items()}
    rows = [xr.concat([parts[(c, f)] for f in figs], dim="figure") for c in cals]
    ds = xr.concat(rows, dim="calibration").drop_vars("estimator_errors", errors="ignore")
    ds = ds.assign_coords(
        calibration=("calibration", list(cals), {"units": "1", "long_name": "calibration route"}),
        figure=("figure", figs, {"units": "1", "long_name": "figure number in Trent (1989)"}))
    table = paper_table()
    E = np.array([table[f]["modulus"] for f in figs])
    ds["paper_speed"] = ("figure", [table[f]["paper_m_s"] for f in figs],
                         {"units": "m s-1", "long_name": "wave speed reported by Trent (1989)"})
    ds["bond_modulus"] = ("figure", E, {"units": "Pa", "long_name": "bond material Young's modulus"})
    ds["eq3_speed"] = ("figure", [eq3_speed(e, NU_EQ3, RHO_EQ3) for e in E],
                       {"units": "m s-1",
                        "long_name": "Eq. 3 speed of the bond material (nu 0.18, rho 2400 kg/m3)"})
    versions = sorted({v.strip() for d in parts.values()
                       for v in d.attrs.get("code_version", "unknown").split(",")})
    ds.attrs = {"code_version": ", ".join(versions),
                "length_convention": "L = sample length (32 mm), as the paper"}
    return ds


TABLE_COLUMNS = ("figure", "calibration", "estimator", "paper_m_s", "mean_m_s", "std_m_s",
                 "n_seeds", "rel_error", "bond_count", "coordination", "detached",
                 "eq3_bond_m_s", "eq3_over_mean", "alpha", "density_kg_m3")


def table_rows(ds) -> list:
    """One row per figure x calibration x estimator, as in wave_speeds.csv."""
    rows = []
    for c in ds["calibration"].values:
        for f in ds["figure"].values:
            for e in ds["estimator"].values:
                v = ds["wave_speed"].sel(calibration=c, figure=f, estimator=e).values
                ok = v[np.isfinite(v)]
                sub = ds.sel(calibration=c, figure=f)
                mean = float(ok.mean()) if ok.size else math.nan
                paper = float(sub["paper_speed"])
                eq3 = float(sub["eq3_speed"])
                rows.append({
                    "figure": int(f), "calibration": str(c), "estimator": str(e),
                    "paper_m_s": paper, "mean_m_s": mean,
                    "std_m_s": float(ok.std(ddof=1)) if ok.size > 1 else math.nan,
                    "n_seeds": int(ok.size),
                    "rel_error": mean / paper - 1 if np.isfinite(paper) else math.nan,
                    "bond_count": float(sub["bond_count"].mean()),
                    "coordination": float(sub["coordination"].mean()),
                    "detached": float(sub["detached"].mean()),
                    "eq3_bond_m_s": eq3, "eq3_over_mean": eq3 / mean if mean else math.nan,
                    "alpha": float(sub["alpha"].mean()), "density_kg_m3": float(sub["density"].mean())})
    return rows


def write_table(rows, csv_path, md_path):
    """wave_speeds.csv and its Markdown twin; written to temporary files and renamed."""
    write_rows(rows, csv_path, md_path, TABLE_COLUMNS)


# --- targets and report -----------------------------------------------------------------
def targets(ds, estimator="modal", calibration="two_parameter") -> list:
    """The study's acceptance checks as (name, value, goal, passed) rows."""
    sub = ds.sel(calibration=calibration, estimator=estimator)
    figs = [int(f) for f in ds["figure"].values]
    mean = {f: float(np.nanmean(sub["wave_speed"].sel(figure=f))) for f in figs}
    paper = {f: float(sub["paper_speed"].sel(figure=f)) for f in figs}
    rows = []
    for f, tol, kind in ((8, 0.03, "calibrated"), (12, 0.03, "calibrated"),
                         (10, 0.10, "predicted"), (11, 0.10, "predicted")):
        if f in figs:
            err = mean[f] / paper[f] - 1
            rows.append((f"Fig. {f} ({kind}) vs paper", f"{mean[f]:.0f} m/s ({100 * err:+.1f} %)",
                         f"within ±{100 * tol:.0f} % of {paper[f]:.0f}", abs(err) <= tol))
    if 8 in figs and 10 in figs:
        r = sub["wave_speed"].sel(figure=8) / sub["wave_speed"].sel(figure=10)
        rm = float(np.nanmean(r))
        rows.append(("c(20 GPa) / c(10 GPa), Figs. 8/10", f"{rm:.4f} (paper 1.39)",
                     "sqrt(2) = 1.4142 within 1 %", abs(rm / math.sqrt(2) - 1) <= 0.01))
    if 10 in figs and 11 in figs:
        d = (sub["wave_speed"].sel(figure=11) - sub["wave_speed"].sel(figure=10)).values
        rows.append(("more bonds -> faster (Fig. 11 > Fig. 10), every seed",
                     f"{int(np.sum(d > 0))}/{d.size} seeds", "all seeds", bool(np.all(d > 0))))
    if 11 in figs and 12 in figs:
        d = (sub["wave_speed"].sel(figure=12) - sub["wave_speed"].sel(figure=11)).values
        rows.append(("more damage -> slower (Fig. 12 < Fig. 11), every seed",
                     f"{int(np.sum(d < 0))}/{d.size} seeds", "all seeds", bool(np.all(d < 0))))
    return rows


def targets_markdown(rows) -> str:
    lines = ["| check | ours | goal | met |", "|---|---|---|---|"]
    lines += [f"| {n} | {v} | {g} | {'yes' if ok else '**no**'} |" for n, v, g, ok in rows]
    return "\n".join(lines)


# --- sensitivity of the unstated choices ------------------------------------------------
def _dissipated_fraction(ds):
    """Share of the work put in by the driven base that damping has dissipated by t_end."""
    w = float(ds["energy_work_boundary"].values[-1])
    return float(ds["energy_dissipated_damping"].values[-1]) / w if w > 0 else math.nan


def sensitivity(folder, cal: dict, seeds, assemblies=None, log=print) -> list:
    """Effect of the choices the paper does not state, one row per (choice, value, quantity).

    pulse length (Fig. 8), probe band thickness (Fig. 8, time of flight), damping ratio
    (Figs. 4 and 6: share of the input work dissipated by t_end), each over ``seeds``.
    """
    from .simulate import simulate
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


def write_rows(rows, csv_path, md_path, columns=None):
    """Any list of flat dicts as CSV and Markdown (atomic)."""
    import os
    columns = columns or list(rows[0])
    fmt = lambda v: ("" if isinstance(v, float) and math.isnan(v) else
                     f"{v:.4g}" if isinstance(v, float) else str(v))
    tmp = str(csv_path) + ".tmp"
    with open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, columns)
        w.writeheader()
        for r in rows:
            w.writerow({k: fmt(r.get(k, math.nan)) for k in columns})
    os.replace(tmp, csv_path)
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(fmt(r.get(k, math.nan)) for k in columns) + " |" for r in rows]
    tmp = str(md_path) + ".tmp"
    with open(tmp, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    os.replace(tmp, md_path)
