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
import weakref
from dataclasses import dataclass

import numpy as np
import xarray as xr
from numba.core import event as _numba_event

from common import history as _drive
from common import regions as _bands
from common.errors import ConfigError
from common.warn import warn

from . import bonds as _bonds
from . import contacts as _contacts
from . import integrate as _int
from . import kernels as _k
from . import memory as _memory
from . import model as _m
from . import regions
from . import system as _sys
from . import output as _out
from .config import budget, check_threads, resolve, set_name
from .drive import select

COMPONENTS = ("vx", "vy", "omega")


class SimulationError(RuntimeError):
    """A run became unstable or otherwise could not finish."""


@dataclass
class Model:
    """The static side of one run. Kernels see only the typed structs (dem.model), never ``cfg``.

    cfg: the resolved config, for provenance and the output schedule only. Arrays per disc
    (N,): radius (m), mass (kg/m), inertia (kg m), driven (set index, -1 free); width (m,
    0 = not periodic); gravity (2,) m/s^2; bonds: the bond table at the reference state;
    alpha_m (1/s), beta_k (s), local_c (1): damping; kn_c, ks_c (N/m per m), mu_c:
    contacts; dt, dt_critical (s); bands (R, 2) m and members (R, N) bool: probe regions;
    pos0 (N, 2) m: initial centres. threads: numba threads (None = NUMBA_NUM_THREADS);
    parallel_min: smallest N that uses the parallel kernels (results do not depend on it).
    """
    cfg: dict
    radius: np.ndarray
    mass: np.ndarray
    inertia: np.ndarray
    width: float
    gravity: np.ndarray
    bonds: _sys.BondTable
    part: tuple | None         # parallel bond chunks (ptr, bond, role); None until a run needs them
    driven: np.ndarray
    set_names: list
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
    material: _m.BondMaterial
    law: _m.ContactLaw
    drive: _m.Drive
    damping: _m.Damping
    threads: int | None = None
    parallel_min: int = 4096
    dt_method: str = "exact"     # how dt_critical was found: "exact" eigenvalue or "gershgorin" bound
    threads_used: int = 0        # numba threads of the last run (provenance)
    parallel_used: bool = False  # whether that run used the parallel kernels


@dataclass
class State:
    """The evolving side: typed structs whose arrays the kernels update in place; ``step`` = steps done."""
    particles: _m.Particles
    bonds: _m.Bonds
    contacts: _contacts.ContactList
    acc: _m.Accumulators
    work: _m.Workspace
    step: int = 0

    pos = property(lambda self: self.particles.pos)
    vel = property(lambda self: self.particles.vel)
    theta = property(lambda self: self.particles.theta)
    omega = property(lambda self: self.particles.omega)
    bp = property(lambda self: self.bonds.bp)
    active = property(lambda self: self.bonds.active)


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


