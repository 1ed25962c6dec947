"""Snakemake: the calibration's alpha scan from its three sweeps."""
import sys

from common.io import read_netcdf
from study.paper.sensitivity import alpha_scan
from study.tools.tables import write_rows

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
data = {n: read_netcdf(p) for n, p in zip(snakemake.params.names, snakemake.input)}
write_rows(alpha_scan(data["alpha_scan_fig08"], data["alpha_scan_fig11"], data["alpha_scan_fig12"]),
           snakemake.output.csv, snakemake.output.md)
