"""The rain-model deposition as first written (dem.assembly before the cell grid): every drop
scans every deposited disc, with the randoms as one array. It is the oracle of
tests/test_deposit_grid.py: the grid kernel must place every disc at the same bits."""
import numpy as np
from numba import njit

from dem.geometry import min_image as _mi


@njit(cache=True)
def deposit_reference(n, w, r0, y_cap, g_min, g_max, p_stick, floor_rough, u, max_drops, max_events):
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

    Randoms come from ``u`` (uniform [0, 1)). Returns (pos, m placed, randoms used,
    drops, status): status 0 done, 1 out of randoms, 2 too many drops.
    """
    pos = np.zeros((n, 2))
    dist = np.empty(n)
    m = 0
    ku = 0
    drops = 0
    ymax = r0
    tol = 1e-9
    half_pi = 0.5 * np.pi
    dmin = 2.0 * r0 + g_min
    while m < n:
        if drops >= max_drops:
            return pos, m, ku, drops, 2
        if ku + m + 2 + max_events > u.size:
            return pos, m, ku, drops, 1
        drops += 1
        for k in range(m):
            dist[k] = 2.0 * r0 + g_min + (g_max - g_min) * u[ku]
            ku += 1
        x = u[ku] * w
        ku += 1
        yfl = r0 + floor_rough * u[ku]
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
                for k in range(m):
                    dx = _mi(x - pos[k, 0], w)
                    if abs(dx) < dist[k]:
                        yc = pos[k, 1] + np.sqrt(dist[k] * dist[k] - dx * dx)
                        if yc > best and yc <= y + tol * r0:
                            best = yc
                            bi = k
                y = best
                if bi < 0:            # on the floor
                    done = True
                    break
                if u[ku] < p_stick:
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
                rr = dist[sup]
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
                for k in range(m):
                    if k == sup:
                        continue
                    kx = cx + _mi(pos[k, 0] - cx, w)
                    ky = pos[k, 1]
                    ex = kx - cx
                    ey = ky - cy
                    d2 = ex * ex + ey * ey
                    rk = dist[k]
                    if d2 > (rr + rk) * (rr + rk) or d2 == 0.0:
                        continue
                    d = np.sqrt(d2)
                    if d < abs(rr - rk):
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
                        if th > th0 + tol and th < thbest:
                            thbest = th
                            ev = k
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
                if u[ku] < p_stick:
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
        if not done:
            continue
        if y > y_cap:
            continue
        # safety: keep the minimum gap (guards against rounding in the event geometry)
        ok = True
        for k in range(m):
            dx = _mi(x - pos[k, 0], w)
            dy = y - pos[k, 1]
            if dx * dx + dy * dy < dmin * dmin * (1.0 - 1e-12):
                ok = False
                break
        if not ok:
            continue
        pos[m, 0] = x - w * np.floor(x / w)
        pos[m, 1] = y
        if y > ymax:
            ymax = y
        m += 1
    return pos, m, ku, drops, 0
