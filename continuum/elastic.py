"""Isotropic linear elasticity: conversions between moduli, and wave speeds.

All quantities SI: moduli in Pa, density in kg/m^3, speeds in m/s.

Plane strain (eps_zz = 0) is a 3D material constrained out of plane, so its 2D
Lamé constants *are* the 3D ones, and the relations below (which are the 3D
ones) apply unchanged. The P-wave modulus of the 2D model is then
``M = lam + 2 mu``, and Trent's (1989) Eq. 3,

    c = sqrt(E (1 - nu) / ((1 + nu) (1 - 2 nu) rho)),

evaluated with the (E, nu) obtained from (lam, mu) by :func:`E_nu_from_lame`,
is *exactly* ``sqrt(M / rho)``: the two are the same formula written in two
parametrisations (see :func:`eq3_speed` and the tests).

Warning: do not mix these 3D formulas with *plane-stress* 2D moduli. A 2D
identification that assumes plane stress yields ``(E_ps, nu_ps)`` whose P-wave
modulus is ``E_ps / (1 - nu_ps^2)``; feeding such a pair into Eq. 3 gives a
different, wrong speed (for nu = 0.18 the two differ by 2.4 %). Convert first
with :func:`lame_from_plane_stress` (same 2D stiffness tensor, hence the same
waves): ``nu = nu_ps / (1 + nu_ps)``, ``E = E_ps (1 + 2 nu_ps) / (1 + nu_ps)^2``.
"""
from __future__ import annotations

import numpy as np

__all__ = ["lame_from_E_nu", "E_nu_from_lame", "p_wave_modulus", "eq3_speed",
           "p_wave_speed", "s_wave_speed", "lame_from_plane_stress", "check_moduli"]


def lame_from_E_nu(E, nu):
    """(lam, mu) in Pa from Young's modulus ``E`` (Pa) and Poisson's ratio ``nu``."""
    E = np.asarray(E, dtype=float)[()]
    nu = np.asarray(nu, dtype=float)[()]
    lam = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))
    mu = E / (2.0 * (1.0 + nu))
    return lam, mu


def E_nu_from_lame(lam, mu):
    """(E in Pa, nu) from the Lamé constants ``lam``, ``mu`` (Pa); 3D relations."""
    lam = np.asarray(lam, dtype=float)[()]
    mu = np.asarray(mu, dtype=float)[()]
    E = mu * (3.0 * lam + 2.0 * mu) / (lam + mu)
    nu = lam / (2.0 * (lam + mu))
    return E, nu


def p_wave_modulus(lam, mu):
    """P-wave (constrained / oedometric) modulus ``M = lam + 2 mu`` in Pa."""
    return np.asarray(lam, dtype=float)[()] + 2.0 * np.asarray(mu, dtype=float)[()]


def eq3_speed(E, nu, rho):
    """Trent (1989) Eq. 3: c = sqrt(E (1 - nu) / ((1 + nu)(1 - 2 nu) rho)), m/s.

    Example: E = 20 GPa, nu = 0.18, rho = 2400 kg/m^3 gives 3008 m/s.
    """
    E = np.asarray(E, dtype=float)[()]
    nu = np.asarray(nu, dtype=float)[()]
    rho = np.asarray(rho, dtype=float)[()]
    return np.sqrt(E * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu) * rho))


def p_wave_speed(lam, mu, rho):
    """Plane-strain (= 3D) P-wave speed sqrt((lam + 2 mu) / rho) in m/s."""
    return np.sqrt(p_wave_modulus(lam, mu) / np.asarray(rho, dtype=float)[()])


def s_wave_speed(mu, rho):
    """Shear-wave speed sqrt(mu / rho) in m/s."""
    return np.sqrt(np.asarray(mu, dtype=float)[()] / np.asarray(rho, dtype=float)[()])


def lame_from_plane_stress(E_ps, nu_ps):
    """(lam, mu) in Pa of the plane-strain model with the same 2D stiffness as a
    plane-stress material of 2D Young's modulus ``E_ps`` (Pa) and ratio ``nu_ps``."""
    E_ps = np.asarray(E_ps, dtype=float)[()]
    nu_ps = np.asarray(nu_ps, dtype=float)[()]
    return E_ps * nu_ps / (1.0 - nu_ps ** 2), E_ps / (2.0 * (1.0 + nu_ps))


def check_moduli(lam, mu):
    """Raise ValueError unless (lam, mu) describe a stable isotropic solid.

    Requires mu > 0 and a positive 3D bulk modulus lam + 2 mu / 3 > 0, i.e.
    -1 < nu < 1/2 (which also makes the plane-strain energy positive definite).
    """
    if not (np.isfinite(mu) and mu > 0):
        raise ValueError(f"material.mu = {mu!r}: must be a positive shear modulus in Pa")
    if not (np.isfinite(lam) and lam + 2.0 * mu / 3.0 > 0):
        raise ValueError(f"material.lam = {lam!r}: need lam + 2 mu / 3 > 0 (positive bulk "
                         f"modulus, -1 < nu < 0.5) with mu = {mu!r} Pa")
