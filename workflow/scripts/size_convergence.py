"""Snakemake: the size-convergence study -> size_convergence.{csv,md,nc} and its two figures."""
import sys
import time

from common.io import write_netcdf
from study import size
from study.tables import write_rows

sys.stdout = sys.stderr = open(snakemake.log[0], "w", buffering=1)
out = snakemake.output
t0 = time.perf_counter()
ds = size.run_study(dict(snakemake.params.spec), snakemake.params.paper_configs)
ds.attrs["wall_time_s"] = time.perf_counter() - t0
fits = size.extrapolations(ds)
ds.attrs["extrapolation_markdown"] = size.extrapolation_markdown(fits)
size.plot_speed_vs_length(ds, out.speed)
size.plot_seed_spread(ds, out.spread)
write_netcdf(ds, out.nc)
write_rows(size.summary_rows(ds), out.csv, None, size.CSV_COLUMNS)
with open(out.md + ".tmp", "w") as fh:
    fh.write("# Size convergence\n\nSeed means with 95 % t-intervals: see size_convergence.csv.\n\n"
             "## Extrapolation c(L) = c_inf + a / L\n\n" + ds.attrs["extrapolation_markdown"])
import os
os.replace(out.md + ".tmp", out.md)
print(f"size convergence: {time.perf_counter() - t0:.1f} s", flush=True)
