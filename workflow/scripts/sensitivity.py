"""Snakemake: effect of the choices the paper does not state (two-parameter calibration)."""
import json
import sys

from study.sensitivity import sensitivity
from study.tables import write_rows

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
seeds = [int(s) for s in snakemake.params.seeds]
cal = json.load(open(snakemake.input.cal))["two_parameter"]
rows = sensitivity(snakemake.params.folder, cal, seeds,
                         dict(zip(seeds, snakemake.input.assemblies)), log=lambda m: print(m, flush=True))
write_rows(rows, snakemake.output.csv, snakemake.output.md)
