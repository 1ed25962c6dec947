"""Snakemake: comparison.csv / .md, one row per paper case."""
import json
import sys

from continuum.compare import COLUMNS
from dem import study

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
rows = [json.load(open(p)) for p in snakemake.input.rows]
study.write_rows(rows, snakemake.output.csv, snakemake.output.md, list(COLUMNS))
