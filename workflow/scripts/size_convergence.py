"""Snakemake: collect a size study's column and cell jobs -> size_convergence.{csv,md,nc} and two figures."""
from common.job import start

start(snakemake)      # log, named errors (no traceback), memory limit
import json
import os
import time

from common.io import write_netcdf
from study.paper.size import dataset, figures, markdown
from study.pipeline import size
from study.paper.legends import describe
from study.tools.tables import write_rows

out = snakemake.output
spec = dict(snakemake.params.spec)
t0 = time.perf_counter()
parts = [json.load(open(p)) for p in snakemake.input.parts]
ds = size.collect_parts(parts, spec)
fits = dataset.extrapolations(ds)
ds.attrs["extrapolation_markdown"] = markdown.extrapolation_markdown(fits)
figures.plot_speed_vs_length(ds, out.speed)
figures.plot_seed_spread(ds, out.spread)
write_netcdf(ds, out.nc, overwrite=True)
write_rows(dataset.summary_rows(ds), out.csv, None, dataset.CSV_COLUMNS, **describe("size_convergence", dataset.CSV_COLUMNS),
           notes=[f"alpha = {ds.attrs['alpha']:.4f}, disc density rho = {ds.attrs['density']:.0f} kg/m3 "
                  f"({ds.attrs['alpha_density_source']})"])
with open(out.md + ".tmp", "w") as fh:
    fh.write(f"# Size convergence\n\nalpha = {ds.attrs['alpha']:.4f}, rho = {ds.attrs['density']:.0f} kg/m3 "
             f"({ds.attrs['alpha_density_source']}). Seed means with 95 % t-intervals: see "
             "size_convergence.csv.\n\n" + markdown.interval_markdown(ds) +
             "\n## Extrapolation c(L) = c_inf + a / L\n\n" + ds.attrs["extrapolation_markdown"])
os.replace(out.md + ".tmp", out.md)
print(f"size convergence collected: {time.perf_counter() - t0:.1f} s", flush=True)
