"""Constitutive helpers: Trent's Eq. 3 and the moduli conversions."""
import numpy as np
import pytest

from continuum import elastic


def test_eq3_reference_case():
    # Trent (1989) Eq. 3 with E = 20 GPa, nu = 0.18, rho = 2400 kg/m^3
    c = elastic.eq3_speed(20e9, 0.18, 2400.0)
    assert round(float(c)) == 3008
    assert c == pytest.approx(3008.05, abs=0.01)


@pytest.mark.parametrize("E,nu", [(20e9, 0.18), (1e6, -0.5), (70e9, 0.33), (5e9, 0.49)])
def test_E_nu_lame_round_trip(E, nu):
    lam, mu = elastic.lame_from_E_nu(E, nu)
    E2, nu2 = elastic.E_nu_from_lame(lam, mu)
    assert E2 == pytest.approx(E, rel=1e-13)
    assert nu2 == pytest.approx(nu, rel=1e-12, abs=1e-15)
    # agrees with scikit-fem's helper
    from skfem.models.elasticity import lame_parameters
    assert np.allclose((lam, mu), lame_parameters(E, nu), rtol=1e-14)


@pytest.mark.parametrize("lam,mu,rho", [(4.77e9, 8.47e9, 2400.0), (1e9, 3e9, 2000.0), (-0.5e9, 2e9, 1500.0)])
def test_eq3_equals_sqrt_M_over_rho_for_plane_strain(lam, mu, rho):
    E, nu = elastic.E_nu_from_lame(lam, mu)
    M = elastic.p_wave_modulus(lam, mu)
    assert M == lam + 2 * mu
    assert elastic.eq3_speed(E, nu, rho) == pytest.approx(np.sqrt(M / rho), rel=1e-14)
    assert elastic.p_wave_speed(lam, mu, rho) == pytest.approx(np.sqrt(M / rho), rel=1e-15)


def test_plane_stress_pair_is_not_eq3_but_converts():
    E_ps, nu_ps, rho = 20e9, 0.18, 2400.0
    wrong = elastic.eq3_speed(E_ps, nu_ps, rho)        # 3D formula fed plane-stress moduli
    right = np.sqrt(E_ps / (1 - nu_ps ** 2) / rho)      # plane-stress P-wave speed
    assert abs(wrong / right - 1) > 0.02
    lam, mu = elastic.lame_from_plane_stress(E_ps, nu_ps)
    assert elastic.p_wave_speed(lam, mu, rho) == pytest.approx(right, rel=1e-14)
    E, nu = elastic.E_nu_from_lame(lam, mu)
    assert nu == pytest.approx(nu_ps / (1 + nu_ps), rel=1e-14)
    assert elastic.eq3_speed(E, nu, rho) == pytest.approx(right, rel=1e-14)


def test_check_moduli():
    elastic.check_moduli(1e9, 1e9)
    with pytest.raises(ValueError, match="material.mu"):
        elastic.check_moduli(1e9, 0.0)
    with pytest.raises(ValueError, match="material.lam"):
        elastic.check_moduli(-1e9, 1e9)
