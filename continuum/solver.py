"""Explicit central-difference (leapfrog) time stepping with a lumped mass.

State lives in arrays; ``init`` / ``step`` are pure functions (JAX-MD style)::

    prob = problem(mesh, lam, mu, rho)                 # K, lumped m, constrained DOFs
    init, step = central_difference(prob, history, dt) # dt checked against dt_crit
    state = init()
    state, obs = step(state)                           # obs: quantities at t_n

Scheme (per unit thickness, all DOFs, f = reactions on constrained DOFs only)::

    M (v_{n+1/2} - v_{n-1/2}) / dt = f_n - K u_n
    u_{n+1} = u_n + dt v_{n+1/2}

Free DOFs use f = 0; driven DOFs take ``v_{n+1/2} = (G_{n+1} - G_n) / dt`` with
``G`` the exact imposed displacement (:mod:`continuum.drive`); roller DOFs
``v = 0``. The reactions ``f_n`` then follow from the first line.

Energy (exact discrete balance). With ``KE_n = 1/2 v_{n-1/2}.M v_{n+1/2}`` and
``U_n = 1/2 u_n.K u_n``, substituting the two update lines gives, identically,

    (KE + U)_{n+1} - (KE + U)_n = dt/2 v_{n+1/2}.(f_n + f_{n+1}),

so the boundary work ``W_n = sum_{k<n} dt/2 v_{k+1/2}.(f_k + f_{k+1})`` makes
``KE_n + U_n - W_n`` zero to round-off for any dt, mesh or drive. (This is the
trapezoidal ``W += dt f_n.(v_{n-1/2} + v_{n+1/2})/2`` regrouped so that the sum
stops exactly at t_n; the two differ only by the half-step end terms.) Roller
reactions do no work (v = 0); the work is that of the driven bottom edge.

Stability: the scheme is stable iff ``dt <= 2 / omega_max`` with omega_max^2
the largest eigenvalue of ``M^-1 K`` on the free DOFs (Hughes 2000, Sect. 9.1).
"""
from __future__ import annotations

import time as _time
from typing import Callable, NamedTuple

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from . import forms
from .config import defaults as _defaults, schema as _schema
from .drive import displacement
from common.errors import ConfigError

# the schema's (continuum/schemas/run.json) defaults and choices
_DEFAULTS = _defaults()
DEFAULT_SAFETY = _DEFAULTS["time"]["safety"]
DEFAULT_LATERAL = _DEFAULTS["boundary"]["lateral"]
DEFAULT_DT_METHOD = _DEFAULTS["time"]["dt_method"]
LATERAL = tuple(_schema()["properties"]["boundary"]["properties"]["lateral"]["enum"])


class Problem(NamedTuple):
    """Semi-discrete system on the solver DOFs (reduced if periodic)."""
    K: sp.csr_matrix        # (n, n) stiffness, N/m^2 per unit thickness
    m: np.ndarray           # (n,) lumped mass, kg/m
    P: sp.csr_matrix        # (n_full, n) expands solver DOFs to mesh DOFs
    driven: np.ndarray      # solver DOFs with prescribed velocity
    driven_comp: np.ndarray # 0 = x, 1 = y, for each driven DOF
    fixed: np.ndarray       # solver DOFs held at zero (rollers)
    free: np.ndarray        # bool (n,): not driven, not fixed
    lateral: str
    m_full: np.ndarray      # (n_full,) lumped mass of the mesh DOFs, kg/m
    nodal_dofs: np.ndarray  # (2, n_nodes) mesh DOFs of u_x, u_y per node

    @property
    def constrained(self) -> np.ndarray:
        return np.concatenate([self.driven, self.fixed])


