"""Snakemake: speed against mechanical coordination (CSV in SI with a commented header,
Markdown for people; both with their title, column legend and notes)."""
import sys

from common.io import read_netcdf
from study.pipeline.sweep_table import write_sweep_table

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
ds = read_netcdf(snakemake.input[0])
if ds.attrs.get("alpha_rho_warning"):
    print(f"WARNING AlphaRhoMismatch: {ds.attrs['alpha_rho_warning']}", flush=True)
write_sweep_table(ds, snakemake.output.csv, snakemake.output.md, snakemake.params.estimator)
