"""Snakemake: DEM vs FEM vs Eq. 3 for one case."""
from common.job import start

start(snakemake)      # log, named errors (no traceback), memory limit
import json
import os
from pathlib import Path

from dem import plots
from common.io import read_netcdf
from study.tools.compare import compare, plot_overlay

fig = int(snakemake.wildcards.fig)
runs = [read_netcdf(p) for p in snakemake.input.runs]
row, curves = compare(fig, runs, read_netcdf(snakemake.input.speeds),
                      read_netcdf(snakemake.input.moduli), read_netcdf(snakemake.input.fem))
plots.save(plot_overlay(fig, curves), str(Path(snakemake.output.png).with_suffix("")))
tmp = snakemake.output.json + ".tmp"
with open(tmp, "w") as fh:
    json.dump(row, fh, indent=2)
os.replace(tmp, snakemake.output.json)
print(json.dumps(row, indent=2))
