"""Snakemake: the static column check of one (length, width) column set -> JSON records."""
import json
import sys
import time

from common.io import write_bytes_atomic
from study.paper import column_check as cc
from study.paper import material as mt

sys.stdout = sys.stderr = open(snakemake.log[0], "w", buffering=1)
spec = dict(snakemake.params.spec)
c = spec["column"]
cal = snakemake.input.cal[0] if snakemake.input.cal else None
alpha, rho, source = mt.alpha_rho(spec, cal)
w = snakemake.wildcards
L = next(x for x in c["lengths"] if f"{1e3 * x:g}" == w.mm)
wf = next(x for x in c["width_factors"] if f"{x:g}" == w.wf)
seeds = [c["first_seed"] + s for s in range(c["seeds"])]
bonds = mt.figure_bonds(spec["figures"], alpha, snakemake.params.paper_configs)
t0 = time.perf_counter()
records = cc.column_records(bonds, rho, L, wf, seeds)
part = {"length": L, "width_factor": wf, "seeds": seeds, "alpha": alpha, "density": rho,
        "alpha_density_source": source, "records": records, "wall_s": time.perf_counter() - t0}
write_bytes_atomic(json.dumps(part).encode(), snakemake.output[0], overwrite=True)
print(f"columns {w.mm} mm x {w.wf}: {len(seeds)} seeds in {part['wall_s']:.1f} s", flush=True)
