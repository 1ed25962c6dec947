"""Snakemake: the job table of a sweep (points.csv) and the sweep config it came from."""
import csv
import os
import shutil
import sys

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
rows = snakemake.params.rows
tmp = snakemake.output.table + ".tmp"
with open(tmp, "w", newline="") as fh:
    w = csv.DictWriter(fh, list(rows[0]))
    w.writeheader()
    w.writerows(rows)
os.replace(tmp, snakemake.output.table)
shutil.copyfile(snakemake.input.sweep, snakemake.output.config + ".tmp")
os.replace(snakemake.output.config + ".tmp", snakemake.output.config)
print(f"{len(rows)} points")
