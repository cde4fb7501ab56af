#!/usr/bin/env python3
"""atheris target: the Python entry points with hostile arrays.

``sds.Mapping.forward / inverse / forward_xyz / inverse_xyz``, ``sds.tissot`` and (where the
working tree has it) ``sds.reproject``, called with inputs built from the fuzzer's bytes: every
bit pattern of float64/float32/float16 (NaN payloads, subnormals, +-inf, -0), integers, bool,
objects (numbers, None, strings, huge ints), complex, text, dates, structured dtypes; shapes
0-d to 3-d, zero-length, broadcasting and not; memory layouts C, F, reversed, strided, byte-swapped,
misaligned, read-only, zero-stride broadcast views; ``out=`` right and wrong; degrees on and off.

The checks (docs/conventions.md section 10 "The numpy API", docs/errors.md "Error model"):
- no exception other than ValueError, and its message starts with the function's name
  ("Mapping.forward: ", "sds.tissot: ", "reproject"); no warning of any kind (numpy's
  ComplexWarning or RuntimeWarning included);
- a result has the broadcast shape and the documented dtype (float32 iff every input is a float of
  at most 32 bits; the unit-vector functions and tissot float64);
- per point both outputs NaN or all finite (never inf), and the values are bit for bit those of
  the same call on plain C-contiguous copies (the layout never changes a number).

Run: ``make fuzz-python`` or
``.venv/bin/python fuzz/python/api_arrays.py fuzz/scratch/api_arrays fuzz/corpus/api_arrays -max_total_time=60``.
"""

from __future__ import annotations

import sys
import warnings

import atheris

with atheris.instrument_imports(include=["sds"]):
    import sds

import numpy as np

SPECS = [
    "disc/squircle", "disc/conformal", "hemisphere/lambert", "sphere/equidistant/elliptical",
    "quincuncial/stereographic/conformal", "quincuncial/mixture/squircle,beta=0.7",
    "quincuncial/lambert/shirley,lat0=48.2,lon0=16.4", "hemisphere/harmonic-mean/stretch,center=south",
]
MAPPINGS = [sds.Mapping(s) for s in SPECS]
FLOATS = [np.float64, np.float32, np.float16, np.longdouble]
OTHER = [np.int8, np.uint8, np.int64, np.uint64, np.bool_, np.complex128, np.complex64, "U3", "S3",
         "datetime64[s]", "timedelta64[s]", [("a", "f8")]]
OBJECTS = [None, "1.0", 10**400, -(10**30), 1.5, 2, True, 1j, b"x", [], {}]


@atheris.instrument_func  # the harness's own branches (dtype, shape, layout) count as features
def build(fdp: atheris.FuzzedDataProvider):
    """One input value: a Python scalar, a list, or an ndarray in some dtype, shape and layout."""
    kind = fdp.ConsumeIntInRange(0, 15)
    if kind == 0:
        return fdp.ConsumeFloat()
    if kind == 1:
        return fdp.ConsumeInt(fdp.ConsumeIntInRange(1, 64)) * (10 ** fdp.ConsumeIntInRange(0, 400) if fdp.ConsumeBool() else 1)
    if kind == 2:
        return [fdp.ConsumeFloat() for _ in range(fdp.ConsumeIntInRange(0, 4))]
    if kind == 3:
        return [OBJECTS[fdp.ConsumeIntInRange(0, len(OBJECTS) - 1)] for _ in range(fdp.ConsumeIntInRange(0, 3))]
    ndim = fdp.ConsumeIntInRange(0, 3)
    shape = tuple(fdp.ConsumeIntInRange(0, 4) for _ in range(ndim))
    n = int(np.prod(shape))
    if kind <= 11:
        dtype = np.dtype(FLOATS[fdp.ConsumeIntInRange(0, len(FLOATS) - 1)])
        raw = fdp.ConsumeBytes(n * dtype.itemsize)
        raw += bytes(n * dtype.itemsize - len(raw))
        if dtype == np.longdouble:  # float64 bit patterns, widened (the harness's cast: no check here)
            raw = (raw + bytes(8 * n))[: 8 * n]
            with np.errstate(all="ignore"):
                arr = np.frombuffer(raw, np.float64, count=n).astype(np.longdouble)
        else:
            arr = np.frombuffer(raw, dtype, count=n).copy()
        if kind >= 8:  # mostly in-domain values: scale bit patterns into [-2, 2]
            with np.errstate(all="ignore"):
                arr = np.where(np.isfinite(arr), np.tanh(arr.astype(np.float64)) * 2, arr).astype(arr.dtype)
        arr = arr.reshape(shape)
    elif kind <= 13:
        dtype = np.dtype(OTHER[fdp.ConsumeIntInRange(0, len(OTHER) - 1)])
        arr = np.zeros(shape, dtype)
        if dtype.kind in "iufc":
            raw = fdp.ConsumeBytes(n * dtype.itemsize)
            raw += bytes(n * dtype.itemsize - len(raw))
            arr = np.frombuffer(raw, dtype, count=n).copy().reshape(shape)
    else:
        arr = np.empty(shape, object)
        for idx in np.ndindex(shape):
            arr[idx] = OBJECTS[fdp.ConsumeIntInRange(0, len(OBJECTS) - 1)] if fdp.ConsumeBool() else fdp.ConsumeFloat()
    return layout(arr, fdp.ConsumeIntInRange(0, 8))


