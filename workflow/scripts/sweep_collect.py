"""Snakemake: every batch of a sweep -> results/<sweep>/sweep.nc (complete sweeps only)."""
import sys
from pathlib import Path

from common.io import read_netcdf, write_netcdf
from study import sweeps
from study.collect import collect_sweep

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
sweep = sweeps.load(snakemake.input.sweep)
parts = [read_netcdf(p) for p in snakemake.input.batches]
ds = collect_sweep(sweep, parts, config_text=Path(snakemake.input.sweep).read_text())
ds.attrs["headline_estimator"] = sweep["estimator"]      # study.tables.headline: the tables' default
write_netcdf(ds, snakemake.output[0], overwrite=True)
print(ds)
