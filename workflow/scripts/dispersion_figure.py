"""Snakemake: the dispersion figure of one paper figure (study/pipeline/figures.py)."""
import sys
from pathlib import Path

from common.io import read_netcdf
from dem import plots
from study.pipeline.figures import dispersion

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
ds = read_netcdf(snakemake.input[0])
plots.save(dispersion(ds, int(snakemake.wildcards.fig)), str(Path(snakemake.output[0]).with_suffix("")))
