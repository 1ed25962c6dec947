"""Reference solutions and numerical-verification studies for the continuum twin.

* :func:`dalembert_fixed_free` - exact 1D velocity in a column whose base
  velocity is prescribed and whose top is free (method of images); this is
  :func:`common.exact.dalembert_fixed_free` ``(t, y, c, length, history)``,
  re-exported here, returning an (n_time, n_y) array.
* :func:`discrete_phase_speed` - the phase speed of P1 + lumped mass + central
  differences on a uniform 1D grid (what the plane-wave column reduces to).
* :func:`measure_phase_speed` - the phase speed measured in a run, from the
  ratio of the discrete-time Fourier transforms of the velocity at two heights.
* :func:`convergence_study` - (h, relative phase-speed error) arrays.

Why the column is exactly 1D: for u = (0, f(y)) interpolated on the structured
mesh, every triangle has its three vertices on two adjacent node rows, so
eps_yy is constant in each horizontal strip and grad u_y has no x part; the
x-equations of interior nodes then integrate d(phi)/dx of a strip-constant
field to zero, and the roller/periodic side DOFs carry no x motion. The FEM
therefore reproduces, to round-off, the 1D P1 lumped-mass chain with wave
speed c = sqrt((lam + 2 mu) / rho).
"""
from __future__ import annotations

import numpy as np

from common.exact import dalembert_fixed_free  # noqa: F401  (re-exported: the verification tools in one place)

from . import elastic


def discrete_phase_speed(omega, c: float, h: float, dt: float) -> np.ndarray:
    """Phase speed omega / k of the 1D P1 lumped-mass chain with central differences.

    Dispersion relation: sin(omega dt / 2) = (c dt / h) sin(k h / 2). For fixed
    Courant number r = c dt / h the relative error is (r^2 - 1)(k h)^2 / 24 +
    O((k h)^4): second order in h (Hughes 2000, Sect. 9.1).
    """
    omega = np.asarray(omega, dtype=float)
    r = c * dt / h
    k = 2.0 / h * np.arcsin(np.sin(omega * dt / 2.0) / r)
    return omega / k


def taper(t, flat: float = 0.5) -> np.ndarray:
    """Tukey-type window on the record ``t``: 1 for the first ``flat`` fraction,
    then a raised-cosine fall to 0 at the end. It suppresses the spectral
    leakage of the slow, near-cut-off dispersive tail that is still passing
    when the record stops, while leaving the earlier main pulse untouched."""
    t = np.asarray(t, dtype=float)
    s = (t - t[0]) / (t[-1] - t[0])
    w = np.ones_like(s)
    m = s > flat
    w[m] = 0.5 * (1.0 + np.cos(np.pi * (s[m] - flat) / (1.0 - flat)))
    return w


def measure_phase_speed(t, v1, v2, dy: float, omega: float, c_guess: float, window=None) -> float:
    """Phase speed (m/s) between two records ``v1`` (lower), ``v2`` (``dy`` higher).

    V_j(omega) = sum_n v_j(t_n) exp(-i omega t_n); for a one-way wave in a
    uniform medium V_2 / V_1 = exp(-i k dy), whatever the pulse shape, as long
    as both records hold the whole transit and no reflection. The 2 pi
    ambiguity of the phase is resolved with ``c_guess``. ``window`` (same
    length as ``t``, e.g. :func:`taper`) multiplies both records.
    """
    e = np.exp(-1j * omega * np.asarray(t))
    if window is not None:
        e = e * window
    ratio = np.dot(v2, e) / np.dot(v1, e)
    phi = -np.angle(ratio)
    k_guess = omega / c_guess
    k = (phi + 2 * np.pi * np.round((k_guess * dy - phi) / (2 * np.pi))) / dy
    return float(omega / k)


