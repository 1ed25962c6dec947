"""Issue 9, section 3: moving any free setting of the headline estimator by +-10 % moves the
speed by less than 1 %, on every paper case and seed (contacts off, alpha 0.45, rho 10000;
speeds scale as 1/sqrt(rho) exactly, so rho does not matter).

Headline: ``study.tools.modal.line_speed`` (the dominant line of the free-surface velocity, from the
modes). Its settings: ``share`` (which competing lines set the uncertainty) and, on the sparse
path, ``cover`` (how far above the line the modes are computed). Its record-based twin
``dominant_line`` (estimator ``line``) has more: record length, zero-padding, search-band
edges, the start time and the minimum number of periods; they are moved on the column's exact
linear record (synthesised from the modes) for every case and seed, and on engine records for
two cases (by default seeds 0-1 for the line from the modes, seed 0 for the exact records; seeds 0-9
everywhere, engine records included, under ``-m long``). The Blackman-Harris window has no
parameter. The pulse length and the probe band are settings of the experiment, not of the
estimator (they change the signal); their effect is measured in docs/wavespeed.md.

Contrast, documented: the modal band mean (``column_speed``) fails the same test through its
1.5 x f_dom cut-off on some case and seed.

Figs. 4 and 6 are damped (Rayleigh, 10 % at 20 kHz): their line from the modes is that of the
same network undamped (tested here); their records do not ring for 20 periods, and the
record estimator refuses them (tested here on the paper's Fig. 4 record).
"""
import numpy as np
import pytest

from common.config import merge
from dem import system as _sys
from dem.simulate import build, run
from study.tools import modal
from study.paper.cases import case_config
from study.tools.estimators import dominant_line
from study.paper.facts import figure_config

ALPHA, RHO, TOL = 0.45, 10000.0, 0.01
FIGS = (4, 6, 8, 10, 11, 12)
UNDAMPED = (8, 10, 11, 12)
SEEDS = (0, 1)                      # default run; -m long: LONG_SEEDS
LONG_SEEDS = range(10)
DT_OUT, T_REC = 2e-7, 12e-3         # record: 12 ms (>= 120 periods; separates lines >= 4 / T apart)


def _raw(fig, **over):
    return merge(figure_config(fig), merge({"contacts": {"enabled": False}, "output": {"snapshots": []}}, over))


def _column(fig, seed):
    model, state = build(case_config(_raw(fig), ALPHA, RHO, seed))
    length = _sys.span(state.pos[:, 1], model.radius)
    return model, state, length, modal.line_spectrum(model, state, phases=True)


class _Columns(dict):
    """(fig, seed) -> (model, state, length, line spectrum), built on first use."""
    def __missing__(self, key):
        self[key] = _column(*key)
        return self[key]


@pytest.fixture(scope="module")
def columns():
    return _Columns()


def _moves(base, values):
    return max(abs(v / base - 1) for v in values)


def _check_line_speed(columns, seeds, cover_seeds):
    for key in [(f, s) for f in FIGS for s in seeds]:
        model, state, length, spec = columns[key]
        c = modal.line_speed(model, state, length, spectrum=spec)["speed"]
        shares = [modal.line_speed(model, state, length, spectrum=spec, share=x * modal.COMPETITOR_SHARE)
                  for x in (0.9, 1.1)]
        # the sparse path's cover (its only setting; dense = every mode) at +-10 %
        covers = [modal.line_speed(model, state, length, sparse=True, cover=x * modal.LINE_COVER)
                  for x in (0.9, 1.1)] if key[1] in cover_seeds else []
        assert _moves(c, [d["speed"] for d in shares + covers]) < TOL, key


def test_line_speed_settings_do_not_matter(columns):
    _check_line_speed(columns, SEEDS, (0,))


@pytest.mark.long
def test_line_speed_settings_do_not_matter_all(columns):
    _check_line_speed(columns, LONG_SEEDS, LONG_SEEDS)


