"""Python API robustness (issue 6, part 5): shapes, dtypes, memory layouts, sizes, threads.

The contract (docs/conventions.md, docs/errors.md): inputs of any shape broadcast together; real inputs
(bool, integers, floats of any width, objects holding numbers) are converted, float32 (and
float16) computed as float32, everything else as float64; complex, text, dates and
structured dtypes are refused; every refusal is a ValueError whose message names the function
and the problem. Results never depend on the memory layout, the size (serial or parallel
kernel) or the thread.
"""

from __future__ import annotations

import fractions
import threading

import numpy as np
import pytest

import sds

SPEC = "quincuncial/lambert/elliptical"
M = sds.Mapping(SPEC)


def lonlat(n, seed=1, dtype=np.float64):
    rng = np.random.default_rng(seed)
    lon = rng.uniform(-np.pi, np.pi, n)
    lat = np.arcsin(rng.uniform(-1, 1, n))
    return lon.astype(dtype), lat.astype(dtype)


def same(a, b):
    return a.dtype == b.dtype and a.shape == b.shape and np.array_equal(a, b, equal_nan=True)


# ---------------------------------------------------------------------------------------------
# Shapes
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("sa, sb, want", [
    ((3, 4), (4,), (3, 4)),
    ((3, 1), (1, 4), (3, 4)),
    ((2, 3, 4), (), (2, 3, 4)),
    ((0,), (1,), (0,)),
    ((0, 3), (3,), (0, 3)),
    ((3, 0), (1, 0), (3, 0)),
    ((), (), ()),
    ((1,), (), (1,)),
    ((1, 1, 1, 1, 1, 1, 1, 1), (5,), (1, 1, 1, 1, 1, 1, 1, 5)),
])
def test_broadcast_shapes(sa, sb, want):
    a = np.full(sa, 0.3)
    b = np.full(sb, 0.4)
    for f in (M.forward, M.inverse):
        x, y = f(a, b)
        assert np.shape(x) == np.shape(y) == want
        if want:
            assert x.dtype == np.float64
        # the values are those of the flat computation
        fx, fy = f(np.broadcast_to(a, want).ravel(), np.broadcast_to(b, want).ravel())
        assert np.array_equal(np.ravel(x), fx, equal_nan=True) and np.array_equal(np.ravel(y), fy, equal_nan=True)


@pytest.mark.parametrize("sa, sb", [((3,), (4,)), ((2, 3), (3, 2)), ((0,), (2,))])
def test_shapes_that_do_not_broadcast_name_the_function(sa, sb):
    for name in ("forward", "inverse"):
        with pytest.raises(ValueError, match=rf"^Mapping\.{name}: shapes .* cannot be broadcast together"):
            getattr(M, name)(np.zeros(sa), np.zeros(sb))
    with pytest.raises(ValueError, match=r"^Mapping\.forward_xyz: shapes"):
        M.forward_xyz(np.zeros(sa), np.zeros(sb), 1.0)
    with pytest.raises(ValueError, match=r"^Mapping\.inverse_xyz: shapes"):
        M.inverse_xyz(np.zeros(sa), np.zeros(sb))


def test_zero_length_and_zero_d():
    for dtype in (np.float64, np.float32):
        x, y = M.forward(np.array([], dtype), np.array([], dtype))
        assert x.shape == (0,) and x.dtype == dtype
        x, y = M.inverse(np.zeros((0, 7), dtype), np.zeros((0, 7), dtype))
        assert x.shape == (0, 7) and x.dtype == dtype
        x0, y0 = M.forward(np.array(0.3, dtype), np.array(0.4, dtype))
        assert np.ndim(x0) == 0 and np.asarray(x0).dtype == dtype
        xs, ys = M.forward(dtype(0.3), dtype(0.4))
        assert np.ndim(xs) == 0 and np.asarray(xs).dtype == dtype
    x, y, z = M.inverse_xyz(np.array([]), np.array([]))
    assert x.shape == (0,)
    a, b = M.forward_xyz(np.array([]), np.array([]), np.array([]))
    assert a.shape == (0,)
    e = np.empty(0)
    assert M.forward(e, e, out=(np.empty(0), np.empty(0)))[0].shape == (0,)


