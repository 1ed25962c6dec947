"""Command line of the study layer: ``python -m study measure RUN.nc [-o OUT.nc|OUT.csv]`` and
``python -m study stop [FOLDER]``. Exit codes and error policy: ``common.cli``; every
command and option: docs/cli.md.

``measure`` reads one run file of either engine (``python -m dem run`` or ``python -m
continuum run``: the shared run schema, ``study.tools.runschema``), prints every wave-speed
estimator (``study.tools.measure.measure``) with its one-sigma uncertainty and, with ``-o``, writes
them as a small netCDF (``.nc``) or CSV (``.csv``) file, atomically and never over an
existing file without ``--force``.

``stop`` stops the Snakemake workflow running in a folder as Ctrl-C would: SIGINT to the
snakemake process and its jobs (Snakemake ignores SIGTERM). Snakemake marks the jobs it cut
off as incomplete and deletes their outputs; the next run redoes them (the default profile
sets rerun-incomplete) and keeps the finished ones.
"""
from __future__ import annotations

import argparse
import math
import os
import signal
import sys
import time
from pathlib import Path

from common.cli import guard
from common.errors import NamedError

OUT_SUFFIXES = (".nc", ".csv")


class RunFileError(NamedError):
    """The input of ``measure`` is missing, not a netCDF file, or not a run file."""


class StopError(NamedError):
    """``stop``: nothing to stop, or the workflow did not stop in time."""


# --------------------------------------------------------------------------- measure
def read_run(path) -> "xr.Dataset":
    """A run file's Dataset (loaded, file closed); a RunFileError naming the file otherwise."""
    import xarray as xr

    from study.tools.runschema import check_run, is_particle_run
    path = Path(path)
    if not path.exists():
        raise RunFileError(f"run file {path} does not exist; give the netCDF a run wrote "
                           "(python -m dem run ... -o RUN.nc, or python -m continuum run)")
    if path.is_dir():
        raise RunFileError(f"run file {path} is a directory; give a run's netCDF file")
    try:
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            ds = ds.load()
    except (OSError, ValueError) as exc:
        why = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise RunFileError(f"run file {path}: not a readable netCDF file ({why}); it may be "
                           "truncated or not a netCDF at all") from None
    try:
        check_run(ds)
        if not is_particle_run(ds) and "geometry.L" not in ds.attrs:
            raise ValueError("neither the particles of a DEM run (y0, radius, driven_set) nor the "
                             "column length of a FEM run (attribute geometry.L)")
    except ValueError as exc:
        raise RunFileError(f"run file {path}: not a run of python -m dem or python -m continuum "
                           f"({str(exc).removeprefix('run dataset: ')})") from None
    return ds


def estimates(ds) -> dict:
    """{name: Estimate}: every record-based estimator (study.tools.measure.measure), then the
    mode-based ones when the run carries them (the workflow's runs: ``line_modes``, the
    headline, and ``modal``)."""
    from study.tools.measure import measure, mode_estimates
    est = measure(ds)
    est.update(mode_estimates(ds))
    return est


def speeds_dataset(ds, est: dict, source) -> "xr.Dataset":
    """The estimates of one run as a small Dataset (units, long names, provenance)."""
    import hashlib

    import xarray as xr

    from common import provenance

    from study.tools.measure import ESTIMATOR_OPTIONS
    from study.tools.runschema import acoustic_length, is_particle_run, sample_length
    names = list(est)
    scalar = lambda v, u, ln: ((), float(v), {"units": u, "long_name": ln})
    out = xr.Dataset(
        {"wave_speed": ("estimator", [est[k].value for k in names],
                        {"units": "m s-1", "long_name": "macroscopic longitudinal wave speed"}),
         "wave_speed_uncertainty": ("estimator", [est[k].uncertainty for k in names],
                                    {"units": "m s-1", "long_name": "uncertainty of the wave speed: one "
                                     "sigma; line_modes: identification range (docs/wavespeed.md)"}),
         "estimator_error": ("estimator", [str(est[k].info.get("error", "")) for k in names],
                             {"units": "1", "long_name": "why the estimator gave no speed (empty: it did)"}),
         "sample_length": scalar(sample_length(ds), "m", "sample length L used by the estimators"),
         "acoustic_length": scalar(acoustic_length(ds), "m", "free surface to the driven line")},
        coords={"estimator": ("estimator", names, {"units": "1", "long_name": "wave-speed estimator"})})
    source = Path(source)
    run = {"file": str(source.resolve()), "sha256": hashlib.sha256(source.read_bytes()).hexdigest(),
           "engine": "dem" if is_particle_run(ds) else "continuum",
           "code_version": str(ds.attrs.get("code_version", "")),
           "estimator_options": ESTIMATOR_OPTIONS}
    out.attrs.update(provenance.attrs({"measure": run}, method="python -m study measure "
                                      "(study.tools.measure.measure)"))
    for key in ("calibration", "figure", "seed", "name", "param.name"):
        if key in ds.attrs:
            out.attrs[f"run_{key.removeprefix('param.')}"] = ds.attrs[key]
    return out


