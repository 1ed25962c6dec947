"""Run the continuum twin from a config mapping and collect the results as xarray.

    ds = run(config)                         # in memory
    ds = run(config, out="FEM.nc")           # + one netCDF (atomic), + VTU series if snapshots

See ``continuum/schemas/run.json`` for the fields and defaults, and
``docs/continuum.md`` for the model and the output variables.
"""
from __future__ import annotations

import datetime as _dt
import json
import math
import os
import shutil
import tempfile
from pathlib import Path
from typing import Callable, NamedTuple

import numpy as np
import scipy.sparse as sp
import xarray as xr

from common import history as _history
from common import io as _io
from common import provenance
from common import regions as _regions
from common.errors import ConfigError

from . import config as _config
from . import elastic, mesh as _mesh, output, solver
from .drive import velocity as drive_velocity


class Setup(NamedTuple):
    cfg: dict
    mesh: object
    prob: solver.Problem
    history: _history.History
    dt: float
    dt_crit: float
    n_steps: int
    stride: int
    bands: np.ndarray
    weights: sp.csr_matrix   # (n_regions, n_mesh_nodes) lumped-mass weights, rows sum to 1
    snap_steps: np.ndarray


def history_from(cfg_drive: dict) -> _history.History:
    """The ``common.history.History`` of a (validated) ``drive`` section."""
    try:
        return _history.from_config(cfg_drive)
    except ValueError as exc:
        raise ConfigError("drive", cfg_drive, f"a valid drive history (common.history) ({exc})") from None


def region_weights(mesh, m_nodes: np.ndarray, bands: np.ndarray, h: float, field: str = "regions"):
    """(n_regions, n_nodes) weights m_i / sum m over nodes with band[0] <= y_i <= band[1].

    Bands are widened by 1e-6 h so nodes lying on a band edge (up to
    round-off) count as inside, as ``common.regions.membership`` would for exact
    coordinates.
    """
    tol = 1e-6 * h
    inside = _regions.membership(mesh.p[1], bands + np.array([-tol, tol]))
    for r in range(inside.shape[0]):
        if not inside[r].any():
            raise ConfigError(f"{field}[{r}]", [float(b) for b in bands[r]],
                              f"a band holding at least one mesh node (node rows every {h:.6g} m)")
    w = inside * m_nodes[None, :]
    w /= w.sum(axis=1, keepdims=True)
    return sp.csr_matrix(w)


def setup(config: dict) -> Setup:
    """Validate ``config`` and build mesh, problem, drive and time stepping."""
    cfg = _config.resolve(config)
    W, L = cfg["geometry"]["W"], cfg["geometry"]["L"]
    h = cfg["mesh"]["h"]
    mat = cfg["material_derived"]
    msh = _mesh.column(W, L, h)
    prob = solver.problem(msh, mat["lam"], mat["mu"], mat["rho"], cfg["boundary"]["lateral"])
    history = history_from(cfg["drive"])

    tc = cfg["time"]
    t_end = tc["t_end"]
    dt_crit = solver.critical_dt(prob, tc["dt_method"])
    interval = cfg["output"]["interval"]
    if tc["dt"] is None:
        dt_safe = tc["safety"] * dt_crit
        base = interval if interval is not None else t_end
        dt = base / math.ceil(base / dt_safe * (1.0 - 1e-12))
    else:
        dt = solver.check_dt(tc["dt"], dt_crit, field="time.dt")
    n_steps = math.ceil(t_end / dt * (1.0 - 1e-12))
    stride = 1 if interval is None else max(1, round(interval / dt))

    rc = cfg["regions"]
    if rc["bands"] is None:
        bands = _regions.default_bands(0.0, L, rc["n"], rc["thickness"])
        field = "regions"
    else:
        bands = np.asarray(rc["bands"], dtype=float)
        field = "regions.bands"
    m_nodes = prob.m_full[prob.nodal_dofs[1]]
    weights = region_weights(msh, m_nodes, bands, min(_mesh.spacing(msh)), field)

    snap = np.array([min(n_steps, round(t / dt)) for t in cfg["snapshots"]["times"]], dtype=int)
    return Setup(cfg, msh, prob, history, dt, dt_crit, n_steps, stride, bands, weights, snap)


def _probes(s: Setup) -> sp.csr_matrix:
    """(2 n_regions, n_solver_dofs): rows 0..n-1 average v_y, rows n.. average v_x."""
    nd = s.prob.nodal_dofs
    n_full = s.prob.P.shape[0]
    n_nodes = nd.shape[1]
    Ry = sp.csr_matrix((np.ones(n_nodes), (nd[1], np.arange(n_nodes))), shape=(n_full, n_nodes))
    Rx = sp.csr_matrix((np.ones(n_nodes), (nd[0], np.arange(n_nodes))), shape=(n_full, n_nodes))
    full = sp.vstack([s.weights @ Ry.T, s.weights @ Rx.T]).tocsr()   # (2n, n_full)
    return (full @ s.prob.P).tocsr()


