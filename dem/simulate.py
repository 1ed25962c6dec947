"""One DEM run: config -> model -> time loop -> xarray Dataset.

Data flow: ``build(cfg)`` makes the static ``Model`` (masses, bonds, drive, damping,
dt) and the initial ``State``; ``run(model, state)`` advances it through the output
schedule in compiled chunks and returns the results as a Dataset whose every
variable has ``units`` and ``long_name``. SI units, per unit depth.
"""
from __future__ import annotations

import math
import sys
import time as _time
from dataclasses import dataclass, field

import numpy as np
import xarray as xr

from common import history as _drive
from common import provenance
from common.errors import ConfigError

from . import bonds as _bonds
from . import integrate as _int
from . import kernels as _k
from . import regions
from . import system as _sys
from .config import resolve
from .drive import select

COMPONENTS = ("vx", "vy", "omega")


class SimulationError(RuntimeError):
    """A run became unstable or otherwise could not finish."""


@dataclass
class Model:
    cfg: dict
    radius: np.ndarray
    mass: np.ndarray
    inertia: np.ndarray
    width: float
    gravity: np.ndarray
    bonds: _sys.BondTable
    adj: tuple
    driven: np.ndarray
    set_names: list
    hist_t: np.ndarray
    hist_v: np.ndarray
    hist_n: np.ndarray
    hist_mask: np.ndarray
    alpha_m: float
    beta_k: float
    local_c: float
    contact_on: bool
    kn_c: float
    ks_c: float
    mu_c: float
    dt: float
    dt_critical: float
    bands: np.ndarray
    members: np.ndarray
    pos0: np.ndarray


@dataclass
class State:
    pos: np.ndarray
    vel: np.ndarray
    theta: np.ndarray
    omega: np.ndarray
    bp: np.ndarray
    active: np.ndarray
    step: int = 0
    peak: np.ndarray = None
    c_i: np.ndarray = None
    c_j: np.ndarray = None
    c_fs: np.ndarray = None
    n_c: np.ndarray = field(default_factory=lambda: np.zeros(1, np.int64))
    acc: np.ndarray = field(default_factory=lambda: np.zeros(3))
    c_acc: np.ndarray = field(default_factory=lambda: np.zeros(2))
    frac_acc: np.ndarray = field(default_factory=lambda: np.zeros(1))
    events: np.ndarray = None
    n_events: np.ndarray = field(default_factory=lambda: np.zeros(1, np.int64))
    e_scale: float = 0.0     # largest energy put in so far (initial energy + work), J/m


# --- building ---------------------------------------------------------------------------
def make_assembly(cfg: dict):
    from . import assembly as _asm
    a = cfg["assembly"]
    src = a["source"]
    if src == "random":
        kw = dict(a.get("random") or {})
        kw.setdefault("seed", cfg["seed"])
        try:
            return _asm.random_assembly(**kw)
        except TypeError as exc:
            raise ConfigError(f"config field assembly.random: {exc}") from exc
    if src == "hex":
        h = dict(a.get("hex") or {})
        missing = [k for k in ("nx", "ny", "radius", "gap") if k not in h]
        if missing:
            raise ConfigError(f"config field assembly.hex: missing {missing}")
        return _asm.hex_lattice(h["nx"], h["ny"], h["radius"], h["gap"])
    c = a.get("csv") or {}
    if "path" not in c:
        raise ConfigError("config field assembly.csv.path: required when assembly.source = 'csv'")
    return _asm.read_csv(c["path"], width=c.get("width"))


def damping_coefficients(d: dict):
    """(alpha_m, beta_k, local): Rayleigh xi(w) = alpha_m/(2w) + beta_k w/2 at w = 2 pi f."""
    if d["type"] == "none":
        return 0.0, 0.0, 0.0
    if d["type"] == "local":
        return 0.0, 0.0, float(d["local"])
    w = 2.0 * math.pi * d["frequency"]
    xi = d["ratio"]
    if d["mode"] == "mass":
        return 2.0 * xi * w, 0.0, 0.0
    if d["mode"] == "stiffness":
        return 0.0, 2.0 * xi / w, 0.0
    return xi * w, xi / w, 0.0