def _csv_text(out) -> str:
    import csv
    import io
    buf = io.StringIO()
    a = out.attrs
    buf.write(f"# wave speeds of {a['param.measure.file']} ({a['param.measure.engine']} run); "
              f"{a['method']}; {a['code_version']}\n")
    buf.write(f"# columns: estimator; wave_speed_m_s; uncertainty_m_s (one sigma; line_modes: "
              f"identification range); error (why there is no speed); sample length L = "
              f"{float(out['sample_length']):.6g} m\n")
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["estimator", "wave_speed_m_s", "uncertainty_m_s", "error"])
    for k, name in enumerate(out["estimator"].values):
        v, u = float(out["wave_speed"][k]), float(out["wave_speed_uncertainty"][k])
        w.writerow([str(name), "" if math.isnan(v) else repr(v), "" if math.isnan(u) else repr(u),
                    str(out["estimator_error"].values[k])])
    return buf.getvalue()


def _table(path, ds, est) -> str:
    from study.tools.runschema import is_particle_run, sample_length
    engine = "DEM" if is_particle_run(ds) else "FEM"
    lines = [f"{path}: {engine} run, sample length L = {1e3 * sample_length(ds):.4g} mm",
             f"{'estimator':<15} {'speed (m/s)':>12} {'± 1 sigma (m/s)':>16}"]
    for name, e in est.items():
        if e.ok:
            u = "—" if not math.isfinite(e.uncertainty) else f"{e.uncertainty:.4g}"
            lines.append(f"{name:<15} {e.value:>12.6g} {u:>16}")
        else:
            lines.append(f"{name:<15} {'—':>12} {'':>16}  no speed: {e.info.get('error', 'NaN')}")
    return "\n".join(lines)


def _measure(args) -> int:
    from common.errors import OutputError
    from common.io import check_target, write_bytes_atomic, write_netcdf
    out = args.output
    if out is not None:
        if out.suffix.lower() not in OUT_SUFFIXES:
            raise OutputError(f"output {out}: the name must end in .nc (netCDF) or .csv (CSV); "
                              "the suffix chooses the format")
        check_target(out, args.force, [args.run])        # before the reading and the estimators
    ds = read_run(args.run)
    est = estimates(ds)
    print(_table(args.run, ds, est))
    if out is None:
        return 0
    table = speeds_dataset(ds, est, args.run)
    if out.suffix.lower() == ".nc":
        write_netcdf(table, out, overwrite=args.force)
    else:
        write_bytes_atomic(_csv_text(table).encode(), out, overwrite=args.force)
    print(f"wrote {out}")
    return 0


# --------------------------------------------------------------------------- stop
def _proc_cmdline(pid: int) -> list:
    try:
        raw = Path(f"/proc/{pid}/cmdline").read_bytes()
    except OSError:
        return []
    return [a.decode(errors="replace") for a in raw.split(b"\0") if a]


def _parent(pid: int) -> int:
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return 0
    return int(stat.rsplit(")", 1)[1].split()[1])


def _is_snakemake(cmd: list) -> bool:
    """A snakemake main process: the ``snakemake`` script (``python .../bin/snakemake``) or
    ``python -m snakemake`` -- not the Python job scripts it starts."""
    if not cmd:
        return False
    if Path(cmd[0]).name == "snakemake":
        return True
    if "python" in Path(cmd[0]).name and len(cmd) > 1:
        if Path(cmd[1]).name == "snakemake":
            return True
        if cmd[1:3] == ["-m", "snakemake"]:
            return True
    return False


