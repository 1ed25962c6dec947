"""Snakemake: the DEM runs of one paper figure with a calibration, one file per seed."""
from common.job import start

start(snakemake)      # log, named errors (no traceback), memory limit
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")         # one core per job: the scheduler counts them
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import json

from dem.config import load_raw
from common.io import write_netcdf
from study.paper.cases import case_config, run_case

w = snakemake.wildcards
cal = json.load(open(snakemake.input.cal))[w.cal]
raw = load_raw(snakemake.input.config)
for seed, asm, out in zip(snakemake.params.seeds, snakemake.input.assemblies, snakemake.output):
    cfg = case_config(raw, cal["alpha"], cal["density"], int(seed), asm)
    cfg["output"]["progress"] = False
    cfg["threads"] = int(snakemake.threads)       # the rule's threads reach numba
    ds = run_case(cfg)
    ds.attrs.update(calibration=w.cal, figure=int(w.fig), seed=int(seed))
    write_netcdf(ds, out, overwrite=True)
    print(f"{w.cal} fig{w.fig} seed{seed}: {ds.attrs['n_bonds']} bonds, dt {ds.attrs['dt']:.3g} s,"
          f" modal speed {float(ds['modal_speed']):.1f} m/s", flush=True)
