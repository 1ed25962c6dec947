"""An interrupted sweep resumes: Ctrl-C (SIGINT) partway through the tiny sweep, rerun, and the
collected sweep.nc equals that of an uninterrupted run; finished batches of points are not
redone and no partial file is taken as a result."""
import importlib.util
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import xarray as xr
import yaml

from helpers import default_sigint

pytestmark = pytest.mark.long          # three sweep runs: `make test-long`, not `make test`

ROOT = Path(__file__).resolve().parent.parent
SNAKEMAKE = Path(sys.executable).parent / "snakemake"
TARGET = "results/tiny_sweep/sweep.nc"
BATCHES = "results/tiny_sweep/batches/b*.nc"      # one job (sweep_batch) per batch of points
_spec = importlib.util.spec_from_file_location("same_dataset", ROOT / "tools" / "same_dataset.py")
same_dataset = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(same_dataset)


def _study_folder(folder: Path) -> Path:
    """A folder holding the tiny study config with the tiny sweep, results going to ./results."""
    folder.mkdir(parents=True)
    cfg = yaml.safe_load((ROOT / "tests" / "data" / "tiny" / "config.yaml").read_text())
    cfg["results"] = "results"
    cfg["paper_configs"] = str(ROOT / "tests" / "data" / "tiny" / "paper")   # the copy moved
    cfg["sweeps"] = [str(ROOT / "tests" / "data" / "tiny" / "sweeps" / "tiny.yaml")]
    (folder / "tiny.yaml").write_text(yaml.safe_dump(cfg))
    return folder


def _cmd(*args):
    # the default profile (workflow/profiles/default) applies: this is the user's command
    return [str(SNAKEMAKE), "-s", str(ROOT / "Snakefile"), "--configfile=tiny.yaml", *args]


def _planned_jobs(folder: Path, target=TARGET, timeout=300) -> tuple[dict, set]:
    """({rule: count}, {output file}) of what a dry run would (re)do for ``target``."""
    r = subprocess.run(_cmd("--cores", "1", "-n", target), cwd=folder, capture_output=True,
                       text=True, timeout=timeout)
    text = r.stdout + r.stderr
    assert r.returncode == 0, text[-3000:]
    if "Nothing to be done" in text:
        return {}, set()
    stats = text.split("Job stats:")[1].split("\n\n")[0]
    counts = {m[1]: int(m[2]) for m in re.finditer(r"^(\w+)\s+(\d+)$", stats, re.M) if m[1] != "total"}
    outputs = {folder / f.strip() for m in re.finditer(r"^\s+output: (.*)$", text, re.M)
               for f in m[1].split(",")}
    return counts, outputs


def _assert_nothing_partial(run: Path) -> None:
    """A stopped sweep left no collected sweep.nc and no temporary (partial) file under results/."""
    assert not (run / TARGET).exists()
    leftovers = [f for f in (run / "results").rglob("*") if f.is_file() and "tmp" in f.name]
    assert not leftovers, f"partial files left behind: {leftovers}"


def _wait_for_a_batch(p, log_path: Path, timeout=300) -> None:
    """Wait until the run ``p`` (logging to ``log_path``) has finished one batch of points and
    the next job is under way, so that stopping it now leaves some batches done, others not."""
    deadline = time.monotonic() + timeout
    while "(Rule: sweep_batch)" not in log_path.read_text():
        assert p.poll() is None, "the run ended before any batch finished"
        assert time.monotonic() < deadline, f"no batch finished in {timeout} s"
        time.sleep(0.05)
    time.sleep(1.0)                       # the next job is now under way
    assert p.poll() is None, "the run finished before it could be stopped"


def test_interrupted_sweep_resumes_with_the_same_numbers(tmp_path):
    ref = _study_folder(tmp_path / "uninterrupted")
    r = subprocess.run(_cmd("--cores", "2", TARGET), cwd=ref, capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    n_batches = len(list(ref.glob(BATCHES)))
    assert n_batches >= 2

    # one job at a time, so that Ctrl-C lands while some batches are done and others are not
    run = _study_folder(tmp_path / "interrupted")
    with open(run / "interrupted.log", "w") as log:
        p = subprocess.Popen(_cmd("--cores", "1", TARGET), cwd=run, stdout=log,
                             stderr=subprocess.STDOUT, start_new_session=True,
                             preexec_fn=default_sigint)
        _wait_for_a_batch(p, run / "interrupted.log")
        os.killpg(p.pid, signal.SIGINT)       # what Ctrl-C does: the whole process group
        assert p.wait(timeout=120) != 0
    _assert_nothing_partial(run)

    # a batch file that exists but whose job was cut off is redone (Snakemake's metadata marks
    # it incomplete; the default profile has rerun-incomplete); a finished one is kept
    planned, outputs = _planned_jobs(run)
    done = sorted(set(run.glob(BATCHES)) - outputs)
    assert 1 <= len(done) < n_batches, (done, planned)
    assert "sweep_points" not in planned, planned
    assert planned["sweep_batch"] == n_batches - len(done), planned      # only the unfinished points
    assert planned["sweep_collect"] == 1
    mtimes = {f: f.stat().st_mtime_ns for f in done}

    r = subprocess.run(_cmd("--cores", "2", TARGET), cwd=run, capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    assert {f: f.stat().st_mtime_ns for f in done} == mtimes, "a finished batch was redone"
    assert _planned_jobs(run) == ({}, set())

    with xr.open_dataset(ref / TARGET) as a, xr.open_dataset(run / TARGET) as b:
        diff = same_dataset.differences(a.load(), b.load(), folders=(ref, run))
    assert not diff, "\n".join(diff)