def problem(mesh, lam: float, mu: float, rho: float, lateral: str = DEFAULT_LATERAL) -> Problem:
    """Assemble the column problem on ``mesh`` ([0, W] x [0, L]).

    Bottom edge (y = 0): both components driven. Lateral edges: ``rollers``
    (u_x = 0 on x = 0 and x = W, tangential traction free) or ``periodic``
    (node on x = W tied to its partner on x = 0). Top edge: traction free.

    For a plane wave travelling in y in a homogeneous medium, u = (0, u_y(y, t))
    has sigma_xy = 0 and u_x = 0 everywhere, so it satisfies the roller
    conditions exactly; a periodic column carries the same solution. The two
    lateral conditions are therefore equivalent for the P-wave test (the
    discrete solutions coincide to round-off; see the tests). Rollers cannot
    carry a horizontal (shear) drive; use ``periodic`` for that.
    """
    if lateral not in LATERAL:
        raise ConfigError("boundary.lateral", lateral, f"one of {LATERAL}")
    basis = forms.vector_basis(mesh)
    K, m_full = forms.assemble(basis, lam, mu, rho)
    x, y = mesh.p
    W, L = x.max(), y.max()
    tol = 1e-9 * max(W, L)
    nd = basis.nodal_dofs  # (2, n_nodes)
    bottom = np.flatnonzero(np.abs(y) <= tol)
    left = np.flatnonzero(np.abs(x) <= tol)
    right = np.flatnonzero(np.abs(x - W) <= tol)
    n_nodes = x.size

    if lateral == "periodic":
        if right.size != left.size:
            raise ValueError("periodic sides need matching nodes on x = 0 and x = W")
        lo = left[np.argsort(y[left])]
        ro = right[np.argsort(y[right])]
        if not np.allclose(y[lo], y[ro], atol=tol):
            raise ValueError("periodic sides need matching nodes on x = 0 and x = W")
        target = np.arange(n_nodes)
        target[ro] = lo
        keep = np.ones(n_nodes, bool)
        keep[ro] = False
        new_id = -np.ones(n_nodes, int)
        new_id[keep] = np.arange(keep.sum())
        node_map = new_id[target]
    else:
        node_map = np.arange(n_nodes)
    n_red = node_map.max() + 1
    rows = nd.T.ravel()                                      # mesh DOF
    cols = (2 * node_map[:, None] + np.arange(2)[None, :]).ravel()
    P = sp.csr_matrix((np.ones(rows.size), (rows, cols)), shape=(2 * n_nodes, 2 * n_red))
    if lateral == "periodic":
        K = (P.T @ K @ P).tocsr()
        K.sum_duplicates()
        K.sort_indices()
        m = P.T @ m_full
    else:
        m = m_full.copy()

    bnodes = np.unique(node_map[bottom])
    driven = np.concatenate([2 * bnodes, 2 * bnodes + 1])
    driven_comp = np.concatenate([np.zeros(bnodes.size, int), np.ones(bnodes.size, int)])
    if lateral == "rollers":
        sides = np.setdiff1d(np.union1d(left, right), bottom)
        fixed = 2 * node_map[sides]
    else:
        fixed = np.zeros(0, int)
    free = np.ones(2 * n_red, bool)
    free[driven] = False
    free[fixed] = False
    return Problem(K, np.asarray(m), P, driven, driven_comp, np.asarray(fixed, int), free,
                   lateral, m_full, nd)


# ---------------------------------------------------------------- stability limit