def snakemake_processes(folder) -> list:
    """PIDs of the snakemake main processes whose working directory is ``folder`` (the jobs
    snakemake starts are its descendants and are not listed)."""
    folder = Path(folder).resolve()
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        pid = int(entry.name)
        if pid == os.getpid() or not _is_snakemake(_proc_cmdline(pid)):
            continue
        try:
            cwd = Path(os.readlink(f"/proc/{pid}/cwd")).resolve()
        except OSError:
            continue
        if cwd == folder:
            found.append(pid)
    # keep the outermost one: snakemake may re-execute itself below the first
    return [p for p in found if _ancestors(p).isdisjoint(found)]


def _ancestors(pid: int) -> set:
    out = set()
    p = _parent(pid)
    while p > 1 and p not in out:
        out.add(p)
        p = _parent(p)
    return out


def _descendants(pid: int) -> list:
    children: dict = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            children.setdefault(_parent(int(entry.name)), []).append(int(entry.name))
    out, todo = [], [pid]
    while todo:
        p = todo.pop()
        for c in children.get(p, ()):
            out.append(c)
            todo.append(c)
    return out


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def stop(folder, timeout: float = 120.0) -> list:
    """Send SIGINT (Ctrl-C) to each snakemake process running in ``folder`` and to its jobs,
    and wait until they have ended; the stopped PIDs. Does not touch any other process."""
    pids = snakemake_processes(folder)
    if not pids:
        raise StopError(f"stop: no snakemake process runs in {Path(folder).resolve()} (its "
                        "working directory); give the folder the workflow was started from")
    for pid in pids:
        for p in [pid] + _descendants(pid):     # what Ctrl-C does to the foreground group
            try:
                os.kill(p, signal.SIGINT)
            except ProcessLookupError:
                pass
    deadline = time.monotonic() + timeout
    while any(_alive(p) for p in pids):
        if time.monotonic() > deadline:
            raise StopError(f"stop: snakemake {pids} still running {timeout:.0f} s after SIGINT; "
                            "it may be waiting for a job to end (try again, or SIGINT its process "
                            "group: kill -INT -- -PGID)")
        time.sleep(0.1)
    return pids


def _stop(args) -> int:
    pids = stop(args.folder, args.timeout)
    print(f"stopped snakemake (pid {', '.join(map(str, pids))}) in {Path(args.folder).resolve()}; "
          "rerun the same command to resume (finished jobs are kept, cut-off ones redone)")
    return 0


# --------------------------------------------------------------------------- parser
def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m study",
                                description="bondwave study layer: measuring runs, stopping workflows")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    m = sub.add_parser("measure", help="every wave-speed estimator of one run file, with its uncertainty",
                       description="Measure the wave speed of one run file (DEM or FEM: the shared "
                                   "run schema) with every estimator; print them, and with -o write "
                                   "them as netCDF (.nc) or CSV (.csv).")
    m.add_argument("run", type=Path, metavar="RUN.nc", help="a run file of python -m dem run or "
                   "python -m continuum run (or the workflow's results/runs/...)")
    m.add_argument("-o", "--output", type=Path, default=None, metavar="OUT.nc|OUT.csv",
                   help="also write the estimates: netCDF if the name ends in .nc, CSV if in .csv")
    m.add_argument("--force", action="store_true", help="replace an existing output file")
    m.set_defaults(func=_measure)
    s = sub.add_parser("stop", help="stop the snakemake workflow running in a folder, as Ctrl-C would",
                       description="Send SIGINT to the snakemake process whose working directory is "
                                   "FOLDER and to its jobs, and wait for it to end. Snakemake ignores "
                                   "SIGTERM; SIGINT makes it mark the cut-off jobs incomplete, so the "
                                   "next run redoes them and keeps the finished ones.")
    s.add_argument("folder", nargs="?", type=Path, default=Path("."), metavar="FOLDER",
                   help="the working directory of the snakemake run (default: this one)")
    s.add_argument("--timeout", type=float, default=120.0, metavar="S",
                   help="seconds to wait for it to end (default 120)")
    s.set_defaults(func=_stop)
    return p


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    return guard(lambda: args.func(args), "python -m study")


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
