"""Assembly generation, neighbour search, CSV I/O, topology, figures and ParaView export."""
import math
import time
import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest

from dem import assembly as A
from dem import export, plots, topology
from dem.assembly import Assembly

R = 1.0e-3
PAPER = {0.25e-3: 397, 0.5e-3: 480}      # Trent (1989), Figs. 2 and 3


@pytest.fixture(scope="module")
def default():
    return A.random_assembly()


@pytest.fixture(scope="module")
def seeds():
    return [A.random_assembly(seed=s) for s in range(10)]


def brute_pairs(a, cutoff):
    """O(N^2) reference: every i < j with minimum-image surface gap below cutoff."""
    out = []
    for i in range(a.n):
        for j in range(i + 1, a.n):
            dx = a.pos[j, 0] - a.pos[i, 0]
            if a.width > 0:
                dx -= a.width * round(dx / a.width)
            dy = a.pos[j, 1] - a.pos[i, 1]
            g = math.hypot(dx, dy) - a.radius[i] - a.radius[j]
            if g < cutoff:
                out.append((i, j, g))
    return out


# --- generator ------------------------------------------------------------------------
def test_default_matches_paper_within_4_percent(default):
    assert default.n == 270
    assert np.all(default.radius == R)
    for cutoff, target in PAPER.items():
        nb = A.find_pairs(default, cutoff)[0].size
        assert abs(nb - target) <= 0.04 * target, (cutoff, nb)


def test_seeds_match_paper_within_8_percent(seeds):
    counts = np.array([[A.find_pairs(a, c)[0].size for c in PAPER] for a in seeds])
    for k, target in enumerate(PAPER.values()):
        assert np.all(np.abs(counts[:, k] - target) <= 0.08 * target), counts[:, k]
        # and the mean is close to the paper, not just each seed inside the band
        assert abs(counts[:, k].mean() - target) <= 0.025 * target
    # Trent's 83 extra bonds between R/4 and R/2: few pairs fall in that range
    extra = counts[:, 1] - counts[:, 0]
    assert np.all((extra > 50) & (extra < 120)), extra


def test_minimum_gap_positive_and_at_least_g_min(seeds):
    g_min = A.G_MIN_R * R
    for a in seeds:
        g = A.min_gap(a)
        assert g > 0
        assert g >= g_min
        assert g < 2 * g_min          # the documented bound is the one in force, not a loose one


def test_sample_geometry(seeds):
    for a in seeds:
        assert a.width == pytest.approx(47e-3)
        assert np.all((a.pos[:, 0] >= 0) & (a.pos[:, 0] < a.width))
        assert a.y_bottom == pytest.approx(0.0, abs=1e-15)
        assert 32e-3 - R / 2 <= a.y_top <= 32e-3
        assert np.all(a.pos[:, 1] >= R - 1e-15) and np.all(a.pos[:, 1] <= 32e-3 - R)
        assert np.all(a.vel == 0) and np.all(a.omega == 0)


def test_reproducible_and_seed_dependent():
    a = A.random_assembly(seed=3)
    b = A.random_assembly(seed=3)
    c = A.random_assembly(seed=4)
    assert np.array_equal(a.pos, b.pos) and a.width == b.width
    assert not np.allclose(a.pos, c.pos)


def test_fast_after_compilation():
    A.random_assembly(seed=11)
    t = time.perf_counter()
    A.random_assembly(seed=12)
    assert time.perf_counter() - t < 2.0


def test_explicit_width_and_free_length():
    a = A.random_assembly(n=60, width=20e-3, length=None, seed=1)
    assert a.n == 60 and a.width == 20e-3
    assert A.min_gap(a) >= A.G_MIN_R * R
    b = A.random_assembly(n=60, width=20e-3, length=17e-3, seed=1)
    assert 17e-3 - R / 2 <= b.y_top <= 17e-3


def test_generator_rejects_bad_parameters():
    with pytest.raises(ValueError, match="p_stick"):
        A.random_assembly(p_stick=1.5)
    with pytest.raises(ValueError, match="g_max"):
        A.random_assembly(g_min=3e-4, g_max=2e-4)
    with pytest.raises(ValueError, match="width"):
        A.random_assembly(width=3e-3)
    with pytest.raises(ValueError, match="never fell"):
        A.random_assembly(n=60, width=20e-3, length=40e-3, max_trials=3)


