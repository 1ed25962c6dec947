"""Resonance of the fixed-free column from the linearised model (modal analysis).

The paper reads the wave speed off the ringing of the free surface: c = 4 L f with f the
fundamental of the fixed (driven) - free column. For a linear bonded model that frequency
is an eigenvalue of K phi = w^2 M phi with the driven discs' dofs removed, so it can be
computed exactly instead of estimated from a finite, scattered record. The base
excitation (a uniform vertical motion of the driven layer) loads mode k in proportion to
its participation factor Gamma_k = phi_k^T M r, r = 1 on every vertical dof; the effective
modal mass is Gamma_k^2 (phi M-normalised). In a heterogeneous packing the fundamental
splits over several nearby modes, so we report the effective-mass-weighted mean frequency
of the modes in the band [0, 1.5 f_dom] around the dominant one (f_dom: largest effective
mass) and, as the uncertainty, the effective-mass-weighted spread of that band.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from dem import system as _sys


def base_modes(pos, width, table, mass, inertia, fixed):
    """Eigenfrequencies (Hz) and effective vertical masses of the column with ``fixed`` discs held."""
    K = _sys.linear_stiffness(pos, width, table).toarray()
    m = np.column_stack([mass, mass, inertia]).ravel()
    keep = np.repeat(~np.asarray(fixed, bool), 3) & (np.diag(K) > 0)
    w2, phi = sla.eigh(K[np.ix_(keep, keep)], np.diag(m[keep]))
    r = np.zeros(m.size)
    r[1::3] = 1.0
    gamma = phi.T @ (m[keep] * r[keep])
    return np.sqrt(np.clip(w2, 0.0, None)) / (2 * np.pi), gamma ** 2, float(m[1::3][keep[1::3]].sum())


def fundamental(pos, width, table, mass, inertia, fixed, band=1.5):
    """(f, sigma_f, mass_fraction, f_dominant) of the base-excited fundamental, Hz."""
    f, meff, total = base_modes(pos, width, table, mass, inertia, fixed)
    ok = f > 1e-6 * f.max()
    k = int(np.argmax(np.where(ok, meff, -1.0)))
    sel = ok & (f <= band * f[k])
    w = meff[sel] / meff[sel].sum()
    fbar = float(np.sum(w * f[sel]))
    sigma = float(np.sqrt(np.sum(w * (f[sel] - fbar) ** 2)))
    return fbar, sigma, float(meff[sel].sum() / total), float(f[k])


def column_speed(model, state, length=None):
    """Modal resonance speed c = 4 L f (m/s) of a built model, with its uncertainty.

    ``length`` defaults to the sample length (the paper's convention, ``system.span``).
    """
    if length is None:
        length = _sys.span(state.pos[:, 1], model.radius)
    fixed = model.driven >= 0
    f, sf, frac, fdom = fundamental(state.pos, model.width, model.bonds, model.mass,
                                    model.inertia, fixed)
    return {"speed": 4 * length * f, "uncertainty": 4 * length * sf, "frequency": f,
            "frequency_dominant": fdom, "mass_fraction": frac}