def hann_table(v0: float, duration: float, samples: int = 801) -> dict:
    """A ``drive`` config for a smooth vertical Hann pulse v0 sin^2(pi t / duration)."""
    t = np.linspace(0.0, duration, samples)
    vy = v0 * np.sin(np.pi * t / duration) ** 2
    vy[0] = vy[-1] = 0.0
    return {"shape": "table", "t": t.tolist(), "values": [[0.0, float(v), 0.0] for v in vy]}


def convergence_study(hs=(1e-3, 0.5e-3, 0.25e-3, 0.125e-3), material=None, width=None,
                      length=40e-3, y1=4e-3, y2=12e-3, duration=4e-6, frequency=None,
                      courant=0.6, lateral="periodic", flat=0.5, return_details=False):
    """Relative phase-speed error of the FEM column vs element size ``hs`` (m).

    For each h the column (width ``width``, default max(hs); length ``length``;
    ``lateral`` sides) is run through :func:`continuum.run.run`, every step
    recorded, with a Hann pulse of ``duration`` (s) at the base and a fixed
    Courant number ``dt = courant h / c`` (so the error constant is the same at
    every level). The phase speed at ``frequency`` (Hz, default 0.5 /
    duration) is measured between the node rows at ``y1`` and ``y2`` (m) from
    records that stop before the top reflection arrives (tapered over their
    last ``1 - flat`` fraction, see :func:`taper`).

    Returns ``(h, error)`` with error = c_measured / c - 1 (negative: P1 with
    lumped mass lags; expected (r^2 - 1)(k h)^2 / 24, second order). With
    ``return_details`` a third item holds c_measured, c_predicted (from
    :func:`discrete_phase_speed`), dt, c and omega. Plot ``abs(error)`` vs h
    on log-log axes for the convergence figure.
    """
    from .run import run  # local import: run imports heavy modules

    if material is None:
        material = {"rho": 2400.0, "E": 20e9, "nu": 0.18}
    if frequency is None:
        frequency = 0.5 / duration
    omega = 2 * np.pi * frequency
    hs = np.asarray(hs, dtype=float)
    if width is None:
        width = float(hs.max())
    c0 = _speed(material)
    err, c_meas, c_pred, dts = [], [], [], []
    c = None
    for h in hs:
        for y in (y1, y2):
            if abs(y / h - round(y / h)) > 1e-9:
                raise ValueError(f"y1, y2 must be node rows (multiples of h = {h})")
        cfg = {
            "geometry": {"W": width, "L": length},
            "boundary": {"lateral": lateral},
            "material": material,
            "mesh": {"h": float(h)},
            "drive": hann_table(-1.0, duration),
            "regions": {"bands": [[y1 - h / 4, y1 + h / 4], [y2 - h / 4, y2 + h / 4]]},
            "time": {"t_end": (2 * length - y2) / c0 * 0.98, "dt": courant * float(h) / c0},
        }
        ds = run(cfg)
        c = ds.attrs["numerics.c_p"]
        dt = ds.attrs["numerics.dt"]
        v = ds["vy"].values
        tt = ds["time"].values
        cm = measure_phase_speed(tt, v[:, 0], v[:, 1], y2 - y1, omega, c, taper(tt, flat))
        c_meas.append(cm)
        c_pred.append(float(discrete_phase_speed(omega, c, ds.attrs["numerics.hy"], dt)))
        dts.append(dt)
        err.append(cm / c - 1.0)
    if return_details:
        return hs, np.asarray(err), {"c_measured": np.asarray(c_meas), "c_predicted": np.asarray(c_pred),
                                     "dt": np.asarray(dts), "c": c, "omega": omega}
    return hs, np.asarray(err)


def observed_order(h, error) -> np.ndarray:
    """log(e_i / e_{i+1}) / log(h_i / h_{i+1}) for consecutive refinements."""
    h = np.asarray(h, float)
    e = np.abs(np.asarray(error, float))
    return np.log(e[:-1] / e[1:]) / np.log(h[:-1] / h[1:])


def _speed(material: dict) -> float:
    from .config import _material
    d = _material(material)
    return float(elastic.p_wave_speed(d["lam"], d["mu"], d["rho"]))
