"""Dominant line: c = 4 L f, f the strongest spectral line of a long free-surface record."""
from __future__ import annotations

import math

import numpy as np
from scipy import fft as _fft
from scipy import signal as _signal

from .base import Estimate, _half_level_bins, _not_flat, _parabolic, _series

MIN_PERIODS = 20        # the found line must complete this many periods in the record
LEAK_FLOOR = 1e-3       # other peaks >= this x the dominant enter the leakage bound
MAX_LEAKERS = 400       # at most this many of them (the strongest)


def _kernel_slope(w, dt, pad):
    """|W'(f)| on the padded grid (f >= 0, Hz) and |W''(0)| of the window's transfer function
    W(f) = sum_n w_n cos(2 pi f x_n), x_n the sample times about the window centre."""
    x = (np.arange(w.size) - 0.5 * (w.size - 1)) * dt
    nfft = _fft.next_fast_len(int(pad) * w.size)
    # W'(f) = -2 pi sum w_n x_n sin(2 pi f x_n): the FFT of w x, re-centred
    Z = _fft.rfft(w * x, nfft) * np.exp(-2j * np.pi * _fft.rfftfreq(nfft, dt) * x[0])
    return np.abs(2 * np.pi * Z.imag), (2 * np.pi) ** 2 * float(np.sum(w * x * x))


def _mainlobe_halfwidth(w, dt, pad):
    """First minimum of |W(f)| above f = 0 (Hz): the window's main-lobe half-width."""
    nfft = _fft.next_fast_len(int(pad) * w.size)
    W = np.abs(_fft.rfft(w, nfft))
    k = 1
    while k < W.size - 1 and W[k + 1] < W[k]:
        k += 1
    return k / (nfft * dt)


def _spectrum(v, w, dt, pad):
    x = (v - np.sum(v * w) / np.sum(w)) * w
    nfft = _fft.next_fast_len(int(pad) * v.size)
    S = 2.0 * np.abs(_fft.rfft(x, nfft)) / np.sum(w)    # a line A cos(...) reads A at its peak
    return S, _fft.rfftfreq(nfft, dt)


def _refine(S, freqs, k):
    """Frequency and amplitude of the parabola through ln S at bins k-1, k, k+1."""
    y = np.log(np.maximum(S[k - 1:k + 2], np.finfo(float).tiny))
    d = _parabolic(*y)
    amp = math.exp(y[1] - 0.25 * (y[0] - y[2]) * d)
    return (k + d) * freqs[1], amp


def _halfwidth(S, k):
    """-6 dB full width of the peak at bin k, in bins (linear interpolation)."""
    half = 0.5 * S[k]
    a, b = _half_level_bins(S, k)
    lo = a + (half - S[a]) / (S[a + 1] - S[a]) if S[a + 1] != S[a] else a
    hi = b - (half - S[b]) / (S[b - 1] - S[b]) if S[b - 1] != S[b] else b
    return hi - lo


def _strongest(S, freqs, band):
    peaks, _ = _signal.find_peaks(S)
    peaks = peaks[band[peaks]]
    if peaks.size == 0:
        return None, peaks
    return int(peaks[np.argmax(S[peaks])]), peaks


