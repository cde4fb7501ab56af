"""The singular corners of every disc -> square method that has them (squircle, elliptical,
conformal), in every layout, exact at the corners and accurate next to them (issue 17).

At a corner of the square the three maps have a square-root singularity: an input moved by d moves
the output by about sqrt(d). The contract (docs/errors.md, crates/sds/src/layout/corner.rs): for
exact inputs the corner values are exact, and next to a corner the forward error is the input's
rounding times the map's conditioning (plus the output's own rounding, a few ulp of 1), not the
1e-8 that one rounding of the disc point gives through the square root.

The corners, with their closed forms:
  hemisphere/P/M        lon = +-45, +-135 degrees, lat = 0     -> (+-1, +-1)
  sphere/P/M            lon = +-45, +-135 degrees, lat = -90   -> (+-1, +-1) (pole at the border)
  quincuncial/P/M       lon = 0, +-90, 180 degrees, lat = 0    -> the edge midpoints (0, -1),
                                                                  (+-1, 0), (0, 1)
  and the same with center=south (lat -> -lat). The corner meridians are the f64 values of those
  angles: the f64 pi/4 stands for pi/4 (it is its rounding, 3e-17 below), so that the exact inputs
  of 45 degrees and pi/4 map onto the corner.

Which specs: those whose catalogue row says so (`Mapping.singular_points` non-empty, i.e. a method
with `singular_corners`), every layout, also with center=south.

Truth next to a corner: mpmath at 60 digits through the reference oracle tests/golden/oracle.py
(`Spec`, `forward`: written from the paper, not from our code), at the f64 input with the corner
meridian's f64 value read as the exact meridian (the input lon is corner_f64 + delta with delta
exact; the truth is taken at corner_exact + delta); the latitude is read exactly (on the equator
it is its own offset; next to the pole of a pole-at-border layout the f64 -pi/2 is the pole and
any other latitude its exact value). The bound: 16 eps times the conditioning
(|F(delta(1 + h), lat) - F| + |F(delta, lat(1 + h)) - F|) / h, the output's change under a relative
perturbation of the inputs, plus 8 eps.
"""
import math
import os
import sys

import numpy as np
import pytest

import sds
from conftest import CATALOGUE

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), 'golden'))
# The reference oracle (mpmath, written from the paper and docs/conventions.md, never calling sds).
import mpmath as mp  # noqa: E402
from oracle import Spec, forward as truth_forward  # noqa: E402

mp.mp.dps = 60
EPS = 2.0 ** -52

# (degrees, the f64 value in radians, the exact value)
MERIDIANS = {d: (math.radians(d), mp.pi * d / 180) for d in (0, 45, 90, 135, 180, -45, -90, -135, -180)}
assert MERIDIANS[45][0] == math.pi / 4 and MERIDIANS[90][0] == math.pi / 2

# The sphere points of the singular corners, by layout (closed forms: the disc corners
# (+-1/sqrt2, +-1/sqrt2) are the rim points at disc angles +-45, +-135 degrees, i.e. lon +-45,
# +-135 on the hemisphere's equator (u = r sin lon, v = -r cos lon), on the whole sphere's opposite
# pole, and in the quincuncial layout lon + 45 degrees of those, lon 0, +-90, 180, on the equator
# of either hemisphere; docs/conventions.md, section 4). Images: the hemisphere square's corners,
# turned into the diamond's (the square's edge midpoints) by the quincuncial layout.
DIAG = [(45, (1.0, -1.0)), (135, (1.0, 1.0)), (-45, (-1.0, -1.0)), (-135, (-1.0, 1.0))]
MIDS = [(0, (0.0, -1.0)), (90, (1.0, 0.0)), (-90, (-1.0, 0.0)), (180, (0.0, 1.0)), (-180, (0.0, 1.0))]


def _layout(spec):
    """'hemisphere', 'sphere' (pole at the border) or 'quincuncial', from the catalogue's family."""
    name = spec.split('/')[0]
    fam = next(f for f in CATALOGUE.families if name in (f.name, f.alias))
    if fam.kinks == 'quincuncial':
        return 'quincuncial'
    return fam.domain


