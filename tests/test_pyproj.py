"""Cross-check against PROJ (pyproj), spherical, R = 1: laea, stere, aeqd and ortho agree with our
sphere projections up to PROJ's radius scale (2, 2, pi and 1), in the north polar and in oblique
aspects (our lat0/lon0 are PROJ's +lat_0 +lon_0)."""
import numpy as np
import pytest

import sds

pyproj = pytest.importorskip("pyproj")

# (spec, PROJ string, PROJ's radius scale, lowest cos c of the domain, largest c (degrees) of the
# inverse comparison: both libraries are ill-conditioned next to a flat rim, the antipode of the
# whole-sphere maps and the orthographic hemisphere's horizon)
CASES = [
    ("sphere/lambert", "+proj=laea +R=1", 2.0, -1.0, 150),
    ("hemisphere/stereographic", "+proj=stere +R=1 +k_0=1", 2.0, 0.0, 150),
    ("sphere/equidistant", "+proj=aeqd +R=1", np.pi, -1.0, 150),
    ("hemisphere/orthographic", "+proj=ortho +R=1", 1.0, 0.0, 85),
]


@pytest.mark.parametrize("centre", [(90, 0), (48.2, 16.4), (-33.9, 151.2), (0, -90), (-90, 0)])
@pytest.mark.parametrize("spec, proj, scale, lowest, widest", CASES)
def test_agrees_with_proj(spec, proj, scale, lowest, widest, centre):
    lat0, lon0 = centre
    ours = sds.Mapping(f"{spec},lat0={lat0},lon0={lon0}")
    theirs = pyproj.Proj(f"{proj} +lat_0={lat0} +lon_0={lon0}")
    rng = np.random.default_rng(11)
    lon = rng.uniform(-180, 180, 20000)
    lat = np.degrees(np.arcsin(rng.uniform(-1, 1, 20000)))
    c = np.radians(centre)
    cosc = np.sin(c[0]) * np.sin(np.radians(lat)) + np.cos(c[0]) * np.cos(np.radians(lat)) * np.cos(np.radians(lon) - c[1])
    keep = cosc > lowest + 1e-6  # PROJ's own domain (and ours for the hemisphere)
    if spec.startswith("hemisphere"):
        keep &= cosc > 1e-9
    lon, lat = lon[keep], lat[keep]
    u, v = ours.forward(lon, lat, degrees=True)
    x, y = theirs(lon, lat)
    err = np.maximum(np.abs(scale * u - x), np.abs(scale * v - y))
    i = int(np.argmax(err))
    assert err[i] < 1e-12, f"{spec} at {centre}: ({lon[i]}, {lat[i]}) ours*{scale} = ({scale*u[i]}, {scale*v[i]}), PROJ ({x[i]}, {y[i]})"
    # Inverse: both libraries are ill-conditioned next to a flat rim, so compare where the
    # angular distance from the centre is below `widest` degrees.
    far = cosc[keep] > np.cos(np.radians(widest))
    lon2, lat2 = ours.inverse(u[far], v[far], degrees=True)
    plon, plat = theirs(x[far], y[far], inverse=True)
    d = np.radians(np.abs(((lon2 - plon) + 180) % 360 - 180)) * np.cos(np.radians(lat2))
    worst = np.max(np.maximum(d, np.radians(np.abs(lat2 - plat))))
    assert worst < 1e-13, f"{spec} at {centre}: inverse differs from PROJ by {worst:.3g} rad"


def test_default_is_the_north_polar_aspect():
    u, v = sds.Mapping("sphere/lambert").forward(np.array([40.0]), np.array([10.0]), degrees=True)
    x, y = pyproj.Proj("+proj=laea +R=1 +lat_0=90")(40.0, 10.0)
    assert abs(2 * u[0] - x) < 1e-14 and abs(2 * v[0] - y) < 1e-14
