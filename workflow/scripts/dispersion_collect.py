"""Snakemake: the per-seed dispersion files -> results/paper/dispersion.nc."""
import sys

from common.io import read_netcdf, write_netcdf
from study.paper.dispersion import combine

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
ds = combine([read_netcdf(f) for f in snakemake.input])
write_netcdf(ds, snakemake.output[0], overwrite=True)
print(ds["oracle_max_abs_rel_error"].to_series())