def _expected_discs(cfg: dict, assembly=None) -> int:
    """Discs of the run before its assembly is made (0 if only reading the file would tell)."""
    if assembly is not None:
        return len(assembly.radius)
    a = cfg["assembly"]
    if a["source"] == "hex":
        h = a.get("hex") or {}
        return int(h.get("nx", 0)) * int(h.get("ny", 0))
    if a["source"] == "random":
        return int((a.get("random") or {}).get("n", 0))
    return 0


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
    check_threads(cfg["threads"])          # before the (long) assembly and build
    if _expected_discs(cfg, assembly) >= _memory.LARGE_RUN_DISCS:
        _memory.large_arrays_to_os()       # freed build temporaries leave the process (dem.memory)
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
    del pi_, pj_
    if table.n == 0 and n > 1 and (b["pairs"] is None or not cfg["contacts"]["enabled"]):
        if b["pairs"] is not None:
            why = "bonds.pairs is empty"
        else:
            from .assembly import min_gap
            why = (f"no surface gap is below bonds.cutoff_gap = {b['cutoff_gap']!r} m; the "
                   f"smallest is {min_gap(asm):.4g} m")
        if cfg["contacts"]["enabled"]:
            warn(f"bonds: the assembly of {n} discs has no bonds ({why}): its discs interact "
                 "only where they touch")
        else:
            warn(f"bonds: the assembly of {n} discs has no bonds ({why}) and contacts.enabled "
                 "is false: the discs do not interact")
    part = None                 # built when a parallel run first needs it (parallel_arrays)

    # driven sets
    driven = -np.ones(n, dtype=np.int32)          # int32: 4 B a disc less at 10^6
    names, hists, masks = [], [], []
    for k, d in enumerate(cfg["drive"]):
        name = set_name(d, k)
        ids = select(d["select"], pos, name)
        if np.any(driven[ids] >= 0):
            both = ids[driven[ids] >= 0]
            other = int(driven[both[0]])
            listed = ", ".join(str(int(i)) for i in both[:8]) + (", ..." if both.size > 8 else "")
            raise ConfigError(f"drive[{name}].select", d["select"], f"a selection of discs in no other "
                              f"set ({both.size} of them, discs {listed}, are already in drive[{names[other]}])")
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
    lam, dt_method = _sys.critical_eigenvalue(pos, width, table, mass, inertia)
    if c["enabled"]:
        lam += _sys.contact_eigen_bound(mass, kn_c, ks_c)
    with np.errstate(over="ignore", invalid="ignore"):     # the damping check below names it
        dt_crit = _sys.critical_dt(lam, beta_k)
    if lam > 0 and beta_k > 0 and not (np.isfinite(dt_crit) and dt_crit > 0):
        raise ConfigError("damping.frequency", cfg["damping"]["frequency"],
                          f"high enough for a usable time step: the stiffness-proportional Rayleigh "
                          f"term beta_k = {beta_k:.3g} s leaves no positive critical step (undamped: "
                          f"{2.0 / math.sqrt(lam):.3g} s); raise damping.frequency or lower damping.ratio")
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
        bands = _bands.default_bands(float((y0 - radius).min()), float((y0 + radius).max()),
                                      r["n"], r["thickness"])
    members = regions.membership(y0, bands)

    law = _m.ContactLaw(bool(c["enabled"]), float(kn_c), float(ks_c), float(c["friction"]),
                        _contacts.SKIN_FRACTION * float(radius.max()) if n else 0.0)
    T = float(b["surface_energy"])
    # with beta = 0 everywhere or T infinite, Eq. 2's ratio is exactly 0 for every bond
    track = bool(table.n) and math.isfinite(T) and bool(np.any(table.bp[:, _k.BETA] > 0.0))
    material = _m.BondMaterial(float(b["modulus"]), float(b["poisson"]), T,
                               b["fracture"] == "grow", float(b["growth_increment"]), track,
                               _bonds._GL_X, _bonds._GL_W)
    drive = _m.Drive(hist_t, hist_v, hist_n, np.asarray(masks, dtype=np.bool_).reshape(-1, 3),
                     np.asarray(cfg["gravity"], float))
    damping = _m.Damping(float(alpha_m), float(beta_k), float(local_c))
    model = Model(cfg, radius, mass, inertia, width, drive.gravity, table, part, driven, names,
                  alpha_m, beta_k, local_c, law.on, law.kn, law.ks, law.mu, dt, dt_crit, bands,
                  members, pos.copy(), material, law, drive, damping, threads=cfg.get("threads"),
                  dt_method=dt_method)
    return model, new_state(model, asm)


INITIAL_CANDIDATES_PER_DISC = 2


def contact_capacity(model: Model) -> int:
    """Largest contact candidate list: contacts.capacity x N (at least 16)."""
    return max(16, model.cfg["contacts"]["capacity"] * model.radius.size)