def test_out_with_the_wrong_shape_dtype_kind_or_flags():
    lon, lat = lonlat(6)
    cases = [
        ((np.empty(5), np.empty(6)), r"out= array has shape \(5,\), the result has shape \(6,\)"),
        ((np.empty(6, np.float32), np.empty(6, np.float32)), r"out= array has dtype float32"),
        ((np.empty(6, np.int64), np.empty(6, np.int64)), r"out= array has dtype int64"),
        ([np.empty(6), np.empty(6)], r"out= must be a tuple of 2 arrays"),
        ((np.empty(6),), r"out= must be a tuple of 2 arrays"),
        ((np.empty(6), [0.0] * 6), r"out= must hold numpy arrays, got list"),
    ]
    ro = np.empty(6)
    ro.flags.writeable = False
    cases.append(((np.empty(6), ro), "out= array is read-only"))
    for out, msg in cases:
        with pytest.raises(ValueError, match=r"^Mapping\.forward: " + msg):
            M.forward(lon, lat, out=out)


def test_out_arrays_that_overlap_each_other_are_refused():
    lon, lat = lonlat(6)
    a = np.empty(6)
    with pytest.raises(ValueError, match=r"^Mapping\.forward: .*overlap"):
        M.forward(lon, lat, out=(a, a))


def test_out_overlapping_the_inputs_gives_the_plain_result():
    lon, lat = lonlat(10)
    want = M.forward(lon, lat)
    buf = np.stack([lon, lat])
    M.forward(buf[0], buf[1], out=(buf[1], buf[0]))  # swapped in place
    assert np.array_equal(buf[1], want[0]) and np.array_equal(buf[0], want[1])
    buf = np.concatenate([lon, lat])
    M.forward(buf[:10], buf[10:], out=(buf[:10][::-1], buf[10:][::-1]))  # reversed views of the inputs
    assert np.array_equal(buf[:10][::-1], want[0]) and np.array_equal(buf[10:][::-1], want[1])


# ---------------------------------------------------------------------------------------------
# Dtypes
# ---------------------------------------------------------------------------------------------

REAL_DTYPES = [np.bool_, np.int8, np.uint8, np.int16, np.uint16, np.int32, np.uint32, np.int64, np.uint64,
               np.float16, np.float32, np.float64, np.longdouble]


@pytest.mark.parametrize("dtype", REAL_DTYPES, ids=lambda d: np.dtype(d).name)
def test_real_dtypes_are_converted(dtype):
    m = sds.Mapping("disc/squircle")
    raw = np.array([0, 1, 0, 1] if dtype is np.bool_ else [0, 1, 2, 0], dtype=dtype)  # 2: outside, NaN
    other = np.zeros(4, dtype=dtype)
    x, y = m.forward(raw, other)
    work = np.float32 if np.dtype(dtype).kind == "f" and np.dtype(dtype).itemsize <= 4 else np.float64
    assert x.dtype == work and y.dtype == work, dtype
    wx, wy = m.forward(raw.astype(work), other.astype(work))
    assert same(x, wx) and same(y, wy)
    u, v = m.inverse(raw, other)
    assert u.dtype == work


def test_mixed_dtypes_compute_in_float64_unless_all_are_single():
    a16, a32 = np.array([0.25], np.float16), np.array([0.25], np.float32)
    assert M.inverse(a16, a32)[0].dtype == np.float32
    assert M.inverse(a32, np.array([0], np.int8))[0].dtype == np.float64
    assert M.inverse(a32, 0.25)[0].dtype == np.float64, "a Python float is float64"
    assert M.inverse(a32, np.float32(0.25))[0].dtype == np.float32


def test_longdouble_is_computed_in_float64():
    lon = np.array([0.3], np.longdouble) + np.longdouble(1e-19)
    x, _ = M.forward(lon, np.array([0.5]))
    assert x.dtype == np.float64 and x[0] == M.forward(np.array([0.3]), np.array([0.5]))[0][0]


