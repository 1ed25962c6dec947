"""Snakemake: paper.nc -> wave_speeds.csv and wave_speeds.md."""
import sys

from dem import study
from common.io import read_netcdf

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
rows = study.table_rows(read_netcdf(snakemake.input[0]))
study.write_table(rows, snakemake.output.csv, snakemake.output.md)
