"""Resonance: c = 4 L f from the fundamental of the free-surface velocity."""
from __future__ import annotations

import math

import numpy as np
from scipy import fft as _fft
from scipy import signal as _signal

from .base import Estimate, _half_level_bins, _not_flat, _parabolic, _series

# resonance(): empirical constants of the uncertainty model (see its docstring).
LEAKAGE_FRACTION = 0.005   # systematic part = this x (-6 dB full width of the peak)
NOISE_COEFFICIENT = 0.5    # noise part = this / (T_record * peak-to-background ratio)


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
    left, right = _half_level_bins(X, k)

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
