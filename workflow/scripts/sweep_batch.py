"""Snakemake: one batch of sweep points -> one netCDF (dim job), written atomically."""
from common.job import start

start(snakemake)      # log, named errors (no traceback), memory limit
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")         # one core per job: the scheduler counts them
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import json   # noqa: E402
from pathlib import Path   # noqa: E402

import xarray as xr   # noqa: E402

from common.io import write_netcdf   # noqa: E402
from study.pipeline import sweeps          # noqa: E402
from study.pipeline.point import run_point  # noqa: E402

sweep = sweeps.read(snakemake.input.sweep)
cfg = snakemake.params.settings
cal = json.load(open(snakemake.input.cal[0])) if snakemake.input.cal else None
alpha, rho = sweeps.alpha_rho({**sweep, **cfg}, cal)
# the paper's packings, by seed (their file names end in seedS.csv)
packings = {int(Path(p).stem[4:]): p for p in snakemake.input.assemblies}
out = []
for row in snakemake.params.rows:
    raw = sweeps.point_config(sweep, row, alpha, rho)      # swept alpha or rho win
    raw["threads"] = int(snakemake.threads)                # the rule's threads reach numba
    if cfg["paper_assemblies"]:
        raw["assembly"] = {"source": "csv", "csv": {"path": str(packings[int(row["seed"])])}}
    ds = run_point(raw, cfg["validity"]["min_rigid_fraction"], cfg["fem"], cfg["estimator"],
                   log=lambda m: print(m, flush=True), dynamics=cfg["dynamics"],
                   modal_speed=cfg["modal"], moduli=cfg["moduli"])
    print(f"{row}: {cfg['estimator']} {float(ds['wave_speed'].sel(estimator=cfg['estimator'])):.1f} m/s, "
          f"valid {int(ds['valid'])} {ds.attrs['warning']}, {float(ds['wall_time']):.2f} s", flush=True)
    out.append(ds.expand_dims(job=1).assign_coords(point=("job", [row["point"]], {"units": "1", "long_name": "job id of the point (points.csv)"})))
batch = xr.concat(out, dim="job", combine_attrs="drop_conflicts")
batch.attrs["code_version"] = ", ".join(sorted({d.attrs["code_version"] for d in out}))
batch.attrs["warnings"] = "; ".join(f"{r['point']}: {d.attrs['warning']}" for r, d in
                                    zip(snakemake.params.rows, out) if d.attrs["warning"])
write_netcdf(batch, snakemake.output[0], overwrite=True)
