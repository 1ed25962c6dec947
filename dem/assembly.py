"""Disc assemblies: the container, generators, neighbour search and CSV I/O.

SI units throughout (m, m/s, rad/s, kg/m^3); 2D discs of unit out-of-plane depth.

Geometry conventions
--------------------
* ``x`` is lateral, ``y`` vertical (the direction the wave travels). When
  ``width > 0`` the lateral boundaries are periodic with period ``width`` and
  ``x`` is stored wrapped into ``[0, width)``; ``width == 0`` means not periodic.
* "Sample length" L maps to the outer extent of the discs: the generators put the
  bottom of the lowest disc at ``y = 0``; :func:`random_assembly` keeps every disc
  top at ``y <= L`` with the highest top within ``R/2`` of L (centres in
  ``[R, L - R]``). ``Assembly.y_bottom`` / ``y_top`` give that extent.

The random generator (:func:`random_assembly`) is a ballistic deposition with
restructuring (the "rain model": Visscher & Bolsterli 1972; Jullien & Meakin
1987) of non-touching discs, calibrated to Trent (1989, Figs. 2-3: 397 bonds at a
gap cutoff of R/4, 480 at R/2); docs/assembly.md has the method and the
bond-count statistics over seeds.
"""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
from numba import njit
from scipy.spatial import cKDTree

from common.errors import ConfigError

from . import pcg64 as _pcg
from .geometry import branch, min_image, wrap_period

# --- calibrated defaults of the random generator (see docs/assembly.md) -------------------
G_MIN_R = 0.005           # smallest surface gap between any two discs, g_min / R (docs/calibration.md)
G_MAX_R = 0.267           # largest gap at which a falling disc comes to rest on another, / R
P_STICK = 0.35            # probability that a new contact arrests the falling disc at once
FLOOR_ROUGHNESS_R = 0.05  # spread of the rest height of discs on the floor, / R
EXTRA = 1.75              # discs deposited per disc kept (the n lowest are kept)
AREA_FRACTION = 270 * math.pi * 1e-3 ** 2 / (47e-3 * 32e-3)  # 0.564: default width 47 mm

_CSV_COLUMNS = ("x", "y", "radius", "vx", "vy", "omega")


