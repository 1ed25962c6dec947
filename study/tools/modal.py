"""Resonance of the fixed-free column from the linearised model (modal analysis).

The paper reads the wave speed off the ringing of the free surface: c = 4 L f with f the
fundamental of the fixed (driven) - free column. For a linear bonded model the ringing is a
sum of eigenmodes of K phi = w^2 M phi with the driven discs' dofs removed, so it can be
computed exactly instead of estimated from a finite, scattered record. The base excitation
(a uniform motion of the driven layer) loads mode k in proportion to its participation
factor Gamma_k = phi_k^T M r, r = 1 on every vertical dof; the effective modal mass is
Gamma_k^2 (phi M-normalised).

Two speeds are derived from the modes (docs/wavespeed.md):

* :func:`line_speed` (the headline): c = 4 L f_line, f_line the frequency of the strongest
  spectral line of the free-surface (top probe band) vertical velocity after the drive,
  line amplitudes A_k = |b^T phi_k| |Gamma_k P(w_k)| (b: top-band mean, P: Fourier
  transform of the drive's acceleration). It is what a long record of the ringing shows.
* :func:`column_speed` (secondary, "modal band mean"): the effective-mass-weighted mean
  frequency of the modes in [0, 1.5 f_dom] (f_dom: largest effective mass) and, as the
  uncertainty, the weighted spread of that band. It depends on the 1.5 cut-off.

Columns above ``SPARSE_MIN_DOFS`` free dofs use a sparse shift-invert Lanczos solver for the
lowest modes only (enough to cover the band needed); smaller ones the dense solver.
"""
from __future__ import annotations

import math

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
from scipy.sparse.linalg import eigsh

from dem import system as _sys

SPARSE_MIN_DOFS = 1500      # free dofs above which the sparse eigensolver is used by default
LINE_COVER = 3.0            # sparse path: modes are computed up to at least this x f_line
COMPETITOR_SHARE = 0.5      # line_speed: lines >= this x the dominant amplitude set the uncertainty


def _dense_modes(K, m, keep):
    w2, phi = sla.eigh(K[np.ix_(keep, keep)], np.diag(m[keep]))
    return w2, phi


def _sparse_modes(Ks, m, keep, weight, cover, n_modes=None):
    """Lowest modes of the free system by shift-invert Lanczos, enough to hold every mode up
    to ``cover`` x the frequency of the mode of largest ``weight(w2, phi)`` (or ``n_modes``).
    Needing more than a quarter of all modes, it solves the dense problem instead (Lanczos
    is then slower than a full solve)."""
    Kf = Ks[keep][:, keep].tocsc()
    mf = m[keep]
    M = sp.diags(mf).tocsc()
    n = Kf.shape[0]
    # a shift just below 0: K - sigma M is positive definite even with floating clusters
    sigma = -1e-6 * float(np.mean(Kf.diagonal() / mf))
    v0 = np.ones(n)          # fixed start vector: the same modes in every process
    k = min(n - 2, n_modes if n_modes is not None else 60)
    while True:
        if 4 * k > n:
            return _dense_modes(Kf.toarray(), mf, np.ones(n, bool))
        w2, phi = eigsh(Kf, k=k, M=M, sigma=sigma, which="LM", v0=v0, tol=0.0)
        order = np.argsort(w2)
        w2, phi = w2[order], phi[:, order]
        phi = phi / np.sqrt(np.einsum("ik,i,ik->k", phi, mf, phi))[None, :]
        if n_modes is not None:
            return w2, phi
        f = np.sqrt(np.clip(w2, 0.0, None))
        j = int(np.argmax(weight(w2, phi)))
        if f[-1] > cover * f[j]:
            return w2, phi
        k = 2 * k


def _use_sparse(sparse, n_free):
    if sparse is None:
        return n_free > SPARSE_MIN_DOFS
    return bool(sparse)


def _system(pos, width, table, mass, inertia, fixed):
    Ks = _sys.linear_stiffness(pos, width, table)
    m = np.column_stack([mass, mass, inertia]).ravel()
    keep = np.repeat(~np.asarray(fixed, bool), 3) & (Ks.diagonal() > 0)
    return Ks, m, keep


def _modes(pos, width, table, mass, inertia, fixed, sparse, n_modes, weight, cover):
    """(w2, phi, m, keep) of the free system, dense or sparse."""
    Ks, m, keep = _system(pos, width, table, mass, inertia, fixed)
    if _use_sparse(sparse, int(keep.sum())):
        w2, phi = _sparse_modes(Ks, m, keep, weight, cover, n_modes)
    else:
        w2, phi = _dense_modes(Ks.toarray(), m, keep)
    return w2, phi, m, keep