def test_objects_holding_numbers_are_converted():
    x, y = M.forward(np.array([fractions.Fraction(1, 3), 0.5, 2], dtype=object), 0.25)
    want = M.forward(np.array([1 / 3, 0.5, 2.0]), 0.25)
    assert same(x, want[0]) and same(y, want[1])
    assert same(M.forward([1, 2.5, True], [0, 0, 0])[0], M.forward(np.array([1.0, 2.5, 1.0]), np.zeros(3))[0])


NON_REAL = {
    "complex": (np.array([1 + 1j]), "is complex"),
    "complex scalar": (1j, "is complex"),
    "text": (np.array(["0.5"]), "has dtype <U3, which is not a real number type"),
    "bytes": (b"0.5", "which is not a real number type"),
    "datetime": (np.array(["2020-01-01"], "datetime64[D]"), "datetime64"),
    "timedelta": (np.array([3], "timedelta64[s]"), "timedelta64"),
    "structured": (np.zeros(2, dtype=[("a", "f8")]), "which is not a real number type"),
    "objects": (np.array([{}, 1.0], dtype=object), "holds objects that are not numbers"),
    "a dict": ({}, "holds objects that are not numbers"),
    "ragged": ([[1.0, 2.0], [3.0]], "cannot be converted to an array"),
}


@pytest.mark.parametrize("value, msg", NON_REAL.values(), ids=NON_REAL.keys())
def test_non_real_inputs_are_refused_naming_the_function(value, msg):
    for name in ("forward", "inverse"):
        for args in ((value, 0.5), (0.5, value)):
            with pytest.raises(ValueError) as e:
                getattr(M, name)(*args)
            text = str(e.value)
            assert text.startswith(f"Mapping.{name}: ") and msg in text, text


def test_none_is_refused():
    with pytest.raises(ValueError, match=r"^Mapping\.forward: .*not numbers"):
        M.forward(None, 0.5)


def test_an_int_too_large_for_float_is_a_value_error():
    with pytest.raises(ValueError, match=r"^Mapping\.forward: "):
        M.forward(10**400, 0.5)


def test_unit_vector_inputs_are_checked_like_the_others():
    for bad, msg in ((np.array([1 + 1j]), "complex"), (np.array(["a"]), "not a real number type")):
        with pytest.raises(ValueError, match=rf"^Mapping\.forward_xyz: .*{msg}"):
            M.forward_xyz(bad, 0.0, 1.0)
        with pytest.raises(ValueError, match=rf"^Mapping\.inverse_xyz: .*{msg}"):
            M.inverse_xyz(bad, 0.0)


def test_tissot_inputs_are_checked_like_the_others():
    for bad in (np.array([1j]), np.array(["a"])):
        with pytest.raises(ValueError, match=r"^sds\.tissot: "):
            sds.tissot(SPEC, bad, 0.5)


def test_spec_type_errors_are_value_errors_naming_the_function():
    with pytest.raises(ValueError, match=r"^(sds\.)?describe: "):
        sds.describe(3)
    with pytest.raises(ValueError, match=r"^Mapping: .*spec"):
        sds.Mapping("disc/\udcff")


@pytest.mark.parametrize("spec", [None, 3, b"disc/shirley", ["disc/shirley"]])
def test_a_spec_that_is_not_a_string(spec):
    with pytest.raises(ValueError, match=r"^Mapping: spec must be a string"):
        sds.Mapping(spec)


def test_every_error_is_a_value_error():
    """No other exception type leaks out of the array API for any kind of bad input."""
    for bad in [1j, "x", b"x", {}, [[1], [1, 2]], np.zeros(3), object()]:
        for f in (M.forward, M.inverse):
            try:
                f(bad, np.zeros(2))
            except ValueError:
                pass


# ---------------------------------------------------------------------------------------------
# Memory layouts
# ---------------------------------------------------------------------------------------------


