"""The material speed (study.paper.material, dem.homogenise.relaxed_periodic_moduli): the exact
lattice moduli with every solver, tiling invariance, floppy cells, the seam measure against a
seam of known softness, the ladder rule and the config checks."""
import math

import numpy as np
import pytest

from dem import bloch, homogenise, system
from study.paper import material as mt

R, GAP = 1e-3, 1e-4
E, NU = 1.0e10, 0.18
BONDS = {"cutoff_gap": 2 * GAP, "alpha": 0.4, "intact_fraction": 1.0, "modulus": E, "poisson": NU}


def _solvers():
    out = ["superlu"]
    for name, mod in (("amg", "pyamg"), ("cholmod", "sksparse.cholmod")):
        try:
            __import__(mod)
            out.append(name)
        except ImportError:
            pass
    return out


def _lattice(nx=4, ny=6, jitter=0.0, seed=0):
    cell = bloch.lattice_cell(nx, ny, R, GAP)
    if jitter:
        pos = cell.pos + jitter * np.random.default_rng(seed).uniform(-1, 1, cell.pos.shape)
        cell = bloch.Cell(np.mod(pos, cell.size), cell.radius, cell.size)
    return cell


@pytest.mark.parametrize("solver", _solvers())
def test_relaxed_moduli_of_the_lattice_are_exact_with_every_solver(solver):
    cell = _lattice()
    b = bloch.cell_bonds(cell, 2 * GAP, 0.4, 1.0, E, NU)
    C = homogenise.relaxed_periodic_moduli(cell, b, solver=solver)
    kn, ks = b.table.kn[0], b.table.ks[0]
    lam, mu = math.sqrt(3) / 4 * (kn - ks), math.sqrt(3) / 4 * (kn + ks)
    assert C[1, 1] == pytest.approx(lam + 2 * mu, rel=1e-8)
    assert C[0, 0] == pytest.approx(lam + 2 * mu, rel=1e-8)
    assert C[2, 2] == pytest.approx(mu, rel=1e-8)
    assert C[0, 1] == pytest.approx(lam, rel=1e-8)


@pytest.mark.parametrize("solver", _solvers())
def test_disordered_cell_agrees_with_bloch_and_its_2x2_tiling(solver):
    """A jittered lattice relaxes non-affinely; the solver must give bloch.periodic_moduli, and
    the 2 x 2 tiling of the cell (the same periodic medium) the same C."""
    cell = _lattice(4, 6, jitter=3e-5, seed=2)
    b = bloch.cell_bonds(cell, 2 * GAP + 6e-5, 0.4, 1.0, E, NU)
    ref = bloch.periodic_moduli(cell, b)
    C = homogenise.relaxed_periodic_moduli(cell, b, solver=solver)
    assert np.allclose(C, ref, rtol=1e-7, atol=1e-7 * np.abs(ref).max())
    big = homogenise.tile_cell(cell, 2, 2)
    bb = bloch.cell_bonds(big, 2 * GAP + 6e-5, 0.4, 1.0, E, NU)
    C2 = homogenise.relaxed_periodic_moduli(big, bb, solver=solver)
    assert np.allclose(C2, C, rtol=1e-7, atol=1e-7 * np.abs(C).max())
    aff = bloch.periodic_moduli(cell, b, relax=False)
    assert C[1, 1] < aff[1, 1] and C[2, 2] < aff[2, 2]          # relaxation only softens


def test_unknown_solver_is_a_named_error():
    cell = _lattice()
    b = bloch.cell_bonds(cell, 2 * GAP, 0.4, 1.0, E, NU)
    with pytest.raises(ValueError, match="solver = 'lu'"):
        homogenise.relaxed_periodic_moduli(cell, b, solver="lu")