def new_state(model: Model, asm) -> State:
    """The initial state of a model: the assembly's positions and velocities, bonds intact."""
    n = model.radius.size
    tb = model.bonds
    particles = _m.Particles(np.array(asm.pos, float).reshape(n, 2).copy(),
                             np.array(asm.vel, float).reshape(n, 2).copy(), np.zeros(n),
                             np.array(asm.omega, float).reshape(n).copy(), model.mass, model.inertia,
                             model.radius, model.driven)
    # the bond table changes only under crack growth; otherwise the state shares the model's
    bp = tb.bp.copy() if model.material.grow else tb.bp
    no_part = (np.zeros(0, np.int64), np.zeros((0, 2), np.int32), np.zeros(0, np.int8))
    # the fracture pass (grow) always reads peak; under "off" only a ratio that can leave 0 is kept
    n_peak = tb.n if (model.material.grow or model.material.track) else 0
    bonds = _m.Bonds(tb.i, tb.j, bp, tb.active.copy(), np.zeros(n_peak), *no_part)
    # the candidate list starts small and grows on demand up to contacts.capacity x N
    cap = min(INITIAL_CANDIDATES_PER_DISC * n + 16, contact_capacity(model)) if model.contact_on else 1
    # events happen only under crack growth: room for a growth step per bond and increment
    n_ev = max(1024, 64 * tb.n) if model.material.grow else 1
    acc = _m.Accumulators(np.zeros(4), np.zeros(2), np.zeros(1), np.zeros((n_ev, 7)),
                          np.zeros(1, np.int64))
    # q (32 B a bond) only where it is read: the fracture pass; parallel runs add it
    # (parallel_arrays)
    work = _m.workspace(n, tb.n, model.drive.n.size, model.beta_k > 0, _int.N_ENERGY,
                        keep_q=model.material.grow, per_bond=False)
    # serial lists hold no per-candidate loads; a parallel run adds them (parallel_arrays)
    return State(particles, bonds, _contacts.make_list(n, cap, per_pair=False), acc, work)


# --- running ----------------------------------------------------------------------------
def n_steps(t_end, dt) -> int:
    """The last step of a run: ceil(t_end / dt) (the run reaches t_end even when the output
    interval does not divide it)."""
    return int(math.ceil(t_end / dt - 1e-9))


def history_every(interval, dt) -> int:
    """Steps between history samples."""
    return max(1, int(round(interval / dt)))


def snapshot_steps(snapshots, dt, n_total):
    snaps = np.array([int(round(t / dt)) for t in snapshots], dtype=np.int64)
    if snaps.size and snaps.max() > n_total:
        raise ConfigError(f"config field output.snapshots: {max(snapshots)} s is after time.t_end")
    return snaps


def schedule(t_end, dt, interval, snapshots):
    """Output steps (history) and snapshot steps; chunk ends = their union and the last step.

    The run always reaches step ceil(t_end / dt), even when the output interval does not
    divide t_end (it used to stop at the last output sample).
    """
    n_total = n_steps(t_end, dt)
    out = np.arange(0, n_total + 1, history_every(interval, dt))
    snaps = snapshot_steps(snapshots, dt, n_total)
    ends = np.union1d(np.union1d(out, snaps), [n_total])
    return out, snaps, ends


def _threads(model: Model):
    """Set numba's thread count from the model (None: leave NUMBA_NUM_THREADS); True if parallel.

    Records the count used and whether the parallel kernels run (model.threads_used,
    model.parallel_used) for the run's provenance."""
    import numba
    k = check_threads(model.threads)
    if k is not None:
        numba.set_num_threads(k)
    model.threads_used = int(numba.get_num_threads())
    model.parallel_used = model.threads_used > 1 and model.radius.size >= model.parallel_min
    return model.parallel_used


