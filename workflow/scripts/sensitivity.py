"""Snakemake: effect of the choices the paper does not state (two-parameter calibration)."""
import json
import sys

from dem import study

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
seeds = [int(s) for s in snakemake.params.seeds]
cal = json.load(open(snakemake.input.cal))["two_parameter"]
rows = study.sensitivity(snakemake.params.folder, cal, seeds,
                         dict(zip(seeds, snakemake.input.assemblies)), log=lambda m: print(m, flush=True))
study.write_rows(rows, snakemake.output.csv, snakemake.output.md)
