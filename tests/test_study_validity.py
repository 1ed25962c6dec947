"""Validity of a network: rigidity from the stiffness rank, spanning, backbone, and NaN speeds
with a stated reason for a network that has fallen apart."""
import math

import numpy as np
import pytest

from dem import assembly, topology
from dem.simulate import build
from study.tools import validity
from study.pipeline.point import run_point

NX, NY, R, GAP = 3, 8, 1e-3, 1e-4


def _model(pairs=None):
    a = assembly.hex_lattice(NX, NY, R, GAP)
    bonds = {"cutoff_gap": 2e-4} if pairs is None else {"pairs": [list(p) for p in pairs]}
    cfg = {"bonds": bonds, "contacts": {"enabled": False},
           "drive": [{"select": {"lowest": NX}, "history": {"shape": "square", "velocity": [0.0, -1.0],
                                                           "duration": 1e-6}}],
           "time": {"t_end": 1e-5}, "output": {"interval": 1e-6, "progress": False}}
    return build(cfg, a)


def _assess(model, state, frac=0.9):
    return validity.assess(model, state, frac)


def test_full_lattice_is_rigid_with_its_exact_coordination():
    model, state = _model()
    rec = _assess(model, state)
    assert rec["valid"] and rec["spanning"] and rec["floppy_modes"] == 0
    assert rec["detached"] == 0 and rec["clusters"] == 1 and rec["rigid_fraction"] == 1.0
    # periodic triangular lattice: B = NX NY (rows) + 2 NX (NY - 1) (between rows): z = 6 - 4 / NY
    assert rec["coordination"] == pytest.approx(6 - 4 / NY)
    assert rec["mechanical_coordination"] == pytest.approx(rec["coordination"])


def test_cut_lattice_does_not_span_and_says_so():
    model, state = _model()
    y = state.pos[:, 1]
    mid = 0.5 * (np.sort(np.unique(np.round(y, 9)))[3] + np.sort(np.unique(np.round(y, 9)))[4])
    i, j = model.bonds.i, model.bonds.j
    keep = ~((y[i] < mid) ^ (y[j] < mid))              # drop every bond across one row gap
    model, state = _model(zip(i[keep], j[keep]))
    rec = _assess(model, state)
    assert not rec["valid"] and not rec["spanning"]
    assert rec["reason"] == "no bonded path from the driven layer to the free surface"
    assert rec["clusters"] == 2


def test_zero_modes_count_unbonded_discs_and_free_rigid_bodies():
    model, state = _model()
    n = model.radius.size
    everyone, nobody = np.ones(n, bool), np.zeros(n, bool)
    held = model.driven >= 0
    assert validity.floppy_modes(model, state, everyone, held) == 0
    # the whole periodic strip, nothing held: rigid translations x and y (no rotation: it wraps)
    assert validity.floppy_modes(model, state, everyone, nobody) == 2
    # a disc with every bond removed: 3 mechanisms (two translations, one rotation)
    i, j = model.bonds.i, model.bonds.j
    lone = int(np.flatnonzero(~held)[NX + 1])
    keep = (i != lone) & (j != lone)
    m2, s2 = _model(zip(i[keep], j[keep]))
    assert validity.floppy_modes(m2, s2, everyone, held) == 3
    rec = _assess(m2, s2, frac=0.99)
    assert rec["detached"] == 1 and not rec["valid"] and rec["reason"].startswith("fallen apart")


def test_backbone_prunes_dead_ends_only():
    # a ring 0-1-2-3-0 with a tail 3-4-5: the tail is pruned, the ring stays
    i, j = [0, 1, 2, 3, 3, 4], [1, 2, 3, 0, 4, 5]
    bb = topology.backbone(6, i, j, np.ones(6, bool))
    assert bb.tolist() == [True, True, True, True, False, False]
    assert topology.coordination_of(6, i, j, bb) == 2.0
    assert topology.backbone(6, i, j, np.ones(6, bool), keep=[5]).tolist() == [True] * 6


def test_fallen_apart_network_gets_nan_speeds_and_the_reason(capsys):
    from dem.config import load_raw
    from pathlib import Path
    raw = load_raw(Path(__file__).parent / "data" / "tiny" / "sweeps" / "base.yaml")
    raw["bonds"]["cutoff_gap"] = 1e-4
    ds = run_point(raw)
    assert int(ds["valid"]) == 0
    assert np.all(np.isnan(ds["wave_speed"].values)) and math.isnan(float(ds["fem_speed"]))
    assert math.isnan(float(ds["C22"]))
    reason = str(ds["invalid_reason"].values)
    assert reason and ds.attrs["warning"] == reason
    assert "WARNING" in capsys.readouterr().err
