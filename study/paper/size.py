"""Size convergence: when does the bonded column behave as a continuum?

Columns of the paper's microstructure (``dem.assembly.random_assembly`` at the paper's packing
density, 270 discs per 32 mm at the paper's width) are made at lengths L and widths W, with
contacts off (the paper reports none). Per column:

* ``line_modes`` - the headline: 4 L f of the strongest spectral line of the free-surface velocity
  (``study.tools.modal.line_speed``). The drive is the paper's square pulse with its duration
  scaled with L (the paper runs' pulse at 32 mm), so that the pulse covers the same share of the
  fundamental period at every L: a pulse short against the period loads every odd
  harmonic about equally and the "strongest line" would then be an accident.
* ``modal`` - the effective-mass-weighted band mean (``study.tools.modal.column_speed``), beside.
* ``tof_threshold`` / ``tof_xcorr`` - time of flight of a short half-sine pulse in a
  simulated run (``study.tools.estimators.flight``), from probe bands below the height at which
  the reflection from the free top overlaps the rising pulse. Only for L >= ``tof_min_length``,
  where the pulse is short against the transit time.

The material's speed is c_inf = sqrt(C22 / rho_wave) of doubly periodic cells of the same
generator (``dem.bloch.deposit_cell`` + ``periodic_moduli``; the Bloch k -> 0 P speed). Per
realisation it scatters, so only seed means with intervals are compared. Seeds are drawn
until the 95 % Student-t interval of the mean is within +-``target`` (relative) or a cap is
reached; the achieved half-width is always reported. See docs/size_convergence.md.
"""
from __future__ import annotations

import math
import time

import numpy as np

from common.config import merge

from study.tools.tables import mean_interval

PAPER_LENGTH = 32e-3           # m, Trent's sample
PAPER_DISCS = 270              # discs per paper length at the paper's width
PAPER_DRIVEN = 20              # "the lowermost 20 particles" at the paper's width
COLUMN_ESTIMATORS = ("line_modes", "modal", "tof_threshold", "tof_xcorr")
CELL_ESTIMATOR = "c_inf_cell"
CSV_COLUMNS = ("figure", "length_m", "width_m", "n_seeds", "estimator", "mean_m_s",
               "ci_low_m_s", "ci_high_m_s")


# --- statistics ------------------------------------------------------------------------------
def relative_half_width(x, level=0.95):
    """Half-width of the t-interval over the mean (inf below two finite values)."""
    m, lo, hi, n = mean_interval(x, level)
    return math.inf if n < 2 or m == 0 else 0.5 * (hi - lo) / abs(m)


def fit_inverse_length(length, mean, se, level=0.95):
    """Weighted least squares c(L) = c_inf + a / L through seed means (m/s) with standard
    errors ``se`` (m/s). Returns {"c_inf", "a" (m^2/s), "c_inf_low", "c_inf_high" (t interval
    with n - 2 degrees of freedom, covariance scaled by the reduced chi^2 when it exceeds 1),
    "chi2_red", "n"}; NaN when fewer than 3 finite points."""
    from scipy import stats
    L, c, s = (np.asarray(v, float) for v in (length, mean, se))
    ok = np.isfinite(L) & np.isfinite(c) & np.isfinite(s) & (s > 0)
    L, c, s = L[ok], c[ok], s[ok]
    nan = {"c_inf": math.nan, "a": math.nan, "c_inf_low": math.nan, "c_inf_high": math.nan,
           "chi2_red": math.nan, "n": int(L.size)}
    if L.size < 3:
        return nan
    A = np.column_stack([np.ones_like(L), 1.0 / L]) / s[:, None]
    coef, *_ = np.linalg.lstsq(A, c / s, rcond=None)
    cov = np.linalg.inv(A.T @ A)
    chi2 = float(np.sum((A @ coef - c / s) ** 2) / (L.size - 2))
    cov = cov * max(chi2, 1.0)
    h = float(stats.t.ppf(0.5 + level / 2, L.size - 2) * math.sqrt(cov[0, 0]))
    return {"c_inf": float(coef[0]), "a": float(coef[1]), "c_inf_low": float(coef[0] - h),
            "c_inf_high": float(coef[0] + h), "chi2_red": chi2, "n": int(L.size)}


def sequential_seeds(evaluate, stop_on, *, target=0.03, min_seeds=3, max_seeds=20, first=0,
                     level=0.95, log=print, skipped=None):
    """Evaluate seeds first, first + 1, ... until every estimator in ``stop_on`` has a
    relative t half-width <= ``target`` (after at least ``min_seeds``), or ``max_seeds``.

    ``evaluate(seed) -> {estimator: speed}``, or None for a seed that has no sample (its
    assembly could not be made): that seed is appended to ``skipped`` (a list, if given) and
    does not count; at most 2 x max_seeds seeds are tried. Returns (seeds, {estimator:
    [speeds]}, reached). (A stopping rule that looks at the data makes the interval slightly
    optimistic; the cap and the achieved half-width are reported beside it.)
    """
    if not 0 < target < 1 or not 1 <= int(min_seeds) <= int(max_seeds):
        raise ValueError(f"sequential_seeds: target = {target!r} must be in (0, 1) and "
                         f"1 <= min_seeds ({min_seeds}) <= max_seeds ({max_seeds})")
    seeds, values = [], {}
    reached = False
    for seed in range(int(first), int(first) + 2 * int(max_seeds)):
        if len(seeds) >= int(max_seeds):
            break
        res = evaluate(seed)
        if res is None:
            if skipped is not None:
                skipped.append(seed)
            continue
        seeds.append(seed)
        for k, v in res.items():
            values.setdefault(k, []).append(float(v))
        if len(seeds) >= int(min_seeds):
            widths = [relative_half_width(values.get(k, []), level) for k in stop_on]
            if all(w <= target for w in widths):
                reached = True
                break
    return seeds, values, reached