# --- container ------------------------------------------------------------------------
def test_assembly_wraps_and_inertia():
    a = Assembly([[-1e-3, 2e-3], [11e-3, 5e-3]], 1e-3, width=10e-3)
    assert np.allclose(a.pos[:, 0], [9e-3, 1e-3])
    assert a.y_bottom == pytest.approx(1e-3) and a.y_top == pytest.approx(6e-3)
    m = a.mass(2400.0)
    assert np.allclose(m, 2400.0 * math.pi * 1e-6)
    assert np.allclose(a.inertia(2400.0), 0.5 * m * 1e-6)
    assert a.vel.shape == (2, 2) and a.omega.shape == (2,)
    with pytest.raises(ValueError):
        a.pos[0, 0] = 0.0                     # read-only
    with pytest.raises(ValueError, match="radius"):
        Assembly([[0, 0]], -1.0)


def test_lowest_orders_by_y_then_x():
    pos = [[3e-3, 1e-3], [1e-3, 1e-3], [5e-3, 0.5e-3], [2e-3, 9e-3]]
    a = Assembly(pos, 0.4e-3, width=10e-3)
    assert A.lowest(a, 3).tolist() == [2, 1, 0]
    d = A.random_assembly()
    low = A.lowest(d, 20)
    assert low.size == 20 and np.unique(low).size == 20
    assert d.pos[low, 1].max() <= np.sort(d.pos[:, 1])[19]


# --- neighbour search -----------------------------------------------------------------
@pytest.mark.parametrize("cutoff", [0.25e-3, 0.5e-3, 2e-3])
def test_find_pairs_matches_brute_force(cutoff):
    a = A.random_assembly(n=120, width=24e-3, length=None, seed=5)
    i, j, g = A.find_pairs(a, cutoff)
    ref = brute_pairs(a, cutoff)
    assert list(zip(i.tolist(), j.tolist())) == [(p, q) for p, q, _ in ref]
    assert np.allclose(g, [r[2] for r in ref], rtol=0, atol=1e-15)
    assert np.all(i < j)
    # periodic pairs are really there
    assert np.any(A.crosses_boundary(a, i, j))


def test_find_pairs_polydisperse_not_periodic():
    rng = np.random.default_rng(2)
    pos = rng.uniform(0, 30e-3, size=(80, 2))
    rad = rng.uniform(0.3e-3, 1.2e-3, size=80)
    a = Assembly(pos, rad, width=0.0)
    i, j, g = A.find_pairs(a, 1e-3)
    ref = brute_pairs(a, 1e-3)
    assert list(zip(i.tolist(), j.tolist())) == [(p, q) for p, q, _ in ref]
    assert np.allclose(g, [r[2] for r in ref], rtol=0, atol=1e-15)
    assert A.min_gap(a) == pytest.approx(min(r[2] for r in brute_pairs(a, 1.0)))


def test_pair_across_periodic_boundary():
    w = 20e-3
    a = Assembly([[0.6e-3, 5e-3], [w - 1.5e-3, 5.1e-3], [10e-3, 5e-3]], R, width=w)
    i, j, g = A.find_pairs(a, 0.25e-3)
    assert i.tolist() == [0] and j.tolist() == [1]
    expected = math.hypot(2.1e-3, 0.1e-3) - 2 * R
    assert g[0] == pytest.approx(expected, rel=1e-12)
    b = A.branch_vector(a, 0, 1)
    assert np.allclose(b, [-2.1e-3, 0.1e-3])
    assert A.crosses_boundary(a, [0], [1]).tolist() == [True]
    assert A.min_gap(a) == pytest.approx(expected, rel=1e-12)
    # not periodic: the same discs are far apart
    assert A.find_pairs(Assembly(a.pos, R, width=0.0), 0.25e-3)[0].size == 0
    # a sparse periodic pair: the gap is the minimum-image one even beyond the search limit
    sparse = Assembly([[1e-3, 1e-3], [13e-3, 1e-3]], R, width=20e-3)
    assert A.min_gap(sparse) == pytest.approx(6e-3)


# --- hexagonal lattice ----------------------------------------------------------------
def test_hex_lattice_six_neighbours_with_periodic_images():
    nx, ny, gap = 8, 6, 0.1e-3
    h = A.hex_lattice(nx, ny, R, gap)
    assert h.n == nx * ny
    assert h.width == pytest.approx(nx * (2 * R + gap))
    i, j, g = A.find_pairs(h, gap * 1.01)
    assert np.allclose(g, gap, rtol=0, atol=1e-12)
    deg = np.bincount(i, minlength=h.n) + np.bincount(j, minlength=h.n)
    row = np.arange(h.n) // nx
    interior = (row > 0) & (row < ny - 1)
    assert np.all(deg[interior] == 6)
    assert np.all(deg[~interior] == 4)          # bottom and top rows: 2 in-row + 2 across
    assert np.any(A.crosses_boundary(h, i, j))  # images across x = 0 / width counted
    assert A.find_pairs(h, gap * 0.99)[0].size == 0
    assert np.diff(np.unique(np.round(h.pos[:, 1], 12))) == pytest.approx((2 * R + gap) * math.sqrt(3) / 2)
    assert h.y_bottom == pytest.approx(0.0, abs=1e-15)


