"""Snakemake: quasi-static effective moduli of each seed's assembly of one case."""
from common.job import start

start(snakemake)      # log, named errors (no traceback), memory limit
import json

import xarray as xr

from dem.homogenise import homogenise_config
from common.io import read_netcdf, write_netcdf

per_seed = [homogenise_config(json.loads(read_netcdf(p).attrs["config_json"]))
            for p in snakemake.input.runs]
seed = xr.DataArray([int(s) for s in snakemake.params.seeds], dims="seed",
                    attrs={"units": "1", "long_name": "assembly seed"})
ds = xr.concat(per_seed, dim=seed, combine_attrs="drop_conflicts")
write_netcdf(ds, snakemake.output[0], overwrite=True)
print(ds[["M", "lambda_", "mu", "rho_eff", "c_static", "anisotropy"]].to_dataframe())