def _stop_and_cover(x, target, min_seeds, level=0.95, truth=1.0):
    """``sequential_seeds``' rule on each row of ``x`` (reps, max_seeds), vectorised: the seeds
    it uses (its stopping n, or max_seeds) and whether that n's t-interval holds ``truth``."""
    from scipy import stats
    x = np.asarray(x, float)
    reps, n_max = x.shape
    n = np.arange(1, n_max + 1)
    y = x - truth                     # centred sums: the variance without cancellation
    ybar = np.cumsum(y, 1) / n
    var = (np.cumsum(y * y, 1) - n * ybar * ybar) / np.maximum(n - 1, 1)
    m = truth + ybar
    half = stats.t.ppf(0.5 + level / 2, np.maximum(n - 1, 1)) * np.sqrt(np.maximum(var, 0.0) / n)
    ok = (n >= max(int(min_seeds), 2)) & (half <= target * np.abs(m))
    stop = np.where(ok.any(1), ok.argmax(1), n_max - 1)
    r = np.arange(reps)
    return stop + 1, np.abs(m[r, stop] - truth) <= half[r, stop]


def stopping_coverage(cv, *, target=0.03, min_seeds=5, max_seeds=200, level=0.95, reps=20000,
                      seed=0):
    """What ``sequential_seeds`` does to its interval: the fraction of ``reps`` runs on normal
    samples (mean 1, relative spread ``cv``) whose reported ``level`` t-interval holds the mean.

    Stopping when the interval first looks narrow enough favours samples whose spread came out
    low, so the coverage falls below ``level`` (docs/size_convergence.md). Returns {"coverage",
    "coverage_se", "median_seeds", "capped"} (capped: the share that reached ``max_seeds``)."""
    if not (cv > 0 and reps >= 1):
        raise ValueError(f"stopping_coverage: cv = {cv!r} must be > 0 and reps = {reps!r} >= 1")
    x = 1.0 + cv * np.random.default_rng(seed).standard_normal((int(reps), int(max_seeds)))
    used, covered = _stop_and_cover(x, target, min_seeds, level)
    c = float(covered.mean())
    return {"coverage": c, "coverage_se": math.sqrt(c * (1 - c) / covered.size),
            "median_seeds": float(np.median(used)), "capped": float(np.mean(used == max_seeds))}


# --- columns ---------------------------------------------------------------------------------
def column_discs(length, width_factor):
    """Discs of a column of ``length`` (m) at ``width_factor`` x the paper's width, at the
    paper's packing density (270 per 32 mm at 1x)."""
    return int(round(PAPER_DISCS * float(length) / PAPER_LENGTH * float(width_factor)))


def column_config(raw, length, width_factor, seed, alpha, rho, *, pulse=None, radius=1e-3):
    """Resolved run config of a contact-free column (raw: a paper figure's config).

    The driven layer is the lowest 20 x width_factor discs (the paper's bottom row); the drive
    the paper's 10 m/s square pulse of duration ``pulse`` (default: the figure's own pulse x
    L / 32 mm)."""
    from dem.assembly import default_width

    from .cases import case_config
    if not (length > 0 and width_factor > 0):
        raise ValueError(f"column_config: length = {length!r} m and width_factor = "
                         f"{width_factor!r} must be positive")
    if pulse is None:
        pulse = float(raw["drive"][0]["history"]["duration"]) * length / PAPER_LENGTH
    over = {"assembly": {"source": "random",
                         "random": {"n": column_discs(length, width_factor), "radius": radius,
                                    "length": float(length),
                                    "width": default_width() * float(width_factor)}},
            "contacts": {"enabled": False},
            "drive": [{"name": "bottom", "select": {"lowest": int(round(PAPER_DRIVEN * width_factor))},
                       "components": ["vx", "vy", "omega"],
                       "history": {"shape": "square", "velocity": [0.0, -10.0], "duration": pulse}}],
            "output": {"progress": False}}
    return case_config(merge(raw, over), alpha, rho, seed)


def column_modes(model, state, length=None):
    """{line, modal, runner_up_ratio, ...} of a built column (speeds m/s, c = 4 L f with L the
    sample span unless ``length`` is given)."""
    from study.tools import modal
    line = modal.line_speed(model, state, length)
    band = modal.column_speed(model, state, length)
    return {"line_modes": line["speed"], "modal": band["speed"],
            "line_runner_up_ratio": line["runner_up_ratio"],
            "modal_dominant": 4 * line["length"] * band["frequency_dominant"],
            "span": line["length"]}


