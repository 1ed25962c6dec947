"""Snakemake: comparison.csv / .md, one row per paper case."""
from common.job import start

start(snakemake)      # log, named errors (no traceback), memory limit
import json

from study.tools.compare import COLUMNS
from study.paper.legends import describe
from study.tools.tables import write_rows

rows = [json.load(open(p)) for p in snakemake.input.rows]
write_rows(rows, snakemake.output.csv, snakemake.output.md, list(COLUMNS), **describe("comparison", COLUMNS))
