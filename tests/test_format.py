"""The CLI's number output (crates/sds-python/src/format.rs, `_core.format_rows`) against C's
printf: `snprintf(buf, n, "%.17g", x)` of the C library (through ctypes) and Python's
`'%.17g' % x`, on the special values and on a large random sample of doubles. The one deliberate
difference: a NaN prints as `nan` whatever its sign bit (glibc prints `-nan`)."""

from __future__ import annotations

import ctypes
import ctypes.util
import sys

import numpy as np
import pytest

from sds import _core


def ours(values) -> list[str]:
    return _core.format_rows(np.ascontiguousarray(values, dtype=np.float64), 1).decode().splitlines()


def _libc():
    if sys.platform == "win32":
        return None
    name = ctypes.util.find_library("c")
    try:
        lib = ctypes.CDLL(name) if name else ctypes.CDLL(None)
        lib.snprintf.restype = ctypes.c_int
        return lib
    except (OSError, AttributeError):
        return None


LIBC = _libc()


def c_g17(x: float) -> str:
    buf = ctypes.create_string_buffer(64)
    n = LIBC.snprintf(buf, ctypes.c_size_t(64), b"%.17g", ctypes.c_double(x))
    assert 0 < n < 64
    return buf.value.decode()


def special_values() -> np.ndarray:
    xs = [0.0, -0.0, 1.0, -1.0, 0.1, 0.5, 1e16, 1e17, 1e-4, 1e-5, 9.9999999999999995e-5, 1e-300, 1e300,
          sys.float_info.max, -sys.float_info.max, sys.float_info.min, 5e-324, -5e-324, 2.2250738585072009e-308,
          np.inf, -np.inf, np.pi, 1 / 3, 123456789012345678.0, 99999999999999999.0, 0.30000000000000004]
    for e in range(-325, 309):
        p = 10.0 ** e
        xs += [p, -p, np.nextafter(p, 0), np.nextafter(p, np.inf), 9.5 * p]
    xs += [2.0 ** k for k in range(-1074, 1024)]
    return np.array(xs)


def random_doubles(n: int) -> np.ndarray:
    rng = np.random.default_rng(17)
    bits = rng.integers(0, 2**64, size=n, dtype=np.uint64).view(np.float64)  # every bit pattern
    scaled = rng.random(n) * 10.0 ** rng.integers(-6, 6, size=n)  # map coordinates and angles
    short = rng.integers(0, 100_000, size=n) / 10.0 ** rng.integers(0, 12, size=n)  # a few decimals
    return np.concatenate([bits, scaled, -scaled, short])


def python_g17(x: float) -> str:
    return "%.17g" % x


def test_special_values_as_python_prints_them():
    xs = special_values()
    assert ours(xs) == [python_g17(x) for x in xs]


def test_a_large_random_sample_as_python_prints_it():
    xs = random_doubles(250_000)  # one million doubles
    got = ours(xs)
    want = ["nan" if np.isnan(x) else python_g17(x) for x in xs]
    bad = [(x, g, w) for x, g, w in zip(xs, got, want) if g != w]
    assert not bad, bad[:5]


@pytest.mark.skipif(LIBC is None, reason="no C library reachable through ctypes on this platform")
def test_special_values_and_random_doubles_as_c_printf_prints_them():
    xs = np.concatenate([special_values(), random_doubles(25_000)])
    got = ours(xs)
    bad = [(x, g, c_g17(x)) for x, g in zip(xs, got) if g != ("nan" if np.isnan(x) else c_g17(x))]
    assert not bad, bad[:5]
    # NaN: C's sign follows the sign bit; ours is always "nan"
    for bits in (0x7FF8000000000000, 0xFFF8000000000000, 0x7FF0000000000001):
        x = np.array([bits], np.uint64).view(np.float64)[0]
        assert c_g17(x).lstrip("-") == "nan" and ours([x]) == ["nan"]


def test_rows_and_columns():
    out = _core.format_rows(np.array([1.0, -0.0, np.nan, 0.1]), 2)
    assert out == b"1 -0\nnan 0.10000000000000001\n"
    with pytest.raises(ValueError, match="multiple of n_cols"):
        _core.format_rows(np.array([1.0, 2.0, 3.0]), 2)