def tof_bands(y_drive, length, speed, pulse, n=8, thickness=4e-3):
    """Probe bands (m) for time of flight: from 2 band thicknesses above the driven line up to
    where the reflection from the free top meets the rising pulse (top - c tau / 2, with a
    band thickness to spare). Empty when fewer than 3 bands fit."""
    lo = y_drive + 2 * thickness
    hi = length - max(0.5 * speed * pulse, thickness) - thickness
    if hi - lo < 2 * thickness:
        return np.zeros((0, 2))
    centres = np.linspace(lo, hi, n)
    return np.column_stack([centres - thickness / 2, centres + thickness / 2])


def column_tof(cfg, speed_guess, pulse=1e-5, n_bands=8, assembly=None):
    """Time-of-flight speeds (m/s) of a short run of the column ``cfg``: a half-sine of
    ``pulse`` (s) at the driven layer, recorded until the pulse has passed the highest band.

    Returns {"tof_threshold", "tof_xcorr", "tof_run_time"} (NaN where the estimate failed)."""
    from dem.simulate import build, run

    from study.tools.estimators import base, flight
    model, state = build(cfg, assembly)
    y0 = model.pos0[:, 1]
    span = float((y0 + model.radius).max() - (y0 - model.radius).min())
    y_drive = float(y0[model.driven >= 0].mean())
    bands = tof_bands(y_drive, span, speed_guess, pulse, n_bands)
    nan = {"tof_threshold": math.nan, "tof_xcorr": math.nan, "tof_run_time": 0.0}
    if bands.shape[0] < 3:
        return nan
    t_end = 1.3 * (bands[-1, 1] - y_drive) / speed_guess + 2 * pulse
    over = {"drive": [merge(cfg["drive"][0], {"history": {"shape": "half_sine",
                                                          "velocity": [0.0, -1.0],
                                                          "duration": float(pulse)}})],
            "time": {"t_end": float(t_end)},
            "output": {"interval": float(pulse) / 50, "regions": {"bands": bands.tolist()},
                       "snapshots": [], "progress": False}}
    t0 = time.perf_counter()
    model, state = build(merge(cfg, over), assembly)
    ds = run(model, state)
    t = ds["time"].values
    V = ds["vy"].values
    heights = ds["region_height"].values - y_drive
    thr = base.safe(flight.tof_threshold, t, V, heights)
    xc = base.safe(flight.tof_xcorr, t, V, heights)
    return {"tof_threshold": thr.value, "tof_xcorr": xc.value,
            "tof_run_time": time.perf_counter() - t0}


class AssemblyUnavailable(ValueError):
    """The generator found no deposit of the column's length for this seed (its height fit)."""


def column_estimates(raws, length, width_factor, seed, alpha, rho, *, tof=True, tof_pulse=1e-5):
    """{figure: {estimator or diagnostic: value}} of one realisation (one assembly, each
    figure's bonds), with the run times (s). :class:`AssemblyUnavailable` if the generator's
    height fit fails for this seed (``dem.assembly.random_assembly``: no deposit in
    ``max_trials`` tops out within the length tolerance)."""
    from dem.assembly import HeightFitError
    from dem.simulate import build, make_assembly
    out = {}
    asm = None
    for fig, raw in raws.items():
        t0 = time.perf_counter()
        cfg = column_config(raw, length, width_factor, seed, alpha, rho)
        if asm is None:
            try:
                asm = make_assembly(cfg)
            except HeightFitError as e:
                raise AssemblyUnavailable(str(e)) from None
        model, state = build(cfg, asm)
        t1 = time.perf_counter()
        res = column_modes(model, state)
        res.update(n_discs=int(model.radius.size), build_time=t1 - t0,
                   modes_time=time.perf_counter() - t1)
        if tof:
            res.update(column_tof(cfg, res["line_modes"], tof_pulse, assembly=asm))
        else:
            res.update(tof_threshold=math.nan, tof_xcorr=math.nan, tof_run_time=0.0)
        out[fig] = res
    return out


# --- periodic cells --------------------------------------------------------------------------
def periodic_speed(cell, bonds_cfg, rho):
    """c_inf = sqrt(C22 / rho_wave) (m/s) of a doubly periodic cell under ``bonds_cfg``:
    the relaxed periodic modulus (``dem.bloch.periodic_moduli``) over the wrapping backbone's
    mass per cell area; NaN where the bonded network does not wrap the cell."""
    from dem import bloch

    from .dispersion import cell_case
    sub, sb, rec = cell_case(cell, bonds_cfg)
    if not (rec["wraps_x"] and rec["wraps_y"]):
        return math.nan
    C = bloch.periodic_moduli(sub, sb)
    rho_w = rho * math.pi * float((sub.radius ** 2).sum()) / sub.area
    return math.sqrt(C[1, 1] / rho_w)


def cell_speeds(bonds_by_fig, rho, height, width_factor, seed, radius=1e-3):
    """{figure: c_inf} (m/s) of one periodic deposit cell (``dem.bloch.deposit_cell``, the
    column generator's packing) under each figure's bonds (:func:`periodic_speed`)."""
    from dem import bloch
    from dem.assembly import default_width
    cell, _ = bloch.deposit_cell(height=height, width=default_width() * width_factor,
                                 radius=radius, seed=seed)
    return {fig: periodic_speed(cell, b, rho) for fig, b in bonds_by_fig.items()}


