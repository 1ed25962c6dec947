"""Bond stiffness: Trent's Eq. 1 and the torsion modes against independent quadrature,
and the kernel's forces against the energy it stores."""
import math

import numba
import numpy as np
import pytest
from scipy.integrate import quad

from dem import bonds, kernels as K, system
from tests.helpers import R

E, NU = 2.0e10, 0.18
G = E / (2 * (1 + NU))


def _quad_y(r1, r2, gap, alpha, beta):
    """Independent reference: adaptive quadrature in the lateral coordinate y."""
    rm = min(r1, r2)
    d = r1 + r2 + gap
    x = lambda y, r: math.sqrt(r * r - y * y)
    h = lambda y: d - x(y, r1) - x(y, r2)
    lim = (beta * rm, alpha * rm)
    opts = dict(epsabs=0, epsrel=1e-12, limit=200)
    kn = 2 * E * quad(lambda y: 1 / h(y), *lim, **opts)[0]
    kr = 2 * E * quad(lambda y: y * y / h(y), *lim, **opts)[0]
    a11 = 2 * G * quad(lambda y: x(y, r1) ** 2 / h(y), *lim, **opts)[0]
    a12 = 2 * G * quad(lambda y: x(y, r1) * x(y, r2) / h(y), *lim, **opts)[0]
    a22 = 2 * G * quad(lambda y: x(y, r2) ** 2 / h(y), *lim, **opts)[0]
    return np.array([kn, kr, a11, a12, a22])


@pytest.mark.parametrize("gap", [1e-6, 2e-5, 1e-4, 2.5e-4, 5e-4])
@pytest.mark.parametrize("alpha,beta", [(0.9, 0.045), (0.5, 0.0), (1.0, 0.2), (0.3, 0.06)])
def test_closed_form_matches_quadrature(gap, alpha, beta):
    a = 1 + gap / (2 * R)
    # Eq. 1 as printed, evaluated literally
    f = lambda w: -w + a / math.sqrt(a * a - 1) * math.acos((a * math.cos(w) - 1) / (a - math.cos(w)))
    eq1 = f(math.asin(alpha)) - f(math.asin(beta))
    assert bonds.eq1(a, alpha, beta) == pytest.approx(eq1, rel=1e-12)
    closed = np.array(bonds.closed_form(R, gap, alpha, beta, E, NU))
    ref = _quad_y(R, R, gap, alpha, beta)
    assert closed[0] == pytest.approx(E * eq1, rel=1e-9)
    np.testing.assert_allclose(closed, ref[[0, 1, 2]], rtol=1e-8)
    np.testing.assert_allclose(ref[2:], ref[2], rtol=1e-10)   # equal radii: A11 = A12 = A22
    gl = np.array(bonds.quadrature(R, R, gap, alpha, beta, E, NU, bonds._GL_X, bonds._GL_W))
    np.testing.assert_allclose(gl, ref, rtol=1e-8 if beta > 0 or gap > 1e-5 else 1e-5)


@pytest.mark.parametrize("r2", [0.5e-3, 1.5e-3, 3e-3])
def test_unequal_radii_quadrature(r2):
    gl = np.array(bonds.quadrature(R, r2, 1e-4, 0.8, 0.04, E, NU, bonds._GL_X, bonds._GL_W))
    np.testing.assert_allclose(gl, _quad_y(R, r2, 1e-4, 0.8, 0.04), rtol=1e-9)
    # the shear matrix is positive semi-definite (Cauchy-Schwarz)
    assert gl[2] * gl[4] >= gl[3] ** 2


def test_stiffness_trends():
    """Thin bonds are much stiffer; a longer crack softens every mode."""
    thin = np.array(bonds.closed_form(R, 1e-5, 0.9, 0.045, E, NU))
    thick = np.array(bonds.closed_form(R, 2e-4, 0.9, 0.045, E, NU))
    cracked = np.array(bonds.closed_form(R, 2e-4, 0.9, 0.18, E, NU))
    assert thin[0] > 4 * thick[0]          # 4.7x for a 20x thinner gap at beta/alpha = 0.05
    assert np.all(cracked < thick)


def _one_bond(r2=R, gap=1e-4, theta=(0.0, 0.0), phi=0.3):
    L = R + r2 + gap
    pos = np.array([[0.0, 0.0], [L * math.cos(phi), L * math.sin(phi)]])
    radius = np.array([R, r2])
    tb = system.make_bonds(pos, radius, 0.0, [0], [1], 0.9, 0.045, E, NU, theta=np.array(theta))
    return pos, radius, tb


