"""Snakemake: results/report.md from the collected results."""
import json
import sys
from pathlib import Path

from common.io import read_netcdf
from study.paper.calibration import HEADLINE_ROUTE
from study.paper.summary import assembly_markdown, calibration_markdown, eq3_sentence

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
res = Path(snakemake.output[0]).parent
cal = json.load(open(snakemake.input.cal))
topo = json.load(open(snakemake.input.topology))
paper = read_netcdf(res / "paper" / "paper.nc")
est = cal["estimator"]


parts = [
    "# bondwave study report",
    f"Code version: `{paper.attrs.get('code_version', 'unknown')}`. Calibration seeds: "
    f"{cal['calibration_seeds']}. Estimator: `{est}` (docs/calibration.md). Headline route: "
    f"`{HEADLINE_ROUTE}`.",
    "## Calibration of the parameters the paper does not give",
    calibration_markdown(cal, title=None),
    "## Predictions: the checks that could have failed",
    Path(snakemake.input.predictions).read_text(),
    *([Path(snakemake.input.cycle[0]).read_text()] if snakemake.input.cycle else []),
    "## Sensitivity to alpha (seed means)",
    *([(res / "paper" / "alpha_scan.md").read_text()] if (res / "paper" / "alpha_scan.md").exists() else
      ["(no alpha scan: its sweeps are not in paper_sweeps)"]),
    "## Wave speeds (mean and bootstrap 95 % interval, per seed role)",
    eq3_sentence(),
    Path(snakemake.input.table).read_text(),
    *([(f"## Sensitivity to the unstated choices ({HEADLINE_ROUTE} calibration)"),
       (res / "paper" / "sensitivity.md").read_text()] if (res / "paper" / "sensitivity.md").exists() else []),
    "## Assembly of the figure seed",
    assembly_markdown(topo),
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
# the sweeps of config["sweeps"]: each one's tables and figures, linked relative to this file
for name, files in snakemake.params.sweeps.items():
    parts.append(f"## Sweep {name}")
    parts += [Path(t).read_text() for t in files["tables"]]
    parts += [f"![{Path(f).stem}]({Path(f).relative_to(res)})" for f in files["figures"]]
    if not files["tables"] and not files["figures"]:
        parts.append(f"(no tables or figures: products = [] in its sweep file; the data are in {name}/sweep.nc)")
tmp = Path(str(snakemake.output[0]) + ".tmp")
tmp.write_text("\n\n".join(parts) + "\n")
tmp.replace(snakemake.output[0])