# --- CSV --------------------------------------------------------------------------------
def test_csv_round_trip(tmp_path, default):
    rng = np.random.default_rng(0)
    a = Assembly(default.pos, default.radius, default.width,
                 vel=rng.normal(size=(default.n, 2)), omega=rng.normal(size=default.n))
    p = A.write_csv(a, tmp_path / "a.csv")
    b = A.read_csv(p)
    assert b.width == a.width
    for name in ("pos", "radius", "vel", "omega"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    c = A.read_csv(p, width=60e-3)            # the argument overrides the file
    assert c.width == 60e-3


def test_csv_minimal_columns(tmp_path):
    p = tmp_path / "m.csv"
    p.write_text("x,y,radius\n1e-3,1e-3,1e-3\n3.5e-3,1e-3,1e-3\n")
    a = A.read_csv(p)
    assert a.n == 2 and a.width == 0.0 and np.all(a.vel == 0)


@pytest.mark.parametrize("text, match", [
    ("x,y\n0,0\n", "missing column 'radius'"),
    ("x,y,radius\n0,abc,1e-3\n", r"line 2, column 'y': 'abc' is not a number"),
    ("x,y,radius\n0,0,1e-3\n5e-3,0,0\n", r"line 3, column 'radius'.*positive"),
    ("x,y,radius\n0,0,1e-3\n1.5e-3,0,1e-3\n", r"overlapping discs on lines 2 and 3"),
    ("# width = 20e-3\nx,y,radius\n0.5e-3,0,1e-3\n19e-3,0,1e-3\n", r"overlapping discs on lines 3 and 4"),
    ("x,y,radius,vx\n0,0,1e-3,0\n", "missing column 'vy'"),
    ("x,y,radius,colour\n0,0,1e-3,red\n", "unknown column 'colour'"),
    ("x,y,radius\n0,0\n", "line 2: 2 values"),
    ("x,y,radius\n", "no data rows"),
])
def test_bad_csv_names_the_problem(tmp_path, text, match):
    p = tmp_path / "bad.csv"
    p.write_text(text)
    with pytest.raises(ValueError, match=match):
        A.read_csv(p)


# --- topology ---------------------------------------------------------------------------
def test_topology_hand_made_graph():
    # 0-1-2-3-4 and 1-3: main component of 5; 5 isolated; 6-7-8 a 3-cluster; 9 isolated
    i = [0, 1, 2, 3, 1, 6, 7]
    j = [1, 2, 3, 4, 3, 7, 8]
    lab = topology.components(10, i, j)
    assert lab[[0, 1, 2, 3, 4]].tolist() == [0] * 5           # largest first
    assert lab[6] == lab[7] == lab[8] == 1
    assert len(set(lab.tolist())) == 4
    r = topology.report(10, i, j, driven=[0])
    assert r["n_components"] == 4
    assert r["largest"] == 5
    assert r["detached"] == [5, 9]
    assert r["clusters"] == [[6, 7, 8]] and r["cluster_sizes"] == [3]
    assert r["not_in_largest"] == 5
    assert r["coordination"] == pytest.approx(2 * 7 / 10)
    assert r["coordination_bonded"] == pytest.approx(14 / 8)
    assert r["degree_histogram"] == [2, 4, 2, 2]
    assert r["unreached"] == [5, 6, 7, 8, 9]
    assert "2 unattached" in topology.summary(r)
    with pytest.raises(ValueError, match="itself"):
        topology.components(3, [0], [0])
    with pytest.raises(ValueError, match="outside"):
        topology.components(3, [0], [3])


def test_default_assembly_is_nearly_all_connected(default):
    i, j, _ = A.find_pairs(default, 0.25e-3)
    r = topology.report(default.n, i, j, driven=A.lowest(default, 20))
    assert r["largest"] >= 0.95 * default.n
    assert len(r["detached"]) <= 5


# --- figures ---------------------------------------------------------------------------
def test_plot_and_save(tmp_path, default):
    i, j, _ = A.find_pairs(default, 0.25e-3)
    fig, ax = plots.plot_assembly(default, i, j, title="test")
    assert f"270 BALLS, 0 CONTACTS, {i.size} BONDS" in ax.get_title()
    paths = plots.save(fig, tmp_path / "fig" / "f2")
    assert [p.suffix for p in paths] == [".png", ".svg"]
    assert all(p.stat().st_size > 1000 for p in paths)
    assert plots.header(Assembly([[0, 0], [2e-3, 0]], R), 1) == "2 BALLS, 1 CONTACTS, 1 BONDS"
    fig, ax = plots.plot_assembly(default, i, j, periodic_bonds="omit", values=default.pos[:, 1])
    assert any("not drawn" in t.get_text() for t in ax.texts)


# --- ParaView export --------------------------------------------------------------------
def test_vtu_reads_back(tmp_path, default):
    i, j, gap = A.find_pairs(default, 0.25e-3)
    cross = A.crosses_boundary(default, i, j)
    assert cross.any()
    p = export.assembly_vtu(tmp_path / "a.vtu", default, i, j, point_data={"y0": default.pos[:, 1]})
    m = meshio.read(p)
    assert m.points.shape == (default.n, 3)
    types = {b.type: b.data for b in m.cells}
    assert types["vertex"].shape == (default.n, 1)
    assert types["line"].shape == (i.size - cross.sum(), 2)
    assert np.allclose(m.point_data["radius"], default.radius)
    assert m.point_data["velocity"].shape == (default.n, 3)
    assert np.allclose(m.point_data["y0"], default.pos[:, 1])
    bond = m.cell_data["bond"][1]
    assert np.array_equal(types["line"], np.column_stack([i[bond], j[bond]]))
    assert np.allclose(m.cell_data["gap"][1], gap[bond])
    # split: every bond drawn, two half-lines and two ghost points per boundary bond
    m2 = meshio.read(export.assembly_vtu(tmp_path / "b.vtu", default, i, j, periodic="split"))
    assert m2.points.shape[0] == default.n + 2 * cross.sum()
    assert {b.type: len(b.data) for b in m2.cells}["line"] == i.size + cross.sum()


def test_snapshot_series_pvd_lists_every_file(tmp_path, default):
    i, j, _ = A.find_pairs(default, 0.25e-3)
    times = np.array([0.0, 1e-6, 2.5e-6, 4e-6])
    vel = np.zeros((times.size, default.n, 2))
    vel[:, :, 1] = -10.0 * np.arange(times.size)[:, None]
    pvd = export.snapshot_series(tmp_path / "out" / "run", default, i, j, times, vel)
    ds = ET.parse(pvd).getroot().find("Collection").findall("DataSet")
    assert [float(d.get("timestep")) for d in ds] == times.tolist()
    files = [pvd.parent / d.get("file") for d in ds]
    assert len(set(files)) == times.size and all(f.exists() for f in files)
    last = meshio.read(files[-1])
    assert np.allclose(last.point_data["velocity"][:, 1], -30.0)
    with pytest.raises(ValueError, match="velocities shape"):
        export.snapshot_series(tmp_path / "x", default, i, j, times, vel[:2])


def test_band_order_numbers_the_same_discs_row_by_row():
    dep = A.random_assembly(n=400, seed=5, length=None)
    bands = A.random_assembly(n=400, seed=5, length=None, order="bands")
    key = lambda p: p[np.lexsort((p[:, 1], p[:, 0]))]
    assert np.array_equal(key(dep.pos), key(bands.pos)) and bands.width == dep.width
    row = np.floor(bands.pos[:, 1] / (2 * R))
    assert np.all(np.diff(row) >= 0)
    same_row = np.diff(row) == 0
    assert np.all(np.diff(bands.pos[:, 0])[same_row] > 0)
    assert not np.array_equal(dep.pos, bands.pos)         # deposition order is another one
    # bonded neighbours sit within a few rows of discs in memory
    spread = {}
    for name, asm in (("deposition", dep), ("bands", bands)):
        i, j, _ = A.find_pairs(asm, 0.25 * R)
        spread[name] = int(np.abs(i.astype(int) - j).max())
    per_row = bands.n / (row.max() + 1)
    assert spread["bands"] < 4 * per_row < spread["deposition"]
    with pytest.raises(ValueError, match=r"order = 'rows': must be one of deposition, bands"):
        A.random_assembly(n=40, length=None, order="rows")