def singular_specs():
    """Every spec with singular corners (the catalogue's `Mapping.singular_points`), canonical and
    with center=south, and the option specs with a polar aspect (an oblique one moves the corners
    off these closed forms). Not disc/M: its corner's disc point (+-1/sqrt2, +-1/sqrt2) has no
    exact f64 input."""
    base = [s for s in CATALOGUE.specs() if _layout(s) != 'disc' and sds.Mapping(s).singular_points]
    extra = [s for s in CATALOGUE.option_specs
             if 'lat0' not in s and 'lon0' not in s and sds.Mapping(s).singular_points]
    out = []
    for s in base + [s + ',center=south' for s in base if 'center' not in s] + extra:
        if s not in out:
            out.append(s)
    # pole-at-border is the sphere family's alias: once as it comes, with the centre south
    sph = [s for s in base if _layout(s) == 'sphere']
    out += ['pole-at-border/' + s.split('/', 1)[1] + ',center=south' for s in sph[:1]]
    return out


def corners():
    """(spec, corner lon in degrees, corner lat in degrees, exact image)."""
    out = []
    for spec in singular_specs():
        south = 'center=south' in spec
        layout = _layout(spec)
        if layout == 'hemisphere':
            out += [(spec, lon, 0.0, img) for lon, img in DIAG]
        elif layout == 'quincuncial':
            out += [(spec, lon, 0.0, img) for lon, img in MIDS]
        else:
            out += [(spec, lon, 90.0 if south else -90.0, img) for lon, img in DIAG]
    return out


CORNERS = corners()


def test_the_corners_are_the_catalogues_singular_points():
    """The closed-form images above are exactly `Mapping.singular_points` of each spec."""
    for spec in singular_specs():
        want = sorted(set(img for s, _, _, img in CORNERS if s == spec))
        assert sorted(set(map(tuple, sds.Mapping(spec).singular_points))) == want, spec
    # and every method the catalogue marks singular is covered, in every layout
    sing = [m.name for m in CATALOGUE.methods if m.singular_corners]
    for layout in ('hemisphere', 'sphere', 'quincuncial'):
        got = {s.split('/')[2].split(',')[0] for s in singular_specs() if _layout(s) == layout}
        assert got == set(sing), (layout, got)


@pytest.mark.parametrize('dtype', [np.float64, np.float32])
def test_corners_are_exact(dtype):
    """Every corner, in degrees and in radians (f64 values), as f64 and f32: the closed form to the
    bit. Not float32 radians where the float32 value of the meridian is not the float64 one (+-pi/4,
    +-pi/2, ...: 2.2e-8 and more away, that input's own rounding, which the square root amplifies
    as it must); float32 degrees are exact."""
    bad = []
    for spec, lon, lat, img in CORNERS:
        m = sds.Mapping(spec)
        for degrees in (True, False):
            a = lon if degrees else MERIDIANS[lon][0]
            b = lat if degrees else math.radians(lat)
            if float(dtype(a)) != a:
                continue  # (the float32 pole is the pole, by the 4-ulp rule)
            x, y = m.forward(np.array([a], dtype), np.array([b], dtype), degrees=degrees)
            if (float(x[0]), float(y[0])) != img:
                bad.append('%s (%r, %r) degrees=%s: (%r, %r), want %r' % (spec, a, b, degrees, float(x[0]), float(y[0]), img))
    assert not bad, '\n'.join(bad[:20]) + '\n%d in all' % len(bad)


def test_the_reported_points():
    """The issue's own cases: 1e-8 off before."""
    q = sds.Mapping('quincuncial/stereographic/conformal')
    x, y = q.forward(np.array([0.0, 90.0, -90.0, 180.0]), np.zeros(4), degrees=True)
    assert list(zip(x.tolist(), y.tolist())) == [(0.0, -1.0), (1.0, 0.0), (-1.0, 0.0), (0.0, 1.0)]
    h = sds.Mapping('hemisphere/stereographic/conformal')
    x, y = h.forward(np.array([45.0]), np.array([0.0]), degrees=True)
    assert (x[0], y[0]) == (1.0, -1.0)


OFFSETS = [1e-3, 1e-6, 1e-9, 1e-12, 1e-15, 1e-20, 1e-40, 1e-100, 1e-300]