def base_modes(pos, width, table, mass, inertia, fixed, *, sparse=None, n_modes=None, cover=1.5):
    """Eigenfrequencies (Hz) and effective vertical masses of the column with ``fixed`` discs
    held, and the total free vertical mass.

    Dense (all modes) up to ``SPARSE_MIN_DOFS`` free dofs, else (or with ``sparse=True``) the
    lowest modes up to at least ``cover`` x the frequency of the largest effective mass
    (``n_modes``: exactly that many lowest modes).
    """
    if not _use_sparse(sparse, 3 * int(np.count_nonzero(~np.asarray(fixed, bool)))):
        # the original dense path, kept operation for operation (bit-identical results)
        K = _sys.linear_stiffness(pos, width, table).toarray()
        m = np.column_stack([mass, mass, inertia]).ravel()
        keep = np.repeat(~np.asarray(fixed, bool), 3) & (np.diag(K) > 0)
        w2, phi = sla.eigh(K[np.ix_(keep, keep)], np.diag(m[keep]))
    else:
        Ks, m, keep = _system(pos, width, table, mass, inertia, fixed)
        ry = np.tile([0.0, 1.0, 0.0], m.size // 3)[keep] * m[keep]
        w2, phi = _sparse_modes(Ks, m, keep, lambda w2_, phi_: (phi_.T @ ry) ** 2, cover, n_modes)
    r = np.zeros(m.size)
    r[1::3] = 1.0
    gamma = phi.T @ (m[keep] * r[keep])
    return np.sqrt(np.clip(w2, 0.0, None)) / (2 * np.pi), gamma ** 2, float(m[1::3][keep[1::3]].sum())


def fundamental(pos, width, table, mass, inertia, fixed, band=1.5, *, sparse=None):
    """(f, sigma_f, mass_fraction, f_dominant) of the base-excited fundamental, Hz."""
    f, meff, total = base_modes(pos, width, table, mass, inertia, fixed, sparse=sparse,
                                cover=1.05 * band)
    return band_mean(f, meff, total, band)


def band_mean(f, meff, total, band=1.5):
    """(f, sigma_f, mass_fraction, f_dominant): effective-mass-weighted mean and spread of the
    modes in [0, band x f_dom] (f_dom: largest effective mass), from :func:`base_modes`."""
    ok = f > 1e-6 * f.max()
    k = int(np.argmax(np.where(ok, meff, -1.0)))
    sel = ok & (f <= band * f[k])
    w = meff[sel] / meff[sel].sum()
    fbar = float(np.sum(w * f[sel]))
    sigma = float(np.sqrt(np.sum(w * (f[sel] - fbar) ** 2)))
    return fbar, sigma, float(meff[sel].sum() / total), float(f[k])


def column_speed(model, state, length=None, *, band=1.5, sparse=None):
    """Modal band-mean speed c = 4 L f (m/s) of a built model, with its uncertainty.

    ``length`` defaults to the sample length (the paper's convention, ``system.span``);
    ``band``: the cut-off (x f_dom) of the band mean.
    """
    if length is None:
        length = _sys.span(state.pos[:, 1], model.radius)
    fixed = model.driven >= 0
    f, sf, frac, fdom = fundamental(state.pos, model.width, model.bonds, model.mass,
                                    model.inertia, fixed, band, sparse=sparse)
    return {"speed": 4 * length * f, "uncertainty": 4 * length * sf, "frequency": f,
            "frequency_dominant": fdom, "mass_fraction": frac}


# --- the dominant line of the free-surface velocity ------------------------------------

def drive_spectrum(t, v, omega):
    """Fourier transform P(w) = int a(s) e^{-i w s} ds of the acceleration a = dv/ds of a
    piecewise-linear velocity history (``common.history`` semantics: breakpoints ``t`` (s),
    values ``v`` (m/s), a repeated time is a jump, v = v[0] from the run start s = 0 to
    t[0], the last value holds). The run starts from rest, so the step 0 -> v(0) at s = 0
    counts. Exact for any such history (square, sampled half-sine, table). w: rad/s."""
    t = np.asarray(t, dtype=float)
    v = np.asarray(v, dtype=float)
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    if t.size == 0 or t[0] < 0 or np.any(np.diff(t) < 0):
        raise ValueError(f"drive history: breakpoints {t.tolist()} must be non-empty, >= 0 s and "
                         "non-decreasing")
    if v[-1] != 0.0:
        raise ValueError(f"drive history: last value {v[-1]} m/s is not 0; a drive that never stops "
                         "leaves no free ringing to read a line from")
    pts_t = np.concatenate([[0.0, 0.0], t])
    pts_v = np.concatenate([[0.0, v[0]], v])
    P = np.zeros(w.shape, dtype=complex)
    for a in range(pts_t.size - 1):
        t0, t1, v0, v1 = pts_t[a], pts_t[a + 1], pts_v[a], pts_v[a + 1]
        if v1 == v0:
            continue
        if t1 == t0:                                   # a jump: a = dv delta(s - t0)
            P += (v1 - v0) * np.exp(-1j * w * t0)
        else:                                          # a ramp: constant a over [t0, t1]
            s = (v1 - v0) / (t1 - t0)
            small = np.abs(w) * (t1 - t0) < 1e-8
            ws = np.where(small, 1.0, w)
            seg = (np.exp(-1j * ws * t0) - np.exp(-1j * ws * t1)) / (1j * ws)
            P += s * np.where(small, (t1 - t0) * np.exp(-1j * w * t0), seg)
    return P


def _drive_histories(model):
    """(t, vx, vy) of the common history of the driven sets; ValueError unless the driven
    layer moves as one rigid translation (the only base motion the modal load here covers)."""
    d = model.drive
    if d.t.shape[0] == 0:
        raise ValueError("line spectrum: the model has no driven set; nothing excites the column")
    if not np.all(np.asarray(d.mask, bool)):
        raise ValueError("line spectrum: every driven set must prescribe vx, vy and omega (the modal "
                         f"model holds all dofs of the driven discs); masks are {np.asarray(d.mask).tolist()}")
    n0 = int(d.n[0])
    t0, v0 = d.t[0, :n0], d.v[0, :n0]
    for s in range(1, d.t.shape[0]):
        ns = int(d.n[s])
        if ns != n0 or not (np.array_equal(d.t[s, :ns], t0) and np.array_equal(d.v[s, :ns], v0)):
            raise ValueError("line spectrum: the driven sets have different histories; only a rigid "
                             "translation of the whole driven layer is supported")
    if np.any(v0[:, 2] != 0.0):
        raise ValueError("line spectrum: the drive prescribes a non-zero omega; only a translation "
                         "of the driven layer is supported")
    return t0, v0[:, 0], v0[:, 1]


def _top_band_vector(model, band):
    """Averaging weights b (per disc) of the probe band: the model's top output region, or
    the discs whose initial centre lies in ``band`` = (y_lo, y_hi) m."""
    if band is None:
        members = np.asarray(model.members[-1], bool)
    else:
        from common.regions import membership
        members = membership(model.pos0[:, 1], np.asarray([band], dtype=float))[0]
    if not members.any():
        raise ValueError(f"line spectrum: probe band {band if band is not None else 'top region'} "
                         "holds no disc")
    return members / members.sum()


def line_spectrum(model, state=None, *, band=None, sparse=None, n_modes=None, cover=LINE_COVER,
                  phases=False):
    """Spectral lines of the free-surface vertical velocity after the drive, from the modes.

    With u_f = r s(t) + sum_k phi_k q_k (r: unit vertical translation, s: drive displacement),
    q_k'' + w_k^2 q_k = -Gamma_k s''(t), so after the drive the top-band mean vertical velocity
    is sum_k -(b^T phi_k) Re[C_k e^{i w_k t}], C_k = Gamma_ky P_y(w_k) + Gamma_kx P_x(w_k), with
    P the Fourier transform of the drive's acceleration (:func:`drive_spectrum`) and b the
    top-band averaging vector (``model.members[-1]``, initial positions; ``band`` = (y_lo,
    y_hi) m overrides it). Line amplitudes (m/s): A_k = |b^T phi_k| |C_k|.

    Returns {"frequency" (Hz), "amplitude" (m/s), "complex" (the complex coefficient
    -(b^T phi_k) C_k, only with ``phases``), "effective_mass" (Gamma_ky^2, kg/m), "total_mass"
    (free vertical mass, kg/m; with the two, :func:`band_mean` gives the modal band mean),
    "n_modes", "f_max_computed" (Hz), "sparse"}, all
    modes with f > 1e-6 f_max (zero modes of floating clusters carry no ringing: P(0) = 0).
    Sparse path: modes up to at least ``cover`` x the strongest line's frequency.
    """
    pos = model.pos0 if state is None else state.pos
    fixed = model.driven >= 0
    ht, hx, hy = _drive_histories(model)
    bvec = np.zeros(3 * model.radius.size)
    bvec[1::3] = _top_band_vector(model, band)

    def coefficients(w2_, phi_, m_, keep_):
        w = np.sqrt(np.clip(w2_, 0.0, None))
        gy = phi_.T @ (m_[keep_] * np.tile([0.0, 1.0, 0.0], m_.size // 3)[keep_])
        gx = phi_.T @ (m_[keep_] * np.tile([1.0, 0.0, 0.0], m_.size // 3)[keep_])
        C = gy * drive_spectrum(ht, hy, w)
        if np.any(hx != 0.0):
            C = C + gx * drive_spectrum(ht, hx, w)
        return -(bvec[keep_] @ phi_) * C

    Ks, m, keep = _system(pos, model.width, model.bonds, model.mass, model.inertia, fixed)
    if _use_sparse(sparse, int(keep.sum())):
        w2, phi = _sparse_modes(Ks, m, keep, lambda w2_, phi_: np.abs(coefficients(w2_, phi_, m, keep)),
                                cover, n_modes)
    else:
        w2, phi = _dense_modes(Ks.toarray(), m, keep)
    z = coefficients(w2, phi, m, keep)
    f = np.sqrt(np.clip(w2, 0.0, None)) / (2 * np.pi)
    ok = f > 1e-6 * f.max()
    gy = phi.T @ (m[keep] * np.tile([0.0, 1.0, 0.0], m.size // 3)[keep])
    out = {"frequency": f[ok], "amplitude": np.abs(z[ok]), "n_modes": int(f.size),
           "effective_mass": gy[ok] ** 2, "total_mass": float(m[1::3][keep[1::3]].sum()),
           "f_max_computed": float(f.max()), "sparse": bool(_use_sparse(sparse, int(keep.sum())))}
    if phases:
        out["complex"] = z[ok]
    return out


def line_record(model, t, state=None, spectrum=None, **kw):
    """Free-surface (top-band) vertical velocity (m/s) at times ``t`` (s) after the drive,
    synthesised from the modes: sum_k Re[z_k e^{i w_k t}] (see :func:`line_spectrum`).
    Exact for the linear undamped contact-free column; not valid during the drive.
    ``spectrum``: a line_spectrum(..., phases=True) result to reuse."""
    s = line_spectrum(model, state, phases=True, **kw) if spectrum is None else spectrum
    return _synthesise(np.asarray(t, dtype=float), 2 * np.pi * s["frequency"], s["complex"])


def _synthesise(t, w, z, block=512):
    """sum_k Re[z_k e^{i w_k t}] at times t; on a uniform grid by blocks that share one phase table."""
    flat = t.ravel()
    out = np.empty(flat.size)
    d = np.diff(flat)
    if flat.size > block and np.allclose(d, d[0], rtol=1e-9, atol=0):
        base = np.exp(1j * np.outer(np.arange(block) * d[0], w))
        for a in range(0, flat.size, block):
            n = min(block, flat.size - a)
            out[a:a + n] = np.real(base[:n] @ (z * np.exp(1j * w * flat[a])))
    else:
        for a in range(0, flat.size, 2048):
            out[a:a + 2048] = np.real(np.exp(1j * np.outer(flat[a:a + 2048], w)) @ z)
    return out.reshape(t.shape)


def line_speed(model, state=None, length=None, *, share=COMPETITOR_SHARE, spectrum=None, **kw):
    """Headline speed c = 4 L f_line (m/s) from the strongest line of :func:`line_spectrum`.

    ``length`` defaults to the sample length (as :func:`column_speed`). Uncertainty (m/s):
    4 L max |f_j - f_line| over the competing lines j of amplitude >= ``share`` x the
    dominant's (0 if none) -- the range over which the reading can move to another line
    when the experiment (pulse, probe band) changes; the frequency itself is an exact
    eigenvalue. The strongest other line is always reported (``runner_up_*``), so a split
    fundamental (two lines of near-equal amplitude) is visible.
    Returns {"speed", "uncertainty", "frequency", "amplitude", "runner_up_ratio",
    "runner_up_frequency", "runner_up_speed", "competitors" (Hz, amplitude >= share),
    "length", "n_modes", "f_max_computed", "sparse"}. ``spectrum``: a :func:`line_spectrum`
    result of the same model to reuse (then ``kw`` is ignored).
    """
    if not 0.0 < share <= 1.0:
        raise ValueError(f"line_speed: share = {share!r}: must be in (0, 1]")
    pos = model.pos0 if state is None else state.pos
    if length is None:
        length = _sys.span(pos[:, 1], model.radius)
    s = line_spectrum(model, state, **kw) if spectrum is None else spectrum
    f, a = s["frequency"], s["amplitude"]
    if f.size == 0 or not a.max() > 0:
        raise ValueError("line_speed: no mode of the column is excited at the top band")
    order = np.argsort(a)[::-1]
    k = int(order[0])
    comp = f[(a >= share * a[k])]
    f2 = float(f[order[1]]) if f.size > 1 else math.nan
    r2 = float(a[order[1]] / a[k]) if f.size > 1 else 0.0
    return {"speed": 4 * length * float(f[k]),
            "uncertainty": 4 * length * float(np.max(np.abs(comp - f[k]))),
            "frequency": float(f[k]), "amplitude": float(a[k]),
            "runner_up_ratio": r2, "runner_up_frequency": f2, "runner_up_speed": 4 * length * f2,
            "competitors": sorted(comp.tolist()), "length": float(length),
            "n_modes": s["n_modes"], "f_max_computed": s["f_max_computed"], "sparse": s["sparse"]}