def _record_variants(t, v, length):
    """dominant_line at its reference settings and with each setting moved by +-10 %."""
    sel = t <= 1.1 * T_REC
    t, v = t[sel], v[sel]
    ref = dominant_line(t, v, length, t_end=T_REC)
    lo, _ = ref.info["band"]
    nyq = 0.5 / (t[1] - t[0])
    kws = [dict(t_end=0.9 * T_REC), dict(t_end=1.1 * T_REC),
           dict(pad=14), dict(pad=18),
           dict(f_min=0.9 * lo), dict(f_min=1.1 * lo), dict(f_max=0.9 * nyq),
           dict(t_start=0.9 * 5e-5), dict(t_start=1.1 * 5e-5)]
    # min_periods only refuses: +-10 % cannot move the value if the line has >= 1.1 x its periods
    assert ref.info["n_periods"] * 0.9 >= 1.1 * ref.info["min_periods"]
    return ref, [dominant_line(t, v, length, **{"t_end": T_REC, **kw}) for kw in kws]


def _check_exact_records(columns, seeds):
    t = np.arange(0.0, 1.1 * T_REC + DT_OUT, DT_OUT)
    for key in [(f, s) for f in UNDAMPED for s in seeds]:
        model, state, length, spec = columns[key]
        v = modal.line_record(model, t, spectrum=spec)
        ref, var = _record_variants(t, v, length)
        assert _moves(ref.value, [e.value for e in var]) < TOL, key
        # and it reads the modes' line: within the window's main lobe (lines closer than
        # that are one peak in a finite record)
        m = modal.line_speed(model, state, length, spectrum=spec)
        assert abs(ref.info["f"] - m["frequency"]) < ref.info["mainlobe_halfwidth"], key


def test_record_line_settings_do_not_matter_on_the_exact_linear_records(columns):
    _check_exact_records(columns, (0,))


@pytest.mark.long
def test_record_line_settings_do_not_matter_on_the_exact_linear_records_all(columns):
    _check_exact_records(columns, LONG_SEEDS)


def _engine_record(fig, seed, t_end=1.1 * T_REC):
    cfg = case_config(_raw(fig, time={"t_end": t_end}), ALPHA, RHO, seed)
    cfg["output"]["progress"] = False
    model, state = build(cfg)
    length = _sys.span(state.pos[:, 1], model.radius)
    ds = run(model, state)
    return ds["time"].values, ds["vy"].values[:, -1], length


@pytest.mark.parametrize("fig, seed", [(8, 0), (11, 1)])
def test_record_line_settings_do_not_matter_on_engine_records(fig, seed):
    ref, var = _record_variants(*_engine_record(fig, seed))
    assert _moves(ref.value, [e.value for e in var]) < TOL


@pytest.mark.long
@pytest.mark.parametrize("fig", UNDAMPED)
@pytest.mark.parametrize("seed", LONG_SEEDS)
def test_record_line_settings_do_not_matter_on_engine_records_all(fig, seed):
    ref, var = _record_variants(*_engine_record(fig, seed))
    assert _moves(ref.value, [e.value for e in var]) < TOL


def test_damped_paper_record_is_refused():
    cfg = case_config(_raw(4), ALPHA, RHO, 0)
    cfg["output"]["progress"] = False
    model, state = build(cfg)
    ds = run(model, state)
    with pytest.raises(ValueError, match="record too short"):
        dominant_line(ds["time"].values, ds["vy"].values[:, -1], _sys.span(state.pos[:, 1], model.radius))


def test_modal_band_mean_fails_the_same_test(columns):
    """The documented contrast: the band mean's cut-off 1.5 x f_dom moved by +-10 % moves the
    speed by 1 % or more on at least one case and seed (measured, not assumed)."""
    model, state, length, spec = columns[(8, 0)]
    f0 = modal.band_mean(spec["frequency"], spec["effective_mass"], spec["total_mass"])[0]
    assert 4 * length * f0 == pytest.approx(modal.column_speed(model, state, length)["speed"], rel=1e-9)
    worst = 0.0
    for key in [(f, s) for f in FIGS for s in SEEDS]:
        model, state, length, spec = columns[key]
        args = (spec["frequency"], spec["effective_mass"], spec["total_mass"])
        f0 = modal.band_mean(*args, 1.5)[0]
        worst = max(worst, _moves(f0, [modal.band_mean(*args, b)[0] for b in (1.35, 1.65)]))
    assert worst >= TOL
