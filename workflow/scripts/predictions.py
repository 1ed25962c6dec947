"""Snakemake: predictions.csv and predictions.md, the checks that could have failed."""
from common.job import start

start(snakemake)      # log, named errors (no traceback), memory limit
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")         # one core per job: the scheduler counts them
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import json

from common.io import read_netcdf
from study.paper import predictions as pr
from study.paper.calibration import HEADLINE_ROUTE
from study.paper.cycle_convention import summary
from study.paper.legends import describe
from study.tools.tables import markdown, read_rows, write_rows

p = snakemake.params
cal = json.load(open(snakemake.input.cal))
speeds = {int(f): read_netcdf(path) for f, path in zip(p.figs, snakemake.input.modes)}
runs = iter(snakemake.input.runs)
per_fig = {f: [read_netcdf(next(runs)) for _ in p.seeds] for f in p.run_figs}
cycle = []
if snakemake.input.cycle:
    cycle = [{k: (v if k == "reading" else float(v) if v else float("nan")) for k, v in r.items()}
             for r in read_rows(snakemake.input.cycle[0])]
cyc = summary(cycle) if cycle else None
fit = next(((1e-6 * s["pulse_us"], 1e-6 * s["pulse_std_us"]) for s in cyc or [] if s["reading"] == "2L/c"), None)
rows = pr.speed_checks(cal, speeds, HEADLINE_ROUTE, p.estimator, p.n_boot, p.boot_seed)
rows += pr.damped_checks(per_fig.get("04"), per_fig.get("06"), n_boot=p.n_boot, seed=p.boot_seed, pulse_fit=fit)
rows += pr.time_checks(per_fig.get("08"), cyc, p.n_boot, p.boot_seed)
# the pulse length of config/paper/base.yaml is the Fig. 7c fit of the 2L/c reading: a second free parameter
line = pr.count(rows, list(cal[HEADLINE_ROUTE]["fitted"]) + (["pulse length (Fig. 7c)"] if per_fig.get("06") else []))
desc = describe("predictions", rows[0])
write_rows(rows, snakemake.output.csv, None, **desc)
tmp = snakemake.output.md + ".tmp"
with open(tmp, "w") as fh:
    fh.write(f"# Predictions of the paper study ({HEADLINE_ROUTE} route, {p.estimator} estimator)\n\n"
             f"{line}\n\n" + markdown(rows, legend=desc["legend"]) + "\n")
os.replace(tmp, snakemake.output.md)
print(line)
