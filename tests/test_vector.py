"""World maps from vector data (sds.vector, `sds draw`): data loading, the land mask on the sphere,
adaptive densification, cuts at discontinuities and domain rims, fills, SVG/PNG output."""

from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import sds
from sds import vector as V
from sds.cli import main as cli_main

pytest.importorskip("PIL")


@pytest.fixture(scope="module")
def world():
    return V.load_world("110m")


# ---------------------------------------------------------------------------------------------
# Data
# ---------------------------------------------------------------------------------------------


def test_embedded_data_loads(world):
    assert len(world.polygons) > 200
    assert len(world.coastlines) > 100 and len(world.borders) > 100
    w50 = V.load_world("50m")
    assert sum(len(l) for l in w50.coastlines) > 5 * sum(len(l) for l in world.coastlines)
    land = V.load_world("land-110m")
    assert land.polygons and land.coastlines and not land.borders


def test_no_artificial_edges_in_lines(world):
    for line in world.coastlines + world.borders:
        a, b = line[:-1], line[1:]
        assert not np.any(V._is_artificial(a, b))


@pytest.mark.parametrize("name", ["110m", "50m"])
@pytest.mark.parametrize(
    "lon,lat,land",
    [
        (20, 10, True),  # Chad
        (-100, 45, True),  # North America
        (135, -25, True),  # Australia
        (0, -89.9, True),  # the south pole: Antarctica
        (120, -85, True),
        (-60, -80, True),
        (0, 0, False),  # Gulf of Guinea
        (-150, 0, False),  # Pacific
        (0, 89.9, False),  # the north pole: Arctic Ocean
        (40, 75, False),  # Barents Sea
        (179.9, 67, True),  # Chukotka, east of the antimeridian cut
        (-179.9, 67, True),
        (-30, -20, False),
    ],
)
def test_land_mask(name, lon, lat, land):
    w = V.load_world(name)
    assert bool(w.mask.lookup(np.array([lon]), np.array([lat]))[0]) is land


def test_geojson_input_and_antimeridian(tmp_path):
    doc = {
        "type": "FeatureCollection",
        "features": [
            {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": [
                [[10, 10], [20, 10], [20, 20], [10, 20], [10, 10]],
                [[14, 14], [16, 14], [16, 16], [14, 16], [14, 14]]]}},
            {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": [
                [[170, -10], [-170, -10], [-170, 10], [170, 10], [170, -10]]]}},
            {"type": "Feature", "properties": {}, "geometry": {"type": "LineString", "coordinates": [[0, 0], [10, 0]]}},
        ],
    }
    p = tmp_path / "shapes.geojson"
    p.write_text(json.dumps(doc))
    w = V.load_world(str(p))
    assert len(w.polygons) == 2
    look = lambda lon, lat: bool(w.mask.lookup(np.array([lon]), np.array([lat]))[0])  # noqa: E731
    assert look(12, 12) and not look(15, 15) and not look(25, 15)  # the hole is a hole
    assert look(179, 0) and look(-179, 0) and not look(160, 0) and not look(0, 0)
    with pytest.raises(FileNotFoundError, match="no such data file: .*missing.json"):
        V.load_world(str(tmp_path / "missing.json"))


def test_pole_ring_closes_through_the_pole():
    # A ring that winds once around the south pole (as world-atlas encodes Antarctica).
    lon = np.linspace(-180, 180, 73)
    ring = np.column_stack([lon, np.full_like(lon, -70.0)])
    m = V.land_mask([[ring]], width=720)
    look = lambda lo, la: bool(m.lookup(np.array([lo]), np.array([la]))[0])  # noqa: E731
    assert look(0, -80) and look(123, -89.9) and not look(0, -60) and not look(0, 80)


# ---------------------------------------------------------------------------------------------
# Lines
# ---------------------------------------------------------------------------------------------


def test_parallels_curve_and_meridians_stay_straight():
    m = sds.Mapping("sphere/lambert")
    size = 512
    # A parallel given by two points only: densification must make it a circle.
    par = np.array([[-180.0, 30.0], [0.0, 30.0], [180.0, 30.0]])
    (line,) = V.project_lines(m, [par], size=size)
    r = np.hypot(line[:, 0], line[:, 1])
    assert np.allclose(r, math.sin(math.radians(30)), atol=1e-12)  # r = sin(colatitude / 2)
    # Chords are within the tolerance of the true curve at their midpoints.
    mid = 0.5 * (line[1:] + line[:-1])
    sag = math.sin(math.radians(30)) - np.hypot(mid[:, 0], mid[:, 1])
    assert sag.max() <= 0.2 * 2 / size + 1e-12
    mer = np.array([[45.0, -80.0], [45.0, 80.0]])
    (ml,) = V.project_lines(m, [mer], size=size)
    ang = np.arctan2(ml[:, 1], ml[:, 0])
    assert np.allclose(ang, math.radians(45 - 90))  # phi = lon - 90 degrees


def test_lines_are_cut_at_quincuncial_seams():
    m = sds.Mapping("quincuncial/lambert/shirley")
    par = np.column_stack([np.linspace(-180, 180, 361), np.full(361, -30.0)])
    pieces = V.project_lines(m, [par], size=512)
    assert len(pieces) == 4  # four corner triangles
    for p in pieces:
        assert np.max(np.hypot(*np.diff(p, axis=0).T)) < 0.05
        assert np.all(np.abs(p) <= 1 + 1e-12)
    # The northern parallels stay one closed line in the inner diamond.
    par_n = par.copy()
    par_n[:, 1] = 30
    (ring,) = V.project_lines(m, [par_n], size=512)
    assert np.all(np.abs(ring[:, 0]) + np.abs(ring[:, 1]) <= 1 + 1e-12)
    assert np.allclose(ring[0], ring[-1], atol=1e-12)


