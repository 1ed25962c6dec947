"""The entry of a workflow rule script: its log, named errors and its memory.

    from common.job import start
    start(snakemake)          # first statement of the script, before the heavy imports

sends stdout and stderr to the rule's log and installs an exception hook, so that a job that
fails for a reason the user can act on ends with one paragraph, written to the log *and* to
Snakemake's own output (the log may sit on the full disk), exit status 1 and no traceback:

* a named error (``common.errors.NamedError``: bad config, full disk, refused output) as it is;
* an unreadable or incomplete input (``common.io.InputFileError``) with the command that
  remakes it (its rule, from Snakemake's metadata in ``.snakemake/metadata``);
* ``MemoryError`` (numpy's "Unable to allocate", numba's "Allocation failed", a shared library
  that cannot be mapped) with the rule, its wildcards, the bytes asked for, the limit in force
  and the rule's ``mem_mb`` resource;
* a write that finds the disk full outside ``common.io`` (which names the bytes needed and free
  itself: ``DiskFullError``) with the file and the bytes free.

Any other exception is a bug: its traceback goes to the log, one line to Snakemake's output.

With ``BONDWAVE_LIMIT_MEMORY=1`` in the environment every job limits its address space
(``RLIMIT_AS``, what ``ulimit -v`` sets) to its ``mem_mb`` resource, so that a local run fails
where a cluster enforcing ``--mem`` would, and with the same named error.
"""
from __future__ import annotations

import base64
import errno
import json
import os
import resource
import sys
import traceback

_JOB: dict = {}
LIMIT_ENV = "BONDWAVE_LIMIT_MEMORY"


def start(snakemake) -> None:
    """Log, exception hook and (with ``BONDWAVE_LIMIT_MEMORY=1``) the memory limit of the job."""
    log = open(snakemake.log[0], "w", buffering=1)
    sys.stdout = sys.stderr = log
    wildcards = {k: v for k, v in snakemake.wildcards.items()}
    _JOB.update(rule=snakemake.rule, wildcards=wildcards, log=str(snakemake.log[0]),
                mem_mb=getattr(snakemake.resources, "mem_mb", None), limit_set=False)
    if os.environ.get(LIMIT_ENV, "") not in ("", "0") and _JOB["mem_mb"]:
        want = int(_JOB["mem_mb"]) * 2**20
        soft, hard = resource.getrlimit(resource.RLIMIT_AS)
        if hard != resource.RLIM_INFINITY:
            want = min(want, hard)
        resource.setrlimit(resource.RLIMIT_AS, (want, hard))
        _JOB["limit_set"] = True
    sys.excepthook = _hook


def _name() -> str:
    wc = ", ".join(f"{k}={v}" for k, v in _JOB.get("wildcards", {}).items())
    return f"rule {_JOB.get('rule', '?')}" + (f" ({wc})" if wc else "")


def _mb(n) -> str:
    return f"{n / 1e6:.1f} MB" if n < 1e9 else f"{n / 1e9:.2f} GB"


def producing_rule(path) -> str | None:
    """The rule that made ``path``, from Snakemake's metadata (None if it is not recorded)."""
    key = base64.urlsafe_b64encode(str(path).encode()).decode()
    meta = os.path.join(".snakemake", "metadata",
                        *[key[i:i + 255] for i in range(0, len(key), 255)])
    try:
        with open(meta) as fh:
            return json.load(fh).get("rule")
    except (OSError, ValueError):
        return None