def _layouts(a):
    """The same values as `a` (2-D, float) in many memory layouts."""
    yield "C", np.ascontiguousarray(a)
    yield "F", np.asfortranarray(a)
    yield "transposed view", np.ascontiguousarray(a.T).T
    yield "strided", np.repeat(a, 3, axis=1)[:, ::3]
    yield "reversed", np.ascontiguousarray(a[::-1, ::-1])[::-1, ::-1]
    big = np.empty(a.shape + (2,), a.dtype)
    big[..., 1] = a
    yield "interleaved", big[..., 1]
    ro = a.copy()
    ro.flags.writeable = False
    yield "read-only", ro
    yield "big-endian", a.astype(a.dtype.newbyteorder(">"))
    raw = np.zeros(a.size * a.itemsize + 1, np.uint8)
    mis = np.frombuffer(raw.data, dtype=a.dtype, count=a.size, offset=1).reshape(a.shape)
    mis[...] = a
    yield "misaligned", mis


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_memory_layout_does_not_change_the_result(dtype):
    lon, lat = lonlat(60, dtype=dtype)
    lon, lat = lon.reshape(6, 10), lat.reshape(6, 10)
    want = M.forward(lon, lat)
    for name_a, a in _layouts(lon):
        for name_b, b in _layouts(lat):
            x, y = M.forward(a, b)
            assert x.dtype == dtype, (name_a, name_b)
            assert np.array_equal(x, want[0]) and np.array_equal(y, want[1]), (name_a, name_b)
    # outputs in any writable layout
    for name, o in _layouts(np.zeros((6, 10), dtype)):
        if not o.flags.writeable or o.dtype.byteorder == ">":
            continue
        o2 = o.copy()
        M.forward(lon, lat, out=(o, o2))
        assert np.array_equal(o, want[0]) and np.array_equal(o2, want[1]), name


def test_broadcast_views_with_zero_strides():
    lon = np.broadcast_to(np.float64(0.7), (1000,))
    lat = np.linspace(-1.5, 1.5, 1000)
    x, y = M.forward(lon, lat)
    wx, wy = M.forward(np.full(1000, 0.7), lat)
    assert np.array_equal(x, wx) and np.array_equal(y, wy)


