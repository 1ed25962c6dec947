"""Small builders shared by the DEM tests (plain arrays, no generator needed)."""
import signal
from types import SimpleNamespace

import numpy as np

from dem import simulate

R = 1.0e-3
RHO = 2400.0


def asm(pos, radius=R, width=0.0, vel=None, omega=None):
    pos = np.asarray(pos, dtype=float).reshape(-1, 2)
    n = pos.shape[0]
    radius = np.broadcast_to(np.asarray(radius, float), (n,)).copy()
    vel = np.zeros((n, 2)) if vel is None else np.asarray(vel, float).reshape(n, 2)
    omega = np.zeros(n) if omega is None else np.asarray(omega, float).reshape(n)
    return SimpleNamespace(pos=pos, radius=radius, width=float(width), vel=vel, omega=omega)


def free_config(pairs, t_end=1e-4, safety=0.5, dt=None, contacts=False, drive=None, **extra):
    """A config with explicit bonds, no drive (unless given), no progress bar."""
    cfg = {"bonds": {"pairs": [list(p) for p in pairs]}, "contacts": {"enabled": contacts},
           "drive": drive if drive is not None else [],
           "time": {"t_end": t_end, "safety": safety, "dt": dt},
           "output": {"interval": 1e-6, "progress": False}}
    for key, val in extra.items():
        cfg[key] = {**cfg.get(key, {}), **val} if isinstance(val, dict) else val
    return cfg


def trajectory(cfg, assembly, n_steps, every=1):
    """Step a model and record (t, pos, vel, theta, omega) every ``every`` steps."""
    model, state = simulate.build(cfg, assembly)
    ts, P, V, TH, W, E = [], [], [], [], [], []
    done = 0
    while done < n_steps:
        k = min(every, n_steps - done)
        v, w, e = simulate.advance(model, state, k)
        done += k
        ts.append((state.step - 1) * model.dt)
        P.append(state.pos.copy())
        V.append(v)
        TH.append(state.theta.copy())
        W.append(w)
        E.append(e)
    return model, state, SimpleNamespace(t=np.array(ts), pos=np.array(P), vel=np.array(V),
                                         theta=np.array(TH), omega=np.array(W),
                                         energy=np.array(E))


def period_from_zero_crossings(t, x):
    """Mean period from upward zero crossings (linear interpolation)."""
    x = np.asarray(x) - np.mean(x)
    idx = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0))
    tc = t[idx] - x[idx] * (t[idx + 1] - t[idx]) / (x[idx + 1] - x[idx])
    return np.diff(tc).mean(), len(tc)


def brute_pairs(pos, radius, width, cutoff_gap):
    """O(N^2) minimum-image pairs with surface gap < cutoff_gap (independent reference)."""
    pos = np.asarray(pos, float)
    n = len(pos)
    radius = np.broadcast_to(np.asarray(radius, float), (n,))
    out = []
    for i in range(n):
        for j in range(i + 1, n):
            d = pos[j] - pos[i]
            if width > 0:
                d[0] -= width * np.round(d[0] / width)
            if np.hypot(*d) - radius[i] - radius[j] < cutoff_gap:
                out.append((i, j))
    return out


def lattice_column(nx=4, ny=30, gap=1e-4, t_end=6e-4):
    """A triangular-lattice column driven by a short half-sine at its lowest row, with its
    exact long-wave speed: c^2 = (3/8)(3 k_n + k_s) a^2 / m (tests/test_homogenise.py) and the
    acoustic length (ny - 1/2) row spacings of the fixed-free chain. (model, state, c, length)."""
    import math

    from dem import assembly
    a = assembly.hex_lattice(nx, ny, R, gap)
    cfg = {"bonds": {"cutoff_gap": 2 * gap}, "contacts": {"enabled": False},
           "drive": [{"select": {"lowest": nx},
                      "history": {"shape": "half_sine", "velocity": [0.0, -1.0], "duration": 1.5e-6}}],
           "time": {"t_end": t_end}, "output": {"interval": 1e-7, "progress": False}}
    model, state = simulate.build(cfg, a)
    length = (ny - 0.5) * (2 * R + gap) * math.sqrt(3) / 2
    kn, ks = model.bonds.kn[0], model.bonds.ks[0]
    c = math.sqrt(3 / 8 * (3 * kn + ks) * (2 * R + gap) ** 2 / model.mass[0])
    return model, state, c, length


def default_sigint():
    """``preexec_fn`` for a child that a test interrupts with SIGINT. A suite started as a
    background job without job control inherits SIGINT ignored, and so would the child (Python
    installs its KeyboardInterrupt handler only where SIGINT is at its default)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