@atheris.instrument_func  # the harness's own branches (dtype, shape, layout) count as features
def layout(arr: np.ndarray, which: int) -> np.ndarray:
    """The same values in another memory layout."""
    if which == 1:
        return np.asfortranarray(arr)
    if which == 2 and arr.ndim:
        return np.ascontiguousarray(arr[..., ::-1])[..., ::-1]
    if which == 3 and arr.ndim:
        return np.repeat(arr, 2, axis=-1)[..., ::2]
    if which == 4:
        ro = arr.copy()
        ro.flags.writeable = False
        return ro
    if which == 5 and arr.dtype.kind in "fiu" and arr.dtype.itemsize > 1:
        return arr.astype(arr.dtype.newbyteorder(">"))
    if which == 6 and arr.dtype.kind == "f":
        raw = np.zeros(arr.size * arr.itemsize + 1, np.uint8)
        mis = np.frombuffer(raw.data, dtype=arr.dtype, count=arr.size, offset=1).reshape(arr.shape)
        mis[...] = arr
        return mis
    if which == 7 and arr.ndim and arr.shape[-1] == 1:
        return np.broadcast_to(arr, arr.shape[:-1] + (3,))
    return arr


def plain(x):
    """The C-contiguous, native-order copy of an accepted input."""
    a = np.asarray(x)
    if a.dtype.kind == "O":
        a = a.astype(np.float64)
    return np.array(a, dtype=a.dtype.newbyteorder("=") if a.dtype.kind in "fiub" else a.dtype, order="C")


def is_single(x) -> bool:
    a = np.asarray(x)
    return a.dtype.kind == "f" and a.dtype.itemsize <= 4


def same(a, b) -> bool:
    """Same shape, dtype and bits (NaN payloads and signed zeros included)."""
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape or a.dtype != b.dtype:
        return False
    return np.ascontiguousarray(a).reshape(-1).view(np.uint8).tobytes() == \
        np.ascontiguousarray(b).reshape(-1).view(np.uint8).tobytes()


def check_total(outs, where, finite_together=True):
    stacked = np.stack([np.asarray(o, np.float64) for o in outs])
    assert not np.isinf(stacked).any(), (where, "an infinite output")
    if finite_together:
        nan = np.isnan(stacked)
        assert (nan.all(axis=0) | ~nan.any(axis=0)).all(), (where, "some outputs NaN, others not")


@atheris.instrument_func  # the harness's own branches (dtype, shape, layout) count as features
def TestOneInput(data: bytes) -> None:
    fdp = atheris.FuzzedDataProvider(data)
    m = MAPPINGS[fdp.ConsumeIntInRange(0, len(MAPPINGS) - 1)]
    func = fdp.ConsumeIntInRange(0, 5)
    degrees = fdp.ConsumeBool()
    n_in = 3 if func == 2 else 2
    args = [build(fdp) for _ in range(n_in)]
    use_out = fdp.ConsumeIntInRange(0, 3)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            shape = np.broadcast_shapes(*(np.shape(a) for a in args))
        except Exception:
            shape = None
        try:
            if func in (0, 1):
                name = "Mapping.forward" if func == 0 else "Mapping.inverse"
                f = m.forward if func == 0 else m.inverse
                out = None
                if use_out == 1 and shape is not None:
                    dt = np.float32 if all(is_single(a) for a in args) else np.float64
                    out = (np.full(shape, 7.0, dt), np.full(shape, 7.0, dt))
                elif use_out == 2:
                    out = (np.empty(3), np.empty(4))
                res = f(*args, degrees=degrees, out=out)
                want_dt = np.float32 if all(is_single(a) for a in args) else np.float64
                assert all(np.asarray(r).dtype == want_dt for r in res), (name, [np.asarray(r).dtype for r in res])
                assert all(np.shape(r) == shape for r in res), (name, shape)
                check_total(res, name)
                ref = f(*(plain(a) for a in args), degrees=degrees)
                assert all(same(r, w) for r, w in zip(res, ref)), (name, "the layout changed a number")
            elif func in (2, 3):
                if m.domain == "disc":
                    return
                name = "Mapping.forward_xyz" if func == 2 else "Mapping.inverse_xyz"
                res = (m.forward_xyz if func == 2 else m.inverse_xyz)(*args)
                assert all(np.asarray(r).dtype == np.float64 and np.shape(r) == shape for r in res), name
                check_total(res, name)
            elif func == 4:
                name = "sds.tissot"
                t = sds.tissot(m, *args, degrees=degrees)
                assert np.shape(t.a) == shape and np.asarray(t.a).dtype == np.float64, name
                cols = [np.asarray(t[k]) for k in ("a", "b", "D_A", "D_I")]
                assert not any(np.isneginf(c).any() for c in cols), name
            else:
                name = "sds.reproject"
                if not hasattr(sds, "reproject"):
                    return
                # the image is the first built array; the map it comes from follows its shape
                img = args[0]
                try:
                    h, w = (np.shape(img) + (0, 0))[:2]
                except ValueError:  # a ragged list: reproject must refuse it by name
                    h, w = 0, 0
                src = "equirect" if w == 2 * h else m.spec
                dst = m.spec if m.domain != "disc" else "disc"
                if src == "equirect" and m.domain == "disc":
                    src = m.spec
                filt = ["nearest", "bilinear", "bicubic", "antialiased"][fdp.ConsumeIntInRange(0, 3)]
                res = sds.reproject(img, to=dst, from_=src, size=1 + use_out * 3, filter=filt)
                assert isinstance(res, np.ndarray) and res.shape[:2] in ((1 + use_out * 3,) * 2, (1 + use_out * 3, 2 + use_out * 6)), (name, res.shape)
        except ValueError as exc:
            text = str(exc)
            assert text.startswith(name + ": "), (name, text)
            assert len(text.split()) >= 3, (name, text)


def main() -> None:
    atheris.Setup(sys.argv, TestOneInput)
    atheris.Fuzz()


if __name__ == "__main__":
    main()
