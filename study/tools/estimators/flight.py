"""Time of flight: arrival times of the first pulse against height, c = 1 / slope."""
from __future__ import annotations

import math

import numpy as np
from scipy import signal as _signal

from .base import Estimate, _parabolic, _regions, _use_mask


def _first_pulse(v, min_fraction):
    """(sign, start, peak, end) indices of the first lobe of v above min_fraction x max|v|.

    start/end are the last sample before / first sample after the peak at which
    sign*v <= 0 (the pulse's foot), or the record ends.
    """
    amp = np.max(np.abs(v))
    hit = np.flatnonzero(np.abs(v) >= min_fraction * amp)
    i = int(hit[0])
    sg = 1.0 if v[i] > 0 else -1.0
    s = sg * v
    j = i
    while j + 1 < s.size and s[j + 1] >= min_fraction * amp:
        j += 1
    ip = i + int(np.argmax(s[i:j + 1]))
    a = ip
    while a > 0 and s[a] > 0:
        a -= 1
    b = ip
    while b < s.size - 1 and s[b] > 0:
        b += 1
    return sg, a, ip, b


def arrival_times_threshold(t, V, fraction=0.5, *, min_fraction=0.5) -> np.ndarray:
    """Arrival time (s) of the first pulse in each region by amplitude threshold.

    t: (n_time,) s; V: (n_time, n_regions) m/s. For region k the first pulse is the
    first lobe of |v_k| above ``min_fraction`` x max|v_k| (same sign throughout); A_k
    is its peak |v|. The arrival is the upward crossing of ``fraction`` x A_k that
    immediately precedes that peak, linearly interpolated between samples (= the first
    time |v_k| reaches fraction x A_k for a clean signal; noise before is ignored).
    Returns (n_regions,) times.
    """
    t, V, _, _ = _regions(t, V)
    if not 0.0 < fraction < 1.0:
        raise ValueError(f"arrival_times_threshold: fraction = {fraction!r}: need 0 < fraction < 1")
    out = np.empty(V.shape[1])
    for k in range(V.shape[1]):
        sg, _, ip, _ = _first_pulse(V[:, k], min_fraction)
        s = sg * V[:, k]
        lev = fraction * s[ip]
        j = ip
        while j > 0 and s[j - 1] >= lev:
            j -= 1
        if j == 0:
            out[k] = t[0]
        else:
            out[k] = t[j - 1] + (lev - s[j - 1]) / (s[j] - s[j - 1]) * (t[j] - t[j - 1])
    return out


def arrival_times_xcorr(t, V, reference=0, *, min_fraction=0.5) -> np.ndarray:
    """Lag (s) of each region's first pulse relative to region ``reference`` by cross-correlation.

    Window (per region): the first pulse, from the last sample with sign*v <= 0 before
    its peak to the first such sample after it, where the first pulse is the first lobe
    above ``min_fraction`` x max|v_k| (as in arrival_times_threshold). Each windowed
    pulse (polarity normalised to positive, zero outside its window) is cross-correlated
    with the reference's; the lag maximising the correlation is refined by a parabola
    through the three correlation values around it. Returns (n_regions,) lags, 0 at the
    reference; a time-of-flight fit only needs differences, so lags serve as arrivals.
    """
    t, V, dt, _ = _regions(t, V)
    nreg = V.shape[1]
    if not -nreg <= int(reference) < nreg:
        raise ValueError(f"arrival_times_xcorr: reference = {reference!r}: no such region (have {nreg})")
    windows = []
    for k in range(nreg):
        sg, a, _, b = _first_pulse(V[:, k], min_fraction)
        windows.append((a, sg * V[a:b + 1, k]))
    ra, rseg = windows[int(reference)]
    out = np.empty(nreg)
    for k, (a, seg) in enumerate(windows):
        corr = _signal.correlate(seg, rseg, mode="full")
        lags = _signal.correlation_lags(seg.size, rseg.size, mode="full")
        m = int(np.argmax(corr))
        d = _parabolic(corr[m - 1], corr[m], corr[m + 1]) if 0 < m < corr.size - 1 else 0.0
        out[k] = (a - ra + lags[m] + d) * dt
    return out