def _kernel(pos, theta, tb, width=0.0):
    f = np.zeros((tb.n, 2)); m = np.zeros((tb.n, 2)); fd = np.zeros((tb.n, 2))
    md = np.zeros((tb.n, 2)); q = np.zeros((tb.n, 4)); e = np.zeros(3)
    z = np.zeros_like(pos)
    K.bond_forces(pos, theta, z, np.zeros(len(theta)), tb.i, tb.j, tb.bp, tb.active, width,
                  0.0, f, m, fd, md, q, e)
    return f, m, e


def test_kernel_definitions_of_kn_ks_kr():
    pos, radius, tb = _one_bond()
    n = (pos[1] - pos[0]) / np.linalg.norm(pos[1] - pos[0])
    t = np.array([-n[1], n[0]])
    eps = 1e-9
    # stretch along the line of centres
    f, m, _ = _kernel(pos + np.array([[0, 0], eps * n]), np.zeros(2), tb)
    assert -f[0] @ n / eps == pytest.approx(tb.kn[0], rel=1e-6)
    # tangential translation with rotations held: k_s
    f, m, _ = _kernel(pos + np.array([[0, 0], eps * t]), np.zeros(2), tb)
    assert -f[0] @ t / eps == pytest.approx(tb.ks[0], rel=1e-6)
    # rolling: opposite rotations, moment per unit relative rotation = k_r
    f, m, _ = _kernel(pos, np.array([eps, -eps]), tb)
    assert -m[0, 0] / (2 * eps) == pytest.approx(tb.kr[0], rel=1e-9)
    assert np.allclose(f, 0, atol=1e-9 * tb.kn[0] * eps)


@pytest.mark.parametrize("r2", [R, 2e-3])
def test_forces_are_the_energy_gradient(r2):
    """Finite differences of the stored energy give the kernel's forces and moments."""
    pos, radius, tb = _one_bond(r2=r2)
    rng = np.random.default_rng(1)
    pos1 = pos + 2e-6 * rng.standard_normal(pos.shape)
    th1 = 2e-3 * rng.standard_normal(2)
    f, m, e = _kernel(pos1, th1, tb)
    U = lambda p, th: _kernel(p, th, tb)[2].sum()
    h = 1e-10
    for dof in range(2):
        dp = np.zeros_like(pos1); dp[1, dof] = h
        fd = -(U(pos1 + dp, th1) - U(pos1 - dp, th1)) / (2 * h)
        assert f[0, dof] == pytest.approx(fd, rel=1e-5, abs=1e-7 * abs(f).max())
    for k in range(2):
        dth = np.zeros(2); dth[k] = 1e-8
        fd = -(U(pos1, th1 + dth) - U(pos1, th1 - dth)) / 2e-8
        assert m[0, k] == pytest.approx(fd, rel=1e-5, abs=1e-7 * abs(m).max())
    # Newton's third law and zero net moment about the origin
    d = pos1[1] - pos1[0]
    torque = m[0, 0] + m[0, 1] + d[0] * f[0, 1] - d[1] * f[0, 0]
    assert abs(torque) < 1e-9 * (abs(m).max() + np.linalg.norm(d) * abs(f).max())


def _cluster():
    # a bonded hexagonal patch of 7 discs
    s = 2 * R + 1e-4
    pts = [[0, 0]] + [[s * math.cos(k * math.pi / 3), s * math.sin(k * math.pi / 3)] for k in range(6)]
    pos = np.array(pts) + 0.01
    pairs = [(0, k) for k in range(1, 7)] + [(k, k % 6 + 1) for k in range(1, 7)]
    i, j = np.array(pairs).T
    tb = system.make_bonds(pos, np.full(7, R), 0.0, np.minimum(i, j), np.maximum(i, j), 0.9,
                           0.045, E, NU, theta=np.linspace(0, 1, 7))
    return pos, tb


@pytest.mark.parametrize("angle", [0.0, 1e-3, 0.7, math.pi / 2, math.pi, 3 * math.pi / 2,
                                   2 * math.pi + 0.3, -5.0])
