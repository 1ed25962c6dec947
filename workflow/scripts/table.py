"""Snakemake: wave_speeds.csv and wave_speeds.md (mode-based speeds of every route and the
signal estimators of the headline runs, per seed role, with bootstrap 95 % intervals)."""
from common.job import start

start(snakemake)      # log, named errors (no traceback), memory limit
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")         # one core per job: the scheduler counts them
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import json

from common.io import read_netcdf
from study.paper.calibration import HEADLINE_ROUTE
from study.paper.speed_table import dynamics_rows, mode_rows, write_table
from study.paper.validation import bootstrap

p = snakemake.params
cal = json.load(open(snakemake.input.cal))
files = iter(snakemake.input.modes)
speeds = {c: {int(f): read_netcdf(next(files)) for f in p.figs} for c in p.cals}
rows = mode_rows(cal, speeds, p.n_boot, p.boot_seed)
scale = bootstrap(cal, speeds[HEADLINE_ROUTE], HEADLINE_ROUTE, p.estimator, p.n_boot, p.boot_seed)["scale"]
roles = {**{int(s): "calibration" for s in p.cal_seeds}, **{int(s): "validation" for s in p.val_seeds}}
rows += dynamics_rows(read_netcdf(snakemake.input.paper), cal, scale, roles, p.n_boot, p.boot_seed)
rows.sort(key=lambda r: (r["route"] != HEADLINE_ROUTE, r["route"], r["figure"], r["estimator"] != p.estimator,
                         r["estimator"], r["role"]))
write_table(rows, snakemake.output.csv, snakemake.output.md)
