"""Snakemake: the FEM twin of one case, with the seed-averaged fitted moduli."""
from common.job import start

start(snakemake)      # log, named errors (no traceback), memory limit

from continuum.run import run
from common.io import read_netcdf
from study.tools.link import fem_config

runs = [read_netcdf(p) for p in snakemake.input.runs]
cfg = fem_config(runs, read_netcdf(snakemake.input.moduli), snakemake.params.mesh_h)
ds = run(cfg, out=snakemake.output[0], overwrite=True)
print(cfg)
