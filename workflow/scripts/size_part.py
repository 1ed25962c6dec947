"""Snakemake: one column set (fixed L, W) or cell set (fixed H, W) of a size study -> JSON records."""
from common.job import start

start(snakemake)      # log, named errors (no traceback), memory limit
import json

from common.io import write_bytes_atomic
from study.pipeline import size

w = snakemake.wildcards
spec = dict(snakemake.params.spec)
cal = snakemake.input.cal[0] if snakemake.input.cal else None
alpha, rho, source = size.alpha_rho(spec, cal)
tag = lambda x: f"{x:g}"
if w.kind == "column":
    L = next(x for x in spec["lengths"] if tag(1e3 * x) == w.mm)
    wf = next(x for x in spec["width_factors"] if tag(x) == w.wf)
    records = size.column_point(size.study_figures(spec, snakemake.params.paper_configs), spec, L, wf,
                                alpha, rho)
else:
    H = next(x for x in spec["cells"]["heights"] if tag(1e3 * x) == w.mm)
    wf = next(x for x in spec["cells"]["width_factors"] if tag(x) == w.wf)
    records = size.cell_point(size.study_figures(spec, snakemake.params.paper_configs), spec, H, wf,
                              alpha, rho)
part = {"kind": w.kind, "alpha": alpha, "density": rho, "alpha_density_source": source,
        "records": records}
write_bytes_atomic(json.dumps(part).encode(), snakemake.output[0], overwrite=True)
print(f"{w.kind} {w.mm} mm x {w.wf}: {len(records[0]['seeds'])} seeds, reached {records[0]['reached']}")