def parallel_arrays(model: Model, state: State):
    """Give ``state`` what only the parallel kernels read, once: the bond loop's chunks, one
    per thread (kept on the model for its other states), q (the parallel energy sum reads
    it; the serial bond loop sums the energies itself) and the contact list's per-candidate
    loads."""
    import numba
    chunks = int(numba.get_num_threads())
    if model.part is None or model.part[0].size != chunks + 1:
        model.part = _sys.partition(model.pos0[:, 1], model.bonds.i, model.bonds.j, chunks)
    if state.bonds.part_ptr.size != chunks + 1:
        state.bonds = state.bonds._replace(part_ptr=model.part[0], part_run=model.part[1],
                                           part_role=model.part[2])
    nb = state.bonds.i.size
    if state.work.q.shape[0] != nb:
        state.work = state.work._replace(q=np.zeros((nb, 4)))
    if not _contacts.has_loads(state.contacts):
        state.contacts = _contacts.grow_list(state.contacts, state.contacts.nb_i.size, True)


def _steps(model: Model, state: State, n_steps: int, rec: _m.Recorder, parallel: bool):
    """n_steps compiled steps from state.step, recording into ``rec``; raises on failure."""
    if parallel:
        parallel_arrays(model, state)
    while True:
        status, dropped, at = _int.run_steps(
            n_steps, state.step, model.dt, model.width, parallel, state.particles, state.bonds,
            model.material, model.law, state.contacts, model.drive, model.damping, state.acc,
            state.work, rec)
        cap = state.contacts.nb_i.size
        if status != _int.CONTACT_OVERFLOW or cap >= contact_capacity(model):
            break
        # the step that overflowed had changed nothing yet but its work arrays: redo it
        n_steps -= at - state.step
        state.step = at
        state.contacts = _contacts.grow_list(state.contacts, min(2 * cap, contact_capacity(model)))
    t = at * model.dt
    if status == _int.BLOWUP:
        e = state.work.out_e
        kin = e[_int.KE_TRANS] + e[_int.KE_ROT]
        state.step = at + 1
        raise SimulationError(f"the run blew up at t = {t:.4g} s: kinetic energy {kin:.3g} J/m is "
                              f"far above the {state.acc.work[_int.A_SCALE]:.3g} J/m put in; "
                              f"dt = {model.dt:.4g} s, critical {model.dt_critical:.4g} s")
    state.step += n_steps
    if status == _int.NONFINITE:
        raise SimulationError(f"the run blew up before t = {t:.4g} s (non-finite velocities); "
                              f"dt = {model.dt:.4g} s, critical {model.dt_critical:.4g} s")
    if status == _int.CONTACT_OVERFLOW:
        raise SimulationError(f"more contact candidates than contacts.capacity x N = "
                              f"{contact_capacity(model)} at t = {t:.4g} s (pairs closer than the "
                              f"Verlet skin {model.law.skin:.3g} m); raise contacts.capacity")
    if dropped:
        raise SimulationError(f"{dropped} fracture events did not fit the event log at t = {t:.4g} s")


def advance(model: Model, state: State, n_steps: int):
    """Advance ``state`` in place by n_steps; returns (v, omega, energies) at the last step."""
    n = model.radius.size
    rec = _m.recorder([], [], np.zeros((0, n), bool), n, _int.N_ENERGY)
    _steps(model, state, n_steps, rec, _threads(model))
    w = state.work
    return w.out_v.copy(), w.out_w.copy(), w.out_e.copy()


