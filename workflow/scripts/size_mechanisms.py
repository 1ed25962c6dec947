"""Snakemake: diagnostics of the size effect -> size_mechanisms.{nc,md} (study.paper.size.mechanisms)."""
from common.job import start

start(snakemake)      # log, named errors (no traceback), memory limit
import os

from common.io import write_netcdf
from study.paper.facts import figure_config
from study.paper.size import mechanisms
from study.pipeline.size import alpha_rho

spec = dict(snakemake.params.spec)
m = spec["mechanisms"]
raws = {int(f): figure_config(f, snakemake.params.paper_configs) for f in spec["figures"]}
seeds = list(range(spec["first_seed"], spec["first_seed"] + int(m["seeds"])))
alpha, rho, source = alpha_rho(spec, snakemake.input.cal[0] if snakemake.input.cal else None)
mech = mechanisms.mechanism_study(raws, m["lengths"], seeds, alpha, rho)
ds = mechanisms.mechanism_dataset(mech, m["lengths"], seeds, spec)
ds.attrs.update(alpha=alpha, density=rho, alpha_density_source=source)
write_netcdf(ds, snakemake.output.nc, overwrite=True)
with open(snakemake.output.md + ".tmp", "w") as fh:
    fh.write("# Size-effect mechanisms (seed means ± 95 % half-widths)\n\n"
             + mechanisms.mechanism_markdown(mech, m["lengths"]))
os.replace(snakemake.output.md + ".tmp", snakemake.output.md)
