"""Snakemake: the FEM twin of one case, with the seed-averaged fitted moduli."""
import sys

from continuum.run import run
from common.io import read_netcdf
from study.tools.link import fem_config

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
runs = [read_netcdf(p) for p in snakemake.input.runs]
cfg = fem_config(runs, read_netcdf(snakemake.input.moduli), snakemake.params.mesh_h)
ds = run(cfg, out=snakemake.output[0], overwrite=True)
print(cfg)
