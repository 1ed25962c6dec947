"""Snakemake: speed against mechanical coordination (CSV in SI, Markdown for people)."""
import sys

from common.io import read_netcdf
from study.tables import sweep_markdown, sweep_rows, write_markdown, write_rows

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
ds = read_netcdf(snakemake.input[0])
rows = sweep_rows(ds, snakemake.params.estimator)
params = [c for c in ds.coords if ds[c].attrs.get("config_path")]
write_rows(rows, snakemake.output.csv)
write_markdown(sweep_markdown(rows, params), snakemake.output.md)
