"""Total numerics through the Python API, with hypothesis (issue 6, part 1; the Rust side is
crates/sds/tests/properties.rs).

For every spec and option variant, in float64 and float32, on arbitrary floats (NaN, inf,
subnormals, huge values, signed zeros) and on points drawn from the closed domain:
- both outputs NaN, or both finite; finite outputs inside the closed target, by the same
  predicates as crates/sds/src/domain.rs (u*u + v*v <= 1, |x| <= 1 and |y| <= 1);
- NaN exactly for the points outside the domain;
- the round trip from the domain to 1e-12, except at the documented ill-conditioned places
  (tests/test_roundtrip.py's docstring): whole-sphere Lambert next to the opposite pole, the
  square-root corners of squircle, elliptical and conformal;
- the scalar fast path, the array kernels, out= and degrees agree.

Sizes: SDS_HYPOTHESIS_EXAMPLES (default 60 examples a test, each up to 32 points) scales every
test for a long run (docs/errors.md).
"""

from __future__ import annotations

import math
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

import sds
from conftest import CATALOGUE, EVERY_SPEC, point_distance, unit_vectors

EXAMPLES = int(os.environ.get("SDS_HYPOTHESIS_EXAMPLES", "60"))
SETTINGS = settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow])
MAPPINGS = {s: sds.Mapping(s) for s in EVERY_SPEC}
PI32 = float(np.float32(np.pi))
HALF_PI32 = float(np.float32(np.pi / 2))

ANY_F64 = st.floats(allow_nan=True, allow_infinity=True, allow_subnormal=True)
EDGE_F64 = st.sampled_from([0.0, -0.0, 5e-324, -5e-324, 2.2250738585072014e-308, 1.0, -1.0,
                            1 - 2**-53, 1 + 2**-52, -(1 - 2**-53), -(1 + 2**-52), math.sqrt(0.5),
                            np.pi / 2, -np.pi / 2, np.nextafter(np.pi / 2, 4), np.pi, -np.pi, 1e300,
                            -1e300, math.inf, -math.inf, math.nan])
COORD = st.one_of(ANY_F64, EDGE_F64, st.floats(-1.0, 1.0), st.floats(-4.0, 4.0))


def _centre(m):
    opts = dict(o.split("=") for o in m.spec.split(",")[1:])
    if "center" in opts:
        return np.array([0.0, 0.0, -1.0])
    return unit_vectors(np.radians(float(opts.get("lon0", 0))), np.radians(float(opts.get("lat0", 90))))


def _oblique(m):
    return "lat0" in m.spec or "lon0" in m.spec


def in_map(m, x, y):
    with np.errstate(all="ignore"):
        if m.codomain == "disc":
            return x * x + y * y <= 1
        return (np.abs(x) <= 1) & (np.abs(y) <= 1)


def membership(m, a, b, band=1e-13):
    """(inside, ambiguous) for forward-domain points (radians on the sphere)."""
    a, b = np.asarray(a, np.float64), np.asarray(b, np.float64)
    with np.errstate(all="ignore"):
        if m.domain == "disc":
            return a * a + b * b <= 1, np.zeros(a.shape, bool)
        ok = np.isfinite(a) & (np.abs(b) <= np.pi / 2)
        if m.domain == "sphere":
            return ok, np.zeros(a.shape, bool)
        if not _oblique(m):
            side = b <= 0 if "center=south" in m.spec else b >= 0
            return ok & side, np.zeros(a.shape, bool)
        d = np.einsum("i,i...->...", _centre(m), unit_vectors(np.where(ok, a, 0), np.where(ok, b, 0)))
        return ok & (d > 0), ok & (np.abs(d) < band)


def check_domain_outputs(m, a, b, what):
    """Inverse outputs: finite points of the forward domain in normal form."""
    assert np.all(np.isfinite(a) & np.isfinite(b)), what
    if m.domain == "disc":
        assert np.all(in_map(sds.Mapping("disc/stretch"), a, b)), what  # the closed disc
        return
    assert np.all(np.abs(b) <= np.pi / 2), what
    assert np.all((a > -np.pi) & (a <= np.pi)), what
    assert np.all(a[np.abs(b) == np.pi / 2] == 0), f"{what}: longitude at a pole must be 0"
    inside, ambiguous = membership(m, a, b)
    assert np.all(inside | ambiguous), f"{what}: an output in the other hemisphere"


