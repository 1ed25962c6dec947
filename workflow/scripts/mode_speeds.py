"""Snakemake: mode-based speeds of one route and figure on the calibration and validation seeds."""
from common.job import start

start(snakemake)      # log, named errors (no traceback), memory limit
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")         # one core per job: the scheduler counts them
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import json

from common import provenance
from common.io import write_netcdf
from dem.config import load_raw
from study.paper.calibration import HEADLINE_ROUTE
from study.paper.validation import available_estimators, mode_speeds

p, w = snakemake.params, snakemake.wildcards
cal = json.load(open(snakemake.input.cal))
seeds = [int(s) for s in p.cal_seeds] + [int(s) for s in p.val_seeds]
assemblies = dict(zip(seeds, snakemake.input.assemblies))
# the headline estimator; on the headline route the other mode-based one beside it
ests = [p.estimator] + ([e for e in available_estimators() if e != p.estimator] if w.cal == HEADLINE_ROUTE else [])
ds = mode_speeds(load_raw(snakemake.input.config), int(w.fig), w.cal, cal, p.cal_seeds, p.val_seeds,
                 ests, assemblies)
ds.attrs["code_version"] = provenance.code_version()
ds.attrs["calibration_json"] = json.dumps({k: cal[k] for k in ("estimator", w.cal)})
ds.attrs["config_json"] = json.dumps(load_raw(snakemake.input.config), sort_keys=True)
write_netcdf(ds, snakemake.output[0], overwrite=True)
print(ds["wave_speed"].to_pandas())
