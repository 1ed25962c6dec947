"""Bond stiffness from Trent's fibre model (Fig. 1), per unit out-of-plane depth.

Geometry (equal radii R): the discs' centres are 2Ra apart, a = 1 + delta, and the
surface gap is 2 delta R. Bond material fills |w| <= asin(alpha) at each disc (w is
the angle from the line of centres); a central crack occupies |w| < asin(beta).
Each fibre at angle w is parallel to the line of centres, has width R cos w dw and
length h(w) = 2R(a - cos w). In the lateral coordinate y = R sin w this reads
h(y) = D - sqrt(R1^2 - y^2) - sqrt(R2^2 - y^2), which also covers unequal radii.

Three relative modes (rigid motion removed, measured in the bond's co-rotating frame):

* tension, stretch dL of the centre distance:   U = k_n dL^2 / 2
* rolling torsion, relative rotation psi_i - psi_j: U = k_r (psi_i - psi_j)^2 / 2
* shearing torsion, rotations psi_i, psi_j of each disc relative to the line of
  centres: U = (A11 psi_i^2 + 2 A12 psi_i psi_j + A22 psi_j^2) / 2

with (both halves of the bond, y from beta*Rm to alpha*Rm, Rm = min radius)

    k_n = 2E  int dy / h          (Trent's Eq. 1 times E for equal radii)
    k_r = 2E  int y^2 / h dy
    A_ab = 2G int x_a x_b / h dy,   x_a = sqrt(R_a^2 - y^2),  G = E / (2(1 + nu)).

For equal radii all A_ab equal k_sh = G R^2 int cos^3 w / (a - cos w) dw. The
tangential stiffness k_s (force per unit relative tangential translation of the
centres, rotations held) is (A11 + 2 A12 + A22) / L0^2. Units: k_n, k_s in N/m per
m depth (Pa); k_r and A_ab in N m/rad per m depth (N).

Closed forms are used for equal radii; Gauss-Legendre quadrature of the same
integrals (in w, where the integrand is smooth) for any radii. See docs/bonds.md.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

_GL_X, _GL_W = np.polynomial.legendre.leggauss(96)


# --- closed forms, equal radii ------------------------------------------------------
@njit(cache=True)
def _i0(a, w):
    """Antiderivative of 1/(a - cos w) on [0, pi]."""
    s = math.sqrt(a * a - 1.0)
    u = (a * math.cos(w) - 1.0) / (a - math.cos(w))
    u = min(1.0, max(-1.0, u))
    return math.acos(u) / s


@njit(cache=True)
def eq1(a, alpha, beta):
    """Trent's Eq. 1: (F/du)/E = [-w + a/sqrt(a^2-1) acos((a cos w - 1)/(a - cos w))]."""
    wa = math.asin(alpha)
    wb = math.asin(beta)
    return (-wa + a * _i0(a, wa)) - (-wb + a * _i0(a, wb))


@njit(cache=True)
def _roll_prim(a, w):
    # int cos w sin^2 w / (a - cos w) dw  (polynomial division in cos w)
    return (w / 2 + math.sin(2 * w) / 4 + a * math.sin(w) + (a * a - 1.0) * w
            - a * (a * a - 1.0) * _i0(a, w))


@njit(cache=True)
def _shear_prim(a, w):
    # int cos^3 w / (a - cos w) dw
    return -(w / 2 + math.sin(2 * w) / 4) - a * math.sin(w) - a * a * w + a ** 3 * _i0(a, w)


@njit(cache=True)
def closed_form(radius, gap, alpha, beta, E, nu):
    """(k_n, k_r, k_sh) for two equal discs; k_sh = A11 = A12 = A22."""
    a = 1.0 + gap / (2.0 * radius)
    wa = math.asin(alpha)
    wb = math.asin(beta)
    G = E / (2.0 * (1.0 + nu))
    kn = E * eq1(a, alpha, beta)
    kr = E * radius ** 2 * (_roll_prim(a, wa) - _roll_prim(a, wb))
    ksh = G * radius ** 2 * (_shear_prim(a, wa) - _shear_prim(a, wb))
    return kn, kr, ksh