def test_rigid_motion_gives_no_force(angle):
    pos, tb = _cluster()
    c, s = math.cos(angle), math.sin(angle)
    rot = np.array([[c, -s], [s, c]])
    moved = (pos - 0.003) @ rot.T + np.array([0.05, -0.02])
    theta = np.linspace(0, 1, 7) + angle
    f, m, e = _kernel(moved, theta, tb)
    scale_f = tb.kn.max() * 1e-3      # force of a 1 mm stretch
    assert np.abs(f).max() < 1e-9 * scale_f
    assert np.abs(m).max() < 1e-9 * scale_f * R
    assert e.sum() < 1e-18 * tb.kn.max() * 1e-6


@pytest.mark.parametrize("threads", [1, 2])
def test_a_bonded_packing_at_rest_stays_at_rest_to_the_bit(threads):
    """Bonds are stress-free where they were made: a disordered, polydisperse, periodic
    packing with no drive keeps every velocity 0.0 and every position unchanged, step after
    step. (Before the length and the turn were measured by the kernels' own formulas, 12 % of
    a paper network's bonds felt a 1-ulp stretch or a 4e-16 rad turn at rest.)"""
    from dem import assembly, simulate
    from tests.helpers import free_config
    rng = np.random.default_rng(7)
    a = assembly.hex_lattice(8, 12, R, 1e-4)
    radius = R * rng.uniform(0.9, 1.0, a.radius.size)       # gaps 1e-4 .. 3e-4 m
    pos = a.pos + rng.uniform(-2e-5, 2e-5, a.pos.shape)
    cfg = free_config([], threads=threads, t_end=1e-4)
    cfg["bonds"] = {"cutoff_gap": 4e-4}
    model, state = simulate.build(cfg, assembly.Assembly(pos, radius, a.width))
    model.parallel_min = 0               # the parallel kernels whenever threads > 1
    assert model.bonds.n > 2 * pos.shape[0]               # bonds across the periodic side too
    pos0 = state.pos.copy()
    v, w, _ = simulate.advance(model, state, 200)
    assert np.all(v == 0.0) and np.all(w == 0.0)
    assert np.array_equal(state.pos, pos0) and np.all(state.theta == 0.0)
    assert model.parallel_used == (threads > 1 and numba.config.NUMBA_NUM_THREADS > 1)


@pytest.mark.roundoff
def test_periodic_bond_identical_to_interior():
    W = 0.02
    L = 2 * R + 1e-4
    inside = np.array([[0.005, 0.001], [0.005 + L, 0.001]])
    across = np.array([[W - L / 2, 0.001], [L / 2, 0.001]])
    tb_in = system.make_bonds(inside, np.full(2, R), W, [0], [1], 0.9, 0.045, E, NU)
    tb_ac = system.make_bonds(across, np.full(2, R), W, [0], [1], 0.9, 0.045, E, NU)
    np.testing.assert_allclose(tb_in.bp[:, K.KN], tb_ac.bp[:, K.KN], rtol=1e-12)  # round-off in the gap
    du = np.array([[1e-6, -2e-6], [-3e-6, 4e-6]])
    th = np.array([1e-3, -2e-3])
    f1, m1, e1 = _kernel(inside + du, th, tb_in, W)
    f2, m2, e2 = _kernel((across + du) % [W, 1e9], th, tb_ac, W)
    np.testing.assert_allclose(f1, f2, rtol=1e-9)
    np.testing.assert_allclose(m1, m2, rtol=1e-9)
    np.testing.assert_allclose(e1, e2, rtol=1e-9)


def test_linear_stiffness_matches_kernel():
    """The assembled tangent matrix (used for dt and homogenisation) equals the kernel's
    response to small displacements."""
    pos, tb = _cluster()
    Kmat = system.linear_stiffness(pos, 0.0, tb).toarray()
    rng = np.random.default_rng(3)
    u = 1e-9 * rng.standard_normal(21)
    disp = u.reshape(7, 3)
    f, m, _ = _kernel(pos + disp[:, :2], np.linspace(0, 1, 7) + disp[:, 2], tb)
    F = np.zeros((7, 2)); M = np.zeros(7)
    ptr, bond, role = system.adjacency(7, tb.i, tb.j)
    K.gather(ptr, bond, role, f, m, F, M)
    resid = np.column_stack([F, M]).ravel()
    np.testing.assert_allclose(-Kmat @ u, resid, rtol=1e-4, atol=1e-6 * np.abs(resid).max())
    # rigid modes are in the null space
    for mode in ([1, 0, 0], [0, 1, 0]):
        r = np.tile(mode, 7).astype(float)
        assert np.abs(Kmat @ r).max() < 1e-9 * np.abs(Kmat).max()
