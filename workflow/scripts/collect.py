"""Snakemake: all per-figure speeds -> results/paper/paper.nc."""
import itertools
import sys

from study.pipeline.collect import collect
from common.io import write_netcdf

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
p = snakemake.params
files = dict(zip(itertools.product(p.cals, p.figs), snakemake.input.speeds))
ds = collect(files, list(p.cals), p.figs, p.seeds)
write_netcdf(ds, snakemake.output[0], overwrite=True)
print(ds)
