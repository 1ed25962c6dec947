"""A run written to its netCDF file: in memory then atomically, or streamed as it goes.

``run_to_file`` decides by ``output.stream`` (dem/schemas/run.json): ``auto`` streams when
the recorded output (``dem.config.output_bytes``) exceeds ``output.stream_threshold``.
Streamed, the schedule is cut into segments of at most ``buffer`` bytes of history (at
least one sample); each segment is run into its own small recorder and appended to the
file (``common.io.StreamedNetCDF``: chunked, temporary name, published only at the end).
Snapshots are written field by field straight from the state, never buffered whole (a
snapshot of 10^6 discs is 40 MB): the run stops before a snapshot's step to write x and y,
then after it to write the step's velocities (``Workspace.out_v``, ``out_w``). The
file holds the same variables, values and attributes as the in-memory result written
by ``common.io.write_netcdf`` (tests/test_dem_stream.py); only the storage differs
(chunked, ``time``, ``snapshot`` and ``event`` unlimited).
"""
from __future__ import annotations

import numpy as np
import xarray as xr

from common.io import StreamedNetCDF, write_netcdf

from . import integrate as _int
from . import model as _m
from . import output as _out
from . import simulate as _sim
from .config import ConfigError, budget
from .geometry import wrap_periods

BUFFER = 16 << 20             # bytes of history samples held between two writes
TIME_CHUNK = 4096             # history samples per HDF5 chunk
ROW_CHUNK = 1 << 17           # discs per HDF5 chunk of a snapshot (1 MiB of float64)


def streams(cfg: dict, n_particles: int, n_bonds: int) -> bool:
    """Whether a run of this config writes its output as it goes (output.stream)."""
    from .config import output_bytes
    mode = cfg["output"]["stream"]
    if mode == "auto":
        return output_bytes(cfg, n_particles, n_bonds) > cfg["output"]["stream_threshold"]
    return bool(mode)


def run_to_file(model, state, path, overwrite=False, stream=None, buffer=BUFFER) -> dict:
    """Run ``model`` from ``state`` and write the results to ``path`` atomically, in memory
    or streamed (``stream``; None: as ``output.stream`` says); returns the file's global
    attributes. ``buffer``: bytes of history held between writes."""
    n, nb = model.radius.size, model.bonds.n
    if stream is None:
        stream = streams(model.cfg, n, nb)
    if not stream:
        ds = _sim.run(model, state)
        write_netcdf(ds, path, overwrite=overwrite)
        return dict(ds.attrs)
    plan = budget(model.cfg, model.dt, n, nb, streamed=True)
    _check_disk(model.cfg, plan["bytes"], path)
    return _streamed(model, state, path, overwrite, plan["bytes"], buffer)


def _check_disk(cfg, need, path):
    """Refuse by name a streamed output that cannot fit on the target's filesystem."""
    from pathlib import Path

    from common.io import free_bytes
    avail = free_bytes(Path(path).resolve().parent)
    if avail is not None and need > avail:
        iv = cfg["output"]["interval"]
        n_out = cfg["time"]["t_end"] / iv + 1
        raise ConfigError("output.interval", iv, f"coarse enough for the streamed outputs to fit on "
                          f"the disk: {n_out:.4g} samples and {len(cfg['output']['snapshots'])} "
                          f"snapshots need {need / 1e9:.3g} GB, {avail / 1e9:.3g} GB are free in "
                          f"{Path(path).resolve().parent}")


def _on_time(var):
    """Whether a (dims, data, attrs) variable of ``output.series`` runs along ``time``."""
    dims = (var[0],) if isinstance(var[0], str) else var[0]
    return dims[0] == "time"


def _streamed(model, state, path, overwrite, need, buffer) -> dict:
    cfg = model.cfg
    dt = model.dt
    last = _sim.n_steps(cfg["time"]["t_end"], dt)
    every = _sim.history_every(cfg["output"]["interval"], dt)
    n_hist = last // every + 1                  # = len(arange(0, last + 1, every))
    snaps = _sim.snapshot_steps(cfg["output"]["snapshots"], dt, last)
    n = model.radius.size
    n_reg = model.members.shape[0]
    h_seg = max(1, buffer // (8 * (2 * n_reg + _int.N_ENERGY)))
    parallel = _sim._threads(model, state)

    data, coords, _ = _out.static(model, state, with_attrs=False)
    s_data, s_coords = _out.series(dt, *_out.empty_series(model))
    skeleton = xr.Dataset({**data, **s_data}, coords={**coords, **s_coords})
    grow = {"time": min(h_seg, TIME_CHUNK), "snapshot": 1}
    with StreamedNetCDF(path, skeleton, grow, {"event": 1024}, overwrite=overwrite, need=need,
                        row_chunk=ROW_CHUNK) as out:
        del data, s_data, skeleton          # written: not held through the run (memory at 1e6)
        progress = _sim.start_progress(model, last + 1)
        nxt, chunk = 0, 1                   # next history sample to write, progress chunk

        def run_through(end):
            """Run the steps through ``end``, the history in segments of h_seg samples."""
            nonlocal nxt, chunk
            while state.step <= end:
                a = nxt
                seg_end = end if a + h_seg >= n_hist else min(end, (a + h_seg - 1) * every)
                b = min(n_hist, seg_end // every + 1)
                steps = np.arange(a, b, dtype=np.int64) * every
                rec = _m.recorder(steps, [], model.members, n, _int.N_ENERGY)
                chunk = _sim.advance_to(model, state, seg_end, rec, parallel, progress, chunk)
                seg, seg_coords = _out.series(dt, steps, rec.hist_v, rec.energy, [], rec.snaps)
                out.append({"time": a}, {k: v[1] for k, v in {**seg, **seg_coords}.items()
                                         if _on_time(v)})
                nxt = b
                del rec, seg, seg_coords    # freed before the next segment's buffers exist

        def write_snapshot(c, name, values):
            out.append({"snapshot": c}, {name: np.asarray(values)[None, :]})

        c = 0
        while c < snaps.size:
            s = int(snaps[c])
            same = int(np.searchsorted(snaps, s, side="right"))   # snapshots c..same-1 at s
            run_through(s - 1)
            # positions live at integer steps: before step s's move they are x_s (wrapped into
            # [0, width) as the recorder wraps them, integrate._snapshot_positions)
            x = wrap_periods(state.pos[:, 0].copy(), model.width)
            for k in range(c, same):
                write_snapshot(k, "snapshot_x", x)
            del x
            for k in range(c, same):
                write_snapshot(k, "snapshot_y", state.pos[:, 1])
            run_through(s)      # step s is its call's last: out_v, out_w are its velocities
            w = state.work
            for name, values in (("snapshot_vx", w.out_v[:, 0]), ("snapshot_vy", w.out_v[:, 1]),
                                 ("snapshot_omega", w.out_w)):
                for k in range(c, same):
                    write_snapshot(k, name, values)
            out.append({"snapshot": c}, {"snapshot_time": snaps[c:same] * dt})
            c = same
        run_through(last)
        progress.close()
        # only what a run changes: the skeleton holds the build's variables already
        f_data, f_coords, f_attrs = _out.static(model, state, initial=False)
        final = xr.Dataset(f_data, coords=f_coords, attrs=f_attrs)
        out.finish(final, {"time": n_hist, "snapshot": snaps.size})
    return dict(final.attrs)
