"""Snakemake: every batch of a sweep -> results/<sweep>/sweep.nc (complete sweeps only)."""
from common.job import start

start(snakemake)      # log, named errors (no traceback), memory limit
import json
import warnings
from pathlib import Path

from common.io import read_parts, write_netcdf
from study.pipeline import sweeps
from study.pipeline.collect import collect_sweep

sweep = sweeps.load(snakemake.input.sweep)
# every batch must be a whole netCDF with the variables the others have: a damaged one is named
parts = read_parts(snakemake.input.batches, needs=("point", "wave_speed", "valid"))
ds = collect_sweep(sweep, parts, config_text=Path(snakemake.input.sweep).read_text())
ds.attrs["headline_estimator"] = sweep["estimator"]      # study.pipeline.sweep_table.headline: the tables' default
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
