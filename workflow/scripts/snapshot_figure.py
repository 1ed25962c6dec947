"""Snakemake: vertical velocity of every particle at six times (Figs. 5a-f, 7a-f), + VTU series."""
import sys
from pathlib import Path

from dem import export, plots
from common.io import read_netcdf

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
ds = read_netcdf(snakemake.input[0])
num = snakemake.wildcards.num
fig = plots.plot_snapshots(ds, title=f"Fig. {int(num)}a-f: vertical velocity of every particle")
stem = Path(snakemake.output[0]).with_suffix("")
plots.save(fig, str(stem))
vtu = Path(snakemake.output[0]).parent.parent / "vtu" / f"fig{num}_snapshots"
vtu.parent.mkdir(parents=True, exist_ok=True)
export.run_snapshots(str(vtu), ds)
