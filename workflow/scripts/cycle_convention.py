"""Snakemake: the cycle-convention decision (study.paper.cycle_convention) as CSV and Markdown."""
from common.job import start

start(snakemake)      # log, named errors (no traceback), memory limit
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")         # one core per job: the scheduler counts them
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import json

from study.paper import cycle_convention as cc
from study.paper.legends import describe
from study.tools.tables import markdown, percent, write_rows

p = snakemake.params
cal = json.load(open(snakemake.input.cal))
seeds = [int(s) for s in p.seeds]
rows = cc.study(cal, seeds, p.folder, dict(zip(seeds, snakemake.input.assemblies)),
                log=lambda m: print(m, flush=True))
summ = cc.summary(rows)
write_rows(rows, snakemake.output.csv, None, **describe("cycle_convention", rows[0]))
tmp = snakemake.output.md + ".tmp"
with open(tmp, "w") as fh:
    fh.write("# Cycle convention\n\n" + cc.verdict(summ) + "\n\n"
             + markdown(summ, fmt={"fig8_vs_paper_26us": percent},
                        legend=describe("cycle_convention_summary", summ[0])["legend"]) + "\nPer seed: cycle_convention.csv.\n")
os.replace(tmp, snakemake.output.md)