# --- the study -------------------------------------------------------------------------------
def _log_default(msg):
    print(msg, flush=True)


def column_point(raws, spec, L, wf, alpha, rho, log=_log_default):
    """One (length, width): seeds drawn until the 95 % interval of each ``stop_on`` estimator
    of every figure is within +-target (or ``max_seeds``); the time-of-flight run only for
    L >= ``tof_min_length`` and on the first ``tof_max_seeds`` seeds (it is the costly part
    and no stopping rule waits for it). Returns one record per figure
    {figure, length, width_factor, seeds, values: {key: [per seed]}, reached, wall}."""
    tof_ok = L >= spec["tof_min_length"] * (1 - 1e-9)
    per_seed = {}

    skipped = []

    def evaluate(seed):
        t0 = time.perf_counter()
        tof = tof_ok and len(per_seed) < int(spec["tof_max_seeds"])
        try:
            res = column_estimates(raws, L, wf, seed, alpha, rho, tof=tof, tof_pulse=spec["tof_pulse"])
        except AssemblyUnavailable as e:
            log(f"L = {1e3 * L:.0f} mm, W = {wf}x, seed {seed}: skipped, no assembly ({e})")
            return None
        per_seed[seed] = res
        log(f"L = {1e3 * L:.0f} mm, W = {wf}x, seed {seed}: " + "; ".join(
            f"fig {f}: line_modes {r['line_modes']:.0f}, modal {r['modal']:.0f}, tof "
            f"{r['tof_threshold']:.0f}/{r['tof_xcorr']:.0f} m/s" for f, r in res.items())
            + f" ({time.perf_counter() - t0:.1f} s)")
        return {f"{f}:{k}": r[k] for f, r in res.items() for k in spec["stop_on"]}

    t0 = time.perf_counter()
    seeds, _, reached = sequential_seeds(
        evaluate, [f"{f}:{k}" for f in raws for k in spec["stop_on"]],
        target=spec["target"], min_seeds=spec["min_seeds"], max_seeds=spec["max_seeds"],
        first=spec["first_seed"], log=log, skipped=skipped)
    wall = time.perf_counter() - t0
    if not seeds:
        raise ValueError(f"size study: L = {L!r} m, width factor {wf!r}: the generator made no "
                         f"assembly for any of the seeds tried ({skipped[0]}..{skipped[-1]})")
    return [{"figure": int(f), "length": float(L), "width_factor": float(wf), "seeds": seeds,
             "skipped": skipped, "reached": reached, "wall": wall,
             "values": {k: [per_seed[s][f][k] for s in seeds] for k in per_seed[seeds[0]][f]}}
            for f in raws]


def column_study(raws, spec, alpha, rho, log=_log_default):
    """:func:`column_point` at every (length, width) of ``spec``: a list of records."""
    return [r for wf in spec["width_factors"] for L in spec["lengths"]
            for r in column_point(raws, spec, L, wf, alpha, rho, log)]


def cell_point(raws, spec, H, wf, alpha, rho, log=_log_default):
    """c_inf of periodic cells of height H at width factor wf, seeds until +-target (or the cap)."""
    c = spec["cells"]
    bonds = {f: raw_bonds(raw, alpha) for f, raw in raws.items()}

    def evaluate(seed):
        t0 = time.perf_counter()
        res = cell_speeds(bonds, rho, H, wf, seed)
        log(f"cell {1e3 * H:.0f} mm x {wf}x, seed {seed}: " + ", ".join(
            f"fig {f} {v:.0f} m/s" for f, v in res.items()) + f" ({time.perf_counter() - t0:.1f} s)")
        return {str(f): v for f, v in res.items()}

    t0 = time.perf_counter()
    seeds, vals, reached = sequential_seeds(
        evaluate, [str(f) for f in raws], target=spec["target"], min_seeds=c["min_seeds"],
        max_seeds=c["max_seeds"], first=spec["first_seed"], log=log)
    wall = time.perf_counter() - t0
    return [{"figure": int(f), "height": float(H), "width_factor": float(wf), "seeds": seeds,
             "reached": reached, "wall": wall, "values": {CELL_ESTIMATOR: vals[str(f)]}}
            for f in raws]


def cell_study(raws, spec, alpha, rho, log=_log_default):
    """:func:`cell_point` at every (height, width) of ``spec["cells"]``: a list of records."""
    c = spec["cells"]
    return [r for wf in c["width_factors"] for H in c["heights"]
            for r in cell_point(raws, spec, H, wf, alpha, rho, log)]


def raw_bonds(raw, alpha):
    """The resolved bond settings of a figure's raw config with bond half-width ``alpha``."""
    from dem.config import resolve
    return resolve(merge(raw, {"bonds": {"alpha": float(alpha)}}))["bonds"]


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


def study_figures(spec, paper_configs=None):
    """{figure: raw config} of the study's figures."""
    from .facts import PAPER_CONFIGS, figure_config
    folder = PAPER_CONFIGS if paper_configs is None else paper_configs
    return {int(f): figure_config(f, folder) for f in spec["figures"]}


