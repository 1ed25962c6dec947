"""Discretisation: forms, lumped mass, constraints, stability limit, driven edge."""
import numpy as np
import pytest
from scipy.integrate import quad

from continuum import elastic, forms, mesh, solver
from continuum.drive import displacement
from common.errors import ConfigError
from common.history import pulse, table

LAM, MU = elastic.lame_from_E_nu(20e9, 0.18)
RHO = 2400.0


def test_stiffness_matches_skfem_linear_elasticity_and_mass_is_total():
    from skfem import asm
    from skfem.models.elasticity import linear_elasticity
    msh = mesh.column(6e-3, 4e-3, 1e-3)
    b = forms.vector_basis(msh)
    K, m = forms.assemble(b, LAM, MU, RHO)
    K2 = asm(linear_elasticity(LAM, MU), b)
    assert abs(K - K2).max() <= 1e-12 * abs(K).max()
    assert np.allclose(m[0::2], m[1::2])               # same mass in x and y
    assert m.sum() / 2 == pytest.approx(RHO * 6e-3 * 4e-3, rel=1e-13)
    # rigid translations carry no strain energy; a uniform stretch has M eps^2 / 2 W L
    ux = np.zeros(b.N); ux[b.nodal_dofs[0]] = 1.0
    assert np.abs(K @ ux).max() < 1e-6 * abs(K).max()
    uy = np.zeros(b.N); uy[b.nodal_dofs[1]] = 1e-3 * msh.p[1]
    M = elastic.p_wave_modulus(LAM, MU)
    assert 0.5 * uy @ K @ uy == pytest.approx(0.5 * M * 1e-6 * 6e-3 * 4e-3, rel=1e-12)


def test_mesh_size_validation():
    msh = mesh.column(35e-3, 32e-3)
    assert mesh.spacing(msh) == pytest.approx((0.5e-3, 0.5e-3), rel=1e-12)
    assert msh.p.shape[1] == 71 * 65
    for bad in (0.0, -1e-3, 36e-3, float("nan"), "0.5e-3"):
        with pytest.raises(ConfigError, match=r"^mesh\.h = "):
            mesh.column(35e-3, 32e-3, bad)
    hx, hy = mesh.spacing(mesh.column(35e-3, 32e-3, 0.3e-3))
    assert hx <= 0.3e-3 and hy <= 0.3e-3


def test_constrained_dofs():
    msh = mesh.column(4e-3, 3e-3, 1e-3)
    p = solver.problem(msh, LAM, MU, RHO, "rollers")
    x, y = msh.p
    nd = p.nodal_dofs
    bottom = np.flatnonzero(y == 0)
    assert set(p.driven) == set(nd[:, bottom].ravel())
    sides = np.flatnonzero(((x == 0) | (x == 4e-3)) & (y > 0))
    assert set(p.fixed) == set(nd[0, sides])
    assert p.free.sum() == p.m.size - p.driven.size - p.fixed.size
    q = solver.problem(msh, LAM, MU, RHO, "periodic")
    assert q.m.size == 2 * 4 * 4 and q.fixed.size == 0
    assert q.m.sum() == pytest.approx(p.m.sum(), rel=1e-14)
    with pytest.raises(ConfigError, match="boundary.lateral"):
        solver.problem(msh, LAM, MU, RHO, "walls")


def test_critical_dt_eigsh_matches_dense_and_gershgorin_is_safe():
    msh = mesh.column(10e-3, 10e-3, 0.5e-3)
    p = solver.problem(msh, LAM, MU, RHO)
    f = np.flatnonzero(p.free)
    assert f.size > 600                                   # exercises the Lanczos branch
    s = 1 / np.sqrt(p.m[f])
    dense = np.linalg.eigvalsh((p.K[f][:, f].toarray() * s[:, None]) * s[None, :])[-1]
    assert solver.omega_max_squared(p) == pytest.approx(dense, rel=1e-9)
    assert solver.critical_dt(p, "gershgorin") <= solver.critical_dt(p)
    # and it is below the 1D limit h / c (the 2D mesh has stiffer modes)
    assert solver.critical_dt(p) < 0.5e-3 / elastic.p_wave_speed(LAM, MU, RHO)


