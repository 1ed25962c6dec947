"""Collected datasets: the paper study's paper.nc (calibration x figure x seed x estimator)."""
from __future__ import annotations

import numpy as np

from .paper import NU_EQ3, RHO_EQ3, paper_table


def collect(files: dict, cals, figs, seeds) -> "xr.Dataset":
    """Stack per-figure speed datasets {(cal, fig): path} (dims seed x estimator) into one
    Dataset with dims calibration x figure x seed x estimator, plus the paper's values."""
    import xarray as xr

    from continuum.elastic import eq3_speed
    from dem.io import read_netcdf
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
