"""Record the full material-speed ladder (a long run CI cannot regenerate) in the repository.

`make material-full` runs `snakemake material_full` and then this tool, which copies the tables
of results/material_full/ into docs/data/material_full/ with a provenance file:

    material_speed.csv   the ladder (copied as written)
    column_check.csv     the static column check (copied as written)
    seam_check.csv       the seam check's rows (study.paper.material.seam_rows of material/seam_check.json)
    provenance.json      command, config, α/ρ and where they came from, code version, commit, date

    python -m tools.record_material [--results results/material_full] [--out docs/data/material_full]
                                    [--command "snakemake material_full ..."]

The marked numbers of docs/material_speed.md (and README's material_headline) stand on these
files (tools/docs_numbers.py).
"""
from __future__ import annotations

import argparse
import csv
import datetime as dt
import json
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TABLES = ("material_speed.csv", "column_check.csv")
DEFAULT_COMMAND = "snakemake material_full --cores 2 --configfile config/config.yaml"


def _git_head(root: Path) -> str:
    try:
        return subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True,
                              text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def _run_attrs(results: Path) -> dict:
    """The run's config, code version and α/ρ source, from material_speed.nc (its attributes)."""
    nc = results / "material_speed.nc"
    if not nc.exists():
        return {}
    import xarray as xr
    with xr.open_dataset(nc) as ds:
        a = dict(ds.attrs)
    out = {"code_version": str(a.get("code_version", "unknown")),
           "alpha": float(a["alpha"]) if "alpha" in a else None,
           "density_kg_m3": float(a["density"]) if "density" in a else None,
           "alpha_density_source": str(a.get("alpha_density_source", "unknown"))}
    if "config_json" in a:
        out["config"] = json.loads(a["config_json"])
    return out


def seam_table(part_path: Path, out: Path) -> None:
    from study.paper.material import seam_rows         # the one study import: the rows as the workflow makes them
    rows = seam_rows(json.loads(part_path.read_text()))
    with open(out, "w", newline="") as fh:
        w = csv.DictWriter(fh, list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def record(results: Path, out: Path, command: str, commit: str | None = None, note: str | None = None) -> dict:
    missing = [n for n in TABLES if not (results / n).exists()]
    if missing:
        raise SystemExit(f"error: {results}: missing {', '.join(missing)} (run `snakemake material_full` first)")
    out.mkdir(parents=True, exist_ok=True)
    for name in TABLES:
        shutil.copyfile(results / name, out / name)
    seam = results / "material" / "seam_check.json"
    if seam.exists():
        seam_table(seam, out / "seam_check.csv")
    attrs = _run_attrs(results)
    made = dt.datetime.fromtimestamp((results / TABLES[0]).stat().st_mtime, dt.timezone.utc)
    prov = {"what": "the full material-speed ladder and static column check (docs/material_speed.md)",
            "command": command,
            "files": sorted(p.name for p in out.glob("*.csv")),
            "made_utc": made.isoformat(timespec="seconds"),
            "recorded_utc": dt.datetime.now(dt.timezone.utc).isoformat(timespec="seconds"),
            "commit": commit or _git_head(ROOT),
            **attrs}
    if attrs.get("alpha_density_source") == "config":
        prov["alpha_density_note"] = (
            f"α = {attrs.get('alpha')} and ρ = {attrs.get('density_kg_m3')} kg/m³ were set as fixed values "
            "(material.alpha, material.density); `make material-full` by default takes them from the "
            "calibration route material.calibration (results/paper/calibration.json), which gives the same "
            "values only if the calibration does")
    if note:
        prov["note"] = note
    (out / "provenance.json").write_text(json.dumps(prov, indent=2, ensure_ascii=False) + "\n")
    print(f"recorded {results} -> {out} ({', '.join(prov['files'])}, provenance.json)")
    return prov


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tools.record_material", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--results", type=Path, default=ROOT / "results" / "material_full")
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "data" / "material_full")
    ap.add_argument("--command", default=DEFAULT_COMMAND, help="the command that made the results")
    ap.add_argument("--commit", default=None, help="the code's commit (default: git rev-parse HEAD)")
    ap.add_argument("--note", default=None)
    args = ap.parse_args(argv)
    record(args.results, args.out, args.command, args.commit, args.note)
    return 0


if __name__ == "__main__":
    sys.exit(main())
