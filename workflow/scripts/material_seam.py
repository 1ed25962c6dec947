"""Snakemake: the seam check (study.paper.material.seam_pair_records) -> JSON records."""
import json
import sys
import time

from common.io import write_bytes_atomic
from study.paper import material as mt

sys.stdout = sys.stderr = open(snakemake.log[0], "w", buffering=1)
spec = dict(snakemake.params.spec)
cal = snakemake.input.cal[0] if snakemake.input.cal else None
alpha, rho, source = mt.alpha_rho(spec, cal)
sc = spec["seam_check"]
seeds = [spec["first_seed"] + 900 + s for s in range(sc["seeds"])]
bonds = mt.figure_bonds(spec["figures"], alpha, snakemake.params.paper_configs)
t0 = time.perf_counter()
records = mt.seam_pair_records(bonds, rho, sc["size"], seeds, solver=spec["solver"])
part = {"size": sc["size"], "seeds": seeds, "alpha": alpha, "density": rho, "alpha_density_source": source,
        "records": records, "wall_s": time.perf_counter() - t0}
write_bytes_atomic(json.dumps(part).encode(), snakemake.output[0], overwrite=True)
print(f"seam check {1e3 * sc['size']:g} mm: {len(seeds)} seeds in {part['wall_s']:.1f} s", flush=True)
