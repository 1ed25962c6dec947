"""Snakemake: the dispersion of every configured paper figure on one seed's periodic cell,
with alpha and rho of the configured calibration route."""
from common.job import start

start(snakemake)      # log, named errors (no traceback), memory limit

from inspect import signature

from common.config import set_dotted
from common.io import read_netcdf, write_netcdf
from dem.assembly import random_assembly
from dem.config import load_raw, resolve
from study.paper.calibration import route_parameters
from study.paper import dispersion

p = snakemake.params
alpha, rho = route_parameters(snakemake.input.cal, p.route, "dispersion.calibration")
figs = {}
for f, path in zip(p.figures, snakemake.input.configs):       # figNN.yaml, in figure order
    raw = load_raw(path)
    set_dotted(raw, "bonds.alpha", alpha)
    set_dotted(raw, "material.density", rho)
    figs[int(f)] = resolve(raw)        # the schema's defaults (poisson...) filled in
seed = int(snakemake.wildcards.seed)
cells = {seed: dispersion.cell_from_dataset(read_netcdf(snakemake.input.cell))}
# an absent assembly.random.length is the generator's own default (dem.assembly.random_assembly)
length = float(figs[min(figs)]["assembly"]["random"].get(
    "length", signature(random_assembly).parameters["length"].default))
ds = dispersion.dispersion_dataset(figs, [seed], k=dispersion.wavenumbers(length, int(p.n_k)),
                                   cells=cells, log=lambda m: print(m, flush=True))
ds.attrs.update(calibration=p.route, alpha=alpha, density=rho)
write_netcdf(ds, snakemake.output[0], overwrite=True)