def neighbours(spec, lon, lat):
    """(delta lon, delta lat) next to the corner, in radians, into the layout's domain."""
    south = lat != 0.0  # the pole-at-border corners: lat = -90 (or +90 with center=south)
    pts = []
    for d in OFFSETS:
        for dl, dt in ((d, 0.0), (-d, 0.0), (0.0, d), (d, d), (-d, 0.5 * d)):
            if spec.startswith('quincuncial/') and dt:
                pts.append((dl, -dt))  # the southern side too
            if south:
                dt = dt if lat < 0 else -dt
            elif 'center=south' in spec and not spec.startswith('quincuncial/'):
                dt = -dt
            pts.append((dl, dt))
    return pts


def distance_to(o, x, y):
    e = max(abs(mp.mpf(x) - o.a), abs(mp.mpf(y) - o.b))
    for ax, ay in o.alts:
        e = min(e, max(abs(mp.mpf(x) - ax), abs(mp.mpf(y) - ay)))
    return e


def _spec_ids():
    seen = []
    for spec, *_ in CORNERS:
        if spec not in seen:
            seen.append(spec)
    return seen


SPECS = _spec_ids()


@pytest.mark.parametrize('spec', SPECS)
def test_next_to_the_corners(spec):
    """Around every corner: within 16 eps times the conditioning plus 8 eps of mpmath."""
    S = Spec(spec)
    m = sds.Mapping(spec)
    h = mp.mpf(10) ** -25
    worst, bad = 0.0, []
    for _, lon, lat, img in [c for c in CORNERS if c[0] == spec]:
        lon_f, lon_x = MERIDIANS[lon]
        lat_f = math.radians(lat)
        lat_x = mp.pi * mp.mpf(lat) / 180
        pts = neighbours(spec, lon, lat)
        a = np.array([lon_f + dl for dl, _ in pts])
        b = np.array([lat_f + dt for _, dt in pts])
        x, y = m.forward(a, b)
        for i, (dl, dt) in enumerate(pts):
            # the input as we read it: the corner meridian's f64 value is the meridian, so the
            # offset from it is a[i] - lon_f, exact; the latitude as given, exactly (the f64
            # -pi/2 itself is the pole, crates/sds/src/layout/corner.rs `sphere_gap`)
            dlon = mp.mpf(float(a[i])) - mp.mpf(lon_f)
            dlat = mp.mpf(0) if float(b[i]) == lat_f else mp.mpf(float(b[i])) - lat_x

            def f(p, q):
                return truth_forward(S, lon_x + p, lat_x + q)
            try:
                o = f(dlon, dlat)
            except RuntimeError:
                # the oracle's conformal d2s (Newton on cn) does not converge within about 1e-40
                # of the corner: there the closed form's square-root bound, |F - corner| <=
                # 4 sqrt(distance) (the map is about sqrt(distance) times a constant below 4)
                d = float(abs(dlon) + abs(dlat))
                assert d < 1e-30, (spec, float(a[i]), float(b[i]))
                dist = max(abs(x[i] - img[0]), abs(y[i] - img[1]))
                if not dist <= 4 * math.sqrt(d) + 8 * EPS:
                    bad.append('%s (%r, %r): (%r, %r), %.3g from the corner %r (no oracle value)'
                               % (spec, float(a[i]), float(b[i]), float(x[i]), float(y[i]), dist, img))
                continue
            if o is None:
                continue
            err = distance_to(o, x[i], y[i])
            cond = mp.mpf(0)
            for p, q in ((dlon * (1 + h), dlat), (dlon, dlat * (1 + h))):
                o2 = f(p, q)
                if o2 is not None:
                    cond += min([max(abs(o2.a - c[0]), abs(o2.b - c[1])) for c in [(o.a, o.b)] + o.alts]) / h
            bound = 16 * EPS * cond + 8 * EPS
            worst = max(worst, float(err / bound))
            if err > bound:
                bad.append('%s (%r, %r): (%r, %r) vs (%s, %s): error %.3g, bound %.3g'
                           % (spec, float(a[i]), float(b[i]), float(x[i]), float(y[i]),
                              mp.nstr(o.a, 17), mp.nstr(o.b, 17), float(err), float(bound)))
    print('%s: worst error / bound %.3g' % (spec, worst))
    assert not bad, '\n'.join(bad[:10]) + '\n%d in all' % len(bad)
