"""Snakemake: identify alpha and rho (two routes) from the paper's speeds."""
import json
import os
import sys

from study import calibration, paper

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
seeds = [int(s) for s in snakemake.params.seeds]
figs = {f: paper.figure_config(f, snakemake.params.folder) for f in (8, 11, 12)}
assemblies = dict(zip(seeds, snakemake.input.assemblies))
res = calibration.calibrate(figs, seeds, snakemake.params.estimator, assemblies,
                      tuple(snakemake.params.bounds), log=lambda m: print(m, flush=True))
tmp = snakemake.output[0] + ".tmp"
with open(tmp, "w") as fh:
    json.dump(res, fh, indent=2)
os.replace(tmp, snakemake.output[0])
print(json.dumps({k: res[k] for k in ("two_parameter", "one_parameter")}, indent=2))
