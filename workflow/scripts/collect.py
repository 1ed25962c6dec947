"""Snakemake: all per-figure speeds -> results/paper/paper.nc."""
from common.job import start

start(snakemake)      # log, named errors (no traceback), memory limit
import itertools

from study.pipeline.collect import collect
from common.io import write_netcdf

p = snakemake.params
files = dict(zip(itertools.product(p.cals, p.figs), snakemake.input.speeds))
ds = collect(files, list(p.cals), p.figs, p.seeds)
write_netcdf(ds, snakemake.output[0], overwrite=True)
print(ds)
