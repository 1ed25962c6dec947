"""Snakemake: the dispersion of every configured paper figure on one seed's periodic cell,
with alpha and rho of the configured calibration route."""
import json
import sys

from common.config import set_dotted
from common.io import read_netcdf, write_netcdf
from dem.config import load_raw, resolve
from study import dispersion

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
p = snakemake.params
cal = json.load(open(snakemake.input.cal))
if p.route not in cal or not isinstance(cal[p.route], dict):
    routes = [k for k, v in cal.items() if isinstance(v, dict) and "alpha" in v]
    raise ValueError(f"config field dispersion.calibration = {p.route!r}: no such route in "
                     f"{snakemake.input.cal}; allowed: {routes}")
alpha, rho = float(cal[p.route]["alpha"]), float(cal[p.route]["density"])
figs = {}
for f, path in zip(p.figures, snakemake.input.configs):       # figNN.yaml, in figure order
    raw = load_raw(path)
    set_dotted(raw, "bonds.alpha", alpha)
    set_dotted(raw, "material.density", rho)
    figs[int(f)] = resolve(raw)        # the schema's defaults (poisson...) filled in
seed = int(snakemake.wildcards.seed)
cells = {seed: dispersion.cell_from_dataset(read_netcdf(snakemake.input.cell))}
length = float(figs[min(figs)]["assembly"]["random"].get("length", 32e-3))
ds = dispersion.dispersion_dataset(figs, [seed], k=dispersion.wavenumbers(length, int(p.n_k)),
                                   cells=cells, log=lambda m: print(m, flush=True))
ds.attrs.update(calibration=p.route, alpha=alpha, density=rho)
write_netcdf(ds, snakemake.output[0], overwrite=True)
