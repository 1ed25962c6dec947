"""Snakemake: moduli and P speed against coordination on the periodic cells, the affine bound,
the threshold-law fit (study/paper/emt.py) -> effective_medium.csv/.md, fit CSV and figure."""
from common.job import start

start(snakemake)      # log, named errors (no traceback), memory limit
import os
from pathlib import Path

from common.io import read_netcdf
from dem import plots
from dem.config import load_raw, resolve
from study.paper.calibration import route_parameters
from study.paper import dispersion, emt
from study.pipeline.figures import effective_medium
from study.paper.legends import describe
from study.tools.tables import write_rows

p = snakemake.params
alpha, rho = route_parameters(snakemake.input.cal, p.route, "effective_medium.calibration")
cfg = resolve(load_raw(snakemake.input.config))
E, nu = float(cfg["bonds"]["modulus"]), float(cfg["bonds"]["poisson"])
radius = float(cfg["assembly"]["random"]["radius"])
cells = {}
for f in snakemake.input.cells:
    ds = read_netcdf(f)
    cells[int(ds.attrs["seed"])] = dispersion.cell_from_dataset(ds)[0]
rows = emt.cases(cells, alpha, rho, E, nu, radius, p.cutoffs, p.intact, log=lambda m: print(m, flush=True))
summ = emt.summary(rows, E)
fit_rows = emt.fits(rows, E, "z_mech") + emt.fits(rows, E, "z")
effect = emt.bond_count_effect(rows, intact=max(p.intact))
o = snakemake.output
write_rows(summ, o.csv, **describe("effective_medium", summ[0]))
write_rows(fit_rows, o.fit, **describe("effective_medium_fit", fit_rows[0]))
text = emt.markdown(summ, fit_rows, effect, {"seeds": sorted(cells), "figure": int(p.figure), "modulus": E,
                                              "poisson": nu, "alpha": alpha, "density": rho, "route": p.route})
tmp = o.md + ".tmp"
with open(tmp, "w") as fh:
    fh.write(text)
os.replace(tmp, o.md)
plots.save(effective_medium(rows, fit_rows, E), str(Path(o.png).with_suffix("")))
print(text)
