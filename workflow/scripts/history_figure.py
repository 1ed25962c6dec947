"""Snakemake: six-region velocity histories of one run (Figs. 4, 6, 8, 10, 11, 12 style)."""
import sys
from pathlib import Path

from dem import plots
from common.io import read_netcdf

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
ds = read_netcdf(snakemake.input[0])
fig = plots.plot_histories(ds, title=f"Fig. {int(snakemake.wildcards.fig)} ({ds.attrs['calibration']}, "
                                     f"seed {ds.attrs['seed']})")
plots.save(fig, str(Path(snakemake.output[0]).with_suffix("")))
