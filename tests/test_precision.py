"""Round-trip precision (sds.precision, the paper's section 5.2): the 1 um floor of every mapping
from every start domain, the f64 limit of the maps with a flat rim (whole-sphere Lambert at the opposite
pole, orthographic at the equator),
and the distance measure itself (closed forms)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import sds
from sds import precision as P

EPS = 2.0 ** -53  # spacing of f64 numbers just below 1

ALL = sds.list_mappings()


def _flat_rim(spec):
    """The catalogue's word: a whole-sphere layout flat at the opposite pole, or a hemisphere
    projection flat at the equator (both squeeze a band next to that rim into f64's last bits)."""
    family, projection, _ = sds.Mapping(spec).parts
    if projection is None:
        return False
    row = sds.catalogue().projection(projection)
    return row.flat_at_far_pole if family == "sphere" else row.flat_at_rim


LIMITED = [s for s in ALL if _flat_rim(s)]


def test_distance_is_the_great_circle_angle_and_the_euclidean_distance():
    m = sds.Mapping("sphere/lambert")
    # a quarter of the equator, a meridian arc, across the seam, pole to pole, a tiny step
    a1, b1 = np.array([0.0, 1.0, math.pi - 1e-3, 0.3, 0.2]), np.array([0.0, 0.1, 0.0, math.pi / 2, 0.4])
    a2, b2 = np.array([math.pi / 2, 1.0, -math.pi + 1e-3, 2.0, 0.2]), np.array([0.0, 0.6, 0.0, -math.pi / 2, 0.4 + 1e-12])
    d = P.distance(m, a1, b1, a2, b2)
    tiny = (0.4 + 1e-12) - 0.4  # exact (Sterbenz): the step the f64 points really are apart
    assert np.allclose(d, [math.pi / 2, 0.5, 2e-3, math.pi, tiny], rtol=1e-12, atol=0)
    assert P.distance(m, np.array([np.nan]), np.array([0.0]), np.array([0.0]), np.array([0.0]))[0] == np.inf
    disc = sds.Mapping("disc/shirley")
    assert P.distance(disc, np.array([0.1]), np.array([0.2]), np.array([0.4]), np.array([0.6]))[0] == pytest.approx(0.5, rel=1e-15)


@pytest.mark.parametrize("spec", [s for s in ALL if s not in LIMITED])
def test_every_round_trip_within_one_micrometre(spec):
    r = P.precision(spec, grid=150)
    assert all(s.nan_count == 0 for s in r.starts), spec
    assert {s.kind for s in r.starts} == {"map", "domain"}
    assert r.max_error_m <= P.FLOOR_M, (spec, r.max_error_m, r.worst_start.worst)
    assert r.meets_floor and not r.f64_limited


@pytest.mark.parametrize("spec", LIMITED + ["sphere/lambert/squircle,center=south", "sphere/lambert,lat0=30,lon0=20",
                                  "hemisphere/orthographic,lat0=45,lon0=10"])
def test_flat_rim_maps_meet_the_floor_outside_the_band_next_to_the_rim(spec):
    r = P.precision(spec, grid=150)
    assert r.f64_limited
    assert r.max_error_m_outside_band <= P.FLOOR_M, (spec, r.max_error_m_outside_band)
    # and the cap is where the rest is: the overall maximum is larger
    assert r.max_error_m >= r.max_error_m_outside_band
    j = r.as_json()
    assert j["meets_1um_outside_flat_rim_band"] is True and j["flat_rim_band_rad"] == P.FLAT_RIM_BAND_RAD


@pytest.mark.parametrize("method", ["", "/shirley", "/conformal"])
def test_inside_the_cap_the_error_follows_the_f64_law(method):
    # A cap of radius d around the opposite pole lies in a band of width d^2/8 at the rim: one
    # f64 spacing there is 4 eps / d radians on the sphere. The round trip stays within a small
    # multiple of it (and cannot, with f64 map coordinates, do much better).
    m = sds.Mapping("sphere/lambert" + method)
    rng = np.random.default_rng(7)
    d = np.logspace(-8, -2, 4000)
    lon = rng.uniform(-math.pi, math.pi, d.size)
    lat = -math.pi / 2 + d
    x, y = m.forward(lon, lat)
    lo, la = m.inverse(x, y)
    err = P.distance(m, lon, lat, lo, la)
    assert np.all(err <= 64 * EPS / d + 1e-15), (err / (EPS / d)).max()
    # the law is real, not a loose bound: somewhere the error is a sizeable part of it
    assert (err / (4 * EPS / d)).max() > 0.1


def test_the_json_has_the_issue_keys():
    r = P.precision("quincuncial/stereographic/conformal", grid=60).as_json()
    for key in ("max_error", "max_error_m", "worst", "starts", "meets_1um"):
        assert key in r
    assert r["max_error_m"] == pytest.approx(r["max_error"] * P.EARTH_RADIUS_M)
    assert set(r["worst"]) >= {"start", "input", "domain_point", "round_trip"}


def test_bad_grid_is_a_value_error():
    with pytest.raises(ValueError, match="grid"):
        P.precision("disc/shirley", grid=1)
