"""Snakemake: the periodic cells of one ladder size (study.paper.material) -> JSON records."""
import json
import sys
import time

from common.io import write_bytes_atomic
from study.paper import material as mt

sys.stdout = sys.stderr = open(snakemake.log[0], "w", buffering=1)
spec = dict(snakemake.params.spec)
cal = snakemake.input.cal[0] if snakemake.input.cal else None
alpha, rho, source = mt.alpha_rho(spec, cal)
size, seeds = spec["size"], spec["seeds"]       # this size only: another size's change does not rerun it
bonds = mt.figure_bonds(spec["figures"], alpha, snakemake.params.paper_configs)
t0 = time.perf_counter()
records = mt.cell_records(bonds, rho, size, seeds, solver=spec["solver"])
part = {"size": size, "seeds": seeds, "alpha": alpha, "density": rho, "alpha_density_source": source,
        "records": records, "wall_s": time.perf_counter() - t0}
write_bytes_atomic(json.dumps(part).encode(), snakemake.output[0], overwrite=True)
print(f"cells {1e3 * size:g} mm: {len(seeds)} seeds in {part['wall_s']:.1f} s", flush=True)