# ---------------------------------------------------------------------------------------------
# Sizes and threads
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_a_huge_array_gives_the_results_of_small_calls(dtype):
    """Millions of points run in parallel chunks; the result is that of many small (serial) calls."""
    n = 3_000_017
    lon, lat = lonlat(n, seed=9, dtype=dtype)
    x, y = M.forward(lon, lat)
    assert x.shape == (n,) and x.dtype == dtype
    for start in (0, 8191, 8192, n // 2, n - 1000):
        sx, sy = M.forward(lon[start:start + 1000], lat[start:start + 1000])
        assert np.array_equal(sx, x[start:start + 1000]) and np.array_equal(sy, y[start:start + 1000]), start
    p, q = M.inverse(x, y)
    assert np.all(np.isfinite(p)), "every output has an inverse"


def test_many_threads_give_the_serial_results():
    """Different specs, dtypes, directions and out= at once from 16 threads, 3 rounds each."""
    jobs = []
    for k, spec in enumerate(["quincuncial/stereographic/squircle", "sphere/lambert/shirley", "disc/elliptical",
                              "hemisphere/mixture,beta=0.7", "quincuncial/lambert/shirley,lat0=48,lon0=11"]):
        m = sds.Mapping(spec)
        for dtype in (np.float64, np.float32):
            n = 70_000 if k % 2 else 5_000  # above and below the parallel threshold
            lon, lat = lonlat(n, seed=k, dtype=dtype)
            if m.domain == "disc":
                lon, lat = np.cos(lon) * np.cos(lat) * 0.99, np.sin(lon) * np.cos(lat) * 0.99
            jobs.append((m, "forward", lon.astype(dtype), lat.astype(dtype)))
            x, y = m.forward(lon.astype(dtype), lat.astype(dtype))
            jobs.append((m, "inverse", x, y))
    want = [getattr(m, d)(a, b) for m, d, a, b in jobs]
    got = {}
    errors = []

    def work(t):
        try:
            for r in range(3):
                i = (t * 7 + r) % len(jobs)
                m, d, a, b = jobs[i]
                if (t + r) % 2:
                    out = (np.empty_like(want[i][0]), np.empty_like(want[i][1]))
                    getattr(m, d)(a, b, out=out)
                    got[(t, r)] = (i, out)
                else:
                    got[(t, r)] = (i, getattr(m, d)(a, b))
        except Exception as exc:  # pragma: no cover - reported below
            errors.append(exc)

    threads = [threading.Thread(target=work, args=(t,)) for t in range(16)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert not errors, errors
    assert len(got) == 48
    for (t, r), (i, res) in got.items():
        assert np.array_equal(res[0], want[i][0], equal_nan=True) and np.array_equal(res[1], want[i][1], equal_nan=True), (t, r, i)


# ---------------------------------------------------------------------------------------------
# Regression tests of the fuzz and review findings (docs/errors.md, "Findings")
# ---------------------------------------------------------------------------------------------


def test_finding_tissot_complex_is_refused_without_a_warning():
    """sds.tissot used to cast complex input to float64 (numpy's ComplexWarning) and drop the
    imaginary part; now it refuses it as Mapping.forward does, before any warning."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for bad in (np.array([0.1 + 0.2j]), 0.5j, np.array([0.1], np.complex64)):
            with pytest.raises(ValueError, match=r"^sds\.tissot: p is complex"):
                sds.tissot("disc/squircle", bad, 0.2)
            with pytest.raises(ValueError, match=r"^sds\.tissot: q is complex"):
                sds.tissot("disc/squircle", 0.2, bad)
    # real inputs of any kind still work, float32 computed in float64 as before
    t32 = sds.tissot("disc/squircle", np.array([0.1], np.float32), np.array([0.2], np.float32))
    t64 = sds.tissot("disc/squircle", np.array([np.float32(0.1)], np.float64), np.array([np.float32(0.2)], np.float64))
    assert t32.a.dtype == np.float64 and np.array_equal(t32.a, t64.a) and np.array_equal(t32.D_I, t64.D_I)


def test_finding_none_in_an_object_array_is_refused():
    for f, where in ((M.forward, "Mapping.forward"), (M.inverse, "Mapping.inverse")):
        for bad in ([None, 0.5], np.array([0.5, None], dtype=object), None):
            with pytest.raises(ValueError, match=rf"^{where}: .* holds objects that are not numbers"):
                f(bad, 0.5)
    with pytest.raises(ValueError, match=r"^sds\.tissot: "):
        sds.tissot(SPEC, [None], 0.5)


def test_finding_an_int_beyond_float_range_in_an_array_is_a_value_error():
    with pytest.raises(ValueError, match=r"^Mapping\.inverse: a holds an integer too large for a float"):
        M.inverse(np.array([10**400, 1], dtype=object), 0.5)
    with pytest.raises(ValueError, match=r"^Mapping\.forward: lon holds an integer too large"):
        M.forward([10**400], [0.5])
    with pytest.raises(ValueError, match=r"^Mapping\.inverse: an integer too large"):
        M.inverse(0.5, -(10**400))


def test_finding_out_arrays_sharing_memory_are_refused_in_every_entry_point():
    a = np.empty(8)
    with pytest.raises(ValueError, match=r"^Mapping\.inverse: out= arrays overlap"):
        M.inverse(np.zeros(4), np.zeros(4), out=(a[:4], a[3:7]))
    with pytest.raises(ValueError, match=r"^Mapping\.inverse_xyz: out= arrays overlap"):
        M.inverse_xyz(np.zeros(4), np.zeros(4), out=(a[:4], a[4:], a[:4]))
    # disjoint halves of one buffer are fine
    M.inverse(np.zeros(4), np.zeros(4), out=(a[:4], a[4:]))
    assert np.all(np.isfinite(a))


def test_finding_unit_vectors_of_float32_or_objects_are_converted():
    x32 = M.forward_xyz(np.array([0.0], np.float32), np.array([0.0], np.float32), np.array([1.0], np.float32))
    x64 = M.forward_xyz(np.zeros(1), np.zeros(1), np.ones(1))
    assert x32[0].dtype == np.float64 and same(x32[0], x64[0]) and same(x32[1], x64[1])
    obj = M.forward_xyz(np.array([fractions.Fraction(0)], dtype=object), 0, 1)
    assert same(obj[0], x64[0])
    with pytest.raises(ValueError, match=r"^Mapping\.forward_xyz: z holds objects that are not numbers"):
        M.forward_xyz(0.0, 0.0, [None])


def test_finding_interleaved_out_arrays_of_one_buffer_are_not_an_overlap():
    big = np.empty((4, 2))
    x, y = M.inverse(np.zeros(4), np.zeros(4), out=(big[:, 0], big[:, 1]))
    assert np.all(np.isfinite(big))


def test_finding_signalling_nan_and_huge_longdouble_give_nan_without_a_warning():
    """A float16/float32 signalling NaN cast to float64 (mixed dtypes, sds.tissot), or a longdouble
    beyond float64 range, raised numpy's RuntimeWarning 'invalid/overflow encountered in cast'."""
    import warnings

    snan16 = np.array([0x7C01], np.uint16).view(np.float16)
    snan32 = np.array([0x7F800001], np.uint32).view(np.float32)
    huge = np.array([np.finfo(np.longdouble).max], np.longdouble)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for bad in (snan16, snan32):
            x, y = M.forward(bad, np.array([0.5]))  # float64 work dtype: the cast to float64
            assert np.isnan(x[0]) and np.isnan(y[0])
            t = sds.tissot(SPEC, bad, np.float32(0.5))
            assert np.isnan(t.a[0])
            x, y = M.inverse_xyz(bad, np.float32(0.5))[:2]  # unit vectors are float64
            assert np.isnan(x[0]) and np.isnan(y[0])
        if np.finfo(np.longdouble).max > np.finfo(np.float64).max:
            x, y = M.inverse(huge, 0.0)
            assert np.isnan(x[0]) and np.isnan(y[0])


# ---------------------------------------------------------------------------------------------
# sds.tissot and the unit-vector functions: the same shapes, layouts and threads
# ---------------------------------------------------------------------------------------------


def test_tissot_shapes_zero_length_and_zero_d():
    t = sds.tissot(SPEC, np.zeros((0, 3)), np.zeros(3))
    assert t.a.shape == (0, 3) and t.D_I.shape == (0, 3)
    t0 = sds.tissot(SPEC, np.float32(0.3), 0.4)
    assert np.ndim(t0.a) == 0 and np.isfinite(t0.a)
    t2 = sds.tissot(SPEC, np.full((2, 1), 0.3), np.array([0.1, 0.2, 0.3]))
    assert t2.a.shape == (2, 3)
    with pytest.raises(ValueError, match=r"^sds\.tissot: shapes \(3,\) and \(4,\) cannot be broadcast"):
        sds.tissot(SPEC, np.zeros(3), np.zeros(4))


def test_tissot_layout_does_not_change_the_result():
    lon, lat = lonlat(60)
    lon, lat = lon.reshape(6, 10), lat.reshape(6, 10)
    want = sds.tissot(SPEC, lon, lat).as_dict()
    for name_a, a in _layouts(lon):
        got = sds.tissot(SPEC, a, lat).as_dict()
        for key in want:
            assert np.array_equal(got[key], want[key], equal_nan=True), (name_a, key)


def test_unit_vector_layouts_and_zero_length():
    m = sds.Mapping("sphere/lambert/squircle")
    lon, lat = lonlat(60)
    v = np.stack([np.cos(lat) * np.cos(lon), np.cos(lat) * np.sin(lon), np.sin(lat)]).reshape(3, 6, 10)
    want = m.forward_xyz(*v)
    for name, a in _layouts(v[0]):
        got = m.forward_xyz(a, v[1], v[2])
        assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1]), name
    x, y, z = m.inverse_xyz(np.zeros((0, 2)), np.zeros((0, 2)))
    assert x.shape == (0, 2) and x.dtype == np.float64
    x0 = m.inverse_xyz(0.25, 0.5)
    assert all(np.ndim(c) == 0 for c in x0)