def build(cfg: dict | None = None, assembly=None):
    """Resolve the config and make (Model, State)."""
    cfg = resolve(cfg)
    asm = assembly if assembly is not None else make_assembly(cfg)
    pos = np.array(asm.pos, dtype=float)
    radius = np.array(asm.radius, dtype=float)
    n = radius.size
    width = float(asm.width)
    rho = cfg["material"]["density"]
    mass = rho * np.pi * radius ** 2
    inertia = 0.5 * mass * radius ** 2

    b = cfg["bonds"]
    if b["pairs"] is not None:
        pairs = np.asarray(b["pairs"], dtype=np.int64).reshape(-1, 2)
        if pairs.size and pairs.max() >= n:
            raise ConfigError(f"config field bonds.pairs: index {pairs.max()} >= N = {n}")
        pi_, pj_ = np.minimum(pairs[:, 0], pairs[:, 1]), np.maximum(pairs[:, 0], pairs[:, 1])
    else:
        from .assembly import find_pairs
        pi_, pj_, _ = find_pairs(asm, b["cutoff_gap"])
    alpha = b["alpha"]
    beta = alpha * (1.0 - b["intact_fraction"])
    table = _sys.make_bonds(pos, radius, width, pi_, pj_, alpha, beta, b["modulus"], b["poisson"])
    adj = _sys.adjacency(n, table.i, table.j)

    # driven sets
    driven = -np.ones(n, dtype=np.int64)
    names, hists, masks = [], [], []
    for k, d in enumerate(cfg["drive"]):
        name = d.get("name", f"set{k}")
        ids = select(d["select"], pos, name)
        if np.any(driven[ids] >= 0):
            raise ConfigError(f"config field drive[{name}]: particles already belong to another set")
        driven[ids] = k
        try:
            hists.append(_drive.from_config(d["history"]))
        except (ValueError, KeyError) as exc:
            raise ConfigError(f"config field drive[{name}].history: {exc}") from exc
        masks.append([c in d["components"] for c in COMPONENTS])
        names.append(name)
    kmax = max([h.t.size for h in hists], default=1)
    hist_t = np.zeros((len(hists), kmax))
    hist_v = np.zeros((len(hists), kmax, 3))
    hist_n = np.array([h.t.size for h in hists], dtype=np.int64)
    for k, h in enumerate(hists):
        hist_t[k, :h.t.size] = h.t
        hist_v[k, :h.t.size] = h.values

    alpha_m, beta_k, local_c = damping_coefficients(cfg["damping"])
    c = cfg["contacts"]
    kn_c = c["normal_stiffness"] if c["normal_stiffness"] is not None else b["modulus"]
    ks_c = c["shear_stiffness"] if c["shear_stiffness"] is not None else 0.5 * kn_c

    # critical step from the actual bond (and possible contact) stiffnesses
    K = _sys.linear_stiffness(pos, width, table)
    lam = _sys.max_eigenvalue(K, mass, inertia)
    if c["enabled"]:
        lam += _sys.contact_eigen_bound(mass, kn_c, ks_c)
    dt_crit = _sys.critical_dt(lam, beta_k)
    user_dt = cfg["time"]["dt"]
    if user_dt is not None:
        if user_dt > dt_crit:
            raise ConfigError(f"config field time.dt = {user_dt:.4g} s exceeds the critical time step "
                              f"{dt_crit:.4g} s of this assembly (choose dt <= {dt_crit:.4g} s)")
        dt = float(user_dt)
    elif np.isfinite(dt_crit):
        dt = cfg["time"]["safety"] * dt_crit
    else:
        raise ConfigError("config field time.dt = null: nothing is stiff (no bonds, no contacts), "
                          "so no critical step exists; give time.dt explicitly")
    if alpha_m * dt >= 2.0:
        raise ConfigError(f"config field damping: mass-proportional coefficient {alpha_m:.3g} 1/s "
                          f"makes alpha_m*dt = {alpha_m * dt:.3g} >= 2 (unstable)")

    r = cfg["output"]["regions"]
    y0 = pos[:, 1]
    if r["bands"] is not None:
        bands = np.asarray(r["bands"], dtype=float)
    else:
        bands = regions.default_bands(float((y0 - radius).min()), float((y0 + radius).max()),
                                      r["n"], r["thickness"])
    members = regions.membership(y0, bands)

    model = Model(cfg, radius, mass, inertia, width, np.asarray(cfg["gravity"], float), table,
                  adj, driven, names, hist_t, hist_v, hist_n, np.asarray(masks, dtype=np.bool_).reshape(-1, 3),
                  alpha_m, beta_k, local_c, bool(c["enabled"]), float(kn_c), float(ks_c),
                  float(c["friction"]), dt, dt_crit, bands, members, pos.copy())
    cap = max(16, c["capacity"] * n)
    state = State(pos=pos.copy(), vel=np.array(asm.vel, float).reshape(n, 2).copy(),
                  theta=np.zeros(n), omega=np.array(asm.omega, float).reshape(n).copy(),
                  bp=table.bp.copy(), active=table.active.copy(), peak=np.zeros(table.n),
                  c_i=np.zeros(cap, np.int64), c_j=np.zeros(cap, np.int64), c_fs=np.zeros(cap),
                  events=np.zeros((max(1024, 64 * table.n), 7)))
    return model, state