def dominant_line(t, v, length, *, window="blackmanharris", pad=16, f_min=None, f_max=None,
                  t_start=None, t_end=None, min_periods=MIN_PERIODS) -> Estimate:
    """Wave speed c = 4 L f from the strongest spectral line f (Hz) of the free-surface velocity.

    t: (n,) s, uniform step dt; v: (n,) m/s; length: L in m (the caller's convention).
    Record: t_start <= t <= t_end (default: all). Spectrum S: window-weighted mean removed,
    ``window`` (any scipy.signal.get_window name or tuple; default the 4-term Blackman-Harris,
    -92 dB sidelobes, so a line's leakage onto another is < 3e-5 of it), zero-padded to
    ``pad`` x n, scaled so that a line A cos(w t + p) reads A. Line: the highest local maximum
    of S in [f_min, f_max] (default: above the window's DC main lobe, up to Nyquist), refined
    by a parabola through ln S (frequency and amplitude). Refused (ValueError) if the line
    completes fewer than ``min_periods`` periods in the record (names the record length and
    the needed one), or, with the default band, if S inside the DC main lobe exceeds it (a
    stronger line too slow for the record).

    Uncertainty (one bound, u_c = 4 L u_f): u_f = hypot(u_interp, u_leak). u_interp: the
    error of the same refinement on a pure tone at the found frequency on the same grid
    (worst phase, from four; includes its own negative-frequency image). u_leak: the worst-phase
    pull sum_j (A_j / A) |W'(f - f_j)| / |W''(0)| of every other peak j >= LEAK_FLOOR x A
    and of the images at -f_j (W: the window's transfer function). ``info["resolution"]``
    = 1/T_record (Rayleigh) and ``info["mainlobe_halfwidth"]``: lines closer than that are
    not separated; ``info["width_ratio"]``: the peak's -6 dB width over a pure tone's (1 for
    one line; above ~1.1 the peak holds unresolved lines and its position then depends on
    the record length). The strongest other peak is reported (``runner_up_*``): a split fundamental
    shows as a runner-up ratio near 1.
    """
    t, v, dt = _series(t, v, what="dominant_line: v", min_samples=16)
    if not length > 0:
        raise ValueError(f"dominant_line: length = {length!r}: must be a positive length in m")
    if not min_periods > 0:
        raise ValueError(f"dominant_line: min_periods = {min_periods!r}: must be > 0")
    sel = np.ones(t.size, dtype=bool)
    if t_start is not None:
        sel &= t >= t_start
    if t_end is not None:
        sel &= t <= t_end
    if np.count_nonzero(sel) < 16:
        raise ValueError(f"dominant_line: fewer than 16 samples in [t_start={t_start}, t_end={t_end}] s")
    t, v = t[sel], v[sel]
    _not_flat(v, "dominant_line: v")
    try:
        w = _signal.get_window(window, v.size, fftbins=False)
    except (ValueError, TypeError) as exc:
        raise ValueError(f"dominant_line: window = {window!r}: not a scipy.signal window ({exc})") from exc
    n = v.size
    T = n * dt
    S, freqs = _spectrum(v, w, dt, pad)
    lobe = _mainlobe_halfwidth(w, dt, pad)
    lo = lobe if f_min is None else float(f_min)
    hi = freqs[-1] if f_max is None else float(f_max)
    band = (freqs >= lo) & (freqs <= hi) & (freqs > 0)
    band[0] = band[-1] = False
    if not np.any(band):
        raise ValueError(f"dominant_line: empty frequency band [f_min={lo:.4g}, f_max={hi:.4g}] Hz")
    k, peaks = _strongest(S, freqs, band)
    if k is None:
        raise ValueError(f"dominant_line: no spectral peak in [{lo:.4g}, {hi:.4g}] Hz")
    f, amp = _refine(S, freqs, k)
    below = (freqs > 0) & (freqs < lo)
    if f_min is None and np.any(below) and S[below].max() >= S[k]:
        fb = freqs[below][np.argmax(S[below])]
        raise ValueError(f"dominant_line: record too short: content at {fb:.4g} Hz, inside the window's DC "
                         f"main lobe (< {lo:.4g} Hz for the {T:.4g} s record), is stronger than the "
                         f"strongest line above it ({f:.5g} Hz); a longer record resolves it")
    if f * T < min_periods:
        raise ValueError(f"dominant_line: record too short: the strongest line ({f:.5g} Hz) completes "
                         f"{f * T:.3g} periods in the {T:.4g} s record; need >= {min_periods} periods, "
                         f"i.e. a record of >= {min_periods / f:.4g} s")

    # interpolation error on a pure tone at f: e(p) = e0 + a cos 2p + b sin 2p over its phase p
    e = []
    for ph in (0.0, 0.25 * np.pi, 0.5 * np.pi, 0.75 * np.pi):
        St, _ = _spectrum(np.cos(2 * np.pi * f * (t - t[0]) + ph), w, dt, pad)
        kt = k - 2 + int(np.argmax(St[k - 2:k + 3]))
        e.append(_refine(St, freqs, kt)[0] - f)
        if ph == 0.0:
            width_ratio = _halfwidth(S, k) / _halfwidth(St, kt)   # 1: one line; > 1: merged lines
    u_interp = abs(float(np.mean(e))) + math.hypot(0.5 * (e[0] - e[2]), 0.5 * (e[1] - e[3]))
    # leakage of the other peaks (and of all images) on the line's position
    allp, _ = _signal.find_peaks(S)
    others = allp[(allp != k) & (S[allp] >= LEAK_FLOOR * S[k])]
    others = others[np.argsort(S[others])[::-1][:MAX_LEAKERS]]
    slope, curv = _kernel_slope(w, dt, pad)
    fj = freqs[others]
    dist = np.abs(np.concatenate([f - fj, f + fj]))
    pull = np.interp(dist, freqs, slope, right=0.0) / curv
    ratio = np.concatenate([S[others], S[others]]) / S[k]
    u_leak = float(np.sum(ratio * pull))
    u_f = math.hypot(u_interp, u_leak)

    inband = peaks[peaks != k]
    if inband.size:
        j = int(inband[np.argmax(S[inband])])
        f2, a2 = _refine(S, freqs, j)
    else:
        f2, a2 = math.nan, 0.0
    top = peaks[np.argsort(S[peaks])[::-1][:6]]
    info = {
        "f": f, "amplitude": amp, "u_f": u_f, "u_f_interp": u_interp, "u_f_leakage": u_leak,
        "resolution": 1.0 / T, "mainlobe_halfwidth": lobe, "width_ratio": width_ratio, "t_record": T, "n_periods": f * T,
        "min_periods": min_periods, "band": (lo, hi), "window": window, "pad": pad,
        "runner_up_frequency": f2, "runner_up_ratio": a2 / amp, "runner_up_speed": 4.0 * length * f2,
        "peaks": [(float(freqs[p]), float(S[p])) for p in top], "length": length,
    }
    return Estimate(4.0 * length * f, 4.0 * length * u_f, "line", info)
