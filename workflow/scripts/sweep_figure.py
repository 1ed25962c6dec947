"""Snakemake: the figures of one sweep (study/pipeline/figures.py), laid out from its dimensions."""
import sys
from pathlib import Path

from common.io import read_netcdf
from dem import plots
from study.pipeline.figures import FIGURES, view

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
ds = read_netcdf(snakemake.input[0])
v = view(ds, snakemake.params.estimator)
print(f"x: {v.x.path}{' (as z_mech)' if v.x_is_zmech else ''}; colour: {v.colour.path if v.colour else '-'}; "
      f"panels: {[d.path for d in v.facets]}; fixed: {[d.path for d in v.fixed]}", flush=True)
for name, path in snakemake.output.items():
    plots.save(FIGURES[name](v), str(Path(path).with_suffix("")))
