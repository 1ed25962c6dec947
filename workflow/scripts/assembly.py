"""Snakemake: one random packing per seed -> CSV (written atomically)."""
import os
import sys

from dem import assembly
from dem.config import load_raw

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
kw = dict(load_raw(snakemake.input.base)["assembly"].get("random") or {})
a = assembly.random_assembly(seed=int(snakemake.wildcards.seed), **kw)
tmp = snakemake.output[0] + ".tmp"
assembly.write_csv(a, tmp)
os.replace(tmp, snakemake.output[0])
print(f"seed {snakemake.wildcards.seed}: {len(a.radius)} discs, width {a.width} m")
