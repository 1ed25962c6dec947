"""A synthetic sweep Dataset shaped as results/<sweep>/sweep.nc (study.pipeline.collect.collect_sweep), for
cheap tests of the sweep tables and figures: no DEM run."""
import itertools
import math

import numpy as np
import xarray as xr

ESTIMATORS = ["line_modes", "modal", "resonance"]


def sweep_dataset(grid, seeds=(0, 1, 2), invalid=None, speed=None, name="synthetic", attrs=None):
    """``grid`` = {dim: (config path, levels, units)}; ``invalid(point) -> reason or ''``;
    ``speed(point, seed) -> m/s`` (default: rises with every swept value, sqrt(E) if swept)."""
    dims = list(grid) + ["seed"]
    shape = tuple(len(v[1]) for v in grid.values()) + (len(seeds),)
    rng = np.random.default_rng(0)
    speed = speed or (lambda p, s: 1000.0 * math.sqrt(p.get("modulus", 1e10) / 1e10)
                      * (1 + 0.3 * sum((k + 1) * v / (max(grid[d][1]) or 1) for k, (d, v) in enumerate(p.items()) if d != "modulus"))
                      * (1 + 0.02 * (s - 1)))
    out = {k: np.full(shape, np.nan) for k in (
        "valid", "bond_modulus", "disc_density", "bond_alpha", "eq3_speed_bond", "bond_count", "coordination",
        "mechanical_coordination", "fem_speed", "misfit", "dem_speed_acoustic", "eq3_speed_fitted",
        "static_speed", "C22", "C22_affine")}
    ws = np.full(shape[:-1] + (len(ESTIMATORS), len(seeds)), np.nan)
    reason = np.full(shape, "", dtype=object)
    pid = np.full(shape, "", dtype=object)
    k = 0
    for idx in itertools.product(*[range(n) for n in shape[:-1]]):
        p = {d: grid[d][1][i] for d, i in zip(grid, idx)}
        why = invalid(p) if invalid else ""
        for j, s in enumerate(seeds):
            at = idx + (j,)
            pid[at] = f"p{k:04d}"
            k += 1
            E = p.get("modulus", 1e10)
            out["bond_modulus"][at] = E
            out["disc_density"][at] = p.get("density", 27400.0)
            out["bond_alpha"][at] = p.get("alpha", 0.9)
            out["eq3_speed_bond"][at] = 2000.0 * math.sqrt(E / 1e10)
            out["bond_count"][at] = 60 + 10 * idx[0] + s
            out["coordination"][at] = 3.0 + 0.4 * idx[0] + 0.05 * s
            out["valid"][at] = 0 if why else 1
            reason[at] = why
            if why:
                continue
            c = speed(p, s)
            out["mechanical_coordination"][at] = 2.8 + 0.5 * idx[0] + 0.05 * s
            ws[idx + (slice(None), j)] = [c, 1.1 * c, 0.95 * c]
            out["dem_speed_acoustic"][at] = 0.9 * c
            out["fem_speed"][at] = 0.9 * c * (1.05 + 0.01 * rng.standard_normal())
            out["eq3_speed_fitted"][at] = 0.9 * c * 1.1
            out["static_speed"][at] = 0.9 * c * 1.02
            out["misfit"][at] = 1.5 + 0.1 * s
            out["C22"][at] = 0.2 * E * (1 + 0.1 * idx[0])
            out["C22_affine"][at] = 0.5 * E * (1 + 0.1 * idx[0])
    var = lambda v, u="1": (dims, v, {"units": u, "long_name": "synthetic"})
    data = {k: var(v) for k, v in out.items()}
    data["wave_speed"] = (dims[:-1] + ["estimator", "seed"], ws, {"units": "m s-1", "long_name": "synthetic"})
    data["invalid_reason"] = var(reason)
    coords = {d: (d, list(lv), {"config_path": path, "units": u, "long_name": path}) for d, (path, lv, u) in grid.items()}
    coords.update(seed=("seed", list(seeds), {"units": "1", "long_name": "assembly seed"}),
                  estimator=("estimator", ESTIMATORS, {"units": "1", "long_name": "wave-speed estimator"}),
                  point_id=(dims, pid, {"units": "1", "long_name": "job id"}))
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update({"title": f"bondwave sweep {name}", "headline_estimator": "line_modes", **(attrs or {})})
    return ds


def poisson_alpha(**kw):
    return sweep_dataset({"poisson": ("bonds.poisson", [0.1, 0.2, 0.3], "1"),
                          "alpha": ("bonds.alpha", [0.5, 0.9], "1")}, name="poisson_alpha", **kw)


def microstructure(seeds=(0, 1, 2), **kw):
    return sweep_dataset({"cutoff_gap": ("bonds.cutoff_gap", [1.25e-4, 2.5e-4, 5e-4], "m"),
                          "intact_fraction": ("bonds.intact_fraction", [1.0, 0.8], "1"),
                          "modulus": ("bonds.modulus", [1e10, 2e10], "Pa")}, seeds=seeds,
                         invalid=lambda p: "fallen apart: only 17 % of the discs" if p["cutoff_gap"] < 2e-4 else "",
                         name="micro", **kw)
