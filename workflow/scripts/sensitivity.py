"""Snakemake: the sensitivity table from the sensitivity sweeps."""
from common.job import start

start(snakemake)      # log, named errors (no traceback), memory limit

from common.io import read_netcdf
from study.paper.sensitivity import rows
from study.paper.legends import describe
from study.tools.tables import write_rows

data = {n: read_netcdf(p) for n, p in zip(snakemake.params.names, snakemake.input)}
table = rows(data)
write_rows(table, snakemake.output.csv, snakemake.output.md, **describe("sensitivity", table[0]),
           notes=["sweeps config/sweeps/sensitivity_*.yaml at alpha and disc density rho of their "
                  "calibration route (alpha_rho in each sweep file)"])
