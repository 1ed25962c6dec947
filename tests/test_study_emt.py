"""Effective-medium context (study/paper/emt.py): the affine bound, the constraint count behind the
rigidity threshold, and the threshold-law fit."""
import math

import numpy as np
import pytest

from dem import bloch
from study.paper import emt

R, GAP, E, NU = 1e-3, 1e-4, 2.0e10, 0.18


def _lattice():
    cell = bloch.lattice_cell(6, 6, R, GAP)
    return cell, bloch.cell_bonds(cell, 1.5 * GAP, 0.9, 0.95, E, NU)


def test_hex_lattice_is_affine_relaxed_equals_the_voigt_bound():
    """One disc per primitive cell, each a centre of inversion: the homogeneous strain leaves
    every disc in equilibrium, so relaxing changes nothing; both equal the exact lattice moduli
    lambda = sqrt(3)/4 (k_n - k_s), mu = sqrt(3)/4 (k_n + k_s)."""
    cell, bonds = _lattice()
    C = bloch.periodic_moduli(cell, bonds)
    Ca = bloch.periodic_moduli(cell, bonds, relax=False)
    np.testing.assert_allclose(C, Ca, rtol=1e-9, atol=1e-9 * Ca[0, 0])
    kn, ks = bonds.table.kn[0], bonds.table.ks[0]
    lam, mu = math.sqrt(3) / 4 * (kn - ks), math.sqrt(3) / 4 * (kn + ks)
    np.testing.assert_allclose(Ca, [[lam + 2 * mu, lam, 0], [lam, lam + 2 * mu, 0], [0, 0, mu]],
                               rtol=1e-8, atol=1e-9 * Ca[0, 0])
    rec = emt.case(cell, 1.5 * GAP, 0.9, 0.95, E, NU, 2400.0)
    assert rec["z"] == pytest.approx(6.0) and rec["z_mech"] == pytest.approx(6.0)
    assert rec["ratio_C22"] == pytest.approx(1.0, rel=1e-9)
    assert rec["ratio_G"] == pytest.approx(1.0, rel=1e-9)


@pytest.fixture(scope="module")
def deposit():
    cell, _ = bloch.deposit_cell(height=16e-3, width=24e-3, seed=3)
    return cell


def test_relaxed_moduli_lie_below_the_affine_bound_on_a_disordered_cell(deposit):
    """Relaxation minimises the energy over the fluctuations, so C_affine - C_relaxed is
    positive semi-definite; on a random packing it is clearly non-zero (non-affine)."""
    b = bloch.cell_bonds(deposit, R / 2, 0.5, 0.95, E, NU)
    keep, wx, wy = bloch.backbone(deposit, b)
    assert wx and wy
    C = bloch.periodic_moduli(*bloch.subcell(deposit, b, keep))
    Ca = bloch.periodic_moduli(deposit, b, relax=False)
    w = np.linalg.eigvalsh(0.5 * ((Ca - C) + (Ca - C).T))
    assert w.min() >= -1e-9 * Ca[0, 0]
    assert C[1, 1] < 0.9 * Ca[1, 1]


def test_each_bond_removes_three_degrees_of_freedom(deposit):
    """The Maxwell count behind z_c = 2: the 6 x 6 stiffness of every bond has rank 3 (stretch,
    shear, roll), its null space the pair's rigid motions."""
    b = bloch.cell_bonds(deposit, R / 4, 0.5, 0.95, E, NU)
    Ke = bloch._element_matrices(deposit, b)[0]
    for K in Ke[:40]:
        w = np.linalg.eigvalsh(0.5 * (K + K.T))
        assert np.count_nonzero(w > 1e-10 * w.max()) == 3