def _blows_up(prob, dt, dt_crit, n=300):
    init, step = solver.central_difference(prob, pulse(duration=2e-7), dt, dt_crit=max(dt, dt_crit))
    st = init()
    peak = 0.0
    for _ in range(n):
        st, obs = step(st)
        peak = max(peak, np.abs(obs.u).max())
    return peak


def test_dt_crit_is_the_actual_stability_limit():
    msh = mesh.column(3e-3, 4e-3, 0.5e-3)
    p = solver.problem(msh, LAM, MU, RHO)
    dc = solver.critical_dt(p)
    stable = _blows_up(p, 0.995 * dc, dc)
    unstable = _blows_up(p, 1.02 * dc, dc)
    assert stable < 1e-5                 # displacements of ~ v0 * duration = 2e-6 m
    assert not unstable < 1e3 * stable   # exponential growth (or overflow to nan/inf)


def test_dt_above_limit_is_refused_with_named_error():
    msh = mesh.column(3e-3, 4e-3, 0.5e-3)
    p = solver.problem(msh, LAM, MU, RHO)
    dc = solver.critical_dt(p)
    with pytest.raises(ValueError) as exc:
        solver.central_difference(p, pulse(), 1.01 * dc)
    assert isinstance(exc.value, ConfigError)
    msg = str(exc.value)
    assert msg.startswith("dt = ") and repr(1.01 * dc) in msg and f"{dc:.6g}" in msg
    for bad in (0.0, -1e-9, float("nan")):
        with pytest.raises(ConfigError, match="^dt = "):
            solver.central_difference(p, pulse(), bad)
    solver.central_difference(p, pulse(), dc)              # the limit itself is allowed


def test_rollers_refuse_horizontal_drive():
    p = solver.problem(mesh.column(3e-3, 4e-3, 1e-3), LAM, MU, RHO)
    with pytest.raises(ConfigError, match="drive.velocity"):
        solver.central_difference(p, pulse(velocity=(1.0, 0.0)), 1e-9)


@pytest.mark.parametrize("hist", [
    pulse(),
    pulse(shape="half_sine"),
    table([1e-6, 2e-6, 2e-6, 5e-6], [[0, 1, 0], [1, -2, 0], [3, 4, 0], [0, 0, 0]]),
])
def test_imposed_displacement_is_exact_integral(hist):
    for T in (0.0, 0.3e-6, 1.5e-6, 2e-6, 4.2e-6, 10e-6, 12e-6):
        G = displacement(hist, T)
        brk = [float(x) for x in hist.t if 0 < x < T]
        ex = [quad(lambda s: hist(s)[c], 0, T, points=brk or None, limit=200, epsabs=1e-16)[0]
              if T > 0 else 0.0 for c in (0, 1)]
        assert np.allclose(G, ex, rtol=1e-10, atol=1e-18)


def test_driven_nodes_follow_prescribed_history():
    msh = mesh.column(2e-3, 4e-3, 0.5e-3)
    p = solver.problem(msh, LAM, MU, RHO)
    hist = pulse(duration=1e-6)
    dt = 0.9 * solver.critical_dt(p)
    init, step = solver.central_difference(p, hist, dt)
    st = init()
    dy = p.driven[p.driven_comp == 1]
    for n in range(40):
        prev = st
        st, obs = step(st)
        assert np.all(obs.u[dy] == displacement(hist, n * dt)[1])
        # step-mean velocity = (G(t_{n+1}) - G(t_n)) / dt; equals g(t_{n+1/2}) off the jump
        G0, G1 = displacement(hist, n * dt)[1], displacement(hist, (n + 1) * dt)[1]
        assert np.allclose(st.v[dy], (G1 - G0) / dt, rtol=1e-12)
        if (n + 1) * dt < 1e-6:
            assert np.allclose(st.v[dy], -10.0, rtol=1e-12)
        assert np.all(st.v[p.fixed] == 0) and np.all(prev.u[p.fixed] == 0)
    assert np.allclose(st.u[dy], -10.0 * 1e-6, rtol=1e-12)    # total imposed displacement exact