def alpha_rho(spec, calibration=None):
    """(alpha, rho, source) of the study: ``alpha`` and ``density`` of the block if both are set
    (source "config"), else the calibration route ``spec["calibration"]`` of the calibration.json
    at ``calibration`` (source: the route)."""
    a, r = spec.get("alpha"), spec.get("density")
    if (a is None) != (r is None):
        raise ValueError(f"size_convergence: alpha = {a!r} and density = {r!r}: set both (fixed values) "
                         "or neither (the calibration route size_convergence.calibration)")
    if a is not None:
        return float(a), float(r), "config"
    if calibration is None:
        raise ValueError("size_convergence: alpha and density are not set, so a calibration.json is "
                         f"needed for route {spec.get('calibration')!r}")
    from .calibration import route_parameters
    a, r = route_parameters(calibration, spec["calibration"], "size_convergence.calibration")
    return a, r, str(spec["calibration"])


def run_study(spec, paper_configs=None, log=_log_default, calibration=None):
    """The size-convergence study of a ``size_convergence`` config block: a Dataset (one
    process; the workflow runs :func:`column_point` and :func:`cell_point` as separate jobs)."""
    raws = study_figures(spec, paper_configs)
    alpha, rho, source = alpha_rho(spec, calibration)
    cols = column_study(raws, spec, alpha, rho, log)
    cells = cell_study(raws, spec, alpha, rho, log)
    ds = study_dataset(cols, cells, spec, alpha, rho, {"size_convergence": spec})
    ds.attrs["alpha_density_source"] = source
    return ds


def collect_parts(parts, spec):
    """The study Dataset from the per-(length, width) and per-(height, width) jobs' parts
    ({kind, alpha, density, alpha_density_source, records}); all must share alpha and rho."""
    ar = {(p["alpha"], p["density"], p["alpha_density_source"]) for p in parts}
    if len(ar) != 1:
        raise ValueError(f"size study: the parts were made with different (alpha, density, source) {sorted(ar)}; "
                         "rerun them (delete the stale size/*.json)")
    alpha, rho, source = ar.pop()
    cols = [r for p in parts if p["kind"] == "column" for r in p["records"]]
    cells = [r for p in parts if p["kind"] == "cell" for r in p["records"]]
    ds = study_dataset(cols, cells, spec, alpha, rho, {"size_convergence": spec})
    ds.attrs["alpha_density_source"] = source
    ds.attrs["wall_time_s"] = float(sum(r["wall"] for p in parts for r in p["records"][:1]))
    return ds


def interval_markdown(ds, level=0.95):
    """Per (figure, width, length): seeds drawn and the relative half-width reached by every
    column estimator (Markdown); the stopping estimators decide ``reached``."""
    est = list(ds["estimator"].values)
    out = ["| figure | W | L (mm) | seeds | target reached | " + " | ".join(f"{e} ±" for e in est) + " |",
           "|---|---|---|---|---|" + "---|" * len(est)]
    for f in ds["figure"].values:
        for wf in ds["width_factor"].values:
            for L in ds["length"].values:
                x = ds["speed"].sel(figure=f, width_factor=wf, length=L)
                n = int((ds["seed"].sel(figure=f, width_factor=wf, length=L).values >= 0).sum())
                hw = []
                for e in est:
                    v = x.sel(estimator=e).values
                    k = int(np.isfinite(v).sum())
                    h = relative_half_width(v, level)
                    hw.append("" if k == 0 else f"{100 * h:.1f} % ({k})" if np.isfinite(h) else f"- ({k})")
                ok = "yes" if int(ds["target_reached"].sel(figure=f, width_factor=wf, length=L)) else "no"
                sk = int(ds["seeds_skipped"].sel(figure=f, width_factor=wf, length=L)) if "seeds_skipped" in ds else 0
                n_txt = f"{n} (+{sk} skipped: no assembly)" if sk else f"{n}"
                out.append(f"| {int(f)} | {wf:g}x | {1e3 * L:.0f} | {n_txt} | {ok} | " + " | ".join(hw) + " |")
    return "\n".join(out) + "\n"


def extrapolation_markdown(rows):
    """The L -> inf fits as a Markdown table."""
    f = lambda v, d=0: "" if not np.isfinite(v) else f"{v:.{d}f}"
    out = ["| figure | W | estimator | shortest L (mm) | mean there (m/s) | fit c_inf (m/s) | 95 % CI | "
           "a (m^2/s) | chi2_red | cells c_inf (m/s) | 95 % CI | shortest / cells |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['figure']} | {r['width_factor']:g}x | {r['estimator']} | "
                   f"{f(1e3 * r['shortest_length'])} | {f(r['shortest_mean'])} | {f(r['c_inf'])} | "
                   f"{f(r['c_inf_low'])}..{f(r['c_inf_high'])} | {f(r['a'], 2)} | {f(r['chi2_red'], 2)} | "
                   f"{f(r['cell_c_inf'])} | {f(r['cell_c_inf_low'])}..{f(r['cell_c_inf_high'])} | "
                   f"{f(r['shortest_over_cell'], 3)} |")
    return "\n".join(out) + "\n"


