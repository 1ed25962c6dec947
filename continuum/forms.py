"""Weak forms of plane-strain elastodynamics and their assembly on P1 vector elements.

Navier's equations ``rho u_tt = div sigma``, ``sigma = lam tr(eps) I + 2 mu eps``,
``eps = sym grad u`` give, after multiplying by a test field v and integrating by
parts over the column (boundary terms vanish on the traction-free top and are
the reactions on the constrained edges),

    m(u_tt, v) + a(u, v) = 0,
    m(u, v) = int rho u . v dx,
    a(u, v) = int lam div u div v + 2 mu eps(u) : eps(v) dx.

Matrices are per unit thickness out of plane (K in N/m^2 = Pa, M in kg/m).
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from skfem import Basis, BilinearForm, ElementTriP1, ElementVector, asm
from skfem.helpers import ddot, dot, sym_grad, trace


def stiffness(lam: float, mu: float) -> BilinearForm:
    """a(u, v) = lam div u div v + 2 mu eps(u):eps(v)   (lam, mu in Pa)."""

    @BilinearForm
    def a(u, v, w):
        eu, ev = sym_grad(u), sym_grad(v)
        return lam * trace(eu) * trace(ev) + 2.0 * mu * ddot(eu, ev)

    return a


def mass(rho: float) -> BilinearForm:
    """m(u, v) = rho u . v   (rho in kg/m^3)."""

    @BilinearForm
    def m(u, v, w):
        return rho * dot(u, v)

    return m


def vector_basis(mesh) -> Basis:
    """P1 vector basis; DOFs 2i, 2i+1 are u_x, u_y of node i (``basis.nodal_dofs``)."""
    return Basis(mesh, ElementVector(ElementTriP1()))


def lump(M: sp.spmatrix) -> np.ndarray:
    """Row-sum lumped mass (kg/m per DOF).

    For P1 triangles the row sums are positive (rho |T| / 3 per vertex and
    component), exact for the total mass, and equal to the nodal quadrature
    (vertex rule) mass; see Hughes (2000), Sect. 7.3.
    """
    m = np.asarray(M.sum(axis=1)).ravel()
    if np.any(m <= 0):
        raise ValueError("lumped mass has non-positive entries")
    return m


def assemble(basis: Basis, lam: float, mu: float, rho: float):
    """(K as CSR, lumped mass vector) on ``basis``."""
    K = asm(stiffness(lam, mu), basis).tocsr()
    K.sum_duplicates()
    K.sort_indices()
    m = lump(asm(mass(rho), basis))
    return K, m