def test_graticule_on_seams_does_not_shatter():
    m = sds.Mapping("quincuncial/stereographic/conformal")
    lines = V.graticule(30)
    pieces = V.project_lines(m, lines, size=512)
    assert len(pieces) < 3 * len(lines)


@pytest.mark.parametrize("spec", ["quincuncial/lambert/shirley", "sphere/equidistant/squircle", "sphere/lambert",
                                  "quincuncial/stereographic/conformal", "hemisphere/harmonic-mean/elliptical"])
def test_no_long_jumps_in_drawn_lines(world, spec):
    m = sds.Mapping(spec)
    for p in V.project_lines(m, world.coastlines + world.borders + V.graticule(30), size=256):
        assert len(p) >= 2
        assert np.all(np.isfinite(p))
        step = np.hypot(*np.diff(p, axis=0).T)
        # No segment crosses the map: long chords only where the map is genuinely stretched.
        assert step.max() < 0.25, (spec, step.max())


def test_hemisphere_lines_are_clipped_at_the_rim(world):
    m = sds.Mapping("hemisphere/lambert")
    pieces = V.project_lines(m, world.coastlines, size=512)
    r_all = np.concatenate([np.hypot(p[:, 0], p[:, 1]) for p in pieces])
    assert r_all.max() <= 1 + 1e-12
    # South America crosses the equator: some line ends on the rim.
    ends = np.array([np.hypot(*p[k]) for p in pieces for k in (0, -1)])
    assert np.sum(ends > 1 - 1e-6) >= 4


# ---------------------------------------------------------------------------------------------
# Fills and output
# ---------------------------------------------------------------------------------------------


def test_fill_is_right_around_the_pole_at_corners_and_border(world):
    dom, land = V.coverage("quincuncial/lambert/shirley", 64, world)
    assert np.all(dom == 1)
    for r, c in [(0, 0), (0, -1), (-1, 0), (-1, -1)]:
        assert land[r, c] == 1  # Antarctica at the four corners
    assert land[32, 32] == 0  # the north pole: ocean
    dom, land = V.coverage("sphere/equidistant/squircle", 64, world)
    border = np.concatenate([land[0], land[-1], land[:, 0], land[:, -1]])
    assert border.min() == 1  # the south pole is spread over the border
    dom, land = V.coverage("sphere/lambert", 64, world)
    assert dom[0, 0] == 0 and dom[32, 32] == 1  # outside the disc


def test_orientation_lon0_points_down(world):
    # Africa (lon 20, lat 10) lies below the centre of a north-polar map.
    m = sds.Mapping("hemisphere/lambert")
    x, y = m.forward(20.0, 10.0, degrees=True)
    assert y < -0.5 and abs(x) < 0.5
    dom, land = V.coverage(m, 64, world)
    row = int((1 - y) / 2 * 64)
    col = int((x + 1) / 2 * 64)
    assert land[row, col] == 1


def test_svg_and_png_output(tmp_path, world):
    pic = V.draw_map("quincuncial/harmonic-mean/elliptical", size=128, data=world, graticule_step=30, tissot=True)
    svg = tmp_path / "m.svg"
    png = tmp_path / "m.png"
    pic.save(svg)
    pic.save(png)
    root = ET.parse(svg).getroot()
    assert root.tag.endswith("svg") and root.get("width") == "128"
    names = {el.get("class") for el in root.iter() if el.tag.endswith("path")}
    assert {"graticule", "borders", "coastlines", "tissot"} <= names
    from PIL import Image

    im = Image.open(png)
    assert im.size == (128, 128) and im.mode == "RGBA"
    a = np.asarray(im).astype(float)
    assert a[..., :3].std() > 20
    with pytest.raises(ValueError, match=r"\.svg or \.png"):
        pic.save(tmp_path / "m.jpg")
    with pytest.raises(ValueError, match="disc"):
        V.draw_map("disc/shirley", size=32)


def test_cli_draw(tmp_path, capsys):
    out = tmp_path / "w.png"
    assert cli_main(["draw", "sphere/lambert", str(out), "--size", "96", "--graticule"]) == 0
    assert out.exists() and out.stat().st_size > 1000
    svg = tmp_path / "w.svg"
    assert cli_main(["draw", "quincuncial/lambert/shirley", str(svg), "--size", "96", "--graticule", "15",
                     "--no-borders", "--tissot"]) == 0
    ET.parse(svg)
    capsys.readouterr()
    assert cli_main(["draw", "disc/shirley", str(tmp_path / "x.svg")]) == 2
    assert "disc" in capsys.readouterr().err
    assert cli_main(["draw", "sphere/lambert", str(tmp_path / "x.gif")]) == 2
    assert ".svg or .png" in capsys.readouterr().err
    assert cli_main(["draw", "sphere/lambert", str(tmp_path / "x.svg"), "--data", "nope.json"]) == 2
    assert "no such data file" in capsys.readouterr().err
    assert cli_main(["draw", "sphere/lambert", str(tmp_path / "x.svg"), "--graticule", "7"]) == 2
