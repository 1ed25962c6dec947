"""Snakemake: diagnostics of the size effect -> size_mechanisms.{nc,md} (study.size)."""
import os
import sys

from common.io import write_netcdf
from study import size
from study.paper import figure_config

sys.stdout = sys.stderr = open(snakemake.log[0], "w", buffering=1)
spec = dict(snakemake.params.spec)
m = spec["mechanisms"]
raws = {int(f): figure_config(f, snakemake.params.paper_configs) for f in spec["figures"]}
seeds = list(range(spec["first_seed"], spec["first_seed"] + int(m["seeds"])))
mech = size.mechanism_study(raws, m["lengths"], seeds, spec["alpha"], spec["density"])
write_netcdf(size.mechanism_dataset(mech, m["lengths"], seeds, spec), snakemake.output.nc)
with open(snakemake.output.md + ".tmp", "w") as fh:
    fh.write("# Size-effect mechanisms (seed means ± 95 % half-widths)\n\n"
             + size.mechanism_markdown(mech, m["lengths"]))
os.replace(snakemake.output.md + ".tmp", snakemake.output.md)