def simulate(s: Setup, progress: Callable | None = None) -> solver.Trajectory:
    init, step = solver.central_difference(s.prob, s.history, s.dt, s.dt_crit)
    return solver.integrate(init, step, s.n_steps, s.stride, _probes(s), s.snap_steps, progress)


def _attrs(units: str, long_name: str, **extra) -> dict:
    return {"units": units, "long_name": long_name, **extra}


def numerics(s: Setup) -> dict:
    hx, hy = _mesh.spacing(s.mesh)
    mat = s.cfg["material_derived"]
    return {
        "dt": s.dt, "dt_critical": s.dt_crit, "n_steps": s.n_steps, "output_stride": s.stride,
        "output_interval_actual": s.stride * s.dt, "t_final": s.n_steps * s.dt,
        "hx": hx, "hy": hy, "n_nodes": int(s.mesh.p.shape[1]), "n_elements": int(s.mesh.t.shape[1]),
        "n_dofs": int(s.prob.m.size), "n_free_dofs": int(s.prob.free.sum()),
        "c_p": float(elastic.p_wave_speed(mat["lam"], mat["mu"], mat["rho"])),
        "c_eq3": float(elastic.eq3_speed(mat["E"], mat["nu"], mat["rho"])),
        "c_s": float(elastic.s_wave_speed(mat["mu"], mat["rho"])),
        "courant_p": float(elastic.p_wave_speed(mat["lam"], mat["mu"], mat["rho"]) * s.dt / hy),
    }


def to_dataset(s: Setup, tr: solver.Trajectory) -> xr.Dataset:
    n_reg = s.bands.shape[0]
    t = tr.t
    g = drive_velocity(s.history, t)
    y = s.mesh.p[1]
    m_nodes = s.prob.m_full[s.prob.nodal_dofs[1]]
    dims_tr = ("time", "region")
    per_unit = " per unit thickness out of plane"
    data = {
        "vy": (dims_tr, tr.probe[:, :n_reg], _attrs(
            "m s-1", "region-averaged vertical velocity (lumped-mass-weighted mean of v_y over "
            "the nodes whose initial y lies in the band)")),
        "vx": (dims_tr, tr.probe[:, n_reg:], _attrs(
            "m s-1", "region-averaged horizontal velocity (lumped-mass-weighted mean of v_x)")),
        "drive_vx": (("time",), g[:, 0], _attrs("m s-1", "prescribed horizontal velocity of the bottom edge")),
        "drive_vy": (("time",), g[:, 1], _attrs("m s-1", "prescribed vertical velocity of the bottom edge")),
        "energy_kinetic_translational": (("time",), tr.kinetic, _attrs(
            "J m-1", "kinetic energy 1/2 v(n-1/2).M v(n+1/2) (no rotational term)" + per_unit)),
        "energy_strain": (("time",), tr.strain, _attrs("J m-1", "strain energy 1/2 u.K u" + per_unit)),
        "energy_work_boundary": (("time",), tr.work, _attrs(
            "J m-1", "work done on the column by the driven bottom edge (exact discrete sum)" + per_unit)),
        "energy_total": (("time",), tr.kinetic + tr.strain - tr.work, _attrs(
            "J m-1", "kinetic + strain - boundary work (zero up to round-off)" + per_unit)),
        "region_y_lo": (("region",), s.bands[:, 0], _attrs("m", "lower bound of the region band")),
        "region_y_hi": (("region",), s.bands[:, 1], _attrs("m", "upper bound of the region band")),
        "region_height": (("region",), s.weights @ y, _attrs(
            "m", "lumped-mass-weighted mean initial height of the region's nodes")),
        "region_mass": (("region",), (s.weights > 0).astype(float) @ m_nodes, _attrs(
            "kg m-1", "lumped mass of the region's nodes" + per_unit)),
        "region_count": (("region",), np.asarray((s.weights > 0).sum(axis=1)).ravel().astype(np.int32),
                         _attrs("1", "mesh nodes in the region")),
    }
    coords = {
        "time": (("time",), t, _attrs("s", "time")),
        "region": (("region",), np.arange(1, n_reg + 1), _attrs("1", "probe region number (1 = driven bottom)")),
    }
    if tr.snap_step.size:
        P = s.prob.P
        nd = s.prob.nodal_dofs
        u_full = (P @ tr.snap_u.T).T
        v_full = (P @ tr.snap_v.T).T
        sd = ("snapshot", "node")
        data.update({
            "snapshot_ux": (sd, u_full[:, nd[0]], _attrs("m", "nodal horizontal displacement at the snapshot time")),
            "snapshot_uy": (sd, u_full[:, nd[1]], _attrs("m", "nodal vertical displacement at the snapshot time")),
            "snapshot_vx": (sd, v_full[:, nd[0]], _attrs("m s-1", "nodal horizontal velocity at the snapshot time")),
            "snapshot_vy": (sd, v_full[:, nd[1]], _attrs("m s-1", "nodal vertical velocity at the snapshot time")),
            "node_x": (("node",), s.mesh.p[0], _attrs("m", "initial node x coordinate")),
            "node_y": (("node",), s.mesh.p[1], _attrs("m", "initial node y coordinate")),
            "triangles": (("cell", "vertex"), s.mesh.t.T.astype(np.int32),
                          _attrs("1", "node indices of each P1 triangle")),
        })
        coords["snapshot_time"] = (("snapshot",), tr.snap_step * s.dt,
                                   _attrs("s", "time of the snapshot (nearest step to the requested time)"))
    ds = xr.Dataset(data, coords=coords)
    params = {k: v for k, v in s.cfg.items()}
    num = numerics(s)
    ds.attrs.update({
        "title": "bondwave continuum twin: plane-strain P1 FEM column",
        "model": "plane-strain isotropic elasticity; P1 triangles, row-sum lumped mass, explicit "
                 "central differences; bottom edge prescribed velocity, top traction free, "
                 f"lateral {s.cfg['boundary']['lateral']}",
        "units_note": "SI; energies, masses and forces per metre out of plane",
        "parameters": json.dumps({"config": params, "numerics": num}, sort_keys=True),
        "created": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "wall_time_loop_s": float(tr.wall),
        "code_version": provenance.code_version(),
    })
    for k, v in provenance.flatten(params).items():
        ds.attrs[k] = v
    for k, v in num.items():
        ds.attrs[f"numerics.{k}"] = v
    return ds


