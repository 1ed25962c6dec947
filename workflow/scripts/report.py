"""Snakemake: results/report.md from the collected results."""
import json
import sys
from pathlib import Path

from study.paper import CALIBRATIONS, targets, targets_markdown
from common.io import read_netcdf

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
res = Path(snakemake.output[0]).parent
cal = json.load(open(snakemake.input.cal))
topo = json.load(open(snakemake.input.topology))
paper = read_netcdf(res / "paper" / "paper.nc")
est = cal["estimator"]
parts = [
    "# bondwave study report",
    f"Code version: `{paper.attrs.get('code_version', 'unknown')}`. Seeds: {cal['seeds']}. "
    f"Calibration estimator: `{est}` (docs/calibration.md).",
    "## Calibration of the parameters the paper does not give",
    "\n".join(["| route | alpha | density (kg/m^3) | target matched inside the bounds |",
               "|---|---|---|---|"]
              + [f"| {r} | {cal[r]['alpha']:.4f} | {cal[r]['density']:.0f} | {cal[r]['matched']} |"
                 for r in CALIBRATIONS if r in cal]),
    "The Eq. 3 density of the paper is 2400 kg/m^3; see docs/calibration.md for the discussion.",
    "Sensitivity to alpha (seed means): the 12/11 ratio is the two-parameter target "
    f"({cal['two_parameter']['ratio_target']:.4f}), the Fig. 8 speed at 2400 kg/m^3 the one-parameter one.",
    *([(res / "paper" / "alpha_scan.md").read_text()] if (res / "paper" / "alpha_scan.md").exists() else
      ["(no alpha scan: its sweeps are not in paper_sweeps)"]),
    *[part for c in paper["calibration"].values
      for part in (f"## Targets ({c} calibration)", targets_markdown(targets(paper, est, c)))],
    "## Wave speeds (mean and spread over seeds)",
    "Eq. 3 speeds use the bond material (nu = 0.18, rho = 2400 kg/m^3): 3008 m/s at 20 GPa, "
    "2.06 times the paper's 1460 m/s.",
    Path(snakemake.input.table).read_text(),
    *([("## Sensitivity to the unstated choices (two-parameter calibration)"),
       (res / "paper" / "sensitivity.md").read_text()] if (res / "paper" / "sensitivity.md").exists() else []),
    "## Assembly of the figure seed",
    "\n".join(["| figure | cutoff (m) | bonds | coordination | detached | small clusters |",
               "|---|---|---|---|---|---|"]
              + [f"| {k} | {v['cutoff_gap_m']:g} | {v['n_bonds']} | {v['coordination']:.3f} | "
                 f"{len(v['detached'])} | {v['cluster_sizes']} |" for k, v in topo.items()]),
    "## Figures",
    *[f"![{p.stem}](paper/figures/{p.name})" for p in sorted((res / "paper" / "figures").glob("*.png"))],
]
if snakemake.params.continuum and (res / "continuum" / "comparison.md").exists():
    parts += ["## Continuum comparison", (res / "continuum" / "comparison.md").read_text()]
tmp = Path(str(snakemake.output[0]) + ".tmp")
tmp.write_text("\n\n".join(parts) + "\n")
tmp.replace(snakemake.output[0])