def test_tissot_and_unit_vectors_from_many_threads_give_the_serial_results():
    lon, lat = lonlat(40_000, seed=5)
    m = sds.Mapping("quincuncial/stereographic/conformal")
    want_t = sds.tissot(m, lon, lat).as_dict()
    x, y = m.forward(lon, lat)
    want_v = m.inverse_xyz(x, y)
    results, errors = [], []

    def work(k):
        try:
            if k % 2:
                results.append(("t", sds.tissot(m, lon, lat).as_dict()))
            else:
                results.append(("v", m.inverse_xyz(x, y)))
        except Exception as exc:  # pragma: no cover - reported below
            errors.append(exc)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(12)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert not errors, errors
    assert len(results) == 12
    for kind, res in results:
        if kind == "t":
            assert all(np.array_equal(res[k], want_t[k], equal_nan=True) for k in want_t)
        else:
            assert all(np.array_equal(r, w) for r, w in zip(res, want_v))


def test_finding_reproject_of_a_longdouble_image_with_signalling_nans_gives_no_warning():
    """atheris api_arrays: sds.reproject cast a longdouble image holding a signalling NaN (or a
    value beyond float64 range) to float64 with numpy's RuntimeWarning 'invalid value encountered
    in cast'."""
    import warnings

    if not hasattr(sds, "reproject"):
        pytest.skip("no sds.reproject")
    snan = np.array([0x7FF0000000000001], np.uint64).view(np.float64)
    with np.errstate(all="ignore"):
        img = np.full((4, 8), 0.5, np.longdouble)
        img[0, 0] = snan[0]
        img[1, 1] = np.finfo(np.longdouble).max
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        out = sds.reproject(img, to="quincuncial/lambert/shirley", size=4, filter="nearest")
    assert out.shape == (4, 4)


