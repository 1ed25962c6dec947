"""Snakemake: every wave-speed estimator on one run."""
import sys

from dem import study
from dem.io import read_netcdf, write_netcdf

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
run = read_netcdf(snakemake.input[0])
ds = study.speed_dataset(run)
write_netcdf(ds, snakemake.output[0], overwrite=True)
print(ds["wave_speed"].to_series())