def tolerance(m, a, b, x, y, base=1e-12, loose=1e-7):
    """The round-trip bound per point (the module doc): base, or loose where ill-conditioned."""
    tol = np.full(np.shape(x), base)
    family, proj, _ = m.parts
    for cx, cy in m.singular_points:  # the catalogue's square-root corners
        tol[np.maximum(np.abs(x - cx), np.abs(y - cy)) < 1e-3] = loose
    if family == "sphere" and CATALOGUE.projection(proj).flat_at_far_pole:
        anti = -_centre(m) if _oblique(m) or "center=south" in m.spec else np.array([0.0, 0.0, -1.0])
        c = np.linalg.norm(unit_vectors(a, b) - anti[:, None], axis=0)
        with np.errstate(divide="ignore"):
            tol = np.maximum(tol, np.minimum(4e-15 / c, loose) + base)
    return tol


specs = st.sampled_from(EVERY_SPEC)
pairs = st.lists(st.tuples(COORD, COORD), min_size=1, max_size=32)


def _arrays(pts, dtype=np.float64):
    a = np.array([p[0] for p in pts], dtype=np.float64)
    b = np.array([p[1] for p in pts], dtype=np.float64)
    with np.errstate(over="ignore"):
        return a.astype(dtype), b.astype(dtype)


@SETTINGS
@given(specs, pairs)
def test_forward_on_arbitrary_floats_is_nan_or_a_point_of_the_map(spec, pts):
    m = MAPPINGS[spec]
    a, b = _arrays(pts)
    x, y = m.forward(a, b)
    assert np.array_equal(np.isnan(x), np.isnan(y)), (spec, a, b, x, y)
    finite = np.isfinite(x)
    assert np.all(finite | np.isnan(x)), "never inf"
    inside, ambiguous = membership(m, a, b)
    assert np.all(finite[inside & ~ambiguous]), (spec, a[~finite & inside], b[~finite & inside])
    assert not np.any(finite & ~inside & ~ambiguous), (spec, a[finite & ~inside], b[finite & ~inside])
    assert np.all(in_map(m, x[finite], y[finite])), spec
    a2, b2 = m.inverse(x[finite], y[finite])
    check_domain_outputs(m, a2, b2, spec)
    err = point_distance(m, m.domain, a[finite], b[finite], a2, b2)
    tol = tolerance(m, a[finite], b[finite], x[finite], y[finite])
    assert np.all(err <= tol), (spec, a[finite][err > tol], b[finite][err > tol], err.max())


@SETTINGS
@given(specs, pairs)
def test_inverse_on_arbitrary_floats_is_nan_or_a_point_of_the_domain(spec, pts):
    m = MAPPINGS[spec]
    x, y = _arrays(pts)
    a, b = m.inverse(x, y)
    assert np.array_equal(np.isnan(a), np.isnan(b)), spec
    ok = in_map(m, x, y)
    assert np.array_equal(np.isfinite(a), ok), (spec, x, y, a, b)
    check_domain_outputs(m, a[ok], b[ok], spec)
    x2, y2 = m.forward(a[ok], b[ok])
    assert np.all(np.isfinite(x2) & in_map(m, x2, y2)), f"{spec}: forward of an inverse output is not in the map"


@st.composite
def domain_points(draw, m):
    """Points of the closed forward domain, many of them on its edges."""
    n = draw(st.integers(1, 32))
    u = draw(st.lists(st.one_of(st.floats(0, 1), st.sampled_from([0.0, 1.0, 1 - 2**-53, 0.5, 5e-324])), min_size=n, max_size=n))
    w = draw(st.lists(st.one_of(st.floats(-math.pi, math.pi), st.sampled_from([0.0, -0.0, math.pi, math.pi / 4, -3 * math.pi / 4])),
                      min_size=n, max_size=n))
    u, w = np.array(u), np.array(w)
    if m.domain == "disc":
        a, b = u * np.cos(w), u * np.sin(w)
        bad = a * a + b * b > 1
        a[bad], b[bad] = a[bad] / np.hypot(a[bad], b[bad]) * (1 - 2**-52), b[bad] / np.hypot(a[bad], b[bad]) * (1 - 2**-52)
        return a, b
    lat = np.arcsin(np.clip(u, 0, 1)) * np.where(np.arange(n) % 2 == 0, 1, -1)
    lon = w * draw(st.sampled_from([1.0, 1.0, 1e3, 1e17]))
    if m.domain == "hemisphere":
        if _oblique(m):
            inside, _ = membership(m, lon, lat, band=0)
            keep = inside & ~membership(m, lon, lat)[1]
            return lon[keep], lat[keep]
        lat = -np.abs(lat) if "center=south" in m.spec else np.abs(lat)
    return lon, lat


