"""Snakemake: the doubly periodic cell of one seed (dem.bloch.deposit_cell), for the
dispersion and effective-medium rules."""
from common.job import start

start(snakemake)      # log, named errors (no traceback), memory limit

from common.io import write_netcdf
from dem.config import load_raw
from study.paper.dispersion import cell_dataset, make_cell

raw = dict(load_raw(snakemake.input.base)["assembly"].get("random") or {})
seed = int(snakemake.wildcards.seed)
cell, info = make_cell(raw, seed)
write_netcdf(cell_dataset(cell, info, seed, {"assembly.random": raw, "seed": seed}),
             snakemake.output[0], overwrite=True)
print(f"seed {seed}: {cell.n} discs, cell {cell.size[0]:.4g} x {cell.size[1]:.4g} m, {info}")
