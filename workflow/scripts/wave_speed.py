"""Snakemake: every wave-speed estimator on each seed's run of one figure."""
from common.job import start

start(snakemake)      # log, named errors (no traceback), memory limit

import xarray as xr

from common.io import read_netcdf, write_netcdf
from study.tools.measure import speed_dataset

per_seed = [speed_dataset(read_netcdf(p)) for p in snakemake.input.runs]
seed = xr.DataArray([int(s) for s in snakemake.params.seeds], dims="seed",
                    attrs={"units": "1", "long_name": "assembly seed"})
ds = xr.concat(per_seed, dim=seed, combine_attrs="drop_conflicts")
# runs made by different code versions are flagged, not hidden
ds.attrs["code_version"] = ", ".join(sorted({d.attrs.get("code_version", "unknown") for d in per_seed}))
ds["estimator_errors"] = ("seed", [d.attrs.get("estimator_errors", "") for d in per_seed],
                          {"units": "1", "long_name": "why an estimator returned NaN"})
write_netcdf(ds, snakemake.output[0], overwrite=True)
print(ds["wave_speed"].to_pandas())