class _Progress:
    """Progress on stderr: says "compiling" when numba compiles a kernel during the run (not
    when every kernel loads from the cache), then an honest ETA from the chunks after the first."""

    def __init__(self, total, enabled):
        self.total, self.enabled = total, enabled
        self.t0 = _time.perf_counter()
        self.t_first = None         # wall time when the first (compiling) chunk finished
        self.done_first = 0
        self.shown = False
        self.said = False           # "compiling" written
        self.last = 0.0
        self.listener = None

    def compiling(self):
        if self.enabled and not self.said:
            sys.stderr.write("\rcompiling the engine kernels (first run; cached afterwards) ...")
            self.shown = self.said = True

    def listen(self):
        """Say "compiling" at the first compilation numba starts until close(). numba's
        "numba:compile" event fires only on a cache miss (a load from the cache is none)."""
        if self.enabled and self.listener is None:
            for old in [x for x in _compile_listeners if x.progress() is None]:
                _unlisten(old)      # of a run that raised before its close()
            self.listener = _CompileListener(self)
            _numba_event.register("numba:compile", self.listener)
            _compile_listeners.append(self.listener)

    def __call__(self, done):
        if not self.enabled:
            return
        now = _time.perf_counter() - self.t0
        if self.t_first is None:
            self.t_first, self.done_first = now, done
        if now < 2.0 or (now - self.last < 0.5 and done < self.total):
            return
        self.last = now
        frac = done / self.total
        bar = "#" * int(30 * frac)
        rate = (done - self.done_first) / max(now - self.t_first, 1e-9)
        eta = f"~{(self.total - done) / rate:5.1f} s left" if rate > 0 else "estimating"
        sys.stderr.write(f"\r[{bar:<30}] {100 * frac:5.1f}%  {now:6.1f} s elapsed, {eta}" + " " * 8)
        self.shown = True

    def close(self):
        if self.listener is not None:
            _unlisten(self.listener)
            self.listener = None
        if self.shown and self.enabled:
            sys.stderr.write("\n")


_compile_listeners = []     # registered by _Progress.listen, not yet unregistered


class _CompileListener(_numba_event.Listener):
    """Calls its progress bar's compiling() when numba starts compiling; holds the bar weakly,
    so a run that raised before close() leaves no bar alive."""

    def __init__(self, progress):
        self.progress = weakref.ref(progress)

    def on_start(self, event):
        bar = self.progress()
        if bar is not None:
            bar.compiling()

    def on_end(self, event):
        pass


def _unlisten(listener):
    _numba_event.unregister("numba:compile", listener)
    _compile_listeners.remove(listener)


def advance_to(model: Model, state: State, end: int, rec: _m.Recorder, parallel: bool,
               progress, chunk: int = 1) -> int:
    """Run the steps up to and including ``end``, recording into ``rec``, in chunks of about
    0.5 s (for the progress bar only: the state lives in arrays, so chunking changes
    nothing). Returns the chunk length reached, to carry into the next call."""
    while state.step <= end:
        k = min(chunk, end + 1 - state.step)
        t0 = _time.perf_counter()
        _steps(model, state, k, rec, parallel)
        progress(state.step)
        took = _time.perf_counter() - t0
        chunk = max(1, int(k * min(4.0, 0.5 / max(took, 1e-6))))
    return chunk


def start_progress(model: Model, total: int) -> _Progress:
    progress = _Progress(total, model.cfg["output"]["progress"])
    progress.listen()
    return progress


def run(model: Model, state: State) -> xr.Dataset:
    """Advance through the whole output schedule in a few large compiled chunks; the results
    Dataset, held in memory (``dem.stream.run_to_file`` writes large runs as they go).

    Refuses first (ConfigError, dem.config.budget) a run whose step count or in-memory
    output would be absurd."""
    cfg = model.cfg
    budget(cfg, model.dt, model.radius.size, model.bonds.n)
    out_steps, snap_steps, ends = schedule(cfg["time"]["t_end"], model.dt,
                                           cfg["output"]["interval"], cfg["output"]["snapshots"])
    n = model.radius.size
    rec = _m.recorder(out_steps, snap_steps, model.members, n, _int.N_ENERGY)
    parallel = _threads(model)
    last = int(ends[-1])
    progress = start_progress(model, last + 1)
    advance_to(model, state, last, rec, parallel, progress)
    progress.close()
    return _out.dataset(model, state, out_steps, rec.hist_v, rec.energy, snap_steps, rec.snaps)


def simulate(cfg: dict | None = None, assembly=None) -> xr.Dataset:
    """Python API: build and run one simulation; returns the results Dataset."""
    model, state = build(cfg, assembly)
    return run(model, state)
