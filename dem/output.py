"""The run's results Dataset: one schema for the in-memory result and the streamed file.

``dataset`` assembles the whole Dataset (every variable with ``units`` and ``long_name``,
the provenance attributes). It is the static part (``static``: discs, bonds, regions,
final state, fracture events, attributes) plus the time series (``series``: region
velocities and energies on the ``time`` dimension, snapshots on ``snapshot``).
``series`` works on any slice of the schedule, so the streamed writer
(``dem.stream``) writes exactly the numbers ``dataset`` would hold, segment by segment.
"""
from __future__ import annotations

import numpy as np
import xarray as xr

from common import provenance

from . import integrate as _int
from . import kernels as _k

# dimensions that grow while a streamed run goes (the others are known at the start)
SERIES_DIMS = ("time", "snapshot")


def _var(dims, data, units, long_name, **extra):
    return (dims, np.asarray(data), {"units": units, "long_name": long_name, **extra})


def series(dt, out_steps, hist_v, energies, snap_steps, snaps):
    """(data_vars, coords) of the time series for history samples ``out_steps`` (H,) with
    region velocities ``hist_v`` (H, R, 2) and energies (H, N_ENERGY), and snapshots at
    ``snap_steps`` (P,) of ``snaps`` (P, 5, N)."""
    data = {
        "vy": _var(("time", "region"), hist_v[:, :, 1], "m s-1", "region-averaged vertical velocity"),
        "vx": _var(("time", "region"), hist_v[:, :, 0], "m s-1", "region-averaged horizontal velocity"),
        "snapshot_x": _var(("snapshot", "particle"), snaps[:, 0], "m", "x position at snapshot"),
        "snapshot_y": _var(("snapshot", "particle"), snaps[:, 1], "m", "y position at snapshot"),
        "snapshot_vx": _var(("snapshot", "particle"), snaps[:, 2], "m s-1", "particle vx at snapshot"),
        "snapshot_vy": _var(("snapshot", "particle"), snaps[:, 3], "m s-1", "particle vy at snapshot"),
        "snapshot_omega": _var(("snapshot", "particle"), snaps[:, 4], "rad s-1",
                               "particle angular velocity at snapshot"),
    }
    for k, name in enumerate(_int.ENERGY_NAMES):
        data[f"energy_{name}"] = _var("time", energies[:, k], "J m-1",
                                      name.replace("_", " ") + " per unit depth")
    # the total strain energy, the FEM's energy_strain, so DEM and FEM runs share the name
    data["energy_strain"] = _var("time", _int.strain_energy(energies), "J m-1",
                                 "strain energy of bonds (tension, rolling, shearing) and contacts "
                                 "per unit depth")
    data["energy_total"] = _var("time", _int.total_energy(energies), "J m-1",
                                "energy balance KE + U - work in + dissipated (constant if correct)")
    coords = {
        "time": ("time", np.asarray(out_steps) * dt, {"units": "s", "long_name": "time"}),
        "snapshot_time": ("snapshot", np.asarray(snap_steps) * dt,
                          {"units": "s", "long_name": "snapshot time"}),
    }
    return data, coords


def peak_ratios(model, state) -> np.ndarray:
    """(nb,) peak Griffith ratios LHS/RHS (Eq. 2). Under fracture "grow" Bonds.peak holds them;
    under "off" it holds the peak of kernels.griffith_measure, converted here; zeros where
    they could not leave 0 (Bonds.peak has 0 rows)."""
    B, mat = state.bonds, model.material
    if B.peak.size != B.i.size:
        return np.zeros(B.i.size)
    if mat.grow:
        return B.peak
    if not B.peak.any():
        # a run's start (a streamed file's skeleton, which xarray copies as it writes):
        # np.zeros' pages cost no memory until written; the converted array raised a 10^6-disc
        # streamed run's peak from 571 to 640 B/disc (10 steps, measured)
        return np.zeros(B.i.size)
    return _k.peak_ratios(B.bp, B.i, B.j, state.particles.radius, B.peak, mat.E, mat.nu, mat.T,
                          np.empty(B.i.size))


