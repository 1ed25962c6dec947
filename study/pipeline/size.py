"""The size-convergence study as the workflow runs it: per (length, width) column set and per
(height, width) cell set, seeds drawn until the interval is within +-target (one job each,
``workflow/rules/size.smk``), the parts collected into the study's Dataset; or all of it in one
process (:func:`run_study`). The study itself: ``study.paper.size``."""
from __future__ import annotations

import time

from study.paper.size.cells import cell_speeds, raw_bonds
from study.paper.size.columns import AssemblyUnavailable, column_estimates
from study.paper.size.dataset import CELL_ESTIMATOR, study_dataset
from study.tools.stats import sequential_seeds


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


def study_figures(spec, paper_configs=None):
    """{figure: raw config} of the study's figures."""
    from study.paper.facts import PAPER_CONFIGS, figure_config
    folder = PAPER_CONFIGS if paper_configs is None else paper_configs
    return {int(f): figure_config(f, folder) for f in spec["figures"]}


def alpha_rho(spec, calibration=None):
    """(alpha, rho, source) of the study: ``alpha`` and ``density`` of the block if both are set
    (source "config"), else the calibration route ``spec["calibration"]`` of the calibration.json
    at ``calibration`` (source: the route)."""
    from study.paper.calibration import fixed_or_route
    return fixed_or_route(spec, calibration, "size_convergence")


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
