"""Snakemake: every batch of a sweep -> results/<sweep>/sweep.nc (complete sweeps only)."""
import json
import sys
import warnings
from pathlib import Path

from common.io import read_netcdf, write_netcdf
from study import sweeps
from study.collect import collect_sweep

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
sweep = sweeps.load(snakemake.input.sweep)
parts = [read_netcdf(p) for p in snakemake.input.batches]
ds = collect_sweep(sweep, parts, config_text=Path(snakemake.input.sweep).read_text())
ds.attrs["headline_estimator"] = sweep["estimator"]      # study.tables.headline: the tables' default
# the (alpha, rho) pair the points start from, and whether a swept alpha left rho behind
cal_files = list(getattr(snakemake.input, "cal", []))
cal = json.load(open(cal_files[0])) if cal_files else None
alpha, rho = sweeps.alpha_rho(sweep, cal)
msg = sweeps.alpha_rho_warning(sweep, alpha, rho)
ds.attrs.update(alpha_rho_alpha=alpha, alpha_rho_density=rho, alpha_rho_warning=msg)
if msg:
    print(f"WARNING AlphaRhoMismatch: {msg}", flush=True)
    warnings.warn(msg, sweeps.AlphaRhoMismatch, stacklevel=1)
write_netcdf(ds, snakemake.output[0], overwrite=True)
print(ds)