def test_lattice_cell_material_speed_and_scaling():
    cell = _lattice()
    res = mt.cell_material(cell, BONDS, 2400.0, seam=True)
    rho = 2400.0 * math.pi * R ** 2 / (math.sqrt(3) / 2 * (2 * R + GAP) ** 2)
    assert res["wraps"] == 1
    assert res["rho_wave"] == pytest.approx(rho, rel=1e-12)
    assert res["c_P"] == pytest.approx(math.sqrt(res["C22"] / rho), rel=1e-12)
    assert res["c_S"] == pytest.approx(math.sqrt(res["C33"] / rho), rel=1e-12)
    assert abs(res["seam_excess"]) < 1e-9                       # no seam in a lattice
    r4 = mt.cell_material(cell, {**BONDS, "modulus": 4 * E}, 2400.0)
    r9 = mt.cell_material(cell, BONDS, 9 * 2400.0)
    assert r4["c_P"] == pytest.approx(2 * res["c_P"], rel=1e-9)   # c ~ sqrt(E), exactly
    assert r9["c_P"] == pytest.approx(res["c_P"] / 3, rel=1e-9)


def test_floppy_cell_has_speed_zero_not_nan():
    cell = _lattice()
    res = mt.cell_material(cell, {**BONDS, "cutoff_gap": 0.5 * GAP}, 2400.0, seam=True)   # no bonds
    assert res["wraps"] == 0
    assert res["c_P"] == 0.0 and res["c_S"] == 0.0 and res["C22"] == 0.0
    rows = mt.speed_rows([{"size": 0.01, "seeds": [1000, 1001],
                           "records": [{"seed": s, "figures": {"8": dict(res)}} for s in (1000, 1001)]}])
    assert rows[0]["c_P_m_s"] == 0.0 and rows[0]["wrapping_probability"] == 0.0


def test_seam_measure_finds_a_seam_of_known_softness():
    """A lattice cell whose bonds across the seam have half the modulus: the rows translate
    rigidly, so the cell is a chain of ny row gaps, one of half stiffness. Exactly:
    C22 = C22_lattice ny / (ny + 1) and the seam's compliance share 1 / (ny + 1)."""
    ny = 16
    cell = _lattice(4, ny)
    full = bloch.cell_bonds(cell, 2 * GAP, 0.4, 1.0, E, NU)
    half = bloch.cell_bonds(cell, 2 * GAP, 0.4, 1.0, E / 2, NU)
    seam = (full.shift[:, 1] != 0)[:, None]
    tb = system.BondTable(full.table.i, full.table.j, np.where(seam, half.table.bp, full.table.bp),
                          full.table.active)
    soft = bloch.CellBonds(full.i, full.j, full.shift, tb)
    fl = {}
    C = homogenise.relaxed_periodic_moduli(cell, soft, fluctuations=fl)
    C0 = homogenise.relaxed_periodic_moduli(cell, full)
    assert C[1, 1] == pytest.approx(C0[1, 1] * ny / (ny + 1), rel=1e-8)
    assert mt.seam_strain_excess(cell, fl["u"][:, 1], fl["eps"]) == pytest.approx(1 / (ny + 1), rel=1e-6)


def test_ladder_rule():
    rng = np.random.default_rng(0)
    sizes = [0.047, 0.094, 0.188, 0.376]
    means = [1300, 1200, 1190, 1188]
    vals = [m + m * 0.002 * rng.standard_normal(8) for m in means]
    lad = mt.ladder_summary(sizes, vals, 0.02)
    assert lad["converged"].tolist() == [False, True, True, False]
    assert lad["l_rve"] == 0.094
    assert lad["change"][1] == pytest.approx(1200 / 1300 - 1, abs=3e-3)
    wide = [m + m * 0.2 * rng.standard_normal(4) for m in means]
    assert math.isnan(mt.ladder_summary(sizes, wide, 0.02)["l_rve"])


def test_config_checks_name_the_field():
    ok = {"sizes": [0.047, 0.094], "seeds": 4, "first_seed": 1000, "tolerance": 0.02}
    assert mt.check_spec(ok)["seed_counts"] == [4, 4]
    assert mt.size_seeds(mt.check_spec(ok), 1) == [2000, 2001, 2002, 2003]
    with pytest.raises(mt.MaterialConfigError, match="first_seed = 5"):
        mt.check_spec({**ok, "first_seed": 5})
    with pytest.raises(mt.MaterialConfigError, match="sizes"):
        mt.check_spec({**ok, "sizes": [0.094, 0.047]})
    with pytest.raises(mt.MaterialConfigError, match="seeds"):
        mt.check_spec({**ok, "seeds": [4]})
    with pytest.raises(mt.MaterialConfigError, match="alpha"):
        mt.alpha_rho({"alpha": 0.4})


