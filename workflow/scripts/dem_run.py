"""Snakemake: one DEM run of a paper figure with a calibration and a seed."""
import json
import sys

from dem import study
from dem.config import load_raw
from dem.io import write_netcdf

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
w = snakemake.wildcards
cal = json.load(open(snakemake.input.cal))[w.cal]
cfg = study.case_config(load_raw(snakemake.input.config), cal["alpha"], cal["density"],
                        int(w.seed), snakemake.input.assembly)
cfg["output"]["progress"] = False
ds = study.run_case(cfg)
ds.attrs.update(calibration=w.cal, figure=int(w.fig), seed=int(w.seed))
write_netcdf(ds, snakemake.output[0], overwrite=True)
print(f"{w.cal} fig{w.fig} seed{w.seed}: {ds.attrs['n_bonds']} bonds, dt {ds.attrs['dt']:.3g} s")
