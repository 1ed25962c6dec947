"""Snakemake: paper.nc -> wave_speeds.csv and wave_speeds.md."""
import sys

from common.io import read_netcdf
from study.tables import table_rows, write_table

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
rows = table_rows(read_netcdf(snakemake.input[0]))
write_table(rows, snakemake.output.csv, snakemake.output.md)
