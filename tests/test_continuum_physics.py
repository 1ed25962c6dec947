"""Physics of the continuum twin: wave speed, dispersion convergence, energy balance."""
import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from continuum import verify
from continuum.run import run, setup, simulate, to_dataset
from common.exact import dalembert_fixed_free

MATERIAL = {"rho": 2400.0, "E": 20e9, "nu": 0.18}     # Eq. 3 speed 3008 m/s


def test_dalembert_reference_satisfies_boundary_conditions():
    g = lambda t: np.where(t < 3e-6, np.sin(np.pi * t / 3e-6), 0.0)
    L, c = 0.01, 2000.0
    t = np.linspace(0, 60e-6, 3001)
    assert np.allclose(dalembert_fixed_free(t, 0.0, c, L, g)[:, 0], g(t), atol=1e-12)  # base
    # free top: velocity doubles on arrival, and the incident pulse arrives at L / c
    top = dalembert_fixed_free(t, L, c, L, g)[:, 0]
    assert top.max() == pytest.approx(2.0, rel=1e-3)
    assert t[np.argmax(top)] == pytest.approx(L / c + 1.5e-6, abs=2e-8)
    # once the base is at rest the column vibrates freely with period 4 L / c
    late = t[t > 3e-6]
    a = dalembert_fixed_free(late, 0.4 * L, c, L, g)[:, 0]
    b = dalembert_fixed_free(late + 4 * L / c, 0.4 * L, c, L, g)[:, 0]
    assert np.allclose(a, b, atol=1e-12) and np.abs(a).max() > 0.5


@pytest.fixture(scope="module")
def half_sine_column():
    """Default geometry and mesh (W = 35 mm, L = 32 mm, h = 0.5 mm, rollers)."""
    cfg = {"material": MATERIAL, "drive": {"shape": "half_sine", "duration": 10e-6},
           "time": {"t_end": 60e-6}}
    s = setup(cfg)
    return s, to_dataset(s, simulate(s))


def _exact_regions(s, t, c, regions=slice(None)):
    """d'Alembert velocity averaged with the FEM's own region weights."""
    L = s.cfg["geometry"]["L"]
    w = s.weights[regions]
    nodes = np.unique(w.nonzero()[1])
    ys, idx = np.unique(s.mesh.p[1][nodes], return_inverse=True)
    V = dalembert_fixed_free(t, ys, c, L, lambda tt: s.history(tt)[..., 1])
    return (w[:, nodes] @ V[:, idx].T).T


def test_wave_speed_matches_eq3_on_default_mesh(half_sine_column):
    s, ds = half_sine_column
    c3 = ds.attrs["numerics.c_eq3"]
    assert c3 == pytest.approx(3008.05, abs=0.01)
    t = ds["time"].values
    v = ds["vy"].values
    top = v[:, -1]
    misfit = lambda c: np.sum((top - _exact_regions(s, t, c, [-1])[:, 0]) ** 2)
    c_fit = minimize_scalar(misfit, bounds=(0.9 * c3, 1.1 * c3), method="bounded",
                            options={"xatol": 0.05}).x
    assert abs(c_fit / c3 - 1) < 0.01
    # and the whole record (incident, doubled at the free top, reflected with sign
    # -1 at the driven base) matches the exact fixed-free solution at c = Eq. 3
    ex = _exact_regions(s, t, c3)
    rel = np.linalg.norm(v - ex, axis=0) / np.linalg.norm(ex, axis=0)
    assert np.all(rel < 0.02), rel
    # free-surface doubling: the top band peaks near 2 x 10 m/s, as the exact solution
    assert ex[:, -1].min() < -19.0
    assert top.min() == pytest.approx(ex[:, -1].min(), rel=0.01)


def test_rollers_equal_periodic_for_the_plane_wave():
    base = {"material": MATERIAL, "geometry": {"W": 6e-3}, "time": {"t_end": 80e-6}}
    per = run(dict(base, boundary={"lateral": "periodic"}))
    rol = run(dict(base, boundary={"lateral": "rollers"}))
    peak = np.abs(per["vy"]).max()
    # periodic: exactly plane (no horizontal motion beyond round-off)
    assert np.abs(per["vx"]).max() < 1e-9 * peak
    # rollers: the same wave up to the corner-mass effect of the row-sum lumping
    assert np.abs(rol["vy"] - per["vy"]).max() < 2e-3 * peak
    assert per.attrs["numerics.dt"] == pytest.approx(rol.attrs["numerics.dt"], rel=1e-2)


