"""Snakemake: the sensitivity table from the sensitivity sweeps."""
from common.job import start

start(snakemake)      # log, named errors (no traceback), memory limit

from common.io import read_netcdf
from study.paper.sensitivity import rows
from study.tools.tables import write_rows

data = {n: read_netcdf(p) for n, p in zip(snakemake.params.names, snakemake.input)}
write_rows(rows(data), snakemake.output.csv, snakemake.output.md)
