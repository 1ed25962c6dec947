"""The shipped Snakemake profiles: the default one is found by itself, and the SLURM one gives
every job the resources sbatch is asked for, with its per-rule settings applied to rules that
exist."""
import re
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
SNAKEMAKE = Path(sys.executable).parent / "snakemake"
SLURM = ROOT / "workflow" / "profiles" / "slurm"


def _snakemake(cwd, *args):
    r = subprocess.run([str(SNAKEMAKE), "-s", str(ROOT / "Snakefile"), *args], cwd=cwd,
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]
    return r.stdout + r.stderr


def _jobs(text: str) -> list[tuple[str, dict]]:
    """(rule, resources) of every job in a dry run's output."""
    out = []
    for block in re.split(r"\n(?=\[.*\]\n(?:local)?rule )", text):
        m = re.search(r"^(?:local)?rule (\w+):", block, re.M)
        r = re.search(r"^\s+resources: (.*)$", block, re.M)
        if m and r:
            res = dict(kv.split("=", 1) for kv in r[1].split(", "))
            out.append((m[1], res))
    return out


def test_default_profile_is_used_from_any_directory(tmp_path):
    text = _snakemake(tmp_path, "-n", "--config", f"results={tmp_path / 'r'}")
    assert re.search(r"Using workflow specific profile \S*profiles/default", text)
    default = yaml.safe_load((ROOT / "workflow" / "profiles" / "default" / "config.yaml").read_text())
    assert default["cores"] == "all" and default["rerun-incomplete"] is True


def test_slurm_profile_resources(tmp_path):
    profile = yaml.safe_load((SLURM / "config.yaml").read_text())
    assert profile["executor"] == "slurm"
    text = _snakemake(tmp_path, "--workflow-profile", str(SLURM), "-n",
                      "--config", f"results={tmp_path / 'r'}")
    jobs = _jobs(text)
    assert len(jobs) > 10
    rules = set(_snakemake(tmp_path, "--list-rules").split())
    for rule, res in jobs:
        for key in ("runtime", "mem_mb", "cpus_per_task"):
            assert key in res, (rule, res)
    for rule, overrides in profile.get("set-resources", {}).items():
        assert rule in rules, f"set-resources names {rule!r}, which the workflow does not have"
        for key, value in overrides.items():
            seen = {res[key] for r, res in jobs if r == rule}
            assert seen <= {str(value)}, (rule, key, seen)