def omega_max_squared(prob: Problem, method: str = DEFAULT_DT_METHOD) -> float:
    """Largest eigenvalue (rad^2/s^2) of M^-1 K restricted to the free DOFs.

    ``eigsh``: Lanczos on the symmetric D^-1/2 K D^-1/2 (dense for small
    systems), with a Gershgorin fallback if it does not converge.
    ``gershgorin``: the row-sum bound max_i sum_j |K_ij| / sqrt(m_i m_j), which
    is never below the true value (a safe but smaller dt).
    """
    f = np.flatnonzero(prob.free)
    if f.size == 0:
        raise ValueError("no free DOFs: the mesh is entirely constrained")
    s = 1.0 / np.sqrt(prob.m[f])
    A = (sp.diags(s) @ prob.K[f][:, f] @ sp.diags(s)).tocsr()
    if method == "gershgorin":
        return float(np.abs(A).sum(axis=1).max())
    if method != "eigsh":
        raise ConfigError("time.dt_method", method, "'eigsh' or 'gershgorin'")
    if f.size <= 600:
        return float(np.linalg.eigvalsh(A.toarray())[-1])
    try:
        val = spla.eigsh(A, k=1, which="LA", tol=1e-10, maxiter=20 * f.size,
                         return_eigenvectors=False, v0=np.ones(f.size) *
                         np.where(np.arange(f.size) % 2, 1.0, -1.0))
        return float(val[0])
    except spla.ArpackNoConvergence:  # pragma: no cover - safety net
        return float(np.abs(A).sum(axis=1).max())


def critical_dt(prob: Problem, method: str = DEFAULT_DT_METHOD) -> float:
    """dt_crit = 2 / omega_max in s."""
    return 2.0 / np.sqrt(omega_max_squared(prob, method))


def check_dt(dt, dt_crit: float, field: str = "dt") -> float:
    """Return ``dt`` if 0 < dt <= dt_crit, else raise ConfigError (a ValueError)."""
    if isinstance(dt, bool) or not isinstance(dt, (int, float, np.floating)) or not np.isfinite(dt) \
            or not dt > 0:
        raise ConfigError(field, dt, "a positive time step in s")
    if dt > dt_crit:
        raise ConfigError(field, dt, f"at most the critical time step dt_crit = {dt_crit:.6g} s "
                          f"(2 / omega_max of the mesh); e.g. {DEFAULT_SAFETY} * dt_crit = "
                          f"{DEFAULT_SAFETY * dt_crit:.6g} s")
    return float(dt)


# ---------------------------------------------------------------- leapfrog

class State(NamedTuple):
    n: int             # step index; the state is at t_n = n dt
    u: np.ndarray      # u_n, m
    v: np.ndarray      # v_{n-1/2}, m/s
    f: np.ndarray      # f_{n-1}: reactions on prob.constrained, N/m
    work: float        # W_{n-1}: boundary work up to t_{n-1}, J/m


class Observation(NamedTuple):
    t: float           # t_n, s
    u: np.ndarray      # u_n, m
    v: np.ndarray      # v_n = (v_{n-1/2} + v_{n+1/2}) / 2, m/s
    kinetic: float     # 1/2 v_{n-1/2}.M v_{n+1/2}, J/m
    strain: float      # 1/2 u_n.K u_n, J/m
    work: float        # W_n, J/m


def central_difference(prob: Problem, history, dt: float, dt_crit: float | None = None):
    """``(init, step)`` for the column driven by ``history`` (a ``common.history.History``).

    ``dt`` (s) is refused (ConfigError naming ``dt``) above ``dt_crit``, which is
    computed from the mesh unless given.
    """
    if dt_crit is None:
        dt_crit = critical_dt(prob)
    dt = check_dt(dt, dt_crit)
    if prob.lateral == "rollers" and np.any(np.asarray(history.values)[:, 0] != 0.0):
        raise ConfigError("drive.velocity", float(np.abs(np.asarray(history.values)[:, 0]).max()),
                          "vx = 0 with roller sides (u_x = 0 there; value shown: max |vx| in m/s); "
                          "use lateral='periodic' for a horizontal drive")
    K, m = prob.K, prob.m
    c = prob.constrained
    d = prob.driven
    dcomp = prob.driven_comp
    fixed = prob.fixed
    mc = m[c]
    n_dof = m.size

    block = 4096
    cache = {}

    def imposed(n: int) -> np.ndarray:
        """G(t_n) on the driven DOFs; tabulated in blocks of steps (pure, cached)."""
        b = n // block
        tab = cache.get(b)
        if tab is None:
            tab = displacement(history, np.arange(b * block, (b + 1) * block) * dt)
            cache.clear()
            cache[b] = tab
        return tab[n - b * block][dcomp]

    def init() -> State:
        u = np.zeros(n_dof)
        u[d] = imposed(0)
        return State(0, u, np.zeros(n_dof), np.zeros(c.size), 0.0)

    def step(state: State):
        n, u, v, f_prev, work = state
        Ku = K @ u
        vn = v - (dt / m) * Ku
        vn[fixed] = 0.0
        ud_next = imposed(n + 1)
        vn[d] = (ud_next - u[d]) / dt
        f = mc * (vn[c] - v[c]) / dt + Ku[c]
        work = work + 0.5 * dt * np.dot(v[c], f_prev + f)
        obs = Observation(n * dt, u, 0.5 * (v + vn), 0.5 * np.dot(m * v, vn),
                          0.5 * np.dot(u, Ku), work)
        u_next = u + dt * vn
        u_next[d] = ud_next
        return State(n + 1, u_next, vn, f, work), obs

    init.dt = step.dt = dt
    init.dt_crit = step.dt_crit = dt_crit
    return init, step


