"""Faults in the workflow, each injected for real on the tiny sweep (issue 29, part 3):

* a job killed with SIGKILL mid-write (held in its fsync by strace's fault injection; without
  strace, mid-run), with a second invocation refused by the live lock and a third by the stale
  one until --unlock;
* a truncated and an incomplete intermediate (a batch cut in half, a batch without a variable);
* a full disk (a small tmpfs as the results folder);
* a job over its memory (its address space limited to its mem_mb resource).

Each run starts from a copy of one uninterrupted run with one batch of points (b1) removed, so
that only that batch and the collection are (re)done; each final sweep.nc must equal the
uninterrupted one. The cheap checks of the pieces (reader, memory message, stale temporary
files) are at the end and are not `long`.
"""
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
import xarray as xr

from test_infra_resume import ROOT, TARGET, _cmd, _planned_jobs, _study_folder, same_dataset

B0 = "results/tiny_sweep/batches/b0.nc"
B1 = "results/tiny_sweep/batches/b1.nc"
LOG_B1 = "results/logs/tiny_sweep/b1.log"
LOG_COLLECT = "results/logs/tiny_sweep/collect.log"
LOCKED = "Directory cannot be locked"
PAPER = "results/paper/paper.nc"
SPEEDS = "results/speeds/admissible/fig08.nc"


