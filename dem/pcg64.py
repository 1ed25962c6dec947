"""Random access into numpy's PCG64 stream of doubles, in compiled code.

``np.random.default_rng(entropy).random(size)[i]`` is the double of the generator's
(i + 1)-th step: PCG64 is a 128-bit linear congruential generator S <- a S + c (mod 2^128)
with the XSL-RR output (O'Neill 2014), and numpy's double is the output's top 53 bits
times 2^-53. Since S_{i+k} = A_k S_i + C_k with A_k = a^k and C_k = c (a^(k-1) + ... + 1),
the double at any offset from a known state costs two multiply-adds with two small tables
(k = k_hi B + k_lo, B = 2048), and nothing of the stream needs to be stored. The rain-model
deposition (dem.assembly) reads its randoms this way; tests/test_pcg64.py checks the values
against numpy's own stream.

States are (hi, lo) pairs of uint64. numba's uint64 arithmetic wraps modulo 2^64 as C's does;
every constant here is a uint64, since a uint64 mixed with an int64 would become a float.
"""
from __future__ import annotations

import numpy as np
from numba import njit

_MULT = 0x2360ED051FC65DA44385DF649FCCF645      # PCG64's multiplier (numpy's pcg64.h)
MULT_HI = np.uint64(_MULT >> 64)
MULT_LO = np.uint64(_MULT & (2 ** 64 - 1))
TABLE_LO = 2048                                  # B: rows of the fine jump table
_U32 = np.uint64(0xFFFFFFFF)
_S32 = np.uint64(32)
_S58 = np.uint64(58)
_S11 = np.uint64(11)
_S63 = np.uint64(63)
_ONE = np.uint64(1)
_ZERO = np.uint64(0)


def initial_state(entropy):
    """(state_hi, state_lo, inc_hi, inc_lo) of ``np.random.default_rng(entropy)``, as uint64."""
    st = np.random.default_rng(entropy).bit_generator.state["state"]
    s, c = int(st["state"]), int(st["inc"])
    m = 2 ** 64 - 1
    return np.uint64(s >> 64), np.uint64(s & m), np.uint64(c >> 64), np.uint64(c & m)


@njit(cache=True, inline="always")
def _mul64(a, b):
    """The 128-bit product of two uint64: (hi, lo)."""
    a0 = a & _U32
    a1 = a >> _S32
    b0 = b & _U32
    b1 = b >> _S32
    p00 = a0 * b0
    p01 = a0 * b1
    p10 = a1 * b0
    mid = (p00 >> _S32) + (p01 & _U32) + (p10 & _U32)
    hi = a1 * b1 + (p01 >> _S32) + (p10 >> _S32) + (mid >> _S32)
    return hi, (mid << _S32) | (p00 & _U32)


@njit(cache=True, inline="always")
def muladd(ah, al, sh, sl, ch, cl):
    """(a s + c) mod 2^128, each a (hi, lo) pair of uint64."""
    hi, lo = _mul64(al, sl)
    hi = hi + ah * sl + al * sh
    lo2 = lo + cl
    carry = _ONE if lo2 < lo else _ZERO
    return hi + ch + carry, lo2


@njit(cache=True)
def jump_tables(inc_hi, inc_lo, n_hi):
    """(lo, hi) tables, each (rows, 4) uint64 [A_hi, A_lo, C_hi, C_lo]: lo row k jumps k steps
    (k < TABLE_LO), hi row k jumps k TABLE_LO steps (k < n_hi)."""
    lo = np.empty((TABLE_LO, 4), np.uint64)
    hi = np.empty((max(n_hi, 1), 4), np.uint64)
    ah, al, ch, cl = _ZERO, _ONE, _ZERO, _ZERO           # k = 0: the identity
    for k in range(TABLE_LO):
        lo[k, 0], lo[k, 1], lo[k, 2], lo[k, 3] = ah, al, ch, cl
        ah, al = muladd(MULT_HI, MULT_LO, ah, al, _ZERO, _ZERO)
        ch, cl = muladd(MULT_HI, MULT_LO, ch, cl, inc_hi, inc_lo)
    # (ah, al, ch, cl) now jumps TABLE_LO steps; hi row k is that applied k times
    bh, bl, dh, dl = ah, al, ch, cl
    ah, al, ch, cl = _ZERO, _ONE, _ZERO, _ZERO
    for k in range(hi.shape[0]):
        hi[k, 0], hi[k, 1], hi[k, 2], hi[k, 3] = ah, al, ch, cl
        ah, al = muladd(bh, bl, ah, al, _ZERO, _ZERO)
        ch, cl = muladd(bh, bl, ch, cl, dh, dl)
    return lo, hi


@njit(cache=True, inline="always")
def jump(lo, hi, sh, sl, k):
    """The state k steps after (sh, sl); k < TABLE_LO * hi.shape[0]."""
    q = k // TABLE_LO
    r = k - q * TABLE_LO
    if q > 0:
        sh, sl = muladd(hi[q, 0], hi[q, 1], sh, sl, hi[q, 2], hi[q, 3])
    return muladd(lo[r, 0], lo[r, 1], sh, sl, lo[r, 2], lo[r, 3])


@njit(cache=True, inline="always")
def double_of(sh, sl):
    """numpy's double in [0, 1) of the state (sh, sl): XSL-RR output, top 53 bits * 2^-53."""
    x = sh ^ sl
    rot = sh >> _S58
    out = (x >> rot) | (x << ((_ZERO - rot) & _S63))
    return np.float64(out >> _S11) * (1.0 / 9007199254740992.0)


@njit(cache=True)
def doubles(lo, hi, sh, sl, offsets):
    """The doubles at the given offsets (>= 1) from the state (sh, sl)."""
    out = np.empty(offsets.size)
    for a in range(offsets.size):
        th, tl = jump(lo, hi, sh, sl, offsets[a])
        out[a] = double_of(th, tl)
    return out