def test_dispersion_error_is_second_order_in_h():
    h, err, d = verify.convergence_study(return_details=True)
    assert np.all(np.diff(h) < 0) and np.all(err < 0)      # lumped mass + CD: waves lag
    order = verify.observed_order(h, err)
    assert np.all((order > 1.6) & (order < 2.5)), order
    # the measured error is the one of the discrete dispersion relation
    # sin(w dt / 2) = r sin(k h / 2), to 1 % of the error itself
    pred = d["c_predicted"] / d["c"] - 1
    assert np.allclose(err, pred, rtol=0.01, atol=0)
    assert abs(err[-1]) < 1e-4                              # h = 0.125 mm: 3e-5 at 125 kHz


@pytest.fixture(scope="module")
def default_square_run():
    """The default case: W = 35 mm, L = 32 mm, h = 0.5 mm, 10 m/s for 10 us, 200 us."""
    return run({"material": MATERIAL, "snapshots": {"times": [5e-6, 20e-6]}})


def test_energy_balance_exact_to_round_off(default_square_run):
    ds = default_square_run
    ke, se, wk = (ds[k].values
                  for k in ("energy_kinetic_translational", "energy_strain", "energy_work_boundary"))
    bal = np.abs(ke + se - wk).max() / np.abs(wk).max()
    # KE + U - W = 0 is an algebraic identity of the scheme (see continuum.solver);
    # only round-off remains: ~1e-13 for ~1900 steps. The un-regrouped trapezoid
    # would leave an O(dt) end term of ~5e-3 here.
    assert bal < 1e-10, bal
    assert np.allclose(ds["energy_total"].values, ke + se - wk)
    # after the pulse the base is held fixed: no more work, energy constant
    after = ds["time"].values > 12e-6
    assert np.ptp(wk[after]) < 1e-10 * wk.max()
    assert np.all(ke >= -1e-9 * wk.max()) and np.all(se >= 0)


def test_work_input_matches_impedance_and_converges():
    # before the reflection returns (2 L / c) the base sees the impedance rho c:
    # W = rho c v0^2 * width * duration, approached at first order for a square pulse
    errs = []
    for h in (0.5e-3, 0.25e-3):
        ds = run({"material": MATERIAL, "geometry": {"W": 1e-3}, "mesh": {"h": h},
                  "boundary": {"lateral": "periodic"}, "time": {"t_end": 15e-6}})
        c = ds.attrs["numerics.c_p"]
        w0 = MATERIAL["rho"] * c * 10.0 ** 2 * 1e-3 * 10e-6
        errs.append(ds["energy_work_boundary"].values[-1] / w0 - 1)
    assert abs(errs[0]) < 0.015
    assert 1.7 < errs[0] / errs[1] < 2.3


def test_periodic_sides_carry_a_shear_wave_at_sqrt_mu_over_rho():
    cfg = {"material": MATERIAL, "geometry": {"W": 2e-3}, "boundary": {"lateral": "periodic"},
           "drive": {"shape": "half_sine", "velocity": [1.0, 0.0], "duration": 10e-6},
           "time": {"t_end": 60e-6}}
    s = setup(cfg)
    ds = to_dataset(s, simulate(s))
    cs = ds.attrs["numerics.c_s"]
    assert cs == pytest.approx(np.sqrt(8474576271.186441 / 2400.0), rel=1e-12)
    L = s.cfg["geometry"]["L"]
    nodes = np.unique(s.weights[[-1]].nonzero()[1])
    ys, idx = np.unique(s.mesh.p[1][nodes], return_inverse=True)
    t = ds["time"].values
    V = dalembert_fixed_free(t, ys, cs, L, lambda tt: s.history(tt)[..., 0])
    ex = (s.weights[[-1]][:, nodes] @ V[:, idx].T).T[:, 0]
    top = ds["vx"].values[:, -1]
    assert np.linalg.norm(top - ex) / np.linalg.norm(ex) < 0.02
    assert np.abs(ds["vy"]).max() < 1e-9 * np.abs(top).max()