# --- mechanisms of the size effect ----------------------------------------------------------
def _lowest_modes(K, m, keep, ry, k=40):
    """Lowest modes (w2, mass-normalised phi) of the free dofs ``keep`` (shift-invert Lanczos,
    a shift just below 0 so that floating clusters do no harm), enough to hold every mode up
    to 1.5 x the frequency of the mode of largest effective vertical mass (weights ``ry``)."""
    import scipy.sparse as sp
    from scipy.sparse.linalg import eigsh
    Kf = K[keep][:, keep].tocsc()
    mf = m[keep]
    n = Kf.shape[0]
    sigma = -1e-6 * float(np.mean(Kf.diagonal() / mf))
    while True:
        k = min(k, n - 2)
        w2, phi = eigsh(Kf, k=k, M=sp.diags(mf).tocsc(), sigma=sigma, which="LM",
                        v0=np.ones(n), tol=0.0)
        o = np.argsort(w2)
        w2, phi = w2[o], phi[:, o] / np.sqrt(np.einsum("ik,i,ik->k", phi[:, o], mf, phi[:, o]))
        j = int(np.argmax((phi.T @ (mf * ry[keep])) ** 2))
        if k >= n - 2 or w2[-1] > 2.25 * w2[j]:
            return w2, phi, j
        k *= 2


def column_mechanics(model, state, band=4e-3):
    """Diagnostics of the size effect for one built column (speeds 4 L f, L = sample span):

    * ``clamp``: the mode of largest effective vertical mass, driven layer held in x, y and
      rotation (as in every run and in ``study.tools.modal``);
    * ``roller``: the same with the driven layer held vertically only (free to slide and
      rotate): no lateral clamp, so no boundary layer of suppressed non-affine relaxation;
    * ``affine``: the Rayleigh quotient of the affine fixed-free shape
      u_y = sin(pi s / 2 L_a), u_x = theta = 0 (s: height above the driven line, L_a the
      acoustic length) -- an upper bound, the speed without any non-affine relaxation;
    * ``acoustic_over_span``: L_a / L, the length-convention factor;
    * ``base_energy_ratio``: the clamped mode's share of strain energy in the ``band`` above
      the driven line over the continuum's share (energy density ~ cos^2(pi s / 2 L_a)).
    """
    from dem import system as _sys
    pos = state.pos
    L = _sys.span(pos[:, 1], model.radius)
    driven = model.driven >= 0
    y_d = float(pos[driven, 1].mean())
    La = float((pos[:, 1] + model.radius).max() - y_d)
    K = _sys.linear_stiffness(pos, model.width, model.bonds)
    m = np.column_stack([model.mass, model.mass, model.inertia]).ravel()
    ry = np.tile([0.0, 1.0, 0.0], model.radius.size)
    live = K.diagonal() > 0
    out = {"acoustic_over_span": La / L}
    for name, held in (("clamp", np.repeat(driven, 3)),
                       ("roller", np.repeat(driven, 3) & (ry > 0))):
        keep = ~held & live
        w2, phi, j = _lowest_modes(K, m, keep, ry)
        out[name] = 4 * L * math.sqrt(max(w2[j], 0.0)) / (2 * math.pi)
        if name == "clamp":
            u = np.zeros(m.size)
            u[keep] = phi[:, j]
            i, jj, _, B, D = _sys.bond_matrices(pos, model.width, model.bonds)
            ue = u[_sys.bond_dofs(i, jj)]
            e = 0.5 * np.einsum("bk,bkl,bl->b", np.einsum("bki,bi->bk", B, ue), D,
                                np.einsum("bki,bi->bk", B, ue))
            s_mid = 0.5 * (pos[i, 1] + pos[jj, 1]) - y_d
            share = float(e[s_mid <= band].sum() / e.sum())
            cont = (band / 2 + La / (2 * math.pi) * math.sin(math.pi * band / La)) / (La / 2)
            out["base_energy_ratio"] = share / cont
    s_h = np.clip(pos[:, 1] - y_d, 0.0, None)
    phi_a = np.zeros(m.size)
    keep = ~np.repeat(driven, 3) & live
    phi_a[1::3] = np.sin(math.pi * s_h / (2 * La))
    phi_a[~keep] = 0.0
    w2a = float(phi_a @ (K @ phi_a)) / float(phi_a @ (m * phi_a))
    out["affine"] = 4 * L * math.sqrt(w2a) / (2 * math.pi)
    return out


def dispersion_ratios(bonds_cfg, rho, lengths, cell):
    """Bloch P phase speed along y at the column fundamental's wavenumber k = 2 pi / 4 L for
    each L, over the k -> 0 speed, on a periodic cell (``dem.bloch.plane_wave_branch``)."""
    from dem import bloch

    from .dispersion import cell_case
    sub, sb, rec = cell_case(cell, bonds_cfg)
    if not (rec["wraps_x"] and rec["wraps_y"]):
        return [math.nan] * len(lengths)
    c0, _ = bloch.acoustic_speeds(sub, sb, rho, (0.0, 1.0), 1e-4 * 2 * math.pi / min(sub.size))
    k = np.array([2 * math.pi / (4 * L) for L in lengths])
    res = bloch.plane_wave_branch(sub, sb, rho, (0.0, 1.0), k, polarisation="P", max_speed=2 * c0)
    return list(res["omega"] / k / c0)


