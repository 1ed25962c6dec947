"""Snakemake: one sweep figure (study/figures.py)."""
import sys
from pathlib import Path

from dem import plots
from common.io import read_netcdf
from study.figures import FIGURES
from study.tables import sweep_frame, sweep_rows

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
ds = read_netcdf(snakemake.input[0])
kind, draw = FIGURES[snakemake.wildcards.plot]
data = sweep_rows(ds, snakemake.params.estimator) if kind == "rows" else sweep_frame(ds, snakemake.params.estimator)
plots.save(draw(data), str(Path(snakemake.output[0]).with_suffix("")))
