"""The mode-based line speed (study.tools.modal.line_speed) and the sparse eigensolver path.

Oracles: (1) the drive's acceleration spectrum of a square pulse is 2 V |sin(w T / 2)|, and
that of any sampled history equals a direct quadrature; (2) on a uniform triangular-lattice
column the dominant line is the discrete fixed-free chain's exact fundamental, and the
record synthesised from the modes (amplitudes and phases) is the DEM's own free-surface
record; (3) the sparse shift-invert path equals the dense solver on a 270-disc paper column.
"""
import math

import numpy as np
import pytest
import scipy.linalg as sla

from common import history as _hist
from common.config import merge
from dem import system as _sys
from dem.simulate import build, run
from study.tools import modal
from study.paper.cases import case_config
from study.paper.facts import figure_config
from tests.helpers import lattice_column

NX, NY, GAP, TAU = 4, 30, 1e-4, 2e-5


@pytest.fixture(scope="module")
def paper_column():
    raw = merge(figure_config(8), {"contacts": {"enabled": False}})
    return build(case_config(raw, 0.45, 10000.0, 0))


@pytest.fixture(scope="module")
def lattice():
    """The uniform lattice column of tests.helpers, driven by a 20 us half-sine (its spectrum
    falls off fast, so the record holds few modes above the fundamental)."""
    from dem import assembly
    _, _, c, length = lattice_column(NX, NY, GAP)
    cfg = {"bonds": {"cutoff_gap": 2 * GAP}, "contacts": {"enabled": False},
           "drive": [{"select": {"lowest": NX},
                      "history": {"shape": "half_sine", "velocity": [0.0, -1.0], "duration": TAU}}],
           "time": {"t_end": 1.2e-4, "dt": 2e-8}, "output": {"interval": 1e-7, "progress": False}}
    model, state = build(cfg, assembly.hex_lattice(NX, NY, 1e-3, GAP))
    ds = run(model, state)
    return model, c, length, ds


def test_square_pulse_spectrum_is_exact():
    h = _hist.pulse((0.0, -10.0), 5e-5, "square")
    w = np.linspace(0.0, 2e6, 301)
    P = modal.drive_spectrum(h.t, h.values[:, 1], w)
    assert np.allclose(np.abs(P), 2 * 10.0 * np.abs(np.sin(w * 5e-5 / 2)), rtol=1e-12, atol=1e-12)


def test_sampled_history_spectrum_matches_quadrature():
    h = _hist.pulse((0.0, -1.0), 1.5e-6, "half_sine", samples=64)
    w = np.array([1e5, 7e5, 3e6])
    P = modal.drive_spectrum(h.t, h.values[:, 1], w)
    # P(w) = i w V(w) for a velocity that starts and ends at rest (integration by parts)
    s = np.linspace(0.0, 1.5e-6, 200001)
    v = np.interp(s, h.t, h.values[:, 1])
    V = np.array([np.trapezoid(v * np.exp(-1j * x * s), s) for x in w])
    assert np.allclose(P, 1j * w * V, rtol=1e-6)


def test_drive_that_never_stops_is_refused():
    with pytest.raises(ValueError, match="last value"):
        modal.drive_spectrum([0.0, 1e-5], [1.0, 1.0], [1e4])


def test_line_speed_is_the_lattice_chain_fundamental(lattice):
    model, c, length, _ = lattice
    m = modal.line_speed(model, None, length)
    n_free = NY - 1
    d = length / (n_free + 0.5)
    f_exact = c / (math.pi * d) * math.sin(math.pi / (2 * (2 * n_free + 1)))
    assert m["frequency"] == pytest.approx(f_exact, rel=1e-6)
    assert m["speed"] == pytest.approx(c, rel=5e-3)
    # the next line is the third harmonic, weaker (1-D: |sin(w T/2)| / (2n - 1))
    assert m["runner_up_frequency"] == pytest.approx(3 * f_exact, rel=0.02)
    assert 0.0 < m["runner_up_ratio"] < 1.0


def test_mode_record_is_the_dem_record(lattice):
    model, _, _, ds = lattice
    t = ds["time"].values
    after = t > TAU + 1e-7                      # the drive has ended
    v_dem = ds["vy"].values[after, -1]
    v_modes = modal.line_record(model, t[after])
    # ~4.6 fundamental periods; the misfit is the integrator's (measured: 1.1 %, 0.33 %,
    # 0.11 % of max|v| at dt = 8, 4, 2e-8 s; independent of the drive amplitude, so linear)
    assert np.max(np.abs(v_modes - v_dem)) < 2e-3 * np.max(np.abs(v_dem))


def test_dense_base_modes_unchanged(paper_column):
    model, state = paper_column
    fixed = model.driven >= 0
    f, meff, total = modal.base_modes(state.pos, model.width, model.bonds, model.mass, model.inertia, fixed)
    K = _sys.linear_stiffness(state.pos, model.width, model.bonds).toarray()
    m = np.column_stack([model.mass, model.mass, model.inertia]).ravel()
    keep = np.repeat(~fixed, 3) & (np.diag(K) > 0)
    w2, phi = sla.eigh(K[np.ix_(keep, keep)], np.diag(m[keep]))
    r = np.zeros(m.size)
    r[1::3] = 1.0
    assert np.array_equal(f, np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi))
    assert np.array_equal(meff, (phi.T @ (m[keep] * r[keep])) ** 2)


def test_sparse_path_equals_dense(paper_column):
    model, state = paper_column
    fixed = model.driven >= 0
    args = (state.pos, model.width, model.bonds, model.mass, model.inertia, fixed)
    fd, md, td = modal.base_modes(*args, sparse=False)
    fs, ms, ts = modal.base_modes(*args, sparse=True)
    n = fs.size
    assert n < fd.size
    assert np.allclose(fs, fd[:n], rtol=1e-8, atol=0)
    assert np.allclose(ms, md[:n], rtol=0, atol=1e-8 * md.max())
    assert ts == td
    for fn in (modal.column_speed, modal.line_speed):
        d, s = fn(model, state, sparse=False), fn(model, state, sparse=True)
        for k in ("speed", "uncertainty", "frequency"):
            assert s[k] == pytest.approx(d[k], rel=1e-8), (fn.__name__, k)
    assert modal.line_speed(model, state, sparse=True)["runner_up_ratio"] == pytest.approx(
        modal.line_speed(model, state)["runner_up_ratio"], rel=1e-8)


def test_line_speed_reports_its_competitors(paper_column):
    model, state = paper_column
    m = modal.line_speed(model, state)
    assert m["frequency"] in m["competitors"]
    # uncertainty = the farthest line of at least half the dominant amplitude
    far = max(abs(f - m["frequency"]) for f in m["competitors"])
    assert m["uncertainty"] == pytest.approx(4 * m["length"] * far)
    if m["runner_up_ratio"] >= modal.COMPETITOR_SHARE:
        assert m["uncertainty"] >= abs(m["runner_up_speed"] - m["speed"]) * (1 - 1e-12)
    with pytest.raises(ValueError, match="share"):
        modal.line_speed(model, state, share=0.0)