def write_fields(s: Setup, tr: solver.Trajectory, out) -> str | None:
    """VTU series of the snapshots next to ``out`` (``FEM.nc`` -> ``FEM_fields/FEM.pvd``)."""
    if not tr.snap_step.size:
        return None
    P, nd = s.prob.P, s.prob.nodal_dofs
    data = []
    for u, v in zip(tr.snap_u, tr.snap_v):
        uf, vf = P @ u, P @ v
        data.append({"displacement": np.column_stack([uf[nd[0]], uf[nd[1]]]),
                     "velocity": np.column_stack([vf[nd[0]], vf[nd[1]]])})
    return str(output.write_vtu_series(output.fields_dir_for(out), Path(out).stem,
                                       s.mesh.p.T, s.mesh.t.T, tr.snap_step * s.dt, data, overwrite=True))


def run(config: dict, out=None, overwrite: bool = False, progress: Callable | None = None) -> xr.Dataset:
    """Run one case. With ``out``: write the netCDF atomically (and the VTU series of
    the snapshots if ``snapshots.fields``); an existing ``out`` is an error unless
    ``overwrite``. Returns the Dataset."""
    s = setup(config)
    fields = bool(s.cfg["snapshots"]["fields"] and s.snap_steps.size)
    if out is not None:
        _io.check_target(out, overwrite)
        fdir = output.fields_dir_for(out)
        if fields and fdir.exists() and not overwrite:    # a directory: check_target is for files
            raise output.OutputExistsError(fdir)
        # --force over a run: its fields folder goes with it, even if the new run writes none
        replacing = overwrite and Path(out).exists()
    tr = simulate(s, progress)
    ds = to_dataset(s, tr)
    if out is not None:
        aside = None          # the fields of the run being replaced (--force), until it is
        try:
            if fdir.exists() and (fields or replacing):
                aside = Path(tempfile.mkdtemp(prefix=fdir.name + ".old", dir=fdir.parent))
                os.replace(fdir, aside / "d")
            if fields:
                ds.attrs["fields_file"] = f"{fdir.name}/{Path(out).stem}.pvd"
                write_fields(s, tr, out)
            _io.write_netcdf(ds, out, overwrite)
        except BaseException:
            if fields:  # the netCDF marks a complete run: do not leave its fields alone
                shutil.rmtree(fdir, ignore_errors=True)
            if aside is not None:          # the old netCDF is still in place: so are its fields
                os.replace(aside / "d", fdir)
            raise
        finally:
            if aside is not None:
                shutil.rmtree(aside, ignore_errors=True)
    return ds