MECHANISM_KEYS = ("clamp", "roller", "affine", "acoustic_over_span", "base_energy_ratio",
                  "dispersion_ratio", "line_modes")


def mechanism_study(raws, lengths, seeds, alpha, rho, cell_height=32e-3, log=_log_default):
    """Per figure, L and seed the diagnostics of :func:`column_mechanics`, the line speed and
    the Bloch dispersion ratio at k = 2 pi / 4 L (cell of ``cell_height`` of the same seed).
    Returns {figure: {key: array (n_lengths, n_seeds)}}."""
    from dem import bloch
    from dem.assembly import default_width
    from dem.simulate import build, make_assembly
    out = {f: {k: np.full((len(lengths), len(seeds)), np.nan) for k in MECHANISM_KEYS} for f in raws}
    for b, seed in enumerate(seeds):
        cell, _ = bloch.deposit_cell(height=cell_height, width=default_width(), seed=seed)
        for f, raw in raws.items():
            ratio = dispersion_ratios(raw_bonds(raw, alpha), rho, lengths, cell)
            for a, L in enumerate(lengths):
                cfg = column_config(raw, L, 1, seed, alpha, rho)
                model, state = build(cfg, make_assembly(cfg))
                res = column_mechanics(model, state)
                res["line_modes"] = column_modes(model, state)["line_modes"]
                res["dispersion_ratio"] = ratio[a]
                for k in MECHANISM_KEYS:
                    out[f][k][a, b] = res[k]
                log(f"mechanisms fig {f} L = {1e3 * L:.0f} mm seed {seed}: " +
                    ", ".join(f"{k} {res[k]:.4g}" for k in MECHANISM_KEYS))
    return out


MECHANISM_META = {
    "clamp": ("m s-1", "4 L f, mode of largest effective mass, driven layer held in x, y, rotation"),
    "roller": ("m s-1", "4 L f, mode of largest effective mass, driven layer held in y only"),
    "affine": ("m s-1", "4 L f of the Rayleigh quotient of the affine fixed-free shape"),
    "acoustic_over_span": ("1", "acoustic length (free top to driven line) over sample span"),
    "base_energy_ratio": ("1", "share of the mode's strain energy within 4 mm of the driven line "
                               "over the continuum's share"),
    "dispersion_ratio": ("1", "Bloch P phase speed at k = 2 pi / 4 L over the k -> 0 speed (32 mm cell)"),
    "line_modes": ("m s-1", "line speed from the modes (study.tools.modal.line_speed)"),
}


def mechanism_dataset(mech, lengths, seeds, spec):
    """The mechanism diagnostics as a Dataset (figure x length x seed)."""
    import xarray as xr

    from common import provenance
    figs = sorted(mech)
    data = {k: (("figure", "length", "seed"), np.stack([mech[f][k] for f in figs]),
                {"units": u, "long_name": ln}) for k, (u, ln) in MECHANISM_META.items()}
    ds = xr.Dataset(data, coords={
        "figure": ("figure", figs, {"units": "1", "long_name": "Trent (1989) figure"}),
        "length": ("length", list(lengths), {"units": "m", "long_name": "column length L"}),
        "seed": ("seed", list(seeds), {"units": "1", "long_name": "assembly seed"})})
    ds.attrs.update(provenance.attrs({"size_convergence": spec},
                                     method="size-effect mechanisms (study.paper.size.mechanism_study)"))
    return ds


def mechanism_markdown(mech, lengths, level=0.95):
    """Seed means (95 % t-interval half-widths) of the mechanism diagnostics."""
    out = []
    for f, d in mech.items():
        out += [f"### Fig. {f}", "", "| L (mm) | " + " | ".join(MECHANISM_KEYS) + " |",
                "|---|" + "---|" * len(MECHANISM_KEYS)]
        for a, L in enumerate(lengths):
            cells = []
            for k in MECHANISM_KEYS:
                m, lo, hi, n = mean_interval(d[k][a], level)
                d_ = 4 if abs(m) < 10 else 0
                cells.append(f"{m:.{d_}f} ± {0.5 * (hi - lo):.{d_}f}" if n > 1 else f"{m:.{d_}f}")
            out.append(f"| {1e3 * L:.0f} | " + " | ".join(cells) + " |")
        out.append("")
    return "\n".join(out) + "\n"


