"""Round trips from every start domain, totality, symmetry and seams, for every spec.

Bounds (radians on the unit sphere, units on the disc and square):
- 1e-12 everywhere, with two documented exceptions where the map itself is ill-conditioned:
  * whole-sphere Lambert (sphere/lambert...), started from the map next to the disc's rim
    (the opposite pole): dr/dtheta = 0 there, so one ulp of a disc coordinate stands for about
    sqrt(8 * 2^-53) = 3e-8 rad of colatitude; we allow 1e-7 for map points whose disc radius
    exceeds 1 - 1e-6 (this is the representation's limit, not an algorithmic one);
  * the square's singular corners of squircle, elliptical and conformal, started from the
    square: the forward map amplifies a rounding d to about sqrt(d), so within 1e-3 of such a
    corner we allow 1e-7.
"""
import numpy as np
import pytest

import sds
from conftest import CATALOGUE, EVERY_SPEC, METHODS, PROJECTIONS, domain_points, map_points, point_distance

TOL = 1e-12
N = 40000


@pytest.mark.parametrize("spec", EVERY_SPEC)
def test_round_trip_from_the_domain(spec, rng):
    m = sds.Mapping(spec)
    a, b = domain_points(m, N, rng)
    x, y = m.forward(a, b)
    assert np.all(np.isfinite(x) & np.isfinite(y)), f"{spec}: non-finite forward output for an in-domain point"
    a2, b2 = m.inverse(x, y)
    assert np.all(np.isfinite(a2) & np.isfinite(b2)), f"{spec}: forward output has no inverse"
    err = point_distance(m, m.domain, a, b, a2, b2)
    i = int(np.argmax(err))
    assert err[i] <= TOL, f"{spec}: ({a[i]!r}, {b[i]!r}) -> ({x[i]!r}, {y[i]!r}) -> ({a2[i]!r}, {b2[i]!r}), error {err[i]:.3g}"


def _corner_allowance(m, x, y):
    """Map points where the documented ill-conditioning applies (see the module doc)."""
    loose = np.zeros(x.shape, bool)
    family, proj, method = m.parts
    # the square-root singular corners, wherever the layout puts them (the catalogue's)
    for cx, cy in m.singular_points:
        loose |= np.maximum(np.abs(x - cx), np.abs(y - cy)) < 1e-3
    if family == "sphere" and CATALOGUE.projection(proj).flat_at_far_pole:
        u, v = (x, y) if m.codomain == "disc" else sds.Mapping("disc/" + method).inverse(x, y)
        loose |= np.hypot(u, v) > 1 - 1e-6
    return loose


@pytest.mark.parametrize("spec", EVERY_SPEC)
def test_round_trip_from_the_map(spec, rng):
    """The paper's section 5.2 test: map grid -> inverse -> forward -> inverse, compared in the domain."""
    m = sds.Mapping(spec)
    x, y = map_points(m, N, rng)
    a, b = m.inverse(x, y)
    if "lat0" in spec and m.domain == "hemisphere":
        keep = np.isfinite(a)
        x, y, a, b = x[keep], y[keep], a[keep], b[keep]
    assert np.all(np.isfinite(a) & np.isfinite(b)), f"{spec}: a map point has no inverse"
    a2, b2 = m.inverse(*m.forward(a, b))
    err = point_distance(m, m.domain, a, b, a2, b2)
    loose = _corner_allowance(m, x, y)
    for sel, tol in ((~loose, TOL), (loose, 1e-7)):
        if sel.any():
            e = np.where(sel, err, 0)
            i = int(np.argmax(e))
            assert e[i] <= tol, f"{spec}: map ({x[i]!r}, {y[i]!r}) -> ({a[i]!r}, {b[i]!r}) -> ... -> ({a2[i]!r}, {b2[i]!r}), error {e[i]:.3g} > {tol}"


@pytest.mark.parametrize("spec", EVERY_SPEC)
def test_outputs_stay_in_the_closed_target(spec, rng):
    m = sds.Mapping(spec)
    a, b = domain_points(m, N, rng)
    x, y = m.forward(a, b)
    if m.codomain == "disc":
        assert np.all(x * x + y * y <= 1), spec
    else:
        assert np.all((np.abs(x) <= 1) & (np.abs(y) <= 1)), spec
    xm, ym = map_points(m, N, rng)
    p, q = m.inverse(xm, ym)
    ok = np.isfinite(p)
    if m.domain == "disc":
        assert np.all(p[ok] ** 2 + q[ok] ** 2 <= 1), spec
    else:
        assert np.all(np.abs(q[ok]) <= np.pi / 2) and np.all((p[ok] > -np.pi) & (p[ok] <= np.pi)), spec
        assert np.all(p[ok][np.abs(q[ok]) == np.pi / 2] == 0), f"{spec}: longitude at a pole must be 0"


@pytest.mark.parametrize("spec", EVERY_SPEC)
def test_out_of_domain_is_nan_and_never_raises(spec):
    m = sds.Mapping(spec)
    nan, inf = np.nan, np.inf
    if m.domain == "disc":
        a = np.array([1 + 2**-52, 0, 0.8, nan, inf, -inf, 0])
        b = np.array([0, -1 - 2**-52, 0.7, 0, 0, 0, nan])
    else:
        a = np.array([0, 0, nan, inf, -inf, 0, 0])
        b = np.array([np.pi / 2 + 1e-15, -2.0, 0, 0, 0, nan, inf])
        if m.domain == "hemisphere" and "lat0" not in spec:
            south = "center=south" in spec
            a = np.append(a, 0.3)
            b = np.append(b, 0.1 if south else -0.1)
    x, y = m.forward(a, b)
    assert np.all(np.isnan(x) & np.isnan(y)), (spec, x, y)
    if m.codomain == "disc":
        p = np.array([1 + 2**-52, 0.8, nan, inf, 0])
        q = np.array([0, 0.7, 0, 0, -inf])
    else:
        p = np.array([1 + 2**-52, 0, nan, inf, 2.0])
        q = np.array([0, -1 - 2**-52, 0, 0, nan])
    u, v = m.inverse(p, q)
    assert np.all(np.isnan(u) & np.isnan(v)), (spec, u, v)