# --- running ----------------------------------------------------------------------------
def schedule(t_end, dt, interval, snapshots):
    """Output steps (history) and snapshot steps; the union gives the chunk ends."""
    n_total = int(math.ceil(t_end / dt - 1e-9))
    every = max(1, int(round(interval / dt)))
    out = np.arange(0, n_total + 1, every)
    snaps = np.array([int(round(t / dt)) for t in snapshots], dtype=np.int64)
    if snaps.size and snaps.max() > n_total:
        raise ConfigError(f"config field output.snapshots: {max(snapshots)} s is after time.t_end")
    ends = np.union1d(out, snaps)
    return out, snaps, ends


def advance(model: Model, state: State, n_steps: int):
    """Advance ``state`` in place by n_steps; returns (v, omega, energies) at the last step."""
    n = model.radius.size
    out_v = np.zeros((n, 2))
    out_w = np.zeros(n)
    out_e = np.zeros(_int.N_ENERGY)
    b = model.cfg["bonds"]
    status, dropped = _int.advance(
        n_steps, state.step, model.dt, state.pos, state.vel, state.theta, state.omega,
        model.mass, model.inertia, model.radius, model.width, model.gravity,
        model.driven, model.hist_t, model.hist_v, model.hist_n, model.hist_mask,
        model.bonds.i, model.bonds.j, state.bp, state.active, *model.adj,
        model.alpha_m, model.beta_k, model.local_c,
        model.contact_on, model.kn_c, model.ks_c, model.mu_c, state.c_i, state.c_j, state.c_fs,
        state.n_c, b["fracture"] == "grow", b["modulus"], b["poisson"], b["surface_energy"],
        b["growth_increment"], _bonds._GL_X, _bonds._GL_W, state.peak, state.events,
        state.n_events, state.acc, state.c_acc, state.frac_acc, out_v, out_w, out_e)
    state.step += n_steps
    t = (state.step - 1) * model.dt
    if status == _int.NONFINITE:
        raise SimulationError(f"the run blew up before t = {t:.4g} s (non-finite velocities); "
                              f"dt = {model.dt:.4g} s, critical {model.dt_critical:.4g} s")
    if status == _int.CONTACT_OVERFLOW:
        raise SimulationError(f"more contacts than contacts.capacity x N at t = {t:.4g} s; "
                              "raise contacts.capacity")
    if dropped:
        raise SimulationError(f"{dropped} fracture events did not fit the event log at t = {t:.4g} s")
    # an instability shows up as kinetic energy far above all the energy put in
    kin = out_e[_int.KE_TRANS] + out_e[_int.KE_ROT]
    if state.e_scale == 0.0:
        state.e_scale = kin + out_e[_int.U_TENSION:_int.U_CONTACT + 1].sum()
    state.e_scale = max(state.e_scale, abs(out_e[_int.W_BOUNDARY]) + abs(out_e[_int.W_BODY]))
    if state.e_scale > 0 and kin > 1e3 * state.e_scale:
        raise SimulationError(f"the run blew up at t = {t:.4g} s: kinetic energy {kin:.3g} J/m is "
                              f"far above the {state.e_scale:.3g} J/m put in; dt = {model.dt:.4g} s, "
                              f"critical {model.dt_critical:.4g} s")
    return out_v, out_w, out_e