def time_of_flight(heights, arrivals, *, time_resolution=0.0, method="time_of_flight") -> Estimate:
    """c = 1/slope of the least-squares line arrival time (s) vs height (m).

    heights: (n,) m; arrivals: (n,) s (n >= 3, at least 3 distinct heights).
    Uncertainty: u_c = c^2 SE(slope), SE = s / sqrt(sum (y - mean y)^2) with s^2 the
    residual variance SSR/(n-2), floored at time_resolution^2/12 (sampling
    quantisation; pass the sampling step dt in s).
    """
    y = np.asarray(heights, dtype=float).ravel()
    ta = np.asarray(arrivals, dtype=float).ravel()
    if y.shape != ta.shape:
        raise ValueError(f"{method}: {y.size} heights but {ta.size} arrival times")
    ok = np.isfinite(y) & np.isfinite(ta)
    y, ta = y[ok], ta[ok]
    if y.size < 3 or np.unique(y).size < 3:
        raise ValueError(f"{method}: need arrival times at >= 3 distinct heights for a slope and its "
                         f"standard error; got {y.size} finite point(s)")
    ym = y.mean()
    sxx = float(np.sum((y - ym) ** 2))
    slope = float(np.sum((y - ym) * (ta - ta.mean())) / sxx)
    intercept = float(ta.mean() - slope * ym)
    if not slope > 0:
        raise ValueError(f"{method}: arrival times do not increase with height (slope {slope:.4g} s/m)")
    resid = ta - (intercept + slope * y)
    s2 = max(float(np.sum(resid ** 2)) / (y.size - 2), time_resolution ** 2 / 12.0)
    se = math.sqrt(s2 / sxx)
    c = 1.0 / slope
    info = {"slope": slope, "slope_se": se, "intercept": intercept, "heights": y.tolist(),
            "arrivals": ta.tolist(), "residuals": resid.tolist(), "time_resolution": time_resolution}
    return Estimate(c, c * c * se, method, info)


def tof_threshold(t, V, heights, fraction=0.5, *, min_fraction=0.5, use=None) -> Estimate:
    """Time-of-flight speed from threshold arrivals (arrival_times_threshold + time_of_flight).

    heights: (n_regions,) m above the driven layer; ``use``: indices or boolean mask of
    regions to fit (default all). Regions closer than about c*tau/2 to the free surface
    (tau = pulse duration) see the reflected pulse superposed and pick late; exclude them.
    """
    t, V, dt, heights = _regions(t, V, heights)
    mask = _use_mask(use, V.shape[1])
    arr = arrival_times_threshold(t, V[:, mask], fraction, min_fraction=min_fraction)
    est = time_of_flight(heights[mask], arr, time_resolution=dt, method="tof_threshold")
    est.info.update(regions_used=np.flatnonzero(mask).tolist(), fraction=fraction)
    return est


def tof_xcorr(t, V, heights, reference=0, *, min_fraction=0.5, use=None) -> Estimate:
    """Time-of-flight speed from cross-correlation lags (arrival_times_xcorr + time_of_flight).

    ``reference`` indexes V's columns (it need not be among ``use``); other arguments as
    tof_threshold.
    """
    t, V, dt, heights = _regions(t, V, heights)
    mask = _use_mask(use, V.shape[1])
    lags = arrival_times_xcorr(t, V, reference, min_fraction=min_fraction)
    est = time_of_flight(heights[mask], lags[mask], time_resolution=dt, method="tof_xcorr")
    est.info.update(regions_used=np.flatnonzero(mask).tolist(), reference=int(reference))
    return est