@SETTINGS
@given(st.data())
def test_every_domain_point_maps_into_the_map_and_back(data):
    spec = data.draw(specs)
    m = MAPPINGS[spec]
    a, b = data.draw(domain_points(m))
    x, y = m.forward(a, b)
    assert np.all(np.isfinite(x) & np.isfinite(y)), (spec, a, b, x, y)
    assert np.all(in_map(m, x, y)), spec
    a2, b2 = m.inverse(x, y)
    check_domain_outputs(m, a2, b2, spec)
    err = point_distance(m, m.domain, a, b, a2, b2)
    tol = tolerance(m, a, b, x, y)
    i = int(np.argmax(err - tol)) if err.size else 0
    assert np.all(err <= tol), f"{spec}: ({a[i]!r}, {b[i]!r}) -> ({x[i]!r}, {y[i]!r}) -> ({a2[i]!r}, {b2[i]!r}), error {err[i]:.3g}"


@SETTINGS
@given(specs, pairs)
def test_float32_in_float32_out_and_every_output_invertible(spec, pts):
    m = MAPPINGS[spec]
    a, b = _arrays(pts, np.float32)
    x, y = m.forward(a, b)
    assert x.dtype == np.float32 and y.dtype == np.float32
    assert np.array_equal(np.isnan(x), np.isnan(y))
    f = np.isfinite(x)
    assert np.all(in_map(m, x[f].astype(np.float64), y[f].astype(np.float64))), spec
    p, q = m.inverse(x[f], y[f])
    assert p.dtype == np.float32 and np.all(np.isfinite(p) & np.isfinite(q)), f"{spec}: an f32 output without an inverse"
    if m.domain != "disc":
        assert np.all((p > -PI32) & (p <= PI32) & (np.abs(q) <= HALF_PI32)), spec
    # inverse of arbitrary f32 map points
    p, q = m.inverse(a, b)
    ok = in_map(m, a.astype(np.float64), b.astype(np.float64))
    assert np.array_equal(np.isfinite(p), ok), spec
    x2, y2 = m.forward(p[ok], q[ok])
    assert np.all(np.isfinite(x2) & np.isfinite(y2)), f"{spec}: an f32 inverse output without a forward image"


@SETTINGS
@given(specs, st.tuples(COORD, COORD), st.booleans())
def test_scalar_path_array_path_and_out_agree_bitwise(spec, pt, degrees):
    m = MAPPINGS[spec]
    a, b = pt
    for f in (m.forward, m.inverse):
        xs, ys = f(a, b, degrees=degrees)  # Python floats: the scalar fast path
        xa, ya = f(np.array([a]), np.array([b]), degrees=degrees)
        o1, o2 = np.empty(1), np.empty(1)
        f(np.array([a]), np.array([b]), degrees=degrees, out=(o1, o2))
        for s, arr, o in ((xs, xa, o1), (ys, ya, o2)):
            assert isinstance(s, np.float64)
            assert np.array_equal(np.array([s]), arr, equal_nan=True) and np.array_equal(arr, o, equal_nan=True), (spec, f, a, b)