def static(model, state, with_attrs=True, initial=True):
    """(data_vars, coords, attrs): everything but the time series, at the current state.

    ``initial=False`` leaves out the variables fixed at the build (initial positions, bond
    properties, regions): a streamed file has them from its skeleton, and at 10^6 discs
    building them again at the end would cost memory.

    The attributes include (and take: common.provenance drains them) the input warnings,
    so a run makes them once, at its end; ``with_attrs=False`` leaves them ({})."""
    cfg = model.cfg
    tb = model.bonds
    bp0, bp = tb.bp, state.bp
    ne = int(state.acc.n_events[0])
    ev = state.acc.events[:ne]
    members = model.members
    pos0 = model.pos0
    data = {}
    if initial:
        with np.errstate(invalid="ignore"):
            # row by row: the same sums as (members * y0).sum(axis=1) without an (R, N) temporary
            heights = (np.array([(m * pos0[:, 1]).sum() for m in members]).reshape(members.shape[0])
                       / members.sum(axis=1))
        data.update({
            "x0": _var("particle", pos0[:, 0], "m", "initial x position"),
            "y0": _var("particle", pos0[:, 1], "m", "initial y position"),
            "radius": _var("particle", model.radius, "m", "disc radius"),
            "mass": _var("particle", model.mass, "kg m-1", "disc mass per unit depth"),
            "driven_set": _var("particle", model.driven.astype(np.int64), "1",
                               "index of the driven set (-1: free)"),
            "bond_i": _var("bond", tb.i.astype(np.int64), "1", "first disc of the bond"),
            "bond_j": _var("bond", tb.j.astype(np.int64), "1", "second disc of the bond"),
            "bond_gap": _var("bond", tb.gap(model.radius), "m", "initial surface gap 2 delta R"),
            "bond_length": _var("bond", bp0[:, _k.L0], "m", "initial centre distance"),
            "bond_alpha": _var("bond", bp0[:, _k.ALPHA], "1", "dimensionless bond half-width alpha"),
            "bond_beta": _var("bond", bp0[:, _k.BETA], "1", "initial dimensionless crack half-length beta"),
            "bond_kn": _var("bond", bp0[:, _k.KN], "N m-2", "initial tension stiffness k_n per unit depth"),
            "bond_ks": _var("bond", tb.ks, "N m-2",
                            "initial tangential stiffness k_s per unit depth (rotations held)"),
            "bond_kr": _var("bond", bp0[:, _k.KR], "N rad-1",
                            "initial rolling-torsion stiffness k_r (moment per relative rotation) per unit depth"),
            "bond_ksh": _var("bond", bp0[:, _k.A11], "N rad-1",
                             "initial shearing-torsion stiffness A11 per unit depth"),
            "region_y_lo": _var("region", model.bands[:, 0], "m", "lower bound of the probe band"),
            "region_y_hi": _var("region", model.bands[:, 1], "m", "upper bound of the probe band"),
            "region_height": _var("region", heights, "m", "mean initial height of the region's particles"),
            "region_count": _var("region", members.sum(axis=1), "1", "particles in the region"),
            "region_members": _var(("region", "particle"), members.astype(np.int8), "1",
                                   "1 if the particle belongs to the region"),
        })
    data.update({
        "final_x": _var("particle", state.pos[:, 0], "m", "final x position"),
        "final_y": _var("particle", state.pos[:, 1], "m", "final y position"),
        "final_theta": _var("particle", state.theta, "rad", "final rotation"),
        "bond_beta_final": _var("bond", bp[:, _k.BETA], "1", "final beta"),
        "bond_peak_ratio": _var("bond", peak_ratios(model, state), "1", "peak Griffith criterion ratio (Eq. 2 LHS/RHS)"),
        "bond_intact": _var("bond", state.active, "1", "1 if the bond is unbroken at the end"),
        "event_time": _var("event", ev[:, 0], "s", "time of crack growth or break"),
        "event_bond": _var("event", ev[:, 1].astype(np.int64), "1", "bond index"),
        "event_x": _var("event", ev[:, 2], "m", "bond midpoint x"),
        "event_y": _var("event", ev[:, 3], "m", "bond midpoint y"),
        "event_mode": _var("event", ev[:, 4].astype(np.int8), "1",
                           "trigger mode: 0 tension, 1 shear, 2 mixed"),
        "event_beta": _var("event", ev[:, 5], "1", "beta after the event"),
        "event_broke": _var("event", ev[:, 6].astype(np.int8), "1", "1 if the bond broke"),
    })
    coords = {"region": ("region", np.arange(1, members.shape[0] + 1),
                         {"units": "1", "long_name": "probe region number (1 = driven bottom)"})}
    if not with_attrs:
        return data, coords, {}
    attrs = provenance.attrs(cfg, dt=model.dt, dt_critical=model.dt_critical,
                             n_steps=int(state.step), n_particles=int(model.radius.size),
                             n_bonds=int(tb.n), width=model.width,
                             alpha_m=model.damping.alpha_m, beta_k=model.damping.beta_k,
                             dt_critical_method=model.dt_method,
                             threads=state.threads_used, parallel_kernels=int(state.parallel_used),
                             drive_sets=", ".join(model.set_names))
    return data, coords, attrs


def dataset(model, state, out_steps, hist_v, energies, snap_steps, snaps) -> xr.Dataset:
    """The results Dataset: ``static`` at the current state plus the whole ``series``."""
    data, coords, attrs = static(model, state)
    s_data, s_coords = series(model.dt, out_steps, hist_v, energies, snap_steps, snaps)
    return xr.Dataset(data_vars={**data, **s_data}, coords={**coords, **s_coords}, attrs=attrs)


def empty_series(model):
    """Zero-length series arrays (the streamed file's skeleton)."""
    r = model.members.shape[0]
    n = model.radius.size
    return (np.zeros(0, np.int64), np.zeros((0, r, 2)), np.zeros((0, _int.N_ENERGY)),
            np.zeros(0, np.int64), np.zeros((0, 5, n)))
