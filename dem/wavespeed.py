"""Macroscopic wave-speed estimators for a driven fixed-free column, each with an uncertainty.

Setting (Trent 1989): a column of acoustic length ``L`` (m) is driven at its bottom
by a short velocity pulse and then held fixed; its top is a free surface. Region
velocity histories ``V[:, k]`` (m/s) are recorded at times ``t`` (s, uniform step)
in horizontal bands at mean heights ``heights[k]`` (m) above the driven layer.

Estimators (all return :class:`Estimate`, value and uncertainty in m/s):

* :func:`resonance`     -- c = 4 L f, f the fundamental of the free-surface velocity.
* :func:`cycle_count`   -- c = 2 L n / (t_last - t_first), Trent's method.
* :func:`tof_threshold` -- time of flight, threshold picks vs height, c = 1/slope.
* :func:`tof_xcorr`     -- time of flight, cross-correlation lags vs height.

Estimators raise ``ValueError`` naming what is missing (flat or short signal, too
few extrema, ...); :func:`safe` turns that into a NaN estimate carrying the reason,
and :func:`all_estimates` runs all four that way. :func:`dalembert_fixed_free` (from
``common.exact``) is the exact 1-D solution used to verify them.
See docs/wavespeed.md for formulas, defaults and the uncertainty definitions.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy import fft as _fft
from scipy import signal as _signal

from common.exact import dalembert_fixed_free  # noqa: F401  (the exact solution lives in common)

__all__ = [
    "ESTIMATORS", "Estimate", "safe", "dalembert_fixed_free", "resonance", "cycle_count",
    "arrival_times_threshold", "arrival_times_xcorr", "time_of_flight", "tof_threshold",
    "tof_xcorr", "all_estimates",
]

ESTIMATORS = ("resonance", "cycle_count", "tof_threshold", "tof_xcorr")

# resonance(): empirical constants of the uncertainty model (see its docstring).
LEAKAGE_FRACTION = 0.005   # systematic part = this x (-6 dB full width of the peak)
NOISE_COEFFICIENT = 0.5    # noise part = this / (T_record * peak-to-background ratio)


@dataclass(frozen=True)
class Estimate:
    """A wave speed ``value`` (m/s) with a one-sigma ``uncertainty`` (m/s).

    ``method`` names the estimator; ``info`` holds its intermediate numbers (or, for a
    failed estimate, ``{"error": reason}`` with value and uncertainty NaN).
    """
    value: float
    uncertainty: float
    method: str
    info: dict = field(default_factory=dict, compare=False)

    @property
    def ok(self) -> bool:
        """True when the estimate is a finite number."""
        return bool(np.isfinite(self.value))


def safe(fn, *args, **kw) -> Estimate:
    """Call ``fn(*args, **kw)``; a ``ValueError`` becomes ``Estimate(nan, nan, name, {"error": msg})``.

    ``name`` is ``fn.__name__`` (also through ``functools.partial``). Other exceptions
    (programming errors) propagate.
    """
    name = getattr(getattr(fn, "func", fn), "__name__", repr(fn))
    try:
        return fn(*args, **kw)
    except ValueError as exc:
        return Estimate(math.nan, math.nan, name, {"error": str(exc)})


# ----------------------------------------------------------------------------- input checks

def _series(t, v, what="v", min_samples=8):
    """Validated float copies of a uniformly sampled record; returns (t, v, dt)."""
    t = np.asarray(t, dtype=float)
    v = np.asarray(v, dtype=float)
    if t.ndim != 1 or v.shape[:1] != t.shape:
        raise ValueError(f"{what}: t has shape {t.shape} and {what} {v.shape}; need the same length n_time")
    if t.size < min_samples:
        raise ValueError(f"{what}: record too short: {t.size} samples, need at least {min_samples}")
    if not np.all(np.isfinite(t)):
        raise ValueError(f"{what}: t contains non-finite times")
    bad = np.count_nonzero(~np.isfinite(v))
    if bad:
        raise ValueError(f"{what}: {bad} non-finite (NaN/inf) velocity samples")
    d = np.diff(t)
    dt = (t[-1] - t[0]) / (t.size - 1)
    if not dt > 0 or np.any(np.abs(d - dt) > 1e-3 * dt):
        raise ValueError(f"{what}: t must be strictly increasing with a uniform step "
                         f"(step range {d.min():.3g}..{d.max():.3g} s)")
    return t, v, dt


def _not_flat(v, what):
    if v.size == 0 or np.ptp(v) == 0.0:
        raise ValueError(f"{what}: signal is flat (all samples equal {v.flat[0] if v.size else 'n/a'}); "
                         "no wave to measure")


def _regions(t, V, heights=None):
    t, V, dt = _series(t, V, what="V")
    if V.ndim != 2:
        raise ValueError(f"V: shape {V.shape}; need (n_time, n_regions)")
    for k in range(V.shape[1]):
        _not_flat(V[:, k], f"V region index {k}")
    if heights is not None:
        heights = np.asarray(heights, dtype=float)
        if heights.shape != (V.shape[1],):
            raise ValueError(f"heights: shape {heights.shape}; need ({V.shape[1]},), one per region")
    return t, V, dt, heights


def _use_mask(use, n):
    if use is None:
        return np.ones(n, dtype=bool)
    use = np.asarray(use)
    if use.dtype == bool:
        if use.shape != (n,):
            raise ValueError(f"use: boolean mask of shape {use.shape}; need ({n},)")
        return use.copy()
    idx = use.astype(int).ravel()
    if np.any((idx < -n) | (idx >= n)):
        raise ValueError(f"use: region indices {idx.tolist()} out of range for {n} regions")
    mask = np.zeros(n, dtype=bool)
    mask[idx] = True
    return mask


def _parabolic(y0, y1, y2):
    """Vertex offset (in samples, within [-0.5, 0.5]) of the parabola through 3 points."""
    den = y0 - 2.0 * y1 + y2
    if den >= 0.0 or not np.isfinite(den):
        return 0.0
    return float(np.clip(0.5 * (y0 - y2) / den, -0.5, 0.5))


# ----------------------------------------------------------------------------- resonance

def resonance(t, v, length, *, pad=8, rel_height=0.2, min_snr=15.0, f_min=None, f_max=None,
              max_asymmetry=1.5) -> Estimate:
    """Wave speed c = 4 L f from the fundamental f (Hz) of the free-surface velocity.

    t: (n,) s, uniform step dt; v: (n,) m/s; length: acoustic length L in m.
    Spectrum |X|: Hann-weighted mean removed, Hann window, zero-padded to ``pad`` x n.
    Peak rule: the LOWEST local maximum at f > 0 (within [f_min, f_max] if given) with
    |X| >= ``rel_height`` x band maximum and >= ``min_snr`` x noise floor (median|X| /
    sqrt(ln 2)); refined by a parabola through ln|X| at its 3 bins. Refused (ValueError)
    rather than silently taking a harmonic: a peak below 2/T_record (T_record = n dt)
    unless f_min is given; content >= rel_height x peak below its main lobe; -6 dB
    half-widths differing by more than ``max_asymmetry`` (a clean line has both 1/T).

    Uncertainty (1 sigma; u_c = 4 L u_f)::

        u_f = sqrt((0.005 W)^2 + (0.5 / (T_record rho))^2)

    W = -6 dB full width of the peak (>= 2/T_record, the Hann width: the Rayleigh
    resolution); 0.005 W bounds the leakage bias of the interpolated peak (simulated:
    <= 0.0075/T for >= 2 periods); rho = peak / noise floor, and 0.5/(T rho) is the
    Monte-Carlo scatter of this estimator in white noise.
    """
    t, v, dt = _series(t, v, what="resonance: v", min_samples=16)
    _not_flat(v, "resonance: v")
    if not length > 0:
        raise ValueError(f"resonance: length = {length!r}: must be a positive length in m")
    n = t.size
    T = n * dt
    w = _signal.windows.hann(n, sym=False)
    x = (v - np.sum(v * w) / np.sum(w)) * w
    nfft = _fft.next_fast_len(int(pad) * n)
    X = np.abs(_fft.rfft(x, nfft))
    freqs = _fft.rfftfreq(nfft, dt)
    df = freqs[1]
    background = float(np.median(X[1:])) / math.sqrt(math.log(2.0))

    band = freqs > 0
    if f_min is not None:
        band &= freqs >= f_min
    if f_max is not None:
        band &= freqs <= f_max
    if not np.any(band):
        raise ValueError(f"resonance: empty frequency band [f_min={f_min}, f_max={f_max}] Hz")
    peaks, _ = _signal.find_peaks(X)
    peaks = peaks[band[peaks]]
    xmax = X[band].max()
    snr = X[peaks] / background if background > 0 else np.full(peaks.size, np.inf)
    good = peaks[(X[peaks] >= rel_height * xmax) & (snr >= min_snr)]
    if good.size == 0:
        raise ValueError("resonance: no significant spectral peak (need a local maximum >= "
                         f"{rel_height} x band maximum and >= {min_snr} x noise floor); signal is "
                         "noise-only, flat or too short")
    k = int(good[0])
    if f_min is None and freqs[k] < 2.0 / T:
        raise ValueError(f"resonance: record too short: lowest spectral peak at {freqs[k]:.4g} Hz is "
                         f"below 2/T_record = {2.0 / T:.4g} Hz (record {T:.4g} s holds fewer than 2 "
                         "periods of it); lengthen the record or pass f_min")
    below = band & (freqs < freqs[k] - 2.0 / T)
    if np.any(below) and X[below].max() >= rel_height * X[k]:
        fb = freqs[below][np.argmax(X[below])]
        raise ValueError(f"resonance: unresolved low-frequency content: |X| at {fb:.4g} Hz, below the "
                         f"main lobe of the lowest peak ({freqs[k]:.4g} Hz), reaches "
                         f"{X[below].max() / X[k]:.2f} x that peak (fundamental merged with DC: "
                         f"record {T:.4g} s too short, or a drift); lengthen the record or pass f_min")
    lx = np.log(np.maximum(X[k - 1:k + 2], np.finfo(float).tiny))
    f = (k + _parabolic(*lx)) * df

    half = X[k] / 2.0
    left = k
    while left > 0 and X[left] > half:
        left -= 1
    right = k
    while right < X.size - 1 and X[right] > half:
        right += 1

    def _cross(i, j):  # crossing of `half` between padded bins i and j
        return freqs[i] + (half - X[i]) * (freqs[j] - freqs[i]) / (X[j] - X[i]) if X[j] != X[i] else freqs[i]

    f_hi = _cross(right - 1, right)
    f_lo = _cross(left, left + 1) if left > 0 else 0.0
    width = f_hi - f_lo
    hw = (f - f_lo, f_hi - f)
    if not min(hw) > 0 or max(hw) / min(hw) > max_asymmetry:
        raise ValueError(f"resonance: distorted peak at {f:.4g} Hz: half-widths {hw[0]:.4g} / {hw[1]:.4g} Hz "
                         f"(a clean line has both ~1/T_record = {1.0 / T:.4g} Hz); unresolved neighbouring "
                         "components, e.g. a fundamental hidden by a too-short record")
    width = max(width, 2.0 / T)
    rho = float(X[k] / background) if background > 0 else math.inf
    u_sys = LEAKAGE_FRACTION * width
    u_noise = NOISE_COEFFICIENT / (T * rho)
    u_f = math.hypot(u_sys, u_noise)
    info = {
        "f": f, "u_f": u_f, "u_f_leakage": u_sys, "u_f_noise": u_noise, "peak_width": width,
        "rayleigh": 1.0 / T, "half_widths": hw, "t_record": T, "n_periods": f * T, "snr": rho,
        "candidate_peaks": freqs[good].tolist(), "length": length,
    }
    return Estimate(4.0 * length * f, 4.0 * length * u_f, "resonance", info)


# ----------------------------------------------------------------------------- cycle count

def _alternating_extrema(t, v, thr, pick, top_level):
    """Times/values of alternating-sign extrema of v beyond +-thr; see cycle_count for the rules."""
    s = np.where(v > thr, 1, np.where(v < -thr, -1, 0))
    idx = np.flatnonzero(s)
    if idx.size == 0:
        return np.empty(0), np.empty(0)
    # groups: maximal runs of same-sign lobes (sub-threshold gaps inside a group are ignored)
    change = np.flatnonzero(np.diff(s[idx]) != 0) + 1
    starts = np.concatenate([[0], change])
    ends = np.concatenate([change, [idx.size]])
    times, values = [], []
    n = v.size
    for a, b in zip(starts, ends):
        i0, i1 = idx[a], idx[b - 1]
        if i0 == 0 or i1 == n - 1:
            continue   # lobe cut by the record start/end: its extremum is not trustworthy
        sg = s[i0]
        seg = sg * v[i0:i1 + 1]
        ip = i0 + int(np.argmax(seg))
        peak = sg * v[ip]
        if pick == "peak":
            tp = t[ip] + _parabolic(sg * v[ip - 1], peak, sg * v[ip + 1]) * (t[1] - t[0])
        else:  # "top": midpoint of the first and last crossings of top_level x peak
            lev = top_level * peak
            above = np.flatnonzero(seg >= lev) + i0
            j0, j1 = above[0], above[-1]
            y0, y1 = sg * v[j0 - 1], sg * v[j0]
            tl = t[j0 - 1] + (lev - y0) / (y1 - y0) * (t[j0] - t[j0 - 1]) if y1 != y0 else t[j0]
            y0, y1 = sg * v[j1], sg * v[j1 + 1]
            tr = t[j1] + (y0 - lev) / (y0 - y1) * (t[j1 + 1] - t[j1]) if y1 != y0 else t[j1]
            tp = 0.5 * (tl + tr)
        times.append(tp)
        values.append(v[ip])
    return np.array(times), np.array(values)


def cycle_count(t, v, length, n_cycles=None, t_start=None, *, min_fraction=0.3, pick="top",
                top_level=0.9) -> Estimate:
    """Trent's cycle count: c = 2 L n / (t_n - t_0) from n "complete cycles" of v.

    A complete cycle is the time between successive extrema of alternating sign of the
    free-surface velocity (a return trip 2 L; half the fundamental period).
    t: (n,) s, uniform step dt; v: (n,) m/s; length: L in m; n_cycles: number of cycles
    to use (default: all available); t_start: analyse only t >= t_start (s).
    Extrema: lobes where |v| > ``min_fraction`` x max|v| (max over t >= t_start);
    consecutive same-sign lobes are merged (keeps alternation, ignores wiggles); lobes
    touching the record ends are dropped. Time of a lobe: ``pick="top"`` (default) the
    midpoint of the first and last crossings of ``top_level`` x lobe peak (robust for
    flat-topped and noisy lobes); ``pick="peak"``: sample maximum refined by a parabola.

    Uncertainty (1 sigma): sqrt(u_scatter^2 + u_dt^2) with u_scatter = std(c_i)/sqrt(n)
    of the per-cycle speeds c_i = 2 L / (t_{i+1} - t_i) (0 when n = 1), and
    u_dt = c sqrt(2) dt / (t_n - t_0), each picked time taken as uncertain by one step dt.
    """
    t, v, dt = _series(t, v, what="cycle_count: v")
    if not length > 0:
        raise ValueError(f"cycle_count: length = {length!r}: must be a positive length in m")
    if pick not in ("top", "peak"):
        raise ValueError(f"cycle_count: pick = {pick!r}: allowed values are 'top', 'peak'")
    if n_cycles is not None and int(n_cycles) < 1:
        raise ValueError(f"cycle_count: n_cycles = {n_cycles!r}: must be >= 1")
    after = t >= t_start if t_start is not None else np.ones(t.size, dtype=bool)
    if np.count_nonzero(after) < 8:
        raise ValueError(f"cycle_count: record too short: fewer than 8 samples after t_start = {t_start} s")
    _not_flat(v[after], "cycle_count: v")
    # search the sub-record t >= t_start only: a lobe cut by t_start is dropped like one
    # cut by the record start
    ta, va = t[after], v[after]
    times, values = _alternating_extrema(ta, va, min_fraction * np.max(np.abs(va)), pick, top_level)
    need = 2 if n_cycles is None else int(n_cycles) + 1
    if times.size < need:
        raise ValueError(f"cycle_count: too few alternating extrema: found {times.size} above "
                         f"{min_fraction} x max|v| (t_start = {t_start}), need {need} for "
                         f"{need - 1} complete cycle(s)")
    if n_cycles is not None:
        times, values = times[:need], values[:need]
    n = times.size - 1
    span = times[-1] - times[0]
    c = 2.0 * length * n / span
    ci = 2.0 * length / np.diff(times)
    u_scatter = float(np.std(ci, ddof=1) / math.sqrt(n)) if n >= 2 else 0.0
    u_dt = c * math.sqrt(2.0) * dt / span
    k = np.arange(times.size)
    slope = np.polyfit(k, times, 1)[0] if n >= 2 else span
    info = {
        "n_cycles": n, "extremum_times": times.tolist(), "extremum_values": values.tolist(),
        "half_periods": np.diff(times).tolist(), "cycle_speeds": ci.tolist(),
        "u_scatter": u_scatter, "u_dt": u_dt, "c_linear_fit": 2.0 * length / slope,
        "t_start": t_start, "length": length, "pick": pick,
    }
    return Estimate(c, math.hypot(u_scatter, u_dt), "cycle_count", info)


# ----------------------------------------------------------------------------- time of flight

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


# ----------------------------------------------------------------------------- all of them

def all_estimates(t, V, heights, length, free_surface_index=-1, *, tof_exclude_free_surface=True,
                  options=None) -> dict:
    """Run every estimator in ESTIMATORS; returns {name: Estimate}, NaN + info["error"] on failure.

    t: (n_time,) s; V: (n_time, n_regions) m/s; heights: (n_regions,) m; length: L in m;
    free_surface_index: column of V used by resonance and cycle_count. The time-of-flight
    fits leave that region out when ``tof_exclude_free_surface`` (default; its first pulse
    overlaps its own reflection) and at least 3 regions remain. ``options`` maps an
    estimator name to extra keyword arguments for it.
    """
    options = dict(options or {})
    unknown = set(options) - set(ESTIMATORS)
    if unknown:
        raise ValueError(f"all_estimates: options for unknown estimator(s) {sorted(unknown)}; "
                         f"known: {ESTIMATORS}")
    V = np.asarray(V, dtype=float)
    if V.ndim != 2:
        return {name: Estimate(math.nan, math.nan, name, {"error": f"V: shape {V.shape}; need (n_time, n_regions)"})
                for name in ESTIMATORS}
    nreg = V.shape[1]
    out = {}
    try:
        vs = V[:, free_surface_index]
    except IndexError:
        msg = f"free_surface_index = {free_surface_index!r}: no such region (have {nreg})"
        out["resonance"] = Estimate(math.nan, math.nan, "resonance", {"error": msg})
        out["cycle_count"] = Estimate(math.nan, math.nan, "cycle_count", {"error": msg})
    else:
        out["resonance"] = safe(resonance, t, vs, length, **options.get("resonance", {}))
        out["cycle_count"] = safe(cycle_count, t, vs, length, **options.get("cycle_count", {}))
    tof_kw = {}
    if tof_exclude_free_surface and nreg - 1 >= 3 and -nreg <= free_surface_index < nreg:
        mask = np.ones(nreg, dtype=bool)
        mask[free_surface_index] = False
        tof_kw["use"] = mask
    out["tof_threshold"] = safe(tof_threshold, t, V, heights, **{**tof_kw, **options.get("tof_threshold", {})})
    out["tof_xcorr"] = safe(tof_xcorr, t, V, heights, **{**tof_kw, **options.get("tof_xcorr", {})})
    return {name: out[name] for name in ESTIMATORS}