# ---------------------------------------------------------------- driver

class Trajectory(NamedTuple):
    step: np.ndarray         # (n_out,) step indices
    t: np.ndarray            # (n_out,) s
    probe: np.ndarray        # (n_out, n_probe): probes @ v_n
    kinetic: np.ndarray      # (n_out,) J/m
    strain: np.ndarray       # (n_out,) J/m
    work: np.ndarray         # (n_out,) J/m
    snap_step: np.ndarray    # (n_snap,) step indices of snapshots
    snap_u: np.ndarray       # (n_snap, n_dof) solver-DOF displacement
    snap_v: np.ndarray       # (n_snap, n_dof) solver-DOF velocity
    wall: float              # s of wall time in the loop


def integrate(init: Callable, step: Callable, n_steps: int, every: int = 1,
              probes: np.ndarray | sp.spmatrix | None = None, snapshot_steps=(),
              progress: Callable | None = None) -> Trajectory:
    """Run steps 0..n_steps, observing every ``every`` steps (and at the last).

    ``probes`` (n_probe, n_dof) maps the solver-DOF velocity v_n to recorded
    values (e.g. region averages). ``progress(n, n_steps)`` is called about
    every 1 % of the run.
    """
    if n_steps < 0 or every < 1:
        raise ValueError("need n_steps >= 0 and every >= 1")
    out = np.unique(np.concatenate([np.arange(0, n_steps + 1, every), [n_steps]]))
    snaps = np.asarray(sorted(set(int(s) for s in snapshot_steps)), dtype=int)
    if snaps.size and (snaps.min() < 0 or snaps.max() > n_steps):
        raise ValueError("snapshot steps outside 0..n_steps")
    state = init()
    n_dof = state.u.size
    if probes is None:
        probes = sp.csr_matrix((0, n_dof))
    n_probe = probes.shape[0]
    rec = np.empty((out.size, n_probe))
    ke, se, wk = (np.empty(out.size) for _ in range(3))
    su = np.empty((snaps.size, n_dof))
    sv = np.empty((snaps.size, n_dof))
    is_out = np.zeros(n_steps + 1, bool)
    is_out[out] = True
    is_snap = np.zeros(n_steps + 1, bool)
    is_snap[snaps] = True
    tick = max(1, n_steps // 100)
    i = j = 0
    t0 = _time.perf_counter()
    for n in range(n_steps + 1):
        state, obs = step(state)
        if is_out[n]:
            rec[i] = probes @ obs.v
            ke[i], se[i], wk[i] = obs.kinetic, obs.strain, obs.work
            i += 1
        if is_snap[n]:
            su[j], sv[j] = obs.u, obs.v
            j += 1
        if progress is not None and (n % tick == 0 or n == n_steps):
            progress(n, n_steps)
    wall = _time.perf_counter() - t0
    return Trajectory(out, out * step.dt, rec, ke, se, wk, snaps, su, sv, wall)
