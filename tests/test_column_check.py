"""Static column check (study.paper.column_check) against closed forms that do not use the project's
element matrices: the fixed-free chain and the triangular-lattice column (a chain of rows)."""
import math

import numpy as np
import pytest
import scipy.sparse as sp

from dem import assembly, system
from study.paper import column_check as cc

R, GAP = 1e-3, 1e-4
A = 2 * R + GAP                  # lattice spacing
S = A * math.sqrt(3) / 2         # row spacing
E, NU, RHO = 1.0e10, 0.18, 2400.0


def _chain_K(n, k):
    """Stiffness of nodes 0..n joined by springs k (1 dof each)."""
    main = np.r_[k, np.full(n - 1, 2 * k), k]
    return sp.diags([main, np.full(n, -k), np.full(n, -k)], [0, 1, -1]).tocsc()


def test_chain_compliance_speed_is_the_closed_form_and_tends_to_the_spring_speed():
    k, m, a = 3.0e6, 2.0e-3, 1.5e-3
    for n in (5, 40, 400):
        free = np.r_[False, np.ones(n, bool)]
        c, comp, mass = cc.compliance_speed(_chain_K(n, k), np.full(n + 1, m), np.ones(n + 1), free, n * a)
        assert comp == pytest.approx(m * m / k * n * (n + 1) * (2 * n + 1) / 6, rel=1e-10)
        assert mass == pytest.approx(n * m)
        assert c == pytest.approx(cc.chain_speed(n, k, m, a), rel=1e-10)
    c0 = a * math.sqrt(k / m)
    err = [abs(cc.chain_speed(n, k, m, a, length=(n + 0.75) * a) / c0 - 1) for n in (50, 100, 200)]
    assert err[0] < 1e-4 and 3.5 < err[0] / err[1] < 4.5      # second order with L = (n + 3/4) a


def _lattice_column(nx, ny, modulus=E, rho=RHO, jitter=0.0, seed=0):
    asm = assembly.hex_lattice(nx, ny, R, GAP)
    pos = np.array(asm.pos)
    if jitter:
        pos = pos + jitter * np.random.default_rng(seed).uniform(-1, 1, pos.shape)
        asm = assembly.Assembly(pos, np.array(asm.radius), asm.width)
    bonds = {"cutoff_gap": 2 * GAP + 2 * jitter, "alpha": 0.4, "intact_fraction": 1.0,
             "modulus": modulus, "poisson": NU}
    tb = cc.column_bonds(asm, bonds)
    rad = np.array(asm.radius)
    mass = rho * math.pi * rad ** 2
    base = np.zeros(asm.n, bool)
    base[:nx] = True                       # row 0
    return asm, tb, mass, base


def test_lattice_column_is_a_chain_of_rows_and_meets_the_exact_lattice_speed():
    """Under a vertical body force the rows of the triangular lattice translate rigidly (the
    +-60 degree bonds' lateral forces and moments cancel), so the column is a chain of ny - 1
    free rows with per-disc row stiffness 2 (3/4 k_n + 1/4 k_s) and spacing a sqrt(3)/2: the
    check must equal that chain's closed form to round-off, and tend to the exact lattice
    speed sqrt(C22 / rho), C22 = sqrt(3)/4 (3 k_n + k_s), rho = m / (sqrt(3)/2 a^2), as 1/L."""
    errs = []
    for ny in (17, 33, 65):
        asm, tb, mass, base = _lattice_column(4, ny)
        res = cc.column_speed(np.array(asm.pos), np.array(asm.radius), asm.width, tb, mass,
                              0.5 * mass * R ** 2, base)
        kn, ks = tb.kn[0], tb.ks[0]
        k_row = 2 * (0.75 * kn + 0.25 * ks)
        assert res["length"] == pytest.approx((ny - 1) * S + R, rel=1e-12)
        assert res["speed"] == pytest.approx(cc.chain_speed(ny - 1, k_row, mass[0], S, res["length"]),
                                             rel=1e-9)
        C22 = math.sqrt(3) / 4 * (3 * kn + ks)
        c_exact = math.sqrt(C22 / (mass[0] / (math.sqrt(3) / 2 * A ** 2)))
        errs.append(res["speed"] / c_exact - 1)
    assert abs(errs[-1]) < 4e-3
    assert abs(2 * errs[2] - errs[1]) < 2e-4             # Richardson: the 1/L limit is the exact speed
    assert 1.8 < errs[0] / errs[1] < 2.2 and 1.8 < errs[1] / errs[2] < 2.2     # first order in S / L