def memory_message(exc: BaseException) -> str:
    """What ran out, how much was asked for, the limit in force and the rule's resources."""
    rule = _JOB.get("rule", "<rule>")
    mem_mb = _JOB.get("mem_mb")
    asked = getattr(exc, "_total_size", None)          # numpy's _ArrayMemoryError
    if asked is not None:
        what = (f"could not allocate {asked} bytes ({_mb(asked)}) for an array of shape "
                f"{tuple(exc.shape)} {exc.dtype}")
    else:
        what = f"could not allocate memory ({' '.join(str(exc).split()) or 'MemoryError'})"
    soft = resource.getrlimit(resource.RLIMIT_AS)[0]
    if soft == resource.RLIM_INFINITY:
        limit = ("no address-space limit (ulimit -v) is set: the machine or the job's cgroup "
                 "(SLURM --mem) ran out")
    else:
        limit = (f"the job's address space is limited to {soft} bytes ({_mb(soft)}"
                 + (f", its mem_mb resource, as {LIMIT_ENV}=1 asks" if _JOB.get("limit_set")
                    else ", RLIMIT_AS: ulimit -v") + ")")
    need = f"the rule declares resources mem_mb = {mem_mb}" if mem_mb else "the rule declares no mem_mb"
    more = 2 * int(mem_mb) if mem_mb else 4000
    return (f"{_name()}: out of memory: {what}; {limit}; {need}. Give the job more memory "
            f"(--set-resources {rule}:mem_mb={more}, a larger ulimit -v or the cluster's --mem) "
            "or make the run smaller; nothing was written")


def _no_memory(exc):
    """The exception in ``exc``'s chain of causes that is a failed allocation or mmap (a
    shared library that cannot be mapped under an address-space limit), or None."""
    seen = set()
    while exc is not None and id(exc) not in seen:
        seen.add(id(exc))
        text = str(exc).lower()
        if (isinstance(exc, MemoryError) or "cannot allocate memory" in text
                or "failed to map segment" in text or getattr(exc, "errno", None) == errno.ENOMEM):
            return exc
        exc = exc.__cause__ or exc.__context__
    return None


def disk_message(exc: OSError) -> str:
    """A write that hit a full disk outside ``common.io`` (the log, a table): where and how much."""
    from .io import free_bytes
    where = exc.filename or "an output or the log"
    folder = os.path.abspath(os.path.dirname(str(exc.filename)) if exc.filename else ".")
    while not os.path.isdir(folder) and os.path.dirname(folder) != folder:
        folder = os.path.dirname(folder)          # the nearest folder that exists: its filesystem
    free = free_bytes(folder)
    return (f"{_name()}: error: the disk is full writing {where} ({exc.strerror}); "
            f"{'unknown' if free is None else free} bytes free in {folder}. "
            "Free some space and rerun the same snakemake command: it redoes this job")


def _hook(kind, exc, tb):
    from .errors import NamedError
    from .io import InputFileError
    if issubclass(kind, InputFileError):
        rule = producing_rule(exc.path)
        msg = (f"{_name()}: error: {exc}. Remake it: rm {exc.path} and rerun the same snakemake "
               "command, which redoes the job that makes it"
               + (f" (rule {rule})" if rule else "") + " and every job that uses it")
    elif issubclass(kind, NamedError):
        msg = f"{_name()}: error: {exc}"
    elif _no_memory(exc) is not None:
        msg = memory_message(_no_memory(exc))
    elif issubclass(kind, OSError) and exc.errno in (errno.ENOSPC, errno.EDQUOT, errno.EFBIG):
        msg = disk_message(exc)
    elif issubclass(kind, KeyboardInterrupt):
        msg = f"{_name()}: interrupted; nothing was written"
    else:
        _say(f"{_name()}: internal error (a bug in bondwave: please report it); the traceback "
             f"is in {_JOB.get('log', 'the log')}", log=False)
        try:
            traceback.print_exception(kind, exc, tb, file=sys.stderr)
            sys.stderr.flush()
        except OSError:
            _drop_log()
        return
    _say(msg)


def _say(msg: str, log: bool = True):
    if log and sys.stderr is not sys.__stderr__:
        try:
            print(msg, file=sys.stderr, flush=True)
        except OSError:                 # the log is on the full disk
            _drop_log()
    print(msg, file=sys.__stderr__, flush=True)


def _drop_log():
    """Stop writing to a log that cannot take it (full disk): no second error at exit."""
    bad = sys.stderr
    sys.stdout = sys.stderr = sys.__stderr__
    for _ in range(2):                   # the first close may fail flushing; the second closes
        try:
            bad.close()
            break
        except (OSError, ValueError):
            pass
