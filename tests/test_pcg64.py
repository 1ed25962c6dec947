"""dem.pcg64: random access into numpy's PCG64 stream, against numpy and big-integer arithmetic."""
import numpy as np
import pytest

from dem import pcg64 as P

M128 = 2 ** 128


def _split(v):
    return np.uint64(v >> 64), np.uint64(v & (2 ** 64 - 1))


def _join(hi, lo):
    return (int(hi) << 64) | int(lo)


def test_muladd_is_the_128_bit_affine_map():
    rng = np.random.default_rng(5)
    for _ in range(2000):
        a, s, c = (int.from_bytes(rng.bytes(16), "little") for _ in range(3))
        got = P.muladd(*_split(a), *_split(s), *_split(c))
        assert _join(*got) == (a * s + c) % M128


@pytest.mark.parametrize("entropy", [[0, 0], [3, 7], 12345])
def test_doubles_at_any_offset_are_numpys_stream(entropy):
    """Offsets inside the fine table, across it, and deep into the coarse one."""
    sh, sl, ih, il = P.initial_state(entropy)
    lo, hi = P.jump_tables(ih, il, 1 + 3_000_000 // P.TABLE_LO)
    ref = np.random.default_rng(entropy).random(3_000_000)
    offs = np.concatenate([np.arange(1, 3 * P.TABLE_LO + 5),
                           np.random.default_rng(1).integers(1, ref.size + 1, 5000)])
    assert np.array_equal(P.doubles(lo, hi, sh, sl, offs), ref[offs - 1])


def test_jumps_compose():
    sh, sl, ih, il = P.initial_state(9)
    lo, hi = P.jump_tables(ih, il, 64)
    for k1, k2 in [(1, 1), (2047, 1), (5000, 70_000), (0, 3)]:
        mid = [np.uint64(v) for v in P.jump(lo, hi, sh, sl, k1)]   # uint64, as in the kernels
        a = P.jump(lo, hi, *mid, k2)
        assert _join(*a) == _join(*P.jump(lo, hi, sh, sl, k1 + k2))
