"""Collected datasets: the paper study's paper.nc (calibration x figure x seed x estimator)."""
from __future__ import annotations

import numpy as np

from study.paper.facts import NU_EQ3, RHO_EQ3, paper_table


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
                        "long_name": "the paper's own comparison: Eq. 3 speed of the bond material "
                                     "(nu 0.18, rho 2400 kg/m3, not the DEM's density)"})
    versions = sorted({v.strip() for d in parts.values()
                       for v in d.attrs.get("code_version", "unknown").split(",")})
    ds.attrs = {"code_version": ", ".join(versions),
                "length_convention": "L = sample length (32 mm), as the paper"}
    return ds


# --- sweeps ---------------------------------------------------------------------------
UNITS = {"bonds.modulus": "Pa", "bonds.cutoff_gap": "m", "bonds.intact_fraction": "1",
         "bonds.alpha": "1", "bonds.poisson": "1", "bonds.surface_energy": "J m-2",
         "material.density": "kg m-3", "damping.ratio": "1", "damping.frequency": "Hz",
         "damping.local": "1", "assembly.random.n": "1", "assembly.random.radius": "m",
         "assembly.random.length": "m", "assembly.random.width": "m", "time.t_end": "s",
         "output.interval": "s", "output.regions.thickness": "m", "output.regions.n": "1"}


class SweepIncomplete(RuntimeError):
    """Points of a sweep have no result yet; the message lists them."""


def dim_names(paths) -> dict:
    """{dotted path: dimension name}: the last component, unless two paths share it."""
    last = [p.split(".")[-1] for p in paths]
    return {p: (l if last.count(l) == 1 else p.replace(".", "_")) for p, l in zip(paths, last)}


def _long_name(path: str) -> str:
    from .sweeps import _run_schema
    node = _run_schema()
    for k in path.split("."):
        node = (node.get("properties") or {}).get(k, {})
    return node.get("description", path)


def _missing_like(ds):
    """A copy of one point's Dataset with every value unknown (NaN, or 'missing' for text)."""
    out = ds.copy(deep=True)
    for v in out.data_vars:
        kind = out[v].dtype.kind
        out[v].values = (np.full(out[v].shape, "point not computed", dtype=object) if kind in "OUS"
                         else np.full(out[v].shape, np.nan))
    out["valid"].values = np.zeros(out["valid"].shape)
    return out


def collect_sweep(sweep: dict, parts, allow_missing=False, config_text: str = ""):
    """One Dataset of a sweep from per-batch Datasets (dim ``job``, coordinate ``point``).

    Grid sweeps: the swept parameters and ``seed`` are dimensions; explicit point lists:
    dims ``point`` x ``seed`` with the parameters as coordinates on ``point``. A job without
    a result raises :class:`SweepIncomplete` naming it, or with ``allow_missing`` stays in
    the dataset as NaN with ``computed = 0`` and is listed in the ``missing_points`` attribute.
    """
    import datetime as _dt

    import xarray as xr

    from .sweeps import parameters
    have = {}
    for ds in parts:
        for k, pid in enumerate(ds["point"].values):
            have[str(pid)] = ds.isel(job=k)
    rows = sweep["rows"]
    missing = [r for r in rows if r["point"] not in have]
    names = parameters(sweep)
    describe = lambda r: f"{r['point']} (" + ", ".join(f"{n} = {r[n]}" for n in names) + f", seed {r['seed']})"
    if missing and (not allow_missing or not have):
        raise SweepIncomplete(f"sweep {sweep['name']}: {len(missing)} of {len(rows)} points have no "
                              "result: " + "; ".join(describe(r) for r in missing))
    template = next(iter(have.values()))
    jobs = [have.get(r["point"]) if r["point"] in have else _missing_like(template) for r in rows]
    for d in jobs:
        d.attrs = {}
        for v in d.data_vars:       # text as objects: concat would cut every string to the first's width
            if d[v].dtype.kind in "US":
                d[v] = d[v].astype(object)
    ds = xr.concat([d.drop_vars("point", errors="ignore") for d in jobs], dim="job",
                   coords="minimal", compat="override", combine_attrs="override")
    ds["computed"] = ("job", [int(r["point"] in have) for r in rows],
                      {"units": "1", "long_name": "1 if the point has a result"})
    dims = dim_names(names)
    coords = {"point_id": ("job", [r["point"] for r in rows]),
              "seed": ("job", [int(r["seed"]) for r in rows])}
    for n in names:
        coords[dims[n]] = ("job", [r[n] for r in rows])
    ds = ds.assign_coords(coords)
    if "grid" in sweep:
        ds = ds.set_index(job=[dims[n] for n in names] + ["seed"]).unstack("job")
        ds = ds.transpose(*[dims[n] for n in names], "seed", ...)
    else:
        n_seed = len(sweep["seeds"])
        ds = ds.assign_coords(point=("job", [k // n_seed for k in range(len(rows))]))
        per_point = {dims[n]: ("point", [rows[k * n_seed][n] for k in range(len(rows) // n_seed)])
                     for n in names}
        ds = ds.drop_vars([dims[n] for n in names]).set_index(job=["point", "seed"]).unstack("job")
        ds = ds.assign_coords(per_point)
        ds["point"].attrs = {"units": "1", "long_name": "sweep point (parameter combination)"}
    for n in names:
        ds[dims[n]].attrs = {"units": UNITS.get(n, "1"), "long_name": _long_name(n), "config_path": n}
    ds["seed"].attrs = {"units": "1", "long_name": "assembly seed"}
    ds["point_id"].attrs = {"units": "1", "long_name": "job id of the point in points.csv"}
    ds["estimator"].attrs = {"units": "1", "long_name": "wave-speed estimator"}
    versions = sorted({v.strip() for p in parts for v in str(p.attrs.get("code_version", "unknown")).split(",")})
    ds.attrs = {
        "Conventions": "CF-1.10",
        "title": f"bondwave sweep {sweep['name']}",
        "code_version": ", ".join(versions),
        "sweep_file": sweep["_file"],
        "sweep_config": config_text,
        "alpha_rho_source": sweep["alpha_rho"]["source"],
        "created": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "missing_points": "; ".join(describe(r) for r in missing),
        "length_convention": "L = sample length (the paper's); dem_speed_acoustic and fem_speed use the acoustic length",
    }
    return ds