def _run(folder, *args, env=None, timeout=900):
    r = subprocess.run(_cmd(*args), cwd=folder, capture_output=True, text=True, timeout=timeout,
                       env={**os.environ, **(env or {})})
    return r.returncode, r.stdout + r.stderr


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The tiny sweep run once, uninterrupted."""
    ref = _study_folder(tmp_path_factory.mktemp("faults") / "reference")
    rc, out = _run(ref, "--cores", "2", TARGET)
    assert rc == 0, out[-3000:]
    return ref


def _without_b1(ref: Path, dest: Path, results_mount=False) -> Path:
    """A copy of the reference run (Snakemake's metadata and mtimes kept) without b1 and sweep.nc."""
    if results_mount:                   # dest/results exists already (a mount point)
        shutil.copytree(ref, dest, symlinks=True, dirs_exist_ok=True)
    else:
        shutil.copytree(ref, dest, symlinks=True)
    (dest / B1).unlink()
    (dest / TARGET).unlink()
    return dest


def _same_as(ref: Path, run: Path):
    with xr.open_dataset(ref / TARGET) as a, xr.open_dataset(run / TARGET) as b:
        diff = same_dataset.differences(a.load(), b.load(), folders=(ref, run))
    assert not diff, "\n".join(diff)


def _tmp_files(folder: Path):
    return sorted(p for p in folder.rglob("*") if p.is_file() and p.name.endswith(".tmp"))


# --- SIGKILL mid-write, and the lock ------------------------------------------------------------
@pytest.mark.long
def test_sigkill_mid_write_redoes_that_job_only_and_the_lock_refuses_a_second_run(reference, tmp_path):
    run = _without_b1(reference, tmp_path / "killed")
    b0_mtime = (run / B0).stat().st_mtime_ns
    batches = run / "results" / "tiny_sweep" / "batches"
    # With strace, every fsync of the run (only common.io's, before it publishes a file) sleeps
    # 120 s: the kill lands while b1 is being written. Without it, while b1's points run.
    strace = shutil.which("strace")
    wrap = [strace, "-f", "-qq", "--seccomp-bpf", "-e", "trace=fsync", "-e",
            "inject=fsync:delay_enter=120s", "-o", "/dev/null"] if strace else []
    under_way = ((lambda: list(batches.glob(".b1.nc.*.tmp"))) if strace else
                 (lambda: (run / LOG_B1).exists() and "m/s, valid" in (run / LOG_B1).read_text()))
    with open(run / "killed.log", "w") as log:
        p = subprocess.Popen(wrap + _cmd("--cores", "1", TARGET), cwd=run, stdout=log,
                             stderr=subprocess.STDOUT, start_new_session=True)
        try:
            deadline = time.monotonic() + 600
            while not under_way():
                assert p.poll() is None, (run / "killed.log").read_text()[-3000:]
                assert time.monotonic() < deadline, "b1 was not under way within 600 s"
                time.sleep(0.05)
            partial = list(batches.glob(".b1.nc.*.tmp"))
            if strace:
                assert f"@{socket.gethostname()}." in partial[0].name

            # a second invocation on the same results folder, while the first runs: refused
            rc, out = _run(run, "--cores", "1", TARGET, timeout=300)
            assert rc != 0 and LOCKED in out, out[-3000:]
            assert p.poll() is None, "the first run ended while the second was refused"
        finally:
            os.killpg(p.pid, signal.SIGKILL)   # snakemake, its job (and strace): nothing can catch it
            p.wait(timeout=60)

    assert not (run / B1).exists() and not (run / TARGET).exists(), "a killed write was published"
    # the only trace of the killed write is its hidden temporary file, which is not a result
    assert [f.name for f in _tmp_files(run / "results")] == [f.name for f in partial]

    # the killed run's lock is stale: refused until --unlock, which is all it takes
    rc, out = _run(run, "--cores", "1", TARGET, timeout=300)
    assert rc != 0 and LOCKED in out, out[-3000:]
    rc, out = _run(run, "--unlock", timeout=300)
    assert rc == 0, out[-3000:]

    planned, outputs = _planned_jobs(run)
    assert planned == {"sweep_batch": 1, "sweep_collect": 1}, planned     # that job and only that one
    assert run / B1 in outputs
    rc, out = _run(run, "--cores", "1", TARGET)
    assert rc == 0, out[-3000:]
    assert (run / B0).stat().st_mtime_ns == b0_mtime, "a finished batch was redone"
    assert not _tmp_files(run / "results"), "the killed writer's temporary file was left"
    assert _planned_jobs(run) == ({}, set())
    _same_as(reference, run)


# --- corrupt and incomplete intermediates -------------------------------------------------------
def _refused(run, fragment):
    rc, out = _run(run, "--cores", "1", TARGET, timeout=300)
    assert rc != 0, out[-3000:]
    head = f"rule sweep_collect (sweep=tiny_sweep): error: input {B1} "
    assert head in out and fragment in out, out[-3000:]
    assert f"Remake it: rm {B1} and rerun the same snakemake command" in out
    assert "(rule sweep_batch)" in out
    log = (run / LOG_COLLECT).read_text()
    assert head in log and "Traceback" not in log and "OSError" not in log, log
    assert not (run / TARGET).exists()
    assert not _tmp_files(run / "results")


@pytest.mark.long
def test_a_truncated_or_incomplete_batch_is_refused_by_name_with_the_remake_command(reference, tmp_path):
    run = tmp_path / "corrupt"
    shutil.copytree(reference, run, symlinks=True)
    (run / TARGET).unlink()
    whole = (run / B1).read_bytes()
    (run / B1).write_bytes(whole[: len(whole) // 2])        # cut in half (a bad copy, a bad disk)
    _refused(run, f"({len(whole) // 2} bytes) is not a readable netCDF file: it is truncated or corrupt")

    with xr.open_dataset(reference / B1) as ds:               # a part without one variable
        ds.load().drop_vars("C11").to_netcdf(run / B1, engine="h5netcdf")
    _refused(run, "lacks the variable C11 that the other parts have")

    (run / B1).unlink()                                      # what the message says to do
    planned, outputs = _planned_jobs(run)
    assert planned == {"sweep_batch": 1, "sweep_collect": 1}, planned


@pytest.fixture(scope="module")
def paper_run(tmp_path_factory):
    """The tiny paper study up to its collected paper.nc."""
    run = _study_folder(tmp_path_factory.mktemp("faults") / "paper")
    rc, out = _run(run, "--cores", "2", PAPER)
    assert rc == 0, out[-3000:]
    return run


@pytest.mark.long
def test_a_speeds_file_cut_in_half_is_refused_by_the_paper_collection(paper_run, tmp_path):
    run = tmp_path / "paper"
    shutil.copytree(paper_run, run, symlinks=True)
    (run / PAPER).unlink()
    whole = (run / SPEEDS).read_bytes()
    (run / SPEEDS).write_bytes(whole[: len(whole) // 2])
    rc, out = _run(run, "--cores", "1", PAPER, timeout=300)
    assert rc != 0, out[-3000:]
    msg = (f"rule collect: error: input {SPEEDS} ({len(whole) // 2} bytes) is not a readable netCDF "
           "file: it is truncated or corrupt")
    assert msg in out and f"Remake it: rm {SPEEDS} and rerun" in out and "(rule wave_speed)" in out, out[-3000:]
    log = (run / "results/logs/collect.log").read_text()
    assert msg in log and "Traceback" not in log, log
    assert not (run / PAPER).exists()
    (run / SPEEDS).unlink()
    planned, _ = _planned_jobs(run, PAPER)
    assert planned == {"wave_speed": 1, "collect": 1}, planned


# --- a full disk --------------------------------------------------------------------------------
@pytest.fixture
def small_disk(tmp_path):
    """tmp_path/run/results on its own 1 MiB tmpfs."""
    if os.geteuid() != 0:
        pytest.skip("a full disk is a tmpfs mounted as the results folder: needs root")
    mnt = tmp_path / "run" / "results"
    mnt.mkdir(parents=True)
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", str(mnt)],
                       capture_output=True, text=True)
    if r.returncode:
        pytest.skip(f"cannot mount a tmpfs here ({r.stderr.strip()})")
    try:
        yield mnt
    finally:
        subprocess.run(["umount", "-l", str(mnt)], capture_output=True)


@pytest.mark.long
def test_a_full_disk_names_the_bytes_and_the_rerun_resumes(reference, small_disk):
    run = _without_b1(reference, small_disk.parent, results_mount=True)
    b0_mtime = (run / B0).stat().st_mtime_ns
    st = os.statvfs(small_disk)
    filler = small_disk / "filler"
    filler.write_bytes(b"\0" * (st.f_bavail * st.f_frsize - 24 * 1024))   # 24 KiB left: b1 needs ~41
    rc, out = _run(run, "--cores", "1", TARGET, timeout=600)
    assert rc != 0, out[-3000:]
    m = re.search(rf"rule sweep_batch \(sweep=tiny_sweep, batch=1\): error: output {B1}: not enough "
                  r"space to write it: needs (\d+) bytes, (\d+) bytes available", out)
    assert m, out[-3000:]
    need, free = int(m[1]), int(m[2])
    assert need > free and free <= 24 * 1024
    assert "Traceback" not in (run / LOG_B1).read_text()
    assert not (run / B1).exists() and not (run / TARGET).exists()
    assert not _tmp_files(small_disk)

    filler.unlink()                                            # space freed
    planned, _ = _planned_jobs(run)
    assert planned == {"sweep_batch": 1, "sweep_collect": 1}, planned
    rc, out = _run(run, "--cores", "1", TARGET, timeout=600)
    assert rc == 0, out[-3000:]
    assert (run / B0).stat().st_mtime_ns == b0_mtime
    assert abs((run / B1).stat().st_size - need) < 0.05 * need, "the estimate was not the file's size"
    _same_as(reference, run)


# --- a job over its memory ----------------------------------------------------------------------
@pytest.mark.long
def test_a_job_over_its_memory_fails_with_a_named_error_and_its_mem_mb_suffices(reference, tmp_path):
    run = _without_b1(reference, tmp_path / "memory")
    limit = {"BONDWAVE_LIMIT_MEMORY": "1"}            # each job's address space = its mem_mb
    rc, out = _run(run, TARGET, "--cores", "1", "--set-resources", "sweep_batch:mem_mb=300",
                   env=limit, timeout=600)
    assert rc != 0, out[-3000:]
    msg = "rule sweep_batch (sweep=tiny_sweep, batch=1): out of memory: "
    assert msg in out, out[-3000:]
    assert f"limited to {300 * 2**20} bytes" in out and "mem_mb = 300" in out
    assert "--set-resources sweep_batch:mem_mb=600" in out
    log = (run / LOG_B1).read_text()
    assert msg in log and "Traceback" not in log, log
    assert not (run / B1).exists()

    # the rule's own mem_mb is enough under the same limit
    rc, out = _run(run, "--cores", "1", TARGET, env=limit, timeout=600)
    assert rc == 0, out[-3000:]
    _same_as(reference, run)


# --- the pieces (cheap) -------------------------------------------------------------------------
def _tiny_dataset():
    return xr.Dataset({"wave_speed": ("estimator", [1.0, 2.0], {"units": "m s-1", "long_name": "c"}),
                       "valid": ((), 1, {"units": "1", "long_name": "valid"})},
                      coords={"estimator": ("estimator", ["a", "b"], {"units": "1", "long_name": "e"})})


def test_the_reader_names_a_truncated_file_and_a_missing_variable(tmp_path):
    from common.io import InputFileError, read_netcdf, read_parts, write_netcdf
    good = write_netcdf(_tiny_dataset(), tmp_path / "fig08.nc")
    data = good.read_bytes()
    cut = tmp_path / "cut.nc"
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(InputFileError, match=rf"input {cut} \(\d+ bytes\) is not a readable netCDF "
                       "file: it is truncated or corrupt \\(.*truncated file"):
        read_netcdf(cut)
    with pytest.raises(InputFileError, match="lacks the variable C11"):
        read_netcdf(good, needs=("C11",))
    other = write_netcdf(_tiny_dataset().drop_vars("valid"), tmp_path / "b1.nc")
    with pytest.raises(InputFileError, match=rf"input {other} lacks the variable valid that the other"):
        read_parts([good, other])
    with pytest.raises(InputFileError, match="does not exist"):
        read_netcdf(tmp_path / "nothing.nc")
    # the paper's collection reads through it too
    from study.pipeline.collect import collect
    with pytest.raises(InputFileError, match=str(cut)):
        collect({("admissible", 8): cut}, ["admissible"], [8], [0])


def test_a_killed_writers_temporary_file_is_cleared_and_a_live_ones_kept(tmp_path):
    from common.io import write_netcdf
    host = socket.gethostname()
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    stale = tmp_path / f".run.nc.{dead.pid}@{host}.abcd1234.tmp"
    live = tmp_path / f".run.nc.{os.getppid()}@{host}.efgh5678.tmp"
    elsewhere = tmp_path / f".run.nc.{dead.pid}@another-node.ijkl9012.tmp"
    for f in (stale, live, elsewhere):
        f.write_bytes(b"half")
    write_netcdf(_tiny_dataset(), tmp_path / "run.nc")
    assert not stale.exists() and live.exists() and elsewhere.exists()


def _job_in_subprocess(tmp_path, body, limit_mb=None):
    """Run ``body`` as a rule script would (common.job.start), return (status, stderr, log)."""
    log = tmp_path / "job.log"
    code = (
        "from types import SimpleNamespace as N\n"
        f"snakemake = N(log=[{str(log)!r}], rule='sweep_batch', wildcards={{'sweep': 's', 'batch': '1'}},\n"
        f"              resources=N(mem_mb={limit_mb or 1500}))\n"
        "from common.job import start\nstart(snakemake)\n" + body)
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    if limit_mb:
        env["BONDWAVE_LIMIT_MEMORY"] = "1"
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                       timeout=120, cwd=tmp_path)
    return r.returncode, r.stderr, log.read_text()


def test_a_failed_allocation_names_the_rule_the_bytes_and_mem_mb(tmp_path):
    rc, err, log = _job_in_subprocess(tmp_path, "import numpy as np\nnp.ones((2**20, 2**20))\n",
                                      limit_mb=1000)
    assert rc == 1
    for text in (err, log):
        assert ("rule sweep_batch (sweep=s, batch=1): out of memory: could not allocate "
                f"{2**43} bytes (8796.09 GB) for an array of shape (1048576, 1048576) float64; the "
                f"job's address space is limited to {1000 * 2**20} bytes") in text, text
        assert "mem_mb = 1000" in text and "Traceback" not in text


def test_a_named_error_in_a_job_is_one_paragraph_and_a_bug_keeps_its_traceback(tmp_path):
    rc, err, log = _job_in_subprocess(tmp_path, "from common.io import read_netcdf\n"
                                      "read_netcdf('results/x.nc')\n")
    assert rc == 1
    assert ("rule sweep_batch (sweep=s, batch=1): error: input results/x.nc does not exist; it was "
            "not used and nothing was written. Remake it: rm results/x.nc") in err
    assert "Traceback" not in err + log
    rc, err, log = _job_in_subprocess(tmp_path, "1 / 0\n")
    assert rc == 1 and "internal error" in err and "Traceback" in log and "ZeroDivisionError" in log


def test_a_full_disk_outside_common_io_names_the_file_and_the_bytes_free(tmp_path):
    rc, err, log = _job_in_subprocess(tmp_path, "import errno\nraise OSError(errno.ENOSPC, "
                                      "'No space left on device', 'results/t/table.csv')\n")
    assert rc == 1 and "Traceback" not in err + log
    assert re.search(r"rule sweep_batch \(sweep=s, batch=1\): error: the disk is full writing "
                     r"results/t/table.csv \(No space left on device\); \d+ bytes free in /", err), err
