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
    cfg["results"] = "results"          # relative to this copy's folder, the working directory
    cfg["paper_configs"] = str(ROOT / "tests" / "data" / "tiny" / "paper")   # the copy moved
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


def _dry_outputs(r) -> set:
    """Output files named by a dry run's job list."""
    return {f.strip() for ln in (r.stdout + r.stderr).splitlines() if ln.strip().startswith("output:")
            for f in ln.split("output:", 1)[1].split(",")}


def test_relative_paths_of_a_config_file_resolve_against_its_folder(tmp_path):
    """--configfile some/dir/cfg.yaml with `results: out` writes to some/dir/out; its relative
    paper_configs, sweep list and include: are read from some/dir as well, whatever the
    working directory (the rule of the DEM, FEM and sweep configs)."""
    study = tmp_path / "some" / "dir"
    (study / "paper").mkdir(parents=True)
    for f in (ROOT / "tests" / "data" / "tiny" / "paper").iterdir():
        (study / "paper" / f.name).write_text(f.read_text())
    (study / "sweeps").mkdir()
    for f in (ROOT / "tests" / "data" / "tiny" / "sweeps").iterdir():
        (study / "sweeps" / f.name).write_text(f.read_text())
    cfg = yaml.safe_load((ROOT / "tests" / "data" / "tiny" / "config.yaml").read_text())
    cfg.update(results="out", paper_configs="paper", sweeps=["sweeps/tiny.yaml"])
    (study / "base.yaml").write_text(yaml.safe_dump(cfg))
    (study / "cfg.yaml").write_text("include: base.yaml\nseeds: [0]\n")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    r = _snakemake(elsewhere, "-s", str(ROOT / "Snakefile"), "-n", "--configfile",
                   str(Path("..") / "some" / "dir" / "cfg.yaml"))
    assert r.returncode == 0, r.stderr[-3000:]
    outs = _dry_outputs(r)
    out = str(study / "out")
    assert f"{out}/assemblies/seed0.csv" in outs, sorted(outs)[:5]
    assert f"{out}/tiny_sweep/sweep.nc" in outs                # the sweep file was found in some/dir
    assert all(o.startswith(out) for o in outs), [o for o in outs if not o.startswith(out)][:3]
    assert not (elsewhere / "out").exists() and not (elsewhere / "results").exists()
    # a --config value is the user's, typed in the working directory: relative to it
    r = _snakemake(elsewhere, "-s", str(ROOT / "Snakefile"), "-n", "--configfile",
                   str(study / "cfg.yaml"), "--config", "results=mine")
    assert r.returncode == 0, r.stderr[-3000:]
    assert "mine/assemblies/seed0.csv" in _dry_outputs(r)


def test_the_default_config_writes_to_the_repository_results_from_anywhere(tmp_path):
    """config/config.yaml says `results: ../results`: the repository's results folder, written
    relative to the working directory when run from the repository (make run)."""
    # -F: every job listed, even where the repository already holds results
    r = _snakemake(tmp_path, "-s", str(ROOT / "Snakefile"), "-n", "-F", "--config", "paper_sweeps=[]")
    assert r.returncode == 0, r.stderr[-3000:]
    outs = _dry_outputs(r)
    assert str(ROOT / "results" / "assemblies" / "seed0.csv") in outs
    r = _snakemake(ROOT, "-n", "-F", "--config", "paper_sweeps=[]")
    assert r.returncode == 0, r.stderr[-3000:]
    assert "results/assemblies/seed0.csv" in _dry_outputs(r)
