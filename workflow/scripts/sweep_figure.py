"""Snakemake: the figures of one sweep (study/figures.py)."""
import sys
from pathlib import Path

from common.io import read_netcdf
from dem import plots
from study.figures import FIGURES
from study.tables import sweep_frame, sweep_rows

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
ds = read_netcdf(snakemake.input[0])
data = {"rows": sweep_rows(ds, snakemake.params.estimator), "frame": sweep_frame(ds, snakemake.params.estimator)}
for name, path in snakemake.output.items():
    kind, draw = FIGURES[name]
    plots.save(draw(data[kind]), str(Path(path).with_suffix("")))
