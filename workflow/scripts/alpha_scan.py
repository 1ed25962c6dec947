"""Snakemake: the calibration's alpha scan from its three sweeps."""
from common.job import start

start(snakemake)      # log, named errors (no traceback), memory limit

from common.io import read_netcdf
from study.paper.sensitivity import alpha_scan
from study.paper.legends import describe
from study.tools.tables import write_rows

data = {n: read_netcdf(p) for n, p in zip(snakemake.params.names, snakemake.input)}
table = alpha_scan(data["alpha_scan_fig08"], data["alpha_scan_fig11"], data["alpha_scan_fig12"])
seeds = {n: [int(s) for s in d["seed"].values] for n, d in data.items()}
write_rows(table, snakemake.output.csv, snakemake.output.md, **describe("alpha_scan", table[0]),
           notes=["means over the seeds with a speed; seeds per sweep: "
                  + "; ".join(f"{n} {len(s)} ({s[0]}..{s[-1]})" for n, s in seeds.items())])
