"""Snakemake: the per-seed dispersion files -> results/paper/dispersion.nc."""
from common.job import start

start(snakemake)      # log, named errors (no traceback), memory limit

from common.io import read_netcdf, write_netcdf
from study.paper.dispersion import combine

ds = combine([read_netcdf(f) for f in snakemake.input])
write_netcdf(ds, snakemake.output[0], overwrite=True)
print(ds["oracle_max_abs_rel_error"].to_series())
