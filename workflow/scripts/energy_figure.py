"""Snakemake: energy terms of the undamped 20 GPa run (Fig. 9), boundary work included."""
import sys
from pathlib import Path

from dem import plots
from common.io import read_netcdf

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
fig = plots.plot_energy(read_netcdf(snakemake.input[0]), title="Fig. 9: energy terms (Fig. 8 run)")
plots.save(fig, str(Path(snakemake.output[0]).with_suffix("")))