def test_rigid_translation_gives_zero_force_and_speed_scales_as_sqrt_E_over_rho():
    asm, tb, mass, base = _lattice_column(5, 12, jitter=2e-5, seed=3)
    pos, rad = np.array(asm.pos), np.array(asm.radius)
    K = system.linear_stiffness(pos, asm.width, tb)
    for comp in (0, 1):
        r = np.zeros(3 * asm.n)
        r[comp::3] = 1.0
        assert np.abs(K @ r).max() <= 1e-9 * abs(K).max()
    c1 = cc.column_speed(pos, rad, asm.width, tb, mass, 0.5 * mass * R ** 2, base)["speed"]
    _, tb4, _, _ = _lattice_column(5, 12, modulus=4 * E, jitter=2e-5, seed=3)
    c4 = cc.column_speed(pos, rad, asm.width, tb4, mass, 0.5 * mass * R ** 2, base)["speed"]
    c_rho = cc.column_speed(pos, rad, asm.width, tb, 9 * mass, 4.5 * mass * R ** 2, base)["speed"]
    assert c4 == pytest.approx(2 * c1, rel=1e-9)
    assert c_rho == pytest.approx(c1 / 3, rel=1e-9)


def test_a_detached_disc_carries_nothing_and_does_not_change_the_speed():
    asm, tb, mass, base = _lattice_column(4, 10)
    pos, rad = np.array(asm.pos), np.array(asm.radius)
    ref = cc.column_speed(pos, rad, asm.width, tb, mass, 0.5 * mass * R ** 2, base)
    # a small disc in a hole of the lattice, mid-way between rows: no bond reaches it
    pos2 = np.vstack([pos, [pos[-1, 0] + 0.5 * A, pos[:, 1].max() - 1.5 * S]])
    rad2 = np.r_[rad, 0.2 * R]
    mass2 = np.r_[mass, RHO * math.pi * (0.2 * R) ** 2]
    tb2 = system.BondTable(tb.i, tb.j, tb.bp, tb.active)
    res = cc.column_speed(pos2, rad2, asm.width, tb2, mass2, 0.5 * mass2 * rad2 ** 2, np.r_[base, False])
    assert res["n_load"] == ref["n_load"]
    assert res["speed"] == pytest.approx(ref["speed"], rel=1e-12)


def test_bonded_to_base_follows_paths():
    base = np.array([True, False, False, False, False])
    mask = cc.bonded_to_base(5, [0, 1, 3], [1, 2, 4], base)
    assert mask.tolist() == [True, True, True, False, False]


def test_column_records_of_a_paper_size_column_are_reproducible():
    """A 32 mm x 1 W deposit under the paper's bonds: same seed, same speed; Fig. 8 (20 GPa) is
    Fig. 10 (10 GPa, same R/4 network) x sqrt(2) exactly; at equal E the R/2 network (Fig. 11,
    more bonds) is stiffer; the length is the column's own acoustic length."""
    from study.paper import material as mt
    bonds = mt.figure_bonds([8, 10, 11], 0.414)
    a = cc.column_records(bonds, 18600.0, 0.032, 1, [1000], log=lambda *_: None)
    b = cc.column_records(bonds, 18600.0, 0.032, 1, [1000], log=lambda *_: None)
    assert a[0]["figures"]["8"]["speed"] == b[0]["figures"]["8"]["speed"]
    f = a[0]["figures"]
    assert f["8"]["speed"] == pytest.approx(math.sqrt(2) * f["10"]["speed"], rel=1e-9)
    assert f["11"]["speed"] > f["10"]["speed"] > 0
    assert 0.025 < a[0]["figures"]["8"]["length"] < 0.034
