"""Snakemake: the sensitivity table from the sensitivity sweeps."""
import sys

from common.io import read_netcdf
from study.paper.sensitivity import rows
from study.tools.tables import write_rows

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
data = {n: read_netcdf(p) for n, p in zip(snakemake.params.names, snakemake.input)}
write_rows(rows(data), snakemake.output.csv, snakemake.output.md)