def _ro(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class Assembly:
    """Discs of a 2D sample (per unit depth).

    pos    (N, 2) centre positions, m (x wrapped into [0, width) when periodic)
    radius (N,)   radii, m (> 0)
    width  lateral period, m; 0 means the lateral boundaries are not periodic
    vel    (N, 2) initial velocities, m/s (default zeros)
    omega  (N,)   initial angular velocities, rad/s (default zeros)

    Arrays are copied and made read-only; use :meth:`with_state` for a changed copy.
    """
    pos: np.ndarray
    radius: np.ndarray
    width: float = 0.0
    vel: np.ndarray = field(default=None)
    omega: np.ndarray = field(default=None)

    def __post_init__(self):
        pos = np.array(self.pos, dtype=float)
        if pos.size == 0:
            pos = pos.reshape(0, 2)
        if pos.ndim != 2 or pos.shape[1] != 2:
            raise ValueError(f"Assembly.pos: shape {np.shape(self.pos)}, need (N, 2)")
        n = pos.shape[0]
        radius = np.array(np.broadcast_to(np.asarray(self.radius, dtype=float), (n,)))
        width = float(self.width)
        if not (math.isfinite(width) and width >= 0):
            raise ValueError(f"Assembly.width = {self.width!r}: must be a finite length >= 0 in m "
                             "(0 = not periodic)")
        if not np.all(np.isfinite(pos)):
            raise ValueError("Assembly.pos: positions must be finite")
        if not np.all(radius > 0) or not np.all(np.isfinite(radius)):
            k = int(np.flatnonzero(~(radius > 0) | ~np.isfinite(radius))[0])
            raise ValueError(f"Assembly.radius[{k}] = {radius[k]!r}: radii must be positive lengths in m")
        if width > 0:
            pos[:, 0] = np.mod(pos[:, 0], width)
            pos[pos[:, 0] >= width, 0] = 0.0     # np.mod can round up to width
        vel = np.zeros((n, 2)) if self.vel is None else np.array(self.vel, dtype=float)
        if vel.shape != (n, 2):
            raise ValueError(f"Assembly.vel: shape {vel.shape}, need ({n}, 2)")
        omega = np.zeros(n) if self.omega is None else np.array(self.omega, dtype=float)
        if omega.shape != (n,):
            raise ValueError(f"Assembly.omega: shape {omega.shape}, need ({n},)")
        for name, val in (("pos", pos), ("radius", radius), ("vel", vel), ("omega", omega)):
            object.__setattr__(self, name, _ro(val))
        object.__setattr__(self, "width", width)

    # --- extents ----------------------------------------------------------------------
    @property
    def n(self) -> int:
        return int(self.pos.shape[0])

    def __len__(self) -> int:
        return self.n

    @property
    def periodic(self) -> bool:
        return self.width > 0

    @property
    def y_bottom(self) -> float:
        """Lowest disc bottom, m (0 for the generators)."""
        return float((self.pos[:, 1] - self.radius).min())

    @property
    def y_top(self) -> float:
        """Highest disc top, m."""
        return float((self.pos[:, 1] + self.radius).max())

    @property
    def height(self) -> float:
        """Outer vertical extent y_top - y_bottom, m."""
        return self.y_top - self.y_bottom

    @property
    def y_min(self) -> float:
        """Lowest centre, m."""
        return float(self.pos[:, 1].min())

    @property
    def y_max(self) -> float:
        """Highest centre, m."""
        return float(self.pos[:, 1].max())

    # --- inertia (per unit depth) -----------------------------------------------------
    def mass(self, rho: float) -> np.ndarray:
        """Disc masses per unit depth, kg/m: rho * pi * R^2."""
        return float(rho) * math.pi * self.radius ** 2

    def inertia(self, rho: float) -> np.ndarray:
        """Disc moments of inertia per unit depth, kg m: m R^2 / 2."""
        return 0.5 * self.mass(rho) * self.radius ** 2

    def area_fraction(self) -> float:
        """Disc area over width * height (periodic assemblies only)."""
        if not self.periodic:
            raise ValueError("Assembly.area_fraction: needs a periodic width > 0")
        return float(np.sum(math.pi * self.radius ** 2) / (self.width * self.height))

    def with_state(self, pos=None, vel=None, omega=None) -> "Assembly":
        """A copy with some of pos, vel, omega replaced."""
        return replace(self, pos=self.pos if pos is None else pos,
                       vel=self.vel if vel is None else vel,
                       omega=self.omega if omega is None else omega)


# --- random generator ------------------------------------------------------------------
_mi = min_image   # the deposition box is always periodic (w > 0)


@njit(cache=True, inline="always")
def _column(x, w, cw, nxc):
    """Grid column of abscissa x (any image), in [0, nxc)."""
    return min(max(int(wrap_period(x, w) / cw), 0), nxc - 1)


@njit(cache=True, inline="always")
def _row(y, ch):
    """Grid row of height y (rows below 0 count as row 0)."""
    return max(int(np.floor(y / ch)), 0)


@njit(cache=True)
def _columns_near(c, reach, nxc, out):
    """The distinct columns within ``reach`` of column c (periodic) into out; their count."""
    if 2 * reach + 1 >= nxc:
        for q in range(nxc):
            out[q] = q
        return nxc
    for d in range(-reach, reach + 1):
        out[d + reach] = (c + d) % nxc
    return 2 * reach + 1


@njit(cache=True, inline="always")
def _rand(lo, hi, bh, bl, j):
    """The j-th double (0-based) after the state (bh, bl) of numpy's PCG64 stream."""
    sh, sl = _pcg.jump(lo, hi, bh, bl, j + 1)
    return _pcg.double_of(sh, sl)


@njit(cache=True)
def _deposit(n, w, r0, y_cap, g_min, g_max, p_stick, floor_rough, state, max_drops, max_events):
    """Rain-model deposition of n equal discs of radius r0, periodic in x (period w).

    Each drop: a disc enters above the pile at a random x and falls straight down.
    Its contact distance with disc k is 2 r0 + g_k, g_k ~ U(g_min, g_max), drawn afresh
    for each drop; with the floor it is a rest height r0 + U(0, floor_rough). On each new
    disc contact it sticks with probability p_stick; otherwise it rolls downhill around the
    disc it rests on (keeping that distance) until it (a) sits stably between two discs,
    (b) reaches the floor, (c) passes the support's equator and falls again, or (d) meets
    another disc: that contact again sticks with p_stick, else the disc rolls on the new
    support if rolling there separates it from the old one, and is wedged (stops) if not.
    A disc whose rest centre is above y_cap is discarded and another one dropped.

    Randoms: numpy's PCG64 stream from ``state`` (dem.pcg64.initial_state), read in the order
    of the plain algorithm: per drop, g_k of every deposited disc k in index order, then x,
    the floor height and the stick draws. Only the g_k of discs near the drop are computed
    (dem.pcg64 reads any offset), and the discs are found through a cell grid, not by a scan
    of the pile; ties go to the lowest index, as the scan's first-found. So the placement is
    the scan's to the bit (tests/test_deposit_grid.py) at O(1) work per drop.
    Returns (pos, m placed, randoms used, drops, status): status 0 done, 2 too many drops.
    """
    pos = np.zeros((n, 2))
    m = 0
    ku = 0
    drops = 0
    ymax = r0
    tol = 1e-9
    half_pi = 0.5 * np.pi
    dmin = 2.0 * r0 + g_min
    # cells a little wider than the largest contact distance 2 r0 + g_max, so a disc that can
    # meet a falling one is in a neighbouring column, and one that can meet a rolling one
    # (centres <= 2 (2 r0 + g_max) apart) is within two cells
    cs = (2.0 * r0 + g_max) * (1.0 + 1e-6)
    nxc = max(int(w / cs), 1)
    cw = w / nxc
    ch = cs
    nrows = 64
    head = -np.ones(nrows * nxc, np.int32)
    nxt = -np.ones(n, np.int32)
    cols = np.empty(5, np.int64)
    lo, hi = _pcg.jump_tables(state[2], state[3], (n + max_events + 4) // _pcg.TABLE_LO + 2)
    bh, bl = state[0], state[1]        # the state before draw number ku
    while m < n:
        if drops >= max_drops:
            return pos, m, ku, drops, 2
        drops += 1
        ku0 = ku
        ku += m                        # g_k of discs 0..m-1: draws ku0 .. ku0 + m - 1
        x = _rand(lo, hi, bh, bl, ku - ku0) * w
        ku += 1
        yfl = r0 + floor_rough * _rand(lo, hi, bh, bl, ku - ku0)
        ku += 1
        y = max(ymax, yfl) + 4.0 * r0
        mode = 0          # 0 falling, 1 rolling around `sup`
        sup = -1
        s = 1.0
        done = False
        for _ev in range(max_events):
            if mode == 0:
                best = yfl
                bi = -1
                ytop = y + tol * r0
                nc = _columns_near(_column(x, w, cw, nxc), 1, nxc, cols)
                r = min(_row(ytop, ch), nrows - 1)
                # rows downwards; a disc in row r lies below (r + 1) ch, so meets below that + cs
                while r >= 0 and (r + 1) * ch + cs > best:
                    for q in range(nc):
                        k = head[r * nxc + cols[q]]
                        while k >= 0:
                            dx = _mi(x - pos[k, 0], w)
                            dk = 2.0 * r0 + g_min + (g_max - g_min) * _rand(lo, hi, bh, bl, k)
                            if abs(dx) < dk:
                                yc = pos[k, 1] + np.sqrt(dk * dk - dx * dx)
                                if yc <= ytop and (yc > best or (yc == best and bi >= 0
                                                                 and k < bi)):
                                    best = yc
                                    bi = k
                            k = nxt[k]
                    r -= 1
                y = best
                if bi < 0:            # on the floor
                    done = True
                    break
                if _rand(lo, hi, bh, bl, ku - ku0) < p_stick:
                    ku += 1
                    done = True
                    break
                ku += 1
                sup = bi
                mode = 1
                dx = _mi(x - pos[sup, 0], w)
                if dx > 0.0:
                    s = 1.0
                elif dx < 0.0:
                    s = -1.0
                else:
                    s = 1.0 if (ku % 2) == 0 else -1.0
            else:
                cx = pos[sup, 0]
                cy = pos[sup, 1]
                rr = 2.0 * r0 + g_min + (g_max - g_min) * _rand(lo, hi, bh, bl, sup)
                dx = _mi(x - cx, w)
                th0 = np.arctan2(s * dx, y - cy)
                thbest = half_pi
                ev = -2
                c = (yfl - cy) / rr
                if c > -1.0 and c < 1.0:
                    thf = np.arccos(c)
                    if thf > th0 + tol and thf < thbest:
                        thbest = thf
                        ev = -1
                nc = _columns_near(_column(cx, w, cw, nxc), 2, nxc, cols)
                for r in range(_row(cy - 2.0 * cs, ch), min(_row(cy + 2.0 * cs, ch), nrows - 1) + 1):
                    for qc in range(nc):
                        k = head[r * nxc + cols[qc]]
                        while k >= 0:
                            if k == sup:
                                k = nxt[k]
                                continue
                            kx = cx + _mi(pos[k, 0] - cx, w)
                            ky = pos[k, 1]
                            ex = kx - cx
                            ey = ky - cy
                            d2 = ex * ex + ey * ey
                            rk = 2.0 * r0 + g_min + (g_max - g_min) * _rand(lo, hi, bh, bl, k)
                            if d2 > (rr + rk) * (rr + rk) or d2 == 0.0:
                                k = nxt[k]
                                continue
                            d = np.sqrt(d2)
                            if d < abs(rr - rk):
                                k = nxt[k]
                                continue
                            a = (rr * rr - rk * rk + d2) / (2.0 * d)
                            h = np.sqrt(max(rr * rr - a * a, 0.0))
                            mx = a * ex / d
                            my = a * ey / d
                            for q in range(2):
                                sg = 1.0 if q == 0 else -1.0
                                px = mx + sg * h * ey / d
                                py = my - sg * h * ex / d
                                th = np.arctan2(s * px, py)
                                # the scan's first-found minimum: ties to the lower index
                                if th > th0 + tol and (th < thbest or (th == thbest and ev >= 0
                                                                        and k < ev)):
                                    thbest = th
                                    ev = k
                            k = nxt[k]
                x = cx + s * rr * np.sin(thbest)
                y = cy + rr * np.cos(thbest)
                if ev == -2:           # past the equator: fall again
                    x += s * tol * r0
                    mode = 0
                    continue
                if ev == -1:           # reached the floor
                    y = max(y, yfl)
                    done = True
                    break
                # contact with disc ev while rolling on sup
                dxs = _mi(x - cx, w)
                dxe = _mi(x - pos[ev, 0], w)
                if dxs * dxe < 0.0:    # cradled between the two: stable
                    done = True
                    break
                if _rand(lo, hi, bh, bl, ku - ku0) < p_stick:
                    ku += 1
                    done = True
                    break
                ku += 1
                dye = y - pos[ev, 1]
                if dye <= 0.0:         # hit the underside of ev: wedged
                    done = True
                    break
                se = 1.0 if dxe > 0.0 else -1.0
                # downhill tangent on ev; roll there only if it moves away from sup
                tx = se * dye
                ty = -se * dxe
                if tx * dxs + ty * (y - cy) <= 0.0:
                    done = True
                    break
                sup = ev
                s = se
        bh, bl = _pcg.jump(lo, hi, bh, bl, ku - ku0)       # the next drop's first draw
        if not done:
            continue
        if y > y_cap:
            continue
        # safety: keep the minimum gap (guards against rounding in the event geometry)
        ok = True
        nc = _columns_near(_column(x, w, cw, nxc), 1, nxc, cols)
        for r in range(_row(y - cs, ch), min(_row(y + cs, ch), nrows - 1) + 1):
            for q in range(nc):
                k = head[r * nxc + cols[q]]
                while k >= 0:
                    dx = _mi(x - pos[k, 0], w)
                    dy = y - pos[k, 1]
                    if dx * dx + dy * dy < dmin * dmin * (1.0 - 1e-12):
                        ok = False
                    k = nxt[k]
        if not ok:
            continue
        pos[m, 0] = wrap_period(x, w)
        pos[m, 1] = y
        if y > ymax:
            ymax = y
        r = _row(y, ch)
        if r >= nrows:                 # the pile outgrew the grid: more rows
            grown = -np.ones(max(2 * nrows, r + 1) * nxc, np.int32)
            grown[:head.size] = head
            head = grown
            nrows = head.size // nxc
        cell = r * nxc + _column(pos[m, 0], w, cw, nxc)
        nxt[m] = head[cell]
        head[cell] = m
        m += 1
    return pos, m, ku, drops, 0


def _positive(name, val):
    val = float(val)
    if not (math.isfinite(val) and val > 0):
        raise ValueError(f"random_assembly.{name} = {val!r}: must be a positive finite number")
    return val


def default_width(n: int = 270, radius: float = 1e-3, length: float = 32e-3) -> float:
    """Width (m) giving the calibrated area fraction n pi R^2 / (width length); 47 mm for Trent's."""
    return n * math.pi * radius ** 2 / (AREA_FRACTION * length)


def _deposit_lowest(n, width, radius, g_min, g_max, p_stick, floor_roughness, entropy,
                    max_drops_per_disc):
    """The n lowest discs of a deposit of EXTRA * n, shifted so the lowest bottom is y = 0.
    Randoms: ``np.random.default_rng(entropy)``'s stream (read at the offsets of _deposit)."""
    n_dep = int(math.ceil(EXTRA * n))
    max_drops = int(max_drops_per_disc) * n_dep
    state = np.array(_pcg.initial_state(entropy), np.uint64)
    pos, m, _used, drops, status = _deposit(n_dep, width, radius, np.inf, g_min, g_max, p_stick,
                                            floor_roughness, state, max_drops, 64)
    if status == 2:
        raise ValueError(f"random_assembly: placed only {m} of {n_dep} discs after {drops} drops "
                         f"(width {width!r} m); raise max_drops_per_disc or p_stick")
    pos = pos[np.sort(np.argsort(pos[:, 1], kind="stable")[:n])]
    pos[:, 1] -= pos[:, 1].min() - radius
    return pos


ORDERS = ("deposition", "bands")    # disc numberings of random_assembly


def band_order(pos, band: float) -> np.ndarray:
    """The permutation numbering discs row by row: rows ``band`` m high from y = 0 upwards, x
    increasing within a row (ties keep their order). Bonded neighbours then sit within about
    two rows of discs in memory, as in the hex lattice."""
    pos = np.asarray(pos, float)
    return np.lexsort((pos[:, 0], np.floor(pos[:, 1] / band)))


class HeightFitError(ValueError):
    """No deposit of a seed's ``max_trials`` topped out within the length tolerance."""


def random_assembly(n: int = 270, radius: float = 1e-3, length=32e-3, width=None,
                    seed: int = 0, g_min=None, g_max=None, p_stick: float = P_STICK,
                    floor_roughness=None, length_tolerance=None, max_trials: int = 200,
                    max_drops_per_disc: int = 20, order: str = "deposition") -> Assembly:
    """A random, non-touching assembly of ``n`` equal discs, periodic in x.

    Rain-model deposition with restructuring (see :func:`_deposit` and docs/assembly.md):
    1.75 n discs are rained onto a floor and the n lowest kept, so the top is a cut through
    the deposit; the bottom of the lowest disc is at y = 0. To fill a sample of length L,
    deposits are redrawn until the highest disc top lies in [L - length_tolerance, L].

    n          number of discs (270)
    radius     disc radius R, m (1e-3)
    length     sample length L, m (32e-3); None: one deposit, height whatever n discs fill
    width      lateral period, m (None: :func:`default_width`, 47e-3 for the defaults)
    seed       integer seed; trial t of the height fit uses np.random.default_rng([seed, t]),
               so the same arguments always give the same assembly
    g_min      minimum surface gap between any two discs, m (None: 0.005 R); min_gap >= g_min
    g_max      largest rest gap of a falling disc on another, m (None: 0.267 R)
    p_stick    probability that a new contact arrests the falling disc (0.35)
    floor_roughness  spread of the rest height of discs on the floor, m (None: 0.05 R)
    length_tolerance  accepted shortfall of the top below L, m (None: R / 2)
    max_trials       deposits tried for the height fit before a ValueError
    max_drops_per_disc  give up (ValueError) after 1.75 n times this many drops
    order      disc numbering: "deposition" (the order the discs landed in, roughly by height;
               the default, which every study so far used) or "bands" (:func:`band_order`: rows
               one diameter high, x within a row). The packing is the same; "bands" keeps
               neighbours close in memory, so the engine's steps run 1.36-1.61 x faster at 1e5-1e6
               discs (BENCHMARKS.md). Elastic runs agree to round-off; where bonds break and
               discs collide the round-off then grows, as in any such run (tests/test_numbering.py)

    With the defaults, over seeds 0-19, the bond counts are 402 +/- 7 at a gap cutoff of
    R/4 and 482 +/- 6 at R/2 (Trent's Figs. 2 and 3: 397 and 480); docs/assembly.md has
    the statistics.
    """
    n = int(n)
    if n < 1:
        raise ValueError(f"random_assembly.n = {n!r}: need at least one disc")
    if order not in ORDERS:
        raise ValueError(f"random_assembly.order = {order!r}: must be one of {', '.join(ORDERS)}")
    seed = int(seed)
    if seed < 0:
        raise ValueError(f"random_assembly.seed = {seed!r}: must be an integer >= 0")
    radius = _positive("radius", radius)
    if length is not None:
        length = _positive("length", length)
    g_min = G_MIN_R * radius if g_min is None else _positive("g_min", g_min)
    g_max = G_MAX_R * radius if g_max is None else _positive("g_max", g_max)
    if g_max < g_min:
        raise ValueError(f"random_assembly: g_max = {g_max!r} m must be >= g_min = {g_min!r} m")
    p_stick = float(p_stick)
    if not 0.0 <= p_stick <= 1.0:
        raise ValueError(f"random_assembly.p_stick = {p_stick!r}: must be a probability in [0, 1]")
    floor_roughness = FLOOR_ROUGHNESS_R * radius if floor_roughness is None else float(floor_roughness)
    if not (math.isfinite(floor_roughness) and floor_roughness >= 0):
        raise ValueError(f"random_assembly.floor_roughness = {floor_roughness!r}: must be >= 0 m")
    tol = 0.5 * radius if length_tolerance is None else _positive("length_tolerance", length_tolerance)
    if int(max_drops_per_disc) < 1 or int(max_trials) < 1:
        raise ValueError("random_assembly: max_trials and max_drops_per_disc must be >= 1")
    if width is None:
        width = default_width(n, radius, 32e-3 if length is None else length)
    width = _positive("width", width)
    w_min = 3 * (2 * radius + g_max)
    if width < w_min:
        raise ValueError(f"random_assembly.width = {width:.4g} m: below 3 (2 R + g_max) = "
                         f"{w_min:.4g} m needed by the periodic neighbour search")
    if length is not None and length < 2 * radius:
        raise ValueError(f"random_assembly.length = {length!r} m: shorter than a disc diameter")
    tops = []
    for trial in range(int(max_trials) if length is not None else 1):
        pos = _deposit_lowest(n, width, radius, g_min, g_max, p_stick, floor_roughness,
                              [seed, trial], max_drops_per_disc)
        top = float(pos[:, 1].max()) + radius
        tops.append(top)
        if length is None or length - tol <= top <= length:
            break
    else:
        raise HeightFitError(f"random_assembly: in {max_trials} deposits the top of {n} discs in a "
                         f"width of {width:.4g} m never fell in [{length - tol:.4g}, {length:.4g}] m "
                         f"(mean {np.mean(tops):.4g} m); adjust width or length_tolerance")
    if order == "bands":
        pos = pos[band_order(pos, 2.0 * radius)]
    asm = Assembly(pos, np.full(n, radius), width)
    g = min_gap(asm)
    if not g >= g_min * (1 - 1e-9):            # pragma: no cover - guarded in the kernel
        raise RuntimeError(f"random_assembly: minimum gap {g!r} m below g_min = {g_min!r} m")
    return asm


# --- regular lattice ---------------------------------------------------------------------
def hex_lattice(nx: int, ny: int, radius: float, gap: float) -> Assembly:
    """A triangular (hexagonal close-packed pattern) lattice, periodic in x.

    ``ny`` rows of ``nx`` discs; centre spacing a = 2 R + gap along rows, rows spaced
    a sqrt(3)/2 and odd rows shifted by a/2, so every nearest-neighbour pair (periodic
    images included) has surface gap ``gap``. width = nx * a; the bottom of the lowest row
    is at y = 0. nx >= 3 keeps the periodic neighbours distinct.
    """
    nx, ny = int(nx), int(ny)
    if nx < 3 or ny < 1:
        raise ValueError(f"hex_lattice: nx = {nx}, ny = {ny}; need nx >= 3 and ny >= 1")
    radius = float(radius)
    gap = float(gap)
    if not radius > 0:
        raise ValueError(f"hex_lattice.radius = {radius!r}: must be a positive length in m")
    if not gap >= 0:
        raise ValueError(f"hex_lattice.gap = {gap!r}: must be a length >= 0 in m")
    a = 2 * radius + gap
    ii, jj = np.meshgrid(np.arange(nx), np.arange(ny))
    x = (ii + 0.5 + 0.5 * (jj % 2)) * a
    y = radius + jj * a * math.sqrt(3) / 2
    pos = np.column_stack([x.ravel(), y.ravel()])
    return Assembly(pos, np.full(pos.shape[0], radius), nx * a)


# --- neighbours ------------------------------------------------------------------------
def branch_vector(assembly: Assembly, i, j) -> np.ndarray:
    """x_j - x_i, minimum image in x when periodic; (..., 2) for index arrays."""
    return branch(assembly.pos, assembly.width, i, j)


def crosses_boundary(assembly: Assembly, i, j) -> np.ndarray:
    """True where the minimum-image bond i-j crosses the periodic x boundary."""
    i = np.asarray(i)
    j = np.asarray(j)
    if assembly.width <= 0:
        return np.zeros(np.broadcast(i, j).shape, dtype=bool)
    direct = assembly.pos[j, 0] - assembly.pos[i, 0]
    return np.abs(direct - branch_vector(assembly, i, j)[..., 0]) > 0.5 * assembly.width


def find_pairs(assembly: Assembly, cutoff_gap: float):
    """Every pair with surface gap |x_j - x_i| - R_i - R_j < cutoff_gap (minimum image).

    Returns (i, j, gap): int64, int64, float64 arrays with i < j, sorted by (i, j).
    """
    cutoff_gap = float(cutoff_gap)
    if not math.isfinite(cutoff_gap):
        raise ValueError(f"find_pairs.cutoff_gap = {cutoff_gap!r}: must be a finite length in m")
    n = assembly.n
    empty = (np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0))
    if n < 2:
        return empty
    rmax = float(assembly.radius.max())
    reach = 2 * rmax + cutoff_gap
    if reach <= 0:
        return empty
    pos = assembly.pos
    w = assembly.width
    y = pos[:, 1] - pos[:, 1].min()
    if w > 0:
        if reach >= 0.5 * w:
            raise ValueError(f"find_pairs: search distance 2 R_max + cutoff = {reach:.4g} m is not "
                             f"below half the periodic width ({w:.4g} m)")
        box_y = float(y.max()) + 2 * reach + 1.0
        tree = cKDTree(np.column_stack([pos[:, 0], y]), boxsize=[w, box_y])
    else:
        tree = cKDTree(np.column_stack([pos[:, 0], y]))
    pairs = tree.query_pairs(reach * (1 + 1e-12), output_type="ndarray")
    if pairs.size == 0:
        return empty
    i = pairs[:, 0].astype(np.int64)
    j = pairs[:, 1].astype(np.int64)
    swap = i > j
    i[swap], j[swap] = j[swap], i[swap]
    d = branch_vector(assembly, i, j)
    gap = np.hypot(d[:, 0], d[:, 1]) - assembly.radius[i] - assembly.radius[j]
    keep = gap < cutoff_gap
    i, j, gap = i[keep], j[keep], gap[keep]
    order = np.lexsort((j, i))
    return i[order], j[order], gap[order]


def min_gap(assembly: Assembly) -> float:
    """Smallest surface gap over all pairs (minimum image), m; inf for fewer than 2 discs."""
    n = assembly.n
    if n < 2:
        return math.inf
    pos = assembly.pos
    w = assembly.width
    y = pos[:, 1] - pos[:, 1].min()
    if w > 0:
        tree = cKDTree(np.column_stack([pos[:, 0], y]), boxsize=[w, float(y.max()) + w + 1.0])
    else:
        tree = cKDTree(np.column_stack([pos[:, 0], y]))
    d, k = tree.query(np.column_stack([pos[:, 0], y]), k=2)
    # upper bound from the nearest centres, then an exact search below that bound
    bound = float(np.min(d[:, 1] - assembly.radius - assembly.radius[k[:, 1]]))
    rmax = float(assembly.radius.max())
    cut = bound + 1e-9 * rmax
    if w > 0:
        cut = min(cut, 0.5 * w * (1 - 1e-9) - 2 * rmax)
    _, _, gap = find_pairs(assembly, cut)
    return min(float(gap.min()), bound) if gap.size else bound


def lowest(assembly: Assembly, k: int = 20) -> np.ndarray:
    """Indices of the k lowest discs (by centre y, ties by x), lowest first."""
    k = int(k)
    if not 0 <= k <= assembly.n:
        raise ValueError(f"lowest: k = {k} must be between 0 and N = {assembly.n}")
    return np.lexsort((assembly.pos[:, 0], assembly.pos[:, 1]))[:k].astype(np.int64)


# --- CSV -------------------------------------------------------------------------------
def write_csv(assembly: Assembly, path) -> Path:
    """Columns x, y, radius, vx, vy, omega (SI); the width in a '# width = ...' line."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as fh:
        fh.write("# bondwave assembly; SI units: x, y, radius in m, vx, vy in m/s, omega in rad/s\n")
        fh.write(f"# width = {assembly.width!r}\n")
        wr = csv.writer(fh)
        wr.writerow(_CSV_COLUMNS)
        for p, r, v, om in zip(assembly.pos, assembly.radius, assembly.vel, assembly.omega):
            wr.writerow([repr(float(p[0])), repr(float(p[1])), repr(float(r)),
                         repr(float(v[0])), repr(float(v[1])), repr(float(om))])
    return path


def read_csv(path, width=None, field: str = "assembly.csv.path") -> Assembly:
    """Read an assembly written by :func:`write_csv` (or by hand).

    A header row names the columns: x, y, radius required; vx, vy (both or neither) and
    omega optional; values in SI units, separated by commas (a UTF-8 byte-order mark is
    allowed). Lines starting with '#' are comments; a comment '# width = <m>' sets the
    periodic width, which the ``width`` argument overrides (absent both, the assembly is
    not periodic). Every defect is a ConfigError (a ValueError) naming ``field``, the file
    and the line and column: a missing file, a directory, an empty file or header only, a
    missing, unknown or repeated column, a ';' separator, a short or long row, a value that
    is not a finite number, a radius <= 0, overlapping or duplicate discs.
    """
    path = Path(path)

    def bad(msg):
        return ConfigError(f"{field} = {str(path)!r}: {msg}")

    if path.is_dir():
        raise bad("is a directory; give the CSV file of the assembly")
    try:
        text_all = path.read_bytes().decode("utf-8-sig")
    except FileNotFoundError:
        raise bad("no such file (a relative path in a config is relative to the config file's "
                  "folder)") from None
    except UnicodeDecodeError as exc:
        raise bad(f"byte {exc.start} is not UTF-8 text; an assembly must be a CSV text file") from None
    except OSError as exc:
        raise bad(f"cannot be read ({exc.strerror})") from None
    file_width = None
    header = None
    header_line = 0
    rows = []
    for lineno, line in enumerate(text_all.splitlines(), start=1):
        text = line.strip()
        if not text:
            continue
        if text.startswith("#"):
            body = text.lstrip("#").strip()
            if "=" in body:
                key, _, val = body.partition("=")
                if key.strip().lower() == "width":
                    try:
                        file_width = float(val)
                    except ValueError:
                        raise bad(f"line {lineno}: width = {val.strip()!r} is not a number") from None
            continue
        fields = next(csv.reader([text]))
        if header is None:
            if len(fields) == 1 and ";" in text:
                raise bad(f"line {lineno}: columns are separated by ';'; use commas "
                          "(x,y,radius,...)")
            header = [f.strip().lower() for f in fields]
            header_line = lineno
            continue
        rows.append((lineno, fields))
    if header is None:
        raise bad("no header row (the file is empty or only comments; need columns x, y, radius)")
    for c in header:
        if c not in _CSV_COLUMNS:
            raise bad(f"line {header_line}: unknown column {c!r}; allowed columns are "
                      f"{', '.join(_CSV_COLUMNS)}")
    dup = {c for c in header if header.count(c) > 1}
    if dup:
        raise bad(f"line {header_line}: duplicate column(s) {sorted(dup)}")
    for c in ("x", "y", "radius"):
        if c not in header:
            raise bad(f"missing column {c!r} (header on line {header_line}: {header})")
    if ("vx" in header) != ("vy" in header):
        missing = "vy" if "vx" in header else "vx"
        raise bad(f"missing column {missing!r}: give both vx and vy or neither")
    if not rows:
        raise bad("no data rows after the header")
    data = np.zeros((len(rows), len(header)))
    for r, (lineno, fields) in enumerate(rows):
        if len(fields) != len(header):
            raise bad(f"line {lineno}: {len(fields)} values, header has {len(header)} columns")
        for c, (name, val) in enumerate(zip(header, fields)):
            try:
                v = float(val)
            except ValueError:
                raise bad(f"line {lineno}, column {name!r}: {val.strip()!r} is not a number") from None
            if not math.isfinite(v):
                raise bad(f"line {lineno}, column {name!r}: {val.strip()!r} is not finite")
            data[r, c] = v
    col = {name: data[:, c] for c, name in enumerate(header)}
    bad_r = np.flatnonzero(col["radius"] <= 0)
    if bad_r.size:
        r = int(bad_r[0])
        raise bad(f"line {rows[r][0]}, column 'radius': {col['radius'][r]!r} m; radii must be positive")
    w = width if width is not None else (file_width if file_width is not None else 0.0)
    w = float(w)
    if not (math.isfinite(w) and w >= 0):
        raise bad(f"width = {w!r}: must be a length >= 0 in m (0 = not periodic)")
    vel = np.column_stack([col["vx"], col["vy"]]) if "vx" in col else None
    omega = col.get("omega")
    if w > 0 and 2 * float(col["radius"].max()) >= 0.5 * w:
        raise bad(f"width = {w!r} m is less than four times the largest radius")
    try:
        asm = Assembly(np.column_stack([col["x"], col["y"]]), col["radius"], w, vel, omega)
        i, j, gap = find_pairs(asm, 0.0)
    except ValueError as exc:          # e.g. coordinates too large for the neighbour search
        raise bad(str(exc)) from None
    if i.size:
        k = int(np.argmin(gap))
        same = "duplicate" if gap[k] <= -2 * min(asm.radius[i[k]], asm.radius[j[k]]) * (1 - 1e-12) \
            else "overlapping"
        raise bad(f"{same} discs on lines {rows[i[k]][0]} and {rows[j[k]][0]} "
                  f"(gap {gap[k]:.3g} m); discs must not overlap")
    return asm