def test_square_cell_is_deterministic_and_closes_the_seam_without_overlaps():
    """Same seed, same cell; every pair (across the seam too) keeps the generator's g_min; the
    record names the cut; the backbone's material speed is finite and positive."""
    from dem.assembly import G_MIN_R
    c1, r1 = mt.square_cell(0.024, 1000)
    c2, r2 = mt.square_cell(0.024, 1000)
    assert np.array_equal(c1.pos, c2.pos) and r1["seam_crossings"] == r2["seam_crossings"]
    _, _, _, gap = bloch.cell_pairs(c1, 0.3 * R)
    assert gap.min() >= G_MIN_R * R * (1 - 1e-6)
    assert c1.size == (0.024, 0.024)
    b = {"cutoff_gap": 0.5 * R, "alpha": 0.414, "intact_fraction": 0.95, "modulus": E, "poisson": NU}
    m1, m2 = mt.cell_material(c1, b, 18600.0), mt.cell_material(c2, b, 18600.0)
    assert m1["c_P"] == m2["c_P"] and m1["c_P"] > 0


def _part(size, cps):
    return {"size": size, "seeds": list(range(1000, 1000 + len(cps))),
            "records": [{"seed": 1000 + s, "figures": {"8": {
                "c_P": c, "c_S": c / 2, "c_P_x": c / 1.4, "C11": 1.0, "C22": 2.0, "C33": 0.5, "C12": 0.3,
                "rho_wave": 1e4, "seam_excess": 0.0, "wraps": 1, "n_discs": 400}}} for s, c in enumerate(cps)]}


def test_speed_rows_mark_convergence_and_the_check_compares_at_l_rve():
    from study.paper import column_check as cc
    parts = [_part(0.047, [1300, 1310, 1290]), _part(0.094, [1200, 1201, 1199]),
             _part(0.188, [1195, 1196, 1194])]
    rows = mt.speed_rows(parts, 0.02)
    assert [r["converged"] for r in rows] == [0, 1, 0]
    assert all(r["l_rve_m"] == 0.094 and r["status"] == "converged at 94 mm" for r in rows)
    assert set(mt.SPEED_COLUMNS) <= set(rows[0])
    col = {"length": 0.128, "width_factor": 2, "records": [
        {"n_discs": 2160, "figures": {"8": {"speed": v, "length": 0.125}}} for v in (1190, 1210, 1200)]}
    check = cc.check_rows([col], rows)
    assert check[0]["cell_size_m"] == 0.094 and check[0]["meets"] == 1
    assert check[0]["static_over_cell"] == pytest.approx(1.0, abs=1e-9)
    assert check[0]["c_cell_same_width_m_s"] == pytest.approx(1200.0)     # the 94 mm cell: 2 x 47 mm
    assert check[0]["excess_length_m"] == pytest.approx(0.0, abs=1e-9)
    md = mt.markdown_table(rows, mt.SPEED_COLUMNS, mt.SPEED_LEGEND, "T")
    assert md.startswith("# T") and "Columns:" in md


def test_seam_rows():
    part = {"size": 0.047, "records": [{"seed": s, "figures": {"11": {
        "c_P_short": 1000 + s, "c_P_tall": 1000.0, "ratio": 1 + s / 1000, "seam_excess_short": 0.01,
        "seam_excess_tall": 0.005}}} for s in (-1, 0, 1)]}
    row = mt.seam_rows(part)[0]
    assert row["ratio"] == pytest.approx(1.0) and row["agrees"] == 1 and row["n_seeds"] == 3


def test_seam_pair_and_cell_records_on_small_cells():
    bonds = mt.figure_bonds([11], 0.414)
    rec = mt.seam_pair_records(bonds, 18600.0, 0.024, [1900], log=lambda *_: None)
    r = rec[0]["figures"]["11"]
    assert r["c_P_short"] > 0 and r["c_P_tall"] > 0 and r["ratio"] == r["c_P_short"] / r["c_P_tall"]
    cells = mt.cell_records(bonds, 18600.0, 0.024, [1000, 1001], log=lambda *_: None)
    rows = mt.speed_rows([{"size": 0.024, "seeds": [1000, 1001], "records": cells}])
    assert rows[0]["n_seeds"] + rows[0]["seeds_without_cell"] == 2