def test_threshold_fit_recovers_a_synthetic_law():
    zc, s = 2.3, 1.7
    z = np.array([2.8, 3.1, 3.5, 3.8, 4.2])
    zc_f, s_f, r2 = emt.fit_threshold(z, s * (z - zc))
    assert zc_f == pytest.approx(zc, rel=1e-12) and s_f == pytest.approx(s, rel=1e-12) and r2 == pytest.approx(1)
    # points below the threshold (m <= 0, or NaN: not rigid) do not enter the fit
    zc_f, s_f, _ = emt.fit_threshold(np.r_[z, 1.5, 1.9], np.r_[s * (z - zc), 0.0, np.nan])
    assert zc_f == pytest.approx(zc, rel=1e-12)


def test_bootstrap_interval_covers_the_truth_and_shrinks_with_more_seeds():
    zc, s = 2.3, 1.7
    rng = np.random.default_rng(1)

    def groups(n):
        out = []
        for _ in range(n):
            z = np.array([2.8, 3.1, 3.5, 3.8, 4.2]) + rng.normal(0, 0.03, 5)
            out.append((z, s * (z - zc) + rng.normal(0, 0.05, 5)))
        return out

    few, many = emt.bootstrap_fit(groups(5), n_boot=500), emt.bootstrap_fit(groups(40), n_boot=500)
    for f in (few, many):
        assert f["z_c_ci_low"] < zc < f["z_c_ci_high"]
        assert f["slope_ci_low"] < s < f["slope_ci_high"]
    assert (many["z_c_ci_high"] - many["z_c_ci_low"]) < 0.6 * (few["z_c_ci_high"] - few["z_c_ci_low"])


def test_a_network_that_does_not_wrap_gets_no_relaxed_modulus(deposit):
    rec = emt.case(deposit, R / 16, 0.5, 0.95, E, NU, 2400.0)
    assert not rec["wraps"]
    assert math.isnan(rec["C22"]) and math.isnan(rec["c_P"]) and math.isnan(rec["ratio_C22"])
    assert rec["C22_affine"] > 0          # the bound exists for any bond set


def test_summary_and_markdown(deposit):
    rows = emt.cases({3: deposit, 4: deposit}, 0.5, 2400.0, E, NU, R, cutoffs_r=(0.25, 0.5),
                     intact=(1.0,), log=lambda m: None)
    summ = emt.summary(rows, E)
    assert [r["cutoff_R"] for r in summ] == [0.25, 0.5]
    assert summ[1]["z"] > summ[0]["z"]
    effect = emt.bond_count_effect(rows)
    assert effect["relaxed"] > effect["affine"] > 1.0
    text = emt.markdown(summ, emt.fits(rows, E), effect, {"seeds": [3, 4], "figure": 11, "modulus": E,
                                                          "poisson": NU, "alpha": 0.5, "density": 2400.0,
                                                          "route": "two_parameter"})
    assert "z_c" in text and "e+" not in text


def test_markdown_says_so_when_no_network_wraps(deposit):
    rows = emt.cases({3: deposit}, 0.5, 2400.0, E, NU, R, cutoffs_r=(0.02, 0.04), intact=(1.0,),
                     log=lambda m: None)
    effect = emt.bond_count_effect(rows, a=0.02, b=0.04)
    text = emt.markdown(emt.summary(rows, E), emt.fits(rows, E), effect,
                        {"seeds": [3], "figure": 11, "modulus": E, "poisson": NU, "alpha": 0.5,
                         "density": 2400.0, "route": "r"})
    assert "No relaxed C22" in text and "grows by" not in text


def test_effective_medium_figure_draws_moduli_ratio_and_speed(deposit):
    from study.pipeline.figures import effective_medium
    rows = emt.cases({3: deposit, 4: deposit}, 0.5, 2400.0, E, NU, R, cutoffs_r=(0.25, 0.5, 0.75),
                     intact=(1.0,), log=lambda m: None)
    fig = effective_medium(rows, emt.fits(rows, E), E)
    assert len(fig.axes) == 3
    speeds = [l for l in fig.axes[2].get_lines() if l.get_label().startswith("relaxed")]
    np.testing.assert_allclose(sorted(speeds[0].get_ydata()), sorted(r["c_P"] for r in rows))