class _Progress:
    def __init__(self, total, enabled):
        self.total, self.enabled = total, enabled
        self.t0 = _time.perf_counter()
        self.shown = False
        self.last = 0.0

    def __call__(self, done):
        if not self.enabled:
            return
        now = _time.perf_counter() - self.t0
        if now < 2.0 or (now - self.last < 0.5 and done < self.total):
            return
        self.last = now
        frac = done / self.total
        bar = "#" * int(30 * frac)
        eta = now / max(frac, 1e-9) - now
        sys.stderr.write(f"\r[{bar:<30}] {100 * frac:5.1f}%  {now:6.1f} s elapsed, ~{eta:5.1f} s left")
        self.shown = True

    def close(self):
        if self.shown and self.enabled:
            sys.stderr.write("\n")


def run(model: Model, state: State) -> xr.Dataset:
    """Advance through the output schedule; return the results Dataset."""
    cfg = model.cfg
    out_steps, snap_steps, ends = schedule(cfg["time"]["t_end"], model.dt,
                                           cfg["output"]["interval"], cfg["output"]["snapshots"])
    n = model.radius.size
    nr = model.members.shape[0]
    counts = model.members.sum(axis=1)
    hist_v = np.full((out_steps.size, nr, 2), np.nan)
    energies = np.zeros((out_steps.size, _int.N_ENERGY))
    snaps = np.zeros((snap_steps.size, n, 5))
    out_index = {s: k for k, s in enumerate(out_steps)}
    snap_index = {}
    for k, s in enumerate(snap_steps):
        snap_index.setdefault(int(s), []).append(k)
    progress = _Progress(int(ends[-1]) + 1, cfg["output"]["progress"])
    for end in ends:
        v, w, e = advance(model, state, int(end) + 1 - state.step)
        end = int(end)
        if end in out_index:
            k = out_index[end]
            with np.errstate(invalid="ignore"):
                hist_v[k] = (model.members.astype(float) @ v) / counts[:, None]
            energies[k] = e
        for k in snap_index.get(end, []):
            # the state is now at step end + 1; step the positions back to the snapshot's step
            xy = state.pos - model.dt * state.vel
            if model.width > 0:
                xy[:, 0] %= model.width
            snaps[k, :, 0:2] = xy
            snaps[k, :, 2:4] = v
            snaps[k, :, 4] = w
        progress(end + 1)
    progress.close()
    return _dataset(model, state, out_steps, hist_v, energies, snap_steps, snaps)


def simulate(cfg: dict | None = None, assembly=None) -> xr.Dataset:
    """Python API: build and run one simulation; returns the results Dataset."""
    model, state = build(cfg, assembly)
    return run(model, state)


# --- output -----------------------------------------------------------------------------
def _var(dims, data, units, long_name, **extra):
    return (dims, np.asarray(data), {"units": units, "long_name": long_name, **extra})