@pytest.mark.parametrize("method", METHODS)
def test_disc_square_commutes_with_the_symmetries_of_the_square(method, rng):
    m = sds.Mapping("disc/" + method)
    r = np.sqrt(rng.uniform(0, 1, 5000))
    t = rng.uniform(-np.pi, np.pi, 5000)
    u, v = r * np.cos(t), r * np.sin(t)
    x, y = m.forward(u, v)
    for su, sv, swap in [(1, 1, True), (-1, 1, False), (1, -1, False), (-1, -1, False), (-1, 1, True), (1, -1, True), (-1, -1, True)]:
        uu, vv = (su * v, sv * u) if swap else (su * u, sv * v)
        xx, yy = m.forward(uu, vv)
        ex, ey = (su * y, sv * x) if swap else (su * x, sv * y)
        err = np.maximum(np.abs(xx - ex), np.abs(yy - ey))
        assert err.max() <= 1e-14, f"disc/{method}: symmetry ({su},{sv},swap={swap}) off by {err.max():.3g}"


@pytest.mark.parametrize("proj", PROJECTIONS)
@pytest.mark.parametrize("method", METHODS)
def test_quincuncial_is_continuous_across_the_equator_and_seams(proj, method):
    """Points just north and south of the equator land next to each other (the diamond's edge),
    and so do points on either side of the fold lines (meridians that meet the square's edge)."""
    m = sds.Mapping(f"quincuncial/{proj}/{method}")
    lon = np.linspace(-np.pi, np.pi, 2001)
    eps = 1e-9
    xn, yn = m.forward(lon, np.full_like(lon, eps))
    xs, ys = m.forward(lon, np.full_like(lon, -eps))
    jump = np.hypot(xn - xs, yn - ys)
    # away from the singular corners (where the map is only Hoelder-1/2) the jump is ~ eps * scale
    assert np.median(jump) < 1e-7 and np.percentile(jump, 99) < 1e-5, (m.spec, jump.max())
    # the seam: with the lon + pi/4 convention the meridians lon = 0, +-pi/2, pi pass through the
    # diamond's corners, and their southern halves run along the square's edge;
    # on the edge both sides of a seam meet at mirror points across the edge midpoint.
    lat = np.linspace(-np.pi / 2 + 1e-3, -1e-3, 500)
    for seam in (0.0, np.pi / 2, -np.pi / 2, np.pi):
        xa, ya = m.forward(np.full_like(lat, seam - 1e-10), lat)
        xb, yb = m.forward(np.full_like(lat, seam + 1e-10), lat)
        assert np.all(np.maximum(np.abs(xa), np.abs(ya)) > 1 - 1e-6), "seam points lie on the square's edge"
        on_x_edge = np.abs(np.abs(xa) - 1) < 1e-6
        mirror = np.where(on_x_edge, np.abs(xa - xb) + np.abs(ya + yb), np.abs(ya - yb) + np.abs(xa + xb))
        assert mirror.max() < 1e-5, (m.spec, seam, mirror.max())


def test_pole_and_corner_conventions():
    q = sds.Mapping("quincuncial/lambert/shirley")
    x, y = q.forward(0.3, -np.pi / 2)
    assert (x, y) == (1.0, 1.0), "the south pole is the corner (1, 1)"
    for cx, cy in [(1, 1), (-1, 1), (-1, -1), (1, -1)]:
        lon, lat = q.inverse(float(cx), float(cy))
        assert lat == -np.pi / 2 and lon == 0.0
    lon, lat = q.inverse(0.0, 0.0)
    assert (lon, lat) == (0.0, np.pi / 2)
    s = sds.Mapping("sphere/equidistant/squircle")
    for p in [(1.0, 0.3), (-0.2, 1.0), (1.0, 1.0)]:
        lon, lat = s.inverse(*p)
        assert lat == -np.pi / 2 and lon == 0.0, "every border point is the south pole"


def test_signed_zeros_are_kept_by_the_disc_square_maps():
    for method in METHODS:
        m = sds.Mapping("disc/" + method)
        x, y = m.forward(np.array([-0.0, 0.5]), np.array([-0.0, -0.0]))
        assert np.signbit(x[0]) and np.signbit(y[0]) and np.signbit(y[1]), method
        u, v = m.inverse(np.array([-0.0]), np.array([-0.0]))
        assert np.signbit(u[0]) and np.signbit(v[0]), method


def test_longitude_wraps_for_any_finite_value():
    m = sds.Mapping("quincuncial/harmonic-mean/elliptical")
    lon = np.array([0.5, 0.5 + 2 * np.pi, 0.5 - 20 * np.pi, 0.5 + 2e3 * np.pi])
    x, y = m.forward(lon, np.full(4, 0.2))
    assert np.abs(x - x[0]).max() < 1e-12 and np.abs(y - y[0]).max() < 1e-12
    xd, yd = m.forward(np.array([30.0, 390.0, -330.0, 30.0 + 360 * 1e6]), np.full(4, 10.0), degrees=True)
    assert np.abs(xd - xd[0]).max() <= 1e-15 and np.abs(yd - yd[0]).max() <= 1e-15, "degrees reduce exactly"
