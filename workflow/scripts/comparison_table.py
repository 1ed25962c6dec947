"""Snakemake: comparison.csv / .md, one row per paper case."""
import json
import sys

from study.tools.compare import COLUMNS
from study.tools.tables import write_rows

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
rows = [json.load(open(p)) for p in snakemake.input.rows]
write_rows(rows, snakemake.output.csv, snakemake.output.md, list(COLUMNS))