def _dataset(model: Model, state: State, out_steps, hist_v, energies, snap_steps, snaps):
    cfg = model.cfg
    tb = model.bonds
    bp0, bp = tb.bp, state.bp
    ne = int(state.n_events[0])
    ev = state.events[:ne]
    members = model.members
    pos0 = model.pos0
    with np.errstate(invalid="ignore"):
        heights = (members * pos0[:, 1]).sum(axis=1) / members.sum(axis=1)
    ds = xr.Dataset(
        data_vars={
            "x0": _var("particle", pos0[:, 0], "m", "initial x position"),
            "y0": _var("particle", pos0[:, 1], "m", "initial y position"),
            "radius": _var("particle", model.radius, "m", "disc radius"),
            "mass": _var("particle", model.mass, "kg m-1", "disc mass per unit depth"),
            "driven_set": _var("particle", model.driven, "1", "index of the driven set (-1: free)"),
            "final_x": _var("particle", state.pos[:, 0], "m", "final x position"),
            "final_y": _var("particle", state.pos[:, 1], "m", "final y position"),
            "final_theta": _var("particle", state.theta, "rad", "final rotation"),
            "bond_i": _var("bond", tb.i, "1", "first disc of the bond"),
            "bond_j": _var("bond", tb.j, "1", "second disc of the bond"),
            "bond_gap": _var("bond", bp0[:, _k.GAP], "m", "initial surface gap 2 delta R"),
            "bond_length": _var("bond", bp0[:, _k.L0], "m", "initial centre distance"),
            "bond_alpha": _var("bond", bp0[:, _k.ALPHA], "1", "dimensionless bond half-width alpha"),
            "bond_beta": _var("bond", bp0[:, _k.BETA], "1", "initial dimensionless crack half-length beta"),
            "bond_beta_final": _var("bond", bp[:, _k.BETA], "1", "final beta"),
            "bond_kn": _var("bond", bp0[:, _k.KN], "N m-2", "initial tension stiffness k_n per unit depth"),
            "bond_ks": _var("bond", tb.ks, "N m-2",
                            "initial tangential stiffness k_s per unit depth (rotations held)"),
            "bond_kr": _var("bond", bp0[:, _k.KR], "N rad-1",
                            "initial rolling-torsion stiffness k_r (moment per relative rotation) per unit depth"),
            "bond_ksh": _var("bond", bp0[:, _k.A11], "N rad-1",
                             "initial shearing-torsion stiffness A11 per unit depth"),
            "bond_peak_ratio": _var("bond", state.peak, "1", "peak Griffith criterion ratio (Eq. 2 LHS/RHS)"),
            "bond_intact": _var("bond", state.active, "1", "1 if the bond is unbroken at the end"),
            "region_y_lo": _var("region", model.bands[:, 0], "m", "lower bound of the probe band"),
            "region_y_hi": _var("region", model.bands[:, 1], "m", "upper bound of the probe band"),
            "region_height": _var("region", heights, "m", "mean initial height of the region's particles"),
            "region_count": _var("region", members.sum(axis=1), "1", "particles in the region"),
            "region_members": _var(("region", "particle"), members.astype(np.int8), "1",
                                   "1 if the particle belongs to the region"),
            "vy": _var(("time", "region"), hist_v[:, :, 1], "m s-1",
                       "region-averaged vertical velocity"),
            "vx": _var(("time", "region"), hist_v[:, :, 0], "m s-1",
                       "region-averaged horizontal velocity"),
            "snapshot_x": _var(("snapshot", "particle"), snaps[:, :, 0], "m", "x position at snapshot"),
            "snapshot_y": _var(("snapshot", "particle"), snaps[:, :, 1], "m", "y position at snapshot"),
            "snapshot_vx": _var(("snapshot", "particle"), snaps[:, :, 2], "m s-1", "particle vx at snapshot"),
            "snapshot_vy": _var(("snapshot", "particle"), snaps[:, :, 3], "m s-1", "particle vy at snapshot"),
            "snapshot_omega": _var(("snapshot", "particle"), snaps[:, :, 4], "rad s-1",
                                   "particle angular velocity at snapshot"),
            "event_time": _var("event", ev[:, 0], "s", "time of crack growth or break"),
            "event_bond": _var("event", ev[:, 1].astype(np.int64), "1", "bond index"),
            "event_x": _var("event", ev[:, 2], "m", "bond midpoint x"),
            "event_y": _var("event", ev[:, 3], "m", "bond midpoint y"),
            "event_mode": _var("event", ev[:, 4].astype(np.int8), "1",
                               "trigger mode: 0 tension, 1 shear, 2 mixed"),
            "event_beta": _var("event", ev[:, 5], "1", "beta after the event"),
            "event_broke": _var("event", ev[:, 6].astype(np.int8), "1", "1 if the bond broke"),
        },
        coords={
            "time": ("time", out_steps * model.dt, {"units": "s", "long_name": "time"}),
            "region": ("region", np.arange(1, members.shape[0] + 1),
                       {"units": "1", "long_name": "probe region number (1 = driven bottom)"}),
            "snapshot_time": ("snapshot", snap_steps * model.dt,
                              {"units": "s", "long_name": "snapshot time"}),
        },
        attrs=provenance.attrs(cfg, dt=model.dt, dt_critical=model.dt_critical,
                               n_steps=int(state.step), n_particles=int(model.radius.size),
                               n_bonds=int(tb.n), width=model.width,
                               alpha_m=model.alpha_m, beta_k=model.beta_k,
                               drive_sets=", ".join(model.set_names)),
    )
    for k, name in enumerate(_int.ENERGY_NAMES):
        ds[f"energy_{name}"] = _var("time", energies[:, k], "J m-1",
                                    name.replace("_", " ") + " per unit depth")
    ds["energy_total"] = _var("time", _int.total_energy(energies), "J m-1",
                              "energy balance KE + U - work in + dissipated (constant if correct)")
    return ds
