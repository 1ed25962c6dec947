"""A sweep started from a script stops cleanly with `python -m study stop FOLDER` (what
`make stop` runs): SIGINT to that folder's snakemake and its jobs, as Ctrl-C would (Snakemake
ignores SIGTERM). The script is not in a process group of its own, so the group cannot be
signalled without hitting the script itself: the stop finds snakemake by its working directory.
Afterwards no complete-looking partial output is left, and the rerun resumes the sweep. Also: a
misspelled sweep path in the workflow's dry run gets a did-you-mean, not the ~60 allowed paths."""
import subprocess
import sys
import time

import pytest
import xarray as xr

from helpers import default_sigint
from test_infra_resume import BATCHES, TARGET, _cmd, _planned_jobs, _study_folder, _wait_for_a_batch, _assert_nothing_partial

pytestmark = pytest.mark.long          # two sweep runs: `make test-long`, not `make test`


def test_stop_interrupts_a_scripted_sweep_which_then_resumes(tmp_path):
    run = _study_folder(tmp_path / "scripted")
    log_path = run / "sweep.log"
    with open(log_path, "w") as log:
        # as a user's script would start it: same session and process group as the caller
        p = subprocess.Popen(_cmd("--cores", "1", TARGET), cwd=run, stdout=log,
                             stderr=subprocess.STDOUT, preexec_fn=default_sigint)
        _wait_for_a_batch(p, log_path)
        r = subprocess.run([sys.executable, "-m", "study", "stop", str(run)], capture_output=True,
                           text=True, timeout=200)
        assert r.returncode == 0, r.stderr
        assert f"pid {p.pid}" in r.stdout and "rerun" in r.stdout
        assert p.wait(timeout=60) != 0        # stopped, not finished
    _assert_nothing_partial(run)
    # every batch file that is there and not planned again is complete: it opens and holds points
    planned, outputs = _planned_jobs(run)
    done = sorted(set(run.glob(BATCHES)) - outputs)
    assert done, planned
    for f in done:
        with xr.open_dataset(f) as ds:
            assert ds.sizes, f
    assert planned.get("sweep_batch", 0) >= 1 and planned["sweep_collect"] == 1, planned

    r = subprocess.run(_cmd("--cores", "2", TARGET), cwd=run, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    assert (run / TARGET).exists() and _planned_jobs(run) == ({}, set())
    # nothing of this folder is running any more
    r = subprocess.run([sys.executable, "-m", "study", "stop", str(run)], capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 2 and "no snakemake process runs in" in r.stderr


def test_misspelled_sweep_path_in_the_workflow_suggests_the_name(tmp_path):
    """Snakemake's dry run of a sweep with a typo: the did-you-mean, not ~60 allowed paths."""
    import yaml
    from test_infra_resume import ROOT
    run = _study_folder(tmp_path / "typo")
    sweep = yaml.safe_load((ROOT / "tests" / "data" / "tiny" / "sweeps" / "tiny.yaml").read_text())
    sweep["base"] = str(ROOT / "tests" / "data" / "tiny" / "sweeps" / sweep["base"])
    sweep["grid"] = {"bonds.poison": [0.2, 0.25]}
    (run / "typo.yaml").write_text(yaml.safe_dump(sweep))
    cfg = yaml.safe_load((run / "tiny.yaml").read_text())
    cfg["sweeps"] = [str(run / "typo.yaml")]
    (run / "tiny.yaml").write_text(yaml.safe_dump(cfg))
    r = subprocess.run(_cmd("--cores", "1", "-n"), cwd=run, capture_output=True, text=True, timeout=300)
    text = r.stdout + r.stderr
    assert r.returncode != 0
    assert "grid/points path = 'bonds.poison'" in text and "did you mean `bonds.poisson`?" in text, text[-3000:]
    assert "time.t_end" not in text and "assembly.random" not in text
    assert 'File "' not in text, text[-3000:]           # the message alone, no traceback frames
