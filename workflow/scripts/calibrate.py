"""Snakemake: alpha and rho of every route from the calibration seeds."""
from common.job import start

start(snakemake)      # log, named errors (no traceback), memory limit
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")         # one core per job: the scheduler counts them
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import json

from study.paper import calibration, facts as paper

p = snakemake.params
seeds = [int(s) for s in p.seeds]
figs = {f: paper.figure_config(f, p.folder) for f in (8, 11, 12)}
assemblies = dict(zip(seeds, snakemake.input.assemblies))
calibration.parallel(snakemake.threads)
res = calibration.calibrate(figs, seeds, p.estimator, assemblies, list(p.routes), tuple(p.bounds),
                            log=lambda m: print(m, flush=True))
tmp = snakemake.output[0] + ".tmp"
with open(tmp, "w") as fh:
    json.dump(res, fh, indent=2)
os.replace(tmp, snakemake.output[0])
calibration.parallel(1)
print(json.dumps({k: res[k] for k in p.routes}, indent=2))