@SETTINGS
@given(specs, st.lists(st.tuples(st.floats(-1e6, 1e6), st.floats(-90, 90)), min_size=1, max_size=16), st.integers(-10**6, 10**6))
@example("quincuncial/lambert/stretch", [(90.0, -1.0)], -1)  # the seam finding (see below)
def test_degrees_reduce_exactly_and_match_radians(spec, pts, turns):
    m = MAPPINGS[spec]
    if m.domain == "disc":
        return
    lon, lat = np.array([p[0] for p in pts]), np.array([p[1] for p in pts])
    x, y = m.forward(lon, lat, degrees=True)
    shifted = lon + 360.0 * turns
    exact = (shifted - 360.0 * turns) == lon  # representable shifts only
    x2, y2 = m.forward(shifted, lat, degrees=True)
    # lon % 360 is exact, but -1 and 359 stay different representatives: equal to rounding
    assert np.array_equal(np.isnan(x[exact]), np.isnan(x2[exact])), spec
    d = np.maximum(np.abs(x - x2), np.abs(y - y2))
    close = d <= 1e3 * tolerance(m, np.radians(lon), np.radians(lat), x, y, 1e-15, 1e-7)
    # A seam point (the quincuncial fold's edges) has two images, mirror images across the edge's
    # midpoint; lon and lon + 360 k may land on either (found at 600 examples: (90, -1) and
    # (-270, -1) on quincuncial/lambert/stretch gave (1, -0.0088) and (1, 0.0088)). Both must
    # be images of the same sphere point.
    seam = exact & np.isfinite(x) & ~close
    if seam.any():
        p1, q1 = m.inverse(x[seam], y[seam])
        p2, q2 = m.inverse(x2[seam], y2[seam])
        on_border = np.maximum(np.abs(x[seam]), np.abs(y[seam])) >= 1 - 1e-12
        assert np.all(on_border), (spec, lon[seam], lat[seam], x[seam], y[seam])
        tol = tolerance(m, np.radians(lon[seam]), np.radians(lat[seam]), x[seam], y[seam], base=1e-12, loose=1e-6)
        assert np.all(point_distance(m, m.domain, p1, q1, p2, q2) <= 10 * tol), (spec, d.max())
    # the same points as radians (compared on the sphere: a seam point has two images on the map)
    lon_r, lat_r = np.radians(np.remainder(lon, 360.0)), np.radians(lat)
    xr, yr = m.forward(lon_r, lat_r)
    both = np.isfinite(x) & np.isfinite(xr)
    p1, q1 = m.inverse(x[both], y[both])
    p2, q2 = m.inverse(xr[both], yr[both])
    tol = tolerance(m, lon_r[both], lat_r[both], x[both], y[both], base=1e-12, loose=1e-6)
    assert np.all(point_distance(m, m.domain, p1, q1, p2, q2) <= 10 * tol), spec
    lo, la = m.inverse(x[np.isfinite(x)], y[np.isfinite(x)], degrees=True)
    assert np.all((lo > -180) & (lo <= 180) & (np.abs(la) <= 90)), spec
    assert np.all(lo[np.abs(la) == 90] == 0), spec


@SETTINGS
@given(specs, st.lists(st.tuples(COORD, COORD, COORD), min_size=1, max_size=16))
def test_unit_vectors_of_any_length(spec, vecs):
    m = MAPPINGS[spec]
    if m.domain == "disc":
        return
    x, y, z = (np.array([v[i] for v in vecs]) for i in range(3))
    a, b = m.forward_xyz(x, y, z)
    assert np.array_equal(np.isnan(a), np.isnan(b))
    vector = np.isfinite(x) & np.isfinite(y) & np.isfinite(z) & ((x != 0) | (y != 0) | (z != 0))
    if m.domain == "sphere":
        assert np.array_equal(np.isfinite(a), vector), (spec, x, y, z, a)
    assert not np.any(np.isfinite(a) & ~vector)
    f = np.isfinite(a)
    assert np.all(in_map(m, a[f], b[f]))
    vx, vy, vz = m.inverse_xyz(a[f], b[f])
    assert np.allclose(vx * vx + vy * vy + vz * vz, 1, rtol=0, atol=1e-15)


@SETTINGS
@given(specs, pairs)
def test_tissot_never_raises_and_is_nan_outside(spec, pts):
    m = MAPPINGS[spec]
    a, b = _arrays(pts)
    t = sds.tissot(m, a, b)
    x, _ = m.forward(a, b)
    assert np.all(np.isnan(t.a[np.isnan(x)])) and np.all(np.isnan(t.D_A[np.isnan(x)])), spec
    inside = np.isfinite(x)
    assert not np.any(np.isneginf(t.a[inside])) and np.all((t.a[inside] >= 0) | np.isnan(t.a[inside])), spec