@pytest.mark.parametrize("dtype", [np.uint64, np.int64, np.uint32, np.int32])
def test_finding_reproject_of_a_64_bit_image_at_its_maximum_does_not_wrap(dtype):
    """atheris api_arrays: a uint64 image of 2**64 - 1 came back as 0 (int64: 2**63 - 1 as
    -2**63), with numpy's RuntimeWarning: float64(2**64 - 1) rounds up to 2**64."""
    import warnings

    if not hasattr(sds, "reproject"):
        pytest.skip("no sds.reproject")
    top = np.iinfo(dtype).max
    img = np.full((2, 1), top, dtype)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        out = sds.reproject(img, to="quincuncial/lambert/shirley", from_="quincuncial/lambert/shirley",
                            size=1, filter="nearest")
    assert out.dtype == dtype
    assert int(out[0, 0]) > top // 2, out  # at the top of the range, not wrapped to 0 or below


def test_finding_reproject_of_a_ragged_list_names_the_function():
    """atheris api_arrays: a ragged list raised numpy's own 'setting an array element with a
    sequence' without the function's name."""
    if not hasattr(sds, "reproject"):
        pytest.skip("no sds.reproject")
    for bad in ([None, [], {}], [[1, 2], [3]]):
        with pytest.raises(ValueError, match=r"^sds\.reproject: the image cannot be converted to an array"):
            sds.reproject(bad, to="quincuncial/lambert/shirley")
    with pytest.raises(ValueError, match=r"^sds\.reproject: the array has dtype object"):
        sds.reproject([None, 1.0], to="quincuncial/lambert/shirley")


def test_finding_reproject_of_a_float16_image_at_its_maximum_stays_finite():
    """atheris api_arrays: a float16 image near 65504 went through bicubic's overshoot past
    float16's range and came back as inf, with numpy's RuntimeWarning 'overflow in cast'."""
    import warnings

    if not hasattr(sds, "reproject"):
        pytest.skip("no sds.reproject")
    # the fuzzer's case: one pixel near -65504 among small ones; bicubic overshoots past it
    img = np.array([[-64736.0, -7.087e-05, 3.7026e-4], [0.024, 0.024, 0.024], [0.024, 0.024, 0.024]], np.float16)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        out = sds.reproject(img, to="sphere/equidistant/elliptical", from_="sphere/equidistant/elliptical",
                            size=7, filter="bicubic")
    assert out.dtype == np.float16 and np.all(np.isfinite(out)), out