# --- figures ---------------------------------------------------------------------------------
def plot_speed_vs_length(ds, path, level=0.95):
    """Speed against L per estimator (seed means with 95 % intervals), one panel per figure,
    with the c_inf band of the largest periodic cell (c_inf itself falls with the cell size),
    each cell size's mean (crosses, at its height) and the line's 1/L extrapolation."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figs = list(ds["figure"].values)
    fig, axes = plt.subplots(1, len(figs), figsize=(5.2 * len(figs), 4.2), squeeze=False)
    marks = {"line_modes": "o", "modal": "s", "tof_threshold": "^", "tof_xcorr": "v"}
    for ax, f in zip(axes[0], figs):
        cell = ds["cell_speed"].sel(figure=f)
        Hb, wb = ds["cell_height"].values[-1], ds["cell_width_factor"].values[-1]
        cm, clo, chi, cn = mean_interval(cell.sel(cell_height=Hb, cell_width_factor=wb).values, level)
        if cn > 1:
            ax.axhspan(clo, chi, color="0.85",
                       label=f"c_inf, {1e3 * Hb:.0f} mm x {wb:g}W cells (n = {cn})")
            ax.axhline(cm, color="0.5", lw=1)
        for r in extrapolations(ds.sel(figure=[f]), level):
            if r["estimator"] == "line_modes" and np.isfinite(r["c_inf"]):
                x = 1e3 * float(ds["length"].values[-1]) * 1.6 * (1 + 0.05 * r["width_factor"])
                ax.errorbar([x], [r["c_inf"]], [[r["c_inf"] - r["c_inf_low"]],
                                                [r["c_inf_high"] - r["c_inf"]]],
                            fmt="*", ms=9, capsize=3, color="k" if r["width_factor"] > 1 else "0.4",
                            label=f"line_modes: c_inf + a/L fit, W = {r['width_factor']:g}x (at right)")
        for H in ds["cell_height"].values:
            for wf in ds["cell_width_factor"].values:
                m, lo, hi, n = mean_interval(cell.sel(cell_height=H, cell_width_factor=wf).values, level)
                if n > 1:
                    ax.errorbar([H * 1e3], [m], [[m - lo], [hi - m]], fmt="x", color="k", ms=5,
                                alpha=0.6)
        for k, wf in enumerate(ds["width_factor"].values):
            for e in ds["estimator"].values:
                sub = ds["speed"].sel(figure=f, width_factor=wf, estimator=e)
                stats_ = [mean_interval(sub.sel(length=L).values, level) for L in ds["length"].values]
                L = np.array([1e3 * L for L, s in zip(ds["length"].values, stats_) if s[3] > 0])
                if not L.size:
                    continue
                m = np.array([s[0] for s in stats_ if s[3] > 0])
                lo = np.array([s[1] for s in stats_ if s[3] > 0])
                hi = np.array([s[2] for s in stats_ if s[3] > 0])
                ax.errorbar(L * (1 + 0.03 * k), m, [m - lo, hi - m], marker=marks[str(e)],
                            ls="-" if k == 0 else "--", capsize=3,
                            label=f"{e}, W = {wf:g}x")
        ax.set_xscale("log", base=2)
        ax.set_xlabel("column length L (mm); cells: height")
        ax.set_ylabel("speed (m/s)")
        ax.set_title(f"Fig. {int(f)} microstructure")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_seed_spread(ds, path):
    """Seed-to-seed standard deviation (relative) against the number of discs, per estimator
    and width (solid: paper width, dashed: 2x; cells: squares), with the 1/sqrt(N) line of
    independent sub-volumes through the smallest column."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import ScalarFormatter
    figs = list(ds["figure"].values)
    fig, axes = plt.subplots(1, len(figs), figsize=(5.2 * len(figs), 4.2), squeeze=False)
    colours = dict(zip(list(ds["estimator"].values) + [CELL_ESTIMATOR], plt.rcParams["axes.prop_cycle"].by_key()["color"]))

    def spread(x):
        x = x[np.isfinite(x)]
        return x.std(ddof=1) / x.mean() if x.size > 1 else np.nan

    for ax, f in zip(axes[0], figs):
        for k, wf in enumerate(ds["width_factor"].values):
            for e in ds["estimator"].values:
                N = [column_discs(L, wf) for L in ds["length"].values]
                s = [spread(ds["speed"].sel(figure=f, length=L, width_factor=wf, estimator=e).values)
                     for L in ds["length"].values]
                ax.plot(N, 100 * np.array(s), "o" + ("-" if k == 0 else "--"), color=colours[str(e)],
                        label=f"{e}, W = {wf:g}x")
        for k, wf in enumerate(ds["cell_width_factor"].values):
            N = [column_discs(H, wf) for H in ds["cell_height"].values]
            s = [spread(ds["cell_speed"].sel(figure=f, cell_height=H, cell_width_factor=wf).values)
                 for H in ds["cell_height"].values]
            ax.plot(N, 100 * np.array(s), "s" + ("-" if k == 0 else "--"),
                    color=colours[CELL_ESTIMATOR], label=f"c_inf cells, W = {wf:g}x")
        Nmin = column_discs(float(ds["length"].values[0]), float(ds["width_factor"].values[0]))
        s0 = spread(ds["speed"].sel(figure=f, estimator="line_modes").isel(length=0, width_factor=0).values)
        if np.isfinite(s0):
            NN = np.geomspace(Nmin, 16 * Nmin, 10)
            ax.plot(NN, 100 * s0 * np.sqrt(Nmin / NN), "k:", label="1/sqrt(N) through line_modes, smallest")
        ax.set_xscale("log")
        ax.set_yscale("log")
        for axis in (ax.xaxis, ax.yaxis):
            axis.set_major_formatter(ScalarFormatter())
            axis.set_minor_formatter(ScalarFormatter())
        ax.tick_params(which="minor", labelsize=6)
        ax.set_xlabel("discs N (column, or cell of the same size)")
        ax.set_ylabel("seed spread, std / mean (%)")
        ax.set_title(f"Fig. {int(f)} microstructure")
        ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
