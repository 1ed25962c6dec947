"""The workflow does not depend on the working directory: it runs from any folder with
`-s /path/to/Snakefile`, and another workflow can use it as a Snakemake `module`."""
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
SNAKEMAKE = Path(sys.executable).parent / "snakemake"


def _snakemake(cwd, *args):
    return subprocess.run([str(SNAKEMAKE), "--cores", "1", *args], cwd=cwd, capture_output=True,
                          text=True, timeout=300)


def _tiny_config(folder: Path) -> Path:
    cfg = yaml.safe_load((ROOT / "tests" / "data" / "tiny" / "config.yaml").read_text())
    cfg["results"] = "results"          # relative: must land in the working directory
    p = folder / "tiny.yaml"
    p.write_text(yaml.safe_dump(cfg))
    return p


def test_dry_run_of_the_default_study_from_another_directory(tmp_path):
    r = _snakemake(tmp_path, "-s", str(ROOT / "Snakefile"), "-n", "--quiet", "rules")
    assert r.returncode == 0, r.stderr[-3000:]
    text = r.stdout + r.stderr
    for rule in ("assembly", "calibrate", "dem_run", "wave_speed", "collect", "report"):
        assert rule in text


def test_a_job_runs_from_another_directory_and_writes_there(tmp_path):
    cfg = _tiny_config(tmp_path)
    r = _snakemake(tmp_path, "-s", str(ROOT / "Snakefile"), f"--configfile={cfg}",
                   "results/assemblies/seed0.csv")
    assert r.returncode == 0, r.stderr[-3000:]
    csv = tmp_path / "results" / "assemblies" / "seed0.csv"
    assert csv.stat().st_size > 0
    # the packing has the tiny config's disc count (its base.yaml, found next to the Snakefile)
    base = yaml.safe_load((ROOT / "tests" / "data" / "tiny" / "paper" / "base.yaml").read_text())
    rows = [ln for ln in csv.read_text().splitlines() if ln and not ln.startswith("#")]
    assert len(rows) == 1 + base["assembly"]["random"]["n"]


def test_usable_as_a_module(tmp_path):
    cfg = _tiny_config(tmp_path)
    (tmp_path / "Snakefile").write_text(
        f'configfile: "{cfg.name}"\n\n'
        "module bondwave:\n"
        f'    snakefile: "{ROOT / "Snakefile"}"\n'
        "    config: config\n\n"
        "use rule * from bondwave\n")
    r = _snakemake(tmp_path, "-n", "--quiet", "rules")
    assert r.returncode == 0, r.stderr[-3000:]
    text = r.stdout + r.stderr
    for rule in ("assembly", "calibrate", "dem_run", "wave_speed", "collect", "table", "report"):
        assert rule in text