# --- quadrature, any radii ----------------------------------------------------------
@njit(cache=True)
def quadrature(r1, r2, gap, alpha, beta, E, nu, gl_x, gl_w):
    """(k_n, k_r, A11, A12, A22) by Gauss-Legendre in w, y = Rm sin w."""
    rm = min(r1, r2)
    d = r1 + r2 + gap
    wa = math.asin(alpha)
    wb = math.asin(beta)
    half = 0.5 * (wa - wb)
    mid = 0.5 * (wa + wb)
    G = E / (2.0 * (1.0 + nu))
    kn = kr = a11 = a12 = a22 = 0.0
    for q in range(gl_x.size):
        w = mid + half * gl_x[q]
        y = rm * math.sin(w)
        dy = rm * math.cos(w) * half * gl_w[q]
        x1 = math.sqrt(r1 * r1 - y * y)
        x2 = math.sqrt(r2 * r2 - y * y)
        h = d - x1 - x2
        kn += dy / h
        kr += y * y * dy / h
        a11 += x1 * x1 * dy / h
        a12 += x1 * x2 * dy / h
        a22 += x2 * x2 * dy / h
    return 2 * E * kn, 2 * E * kr, 2 * G * a11, 2 * G * a12, 2 * G * a22


@njit(cache=True)
def stiffness(r1, r2, gap, alpha, beta, E, nu, gl_x, gl_w):
    """(k_n, k_r, A11, A12, A22): closed form for equal radii, else quadrature."""
    if r1 == r2:
        kn, kr, ksh = closed_form(r1, gap, alpha, beta, E, nu)
        return kn, kr, ksh, ksh, ksh
    return quadrature(r1, r2, gap, alpha, beta, E, nu, gl_x, gl_w)


@njit(cache=True)
def tip_geometry(r1, r2, gap, beta):
    """Lateral position y_t = beta*Rm of the crack tip, fibre length h and arms x1, x2 there."""
    rm = min(r1, r2)
    y = beta * rm
    x1 = math.sqrt(r1 * r1 - y * y)
    # equal radii (every disc of the paper's samples): the same number without a second sqrt,
    # which the Griffith tracking pays per bond and step
    x2 = x1 if r2 == r1 else math.sqrt(r2 * r2 - y * y)
    return y, r1 + r2 + gap - x1 - x2, x1, x2


def bond_stiffness(r1, r2, gap, alpha, beta, E, nu, method="auto"):
    """Vectorised (k_n, k_r, A11, A12, A22) arrays for bonds; method auto|closed|quadrature."""
    r1, r2, gap, alpha, beta = np.broadcast_arrays(*(np.asarray(v, dtype=float)
                                                     for v in (r1, r2, gap, alpha, beta)))
    out = np.empty((5,) + r1.shape)
    it = np.nditer(r1, flags=["multi_index"])
    for _ in it:
        k = it.multi_index
        if method == "quadrature":
            vals = quadrature(r1[k], r2[k], gap[k], alpha[k], beta[k], E, nu, _GL_X, _GL_W)
        elif method == "closed":
            if r1[k] != r2[k]:
                raise ValueError("closed form needs equal radii; use method='quadrature'")
            kn, kr, ksh = closed_form(r1[k], gap[k], alpha[k], beta[k], E, nu)
            vals = (kn, kr, ksh, ksh, ksh)
        else:
            vals = stiffness(r1[k], r2[k], gap[k], alpha[k], beta[k], E, nu, _GL_X, _GL_W)
        out[(slice(None),) + k] = vals
    return tuple(out)


def shear_stiffness(a11, a12, a22, length):
    """k_s: tangential force per unit relative tangential translation, rotations held."""
    return (np.asarray(a11) + 2 * np.asarray(a12) + np.asarray(a22)) / np.asarray(length) ** 2

