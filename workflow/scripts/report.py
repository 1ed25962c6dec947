"""Snakemake: results/report.md from the collected results."""
import json
import sys
from pathlib import Path

from common.io import read_netcdf
from study.paper.calibration import HEADLINE_ROUTE, ROUTES

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
res = Path(snakemake.output[0]).parent
cal = json.load(open(snakemake.input.cal))
topo = json.load(open(snakemake.input.topology))
paper = read_netcdf(res / "paper" / "paper.nc")
est = cal["estimator"]
adm = cal["admissibility"]
fmt_ov = lambda r: ", ".join(f"{k} {100 * v:.0f} %" for k, v in r.get("overlap_fraction", {}).items())
parts = [
    "# bondwave study report",
    f"Code version: `{paper.attrs.get('code_version', 'unknown')}`. Calibration seeds: "
    f"{cal['calibration_seeds']}. Estimator: `{est}` (docs/calibration.md). Headline route: "
    f"`{HEADLINE_ROUTE}`.",
    "## Calibration of the parameters the paper does not give",
    f"Admissibility bound (smallest alpha_max over the calibration seeds' networks): "
    f"alpha = {adm['alpha_bound']:.4f}; per network: "
    + "; ".join(f"{k} {v['min']:.3f}-{v['max']:.3f}" for k, v in adm["spread"].items()) + ".",
    "\n".join(["| route | alpha | density (kg/m^3) | fitted | target matched | admissible | cement overlap |",
               "|---|---|---|---|---|---|---|"]
              + [f"| {r} | {cal[r]['alpha']:.4f} | {cal[r]['density']:.0f} | {', '.join(cal[r]['fitted'])} | "
                 f"{cal[r]['matched']} | {cal[r]['admissible']} | {fmt_ov(cal[r])} |" for r in ROUTES if r in cal]),
    "## Predictions: the checks that could have failed",
    Path(snakemake.input.predictions).read_text(),
    *([Path(snakemake.input.cycle[0]).read_text()] if snakemake.input.cycle else []),
    "## Sensitivity to alpha (seed means)",
    *([(res / "paper" / "alpha_scan.md").read_text()] if (res / "paper" / "alpha_scan.md").exists() else
      ["(no alpha scan: its sweeps are not in paper_sweeps)"]),
    "## Wave speeds (mean and bootstrap 95 % interval, per seed role)",
    "Eq. 3 speeds use the bond material (nu = 0.18, rho = 2400 kg/m^3): 3008 m/s at 20 GPa, "
    "2.06 times the paper's 1460 m/s.",
    Path(snakemake.input.table).read_text(),
    *([(f"## Sensitivity to the unstated choices ({HEADLINE_ROUTE} calibration)"),
       (res / "paper" / "sensitivity.md").read_text()] if (res / "paper" / "sensitivity.md").exists() else []),
    "## Assembly of the figure seed",
    "\n".join(["| figure | cutoff (m) | bonds | coordination | detached | small clusters |",
               "|---|---|---|---|---|---|"]
              + [f"| {k} | {v['cutoff_gap_m']:g} | {v['n_bonds']} | {v['coordination']:.3f} | "
                 f"{len(v['detached'])} | {v['cluster_sizes']} |" for k, v in topo.items()]),
    "## Figures",
    *[f"![{p.stem}](paper/figures/{p.name})" for p in sorted((res / "paper" / "figures").glob("*.png"))],
]
for title, md in (("Effective medium: moduli against coordination (docs/effective_medium.md)",
                   res / "paper" / "effective_medium.md"),
                  ("Size convergence, small version (docs/size_convergence.md; make size for the full one)",
                   res / "paper" / "size_convergence.md")):
    if str(md) in {str(Path(x)) for x in snakemake.input.extra}:
        parts += [f"## {title}", md.read_text()]
if snakemake.params.continuum and (res / "continuum" / "comparison.md").exists():
    parts += ["## Continuum comparison", (res / "continuum" / "comparison.md").read_text()]
tmp = Path(str(snakemake.output[0]) + ".tmp")
tmp.write_text("\n\n".join(parts) + "\n")
tmp.replace(snakemake.output[0])
