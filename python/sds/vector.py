"""World maps from vector data: country borders, coastlines, land fill and a graticule, drawn with
any sphere mapping into SVG or PNG.

Lines are densified adaptively and cut where the map is discontinuous:

- every segment of a line is split (in longitude and latitude, the way Natural Earth's
  shapefiles define their edges; meridians and parallels of the graticule are exact this way) to
  at most ``MAX_STEP_DEG``, then bisected until the mapped midpoint of each piece lies within
  ``tol_px`` pixels of the midpoint of its straight chord, so meridians and parallels curve as the
  map bends them;
- a piece that is still longer than that on the map when it is shorter than ``CUT_EPS_DEG`` on
  the sphere is a jump of the map (a quincuncial seam, the pole spread over the square's corners or
  its border) and is dropped, which cuts the line there;
- a piece with one end outside the map's domain (the other hemisphere of a ``hemisphere/...`` map)
  is bisected to the domain's rim and cut there.

Land is filled by the inverse map (pixel -> lon/lat -> a lon/lat land mask rasterised once from the
polygons with spherical semantics: rings that wind around a pole enclose that pole), so polygons
stay right across cuts and around the pole that becomes the corners or the border of a map (e.g.
Antarctica in the quincuncial and pole-at-border layouts). Pixels are supersampled for smooth
edges.

Data: the embedded Natural Earth copies in ``data/`` (see data/README.md), or any GeoJSON or
TopoJSON file (lon/lat degrees, WGS 84).
"""

from __future__ import annotations

import base64
import functools
import io
import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, Iterable, List, Optional, Sequence, Tuple, Union

import numpy as np

from ._api import Mapping, _mapping

__all__ = [
    "World",
    "load_world",
    "data_path",
    "graticule",
    "project_lines",
    "land_mask",
    "MapPicture",
    "draw_map",
    "MAX_STEP_DEG",
    "CUT_EPS_DEG",
]

# A segment is first split into pieces no longer than this (degrees of lon or lat): the midpoint
# test below cannot see an S-shaped bend inside one piece, and 1 degree is far below the scale at
# which any of our maps bends twice.
MAX_STEP_DEG = 1.0
# A piece this short on the sphere (1e-6 degree, about 0.1 m on Earth) whose image is still longer
# than the flatness tolerance is a jump of the map, not a steep part of it: the steepest continuous
# places of our maps (square-root singularities) map 1e-8 rad to about 1e-4 map units at most.
CUT_EPS_DEG = 1e-6
# Graticule meridians are moved east by this much (about 1 cm on Earth); see graticule().
GRATICULE_NUDGE_DEG = 1e-7
# Bisection levels at most (MAX_STEP_DEG / 2**30 < CUT_EPS_DEG, so the cut test is always reached).
MAX_LEVELS = 32


# ---------------------------------------------------------------------------------------------
# Data
# ---------------------------------------------------------------------------------------------


def data_path(name: str = "") -> Path:
    """The embedded data folder, or the file ``name`` in it (Blue Marble, Natural Earth; see
    ``data/README.md`` in it for sources and licences).

    Looked up in this order: ``SDS_DATA`` when set (a folder laid out the same way); ``sds/data/``
    beside this module (the installed package, or ``python/sds/data/`` of a clone); ``data/`` two
    folders above the package. The path is returned whether or not the file exists.

    >>> import sds
    >>> sds.data_path("bluemarble-4096x2048.jpg").is_file()
    True
    >>> sorted(p.name for p in sds.data_path("naturalearth").glob("countries-*.json"))
    ['countries-110m.json', 'countries-50m.json']
    """
    env = os.environ.get("SDS_DATA")
    if env:
        return Path(env) / name
    here = Path(__file__).resolve()
    for base in (here.parent / "data", here.parents[2] / "data"):
        if (base / "README.md").exists():
            return base / name
    return here.parent / "data" / name


EMBEDDED = {
    "110m": "naturalearth/countries-110m.json",
    "50m": "naturalearth/countries-50m.json",
    "land-110m": "naturalearth/land-110m.json",
    "land-50m": "naturalearth/land-50m.json",
}


@dataclass
class World:
    """Vector data in lon/lat degrees.

    ``polygons``: a list of polygons, each a list of rings (``(n, 2)`` arrays, lon and lat); the
    first ring is the outside, further rings are holes (even-odd inside test). ``coastlines`` and
    ``borders``: lists of polylines (``(n, 2)`` arrays). Artificial edges of the data (along the
    antimeridian or a pole, where the source was cut to a plane) are not in the lines.
    """

    name: str
    polygons: List[List[np.ndarray]] = field(default_factory=list)
    coastlines: List[np.ndarray] = field(default_factory=list)
    borders: List[np.ndarray] = field(default_factory=list)

    @functools.cached_property
    def mask(self) -> "LandMask":
        return land_mask(self.polygons)


def load_world(data: Union[str, os.PathLike, None] = None) -> World:
    """Load vector data: ``None`` or ``'110m'`` (embedded Natural Earth countries 1:110m),
    ``'50m'``, ``'land-110m'``, ``'land-50m'``, or a path to a GeoJSON or TopoJSON file.
    FileNotFoundError for a path that is not there (PermissionError and the like for one that
    cannot be read), ValueError for a file that is not GeoJSON or TopoJSON.

    The land files have coastlines and no borders; every point is lon/lat in degrees:

    >>> import numpy as np, sds
    >>> land = sds.load_world("land-110m")
    >>> land.name, len(land.coastlines) > 100, len(land.borders)
    ('land-110m', True, 0)
    >>> pts = np.concatenate(land.coastlines)
    >>> bool((np.abs(pts[:, 0]) <= 180).all() and (np.abs(pts[:, 1]) <= 90).all())
    True
    """
    key = "110m" if data is None else str(data)
    if key in EMBEDDED:
        return _load_cached(str(data_path(EMBEDDED[key])), key)
    path = Path(key)
    if not path.exists():
        raise FileNotFoundError(
            f"no such data file: {key} (give a GeoJSON or TopoJSON file, or one of the embedded "
            f"sets: {', '.join(EMBEDDED)})"
        )
    return _load_cached(str(path.resolve()), path.name)


@functools.lru_cache(maxsize=8)
def _load_cached(path: str, name: str) -> World:
    try:
        with open(path, "r", encoding="utf-8") as f:
            doc = json.load(f)
    except OSError as exc:  # the file cannot be read: the same kind (PermissionError, ...), a sentence
        raise type(exc)(f"cannot read {path}: {(exc.strerror or str(exc)).lower()}") from None
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ValueError(f"cannot read {path} as GeoJSON or TopoJSON: {exc}") from None
    if not isinstance(doc, dict) or "type" not in doc:
        raise ValueError(f"{path} is not GeoJSON or TopoJSON (no 'type' member)")
    if doc["type"] == "Topology":
        return _from_topojson(doc, name)
    return _from_geojson(doc, name)


def _is_artificial(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Segments a[i] -> b[i] that lie on the cut of a plate carree source: along the antimeridian
    or along a pole (they are not coastlines, only where the data was cut to a plane)."""
    anti = (np.abs(a[:, 0]) >= 180 - 1e-9) & (np.abs(b[:, 0]) >= 180 - 1e-9)
    pole = ((a[:, 1] <= -89.99) & (b[:, 1] <= -89.99)) | ((a[:, 1] >= 89.99) & (b[:, 1] >= 89.99))
    return anti | pole


def _split_artificial(line: np.ndarray) -> List[np.ndarray]:
    """A polyline with its artificial segments removed (so it may fall into several)."""
    if len(line) < 2:
        return []
    bad = _is_artificial(line[:-1], line[1:])
    if not bad.any():
        return [line]
    out, start = [], 0
    for i in np.nonzero(bad)[0]:
        if i + 1 - start >= 2:
            out.append(line[start : i + 1])
        start = i + 1
    if len(line) - start >= 2:
        out.append(line[start:])
    return out


def _degenerate_pole_ring(ring: np.ndarray) -> bool:
    """A ring that runs only around a pole within 0.01 degree of it (world-atlas closes Antarctica
    with such a ring at -89.999; it is an artefact of cutting at the pole, not land)."""
    return bool(np.all(np.abs(ring[:, 1]) >= 89.99))


def _from_topojson(topo: dict, name: str) -> World:
    arcs_raw = topo.get("arcs", [])
    tr = topo.get("transform")
    arcs: List[np.ndarray] = []
    for a in arcs_raw:
        arr = np.asarray(a, dtype=np.float64).reshape(-1, np.shape(a)[1] if len(a) else 2)[:, :2]
        if tr:
            arr = np.cumsum(arr, axis=0) * np.asarray(tr["scale"], float) + np.asarray(tr["translate"], float)
        arcs.append(arr)

    def arc(i: int) -> np.ndarray:
        return arcs[i] if i >= 0 else arcs[~i][::-1]

    def ring(idx: Sequence[int]) -> np.ndarray:
        parts = [arc(i) if k == 0 else arc(i)[1:] for k, i in enumerate(idx)]
        return np.concatenate(parts) if parts else np.zeros((0, 2))

    objects = topo.get("objects", {})
    # Prefer countries (borders + coastlines); else the first object.
    obj_name = "countries" if "countries" in objects else ("land" if "land" in objects else next(iter(objects), None))
    world = World(name)
    if obj_name is None:
        return world
    use: Dict[int, set] = {}
    lines: List[np.ndarray] = []

    def walk(geom: dict, gid: int):
        t = geom.get("type")
        if t == "GeometryCollection":
            for g in geom.get("geometries", []):
                walk(g, id(g))
            return
        if t == "Polygon":
            polys = [geom["arcs"]]
        elif t == "MultiPolygon":
            polys = geom["arcs"]
        elif t in ("LineString", "MultiLineString"):
            seqs = [geom["arcs"]] if t == "LineString" else geom["arcs"]
            for s in seqs:
                lines.extend(_split_artificial(ring(s)))
            return
        else:
            return
        for poly in polys:
            rings = [ring(r) for r in poly]
            rings = [r for r in rings if len(r) >= 3 and not _degenerate_pole_ring(r)]
            if rings:
                world.polygons.append(rings)
            for r in poly:
                for i in r:
                    use.setdefault(i if i >= 0 else ~i, set()).add(gid)

    walk(objects[obj_name], -1)
    for i, owners in use.items():
        target = world.borders if len(owners) > 1 else world.coastlines
        target.extend(_split_artificial(arcs[i]))
    world.coastlines.extend(lines)
    return world


def _from_geojson(doc: dict, name: str) -> World:
    world = World(name)

    def geom(g: Optional[dict]):
        if not g:
            return
        t = g.get("type")
        c = g.get("coordinates")
        if t == "Polygon":
            polys = [c]
        elif t == "MultiPolygon":
            polys = c
        elif t == "LineString":
            world.coastlines.extend(_split_artificial(np.asarray(c, float)[:, :2]))
            return
        elif t == "MultiLineString":
            for s in c:
                world.coastlines.extend(_split_artificial(np.asarray(s, float)[:, :2]))
            return
        elif t == "GeometryCollection":
            for h in g.get("geometries", []):
                geom(h)
            return
        else:
            return
        for poly in polys:
            rings = [np.asarray(r, float)[:, :2] for r in poly if len(r) >= 3]
            for r in rings:
                world.coastlines.extend(_split_artificial(r))
            rings = [r for r in rings if not _degenerate_pole_ring(r)]
            if rings:
                world.polygons.append(rings)

    t = doc.get("type")
    if t == "FeatureCollection":
        for f in doc.get("features", []):
            geom(f.get("geometry"))
    elif t == "Feature":
        geom(doc.get("geometry"))
    else:
        geom(doc)
    return world


# ---------------------------------------------------------------------------------------------
# Land mask on the sphere (a lon/lat raster)
# ---------------------------------------------------------------------------------------------


@dataclass
class LandMask:
    """A boolean lon/lat raster: row 0 at lat 90, column 0 at lon -180."""

    mask: np.ndarray

    def lookup(self, lon_deg: np.ndarray, lat_deg: np.ndarray) -> np.ndarray:
        h, w = self.mask.shape
        ok = np.isfinite(lon_deg) & np.isfinite(lat_deg)
        lon = np.where(ok, lon_deg, 0.0)
        lat = np.where(ok, lat_deg, 0.0)
        col = np.floor((lon + 180.0) * (w / 360.0)).astype(np.int64) % w
        row = np.clip(np.floor((90.0 - lat) * (h / 180.0)).astype(np.int64), 0, h - 1)
        return self.mask[row, col] & ok


def _unwrap(lon: np.ndarray) -> np.ndarray:
    d = np.diff(lon)
    d = (d + 180.0) % 360.0 - 180.0
    return np.concatenate([lon[:1], lon[0] + np.cumsum(d)])


def _prepare_ring(ring: np.ndarray) -> np.ndarray:
    """Unwrap a ring's longitudes (every edge the short way round); a ring that winds around a pole
    is closed through the pole nearer to its mean latitude."""
    r = np.asarray(ring, float)
    if not np.array_equal(r[0], r[-1]):
        r = np.vstack([r, r[:1]])
    lon = _unwrap(r[:, 0])
    lat = np.clip(r[:, 1], -90.0, 90.0)
    turn = lon[-1] - lon[0]
    if abs(turn) > 180.0:  # winds around a pole (turn = +-360)
        pole = -90.0 if np.mean(lat) < 0 else 90.0
        lon = np.concatenate([lon, [lon[-1], lon[0], lon[0]]])
        lat = np.concatenate([lat, [pole, pole, lat[0]]])
    else:
        shift = 360.0 * np.round(np.mean(lon[:-1]) / 360.0)
        lon = lon - shift
    return np.column_stack([lon, lat])


def land_mask(polygons: Sequence[Sequence[np.ndarray]], width: int = 4096) -> LandMask:
    """Rasterise polygons (lists of rings, lon/lat degrees) to a ``width`` x ``width/2`` lon/lat
    mask, even-odd within each polygon and union across polygons. Pixel centres are tested."""
    w = int(width)
    h = w // 2
    out = np.zeros((h, w), dtype=bool)
    sx = w / 360.0
    sy = h / 180.0
    for rings in polygons:
        prepared = [_prepare_ring(r) for r in rings]
        if not prepared:
            continue
        pts = np.concatenate(prepared)
        # Pixel coordinates on a canvas three worlds wide (lon -540..540).
        x_all = (pts[:, 0] + 540.0) * sx
        y_all = (90.0 - pts[:, 1]) * sy
        c0 = max(int(np.floor(x_all.min())) - 1, 0)
        c1 = min(int(np.ceil(x_all.max())) + 2, 3 * w)
        r0 = max(int(np.floor(y_all.min())) - 1, 0)
        r1 = min(int(np.ceil(y_all.max())) + 1, h)
        if c1 <= c0 or r1 <= r0:
            continue
        tog = np.zeros((r1 - r0, c1 - c0 + 1), dtype=np.uint8)
        for ring in prepared:
            x = (ring[:, 0] + 540.0) * sx
            y = (90.0 - ring[:, 1]) * sy
            xa, ya, xb, yb = x[:-1], y[:-1], x[1:], y[1:]
            # Rows whose centre (r + 0.5) lies in [min(ya, yb), max(ya, yb)): half-open, so a
            # vertex on a row centre is counted once.
            lo = np.minimum(ya, yb)
            hi = np.maximum(ya, yb)
            first = np.ceil(lo - 0.5).astype(np.int64)
            last = np.ceil(hi - 0.5).astype(np.int64)  # exclusive
            first = np.maximum(first, r0)
            last = np.minimum(last, r1)
            n = np.maximum(last - first, 0)
            if n.sum() == 0:
                continue
            e = np.repeat(np.arange(len(n)), n)
            rows = first[e] + (np.arange(n.sum()) - np.repeat(np.cumsum(n) - n, n))
            yc = rows + 0.5
            t = (yc - ya[e]) / (yb[e] - ya[e])
            xc = xa[e] + t * (xb[e] - xa[e])
            cols = np.clip(np.ceil(xc - 0.5).astype(np.int64) - c0, 0, c1 - c0)
            np.add.at(tog, (rows - r0, cols), 1)
        inside = (np.cumsum(tog, axis=1, dtype=np.int32) & 1).astype(bool)[:, : c1 - c0]
        # Fold the three worlds onto one.
        cols = np.arange(c0, c1) % w
        sub = out[r0:r1]
        for k in range(3):
            sel = (np.arange(c0, c1) // w) == k
            if sel.any():
                sub[:, cols[sel]] |= inside[:, sel]
    return LandMask(out)


# ---------------------------------------------------------------------------------------------
# Lines: adaptive densification with cuts
# ---------------------------------------------------------------------------------------------


def graticule(step: float = 30.0, *, meridian_limit: Optional[float] = None) -> List[np.ndarray]:
    """Meridians every ``step`` degrees from pole to pole (or to +-``meridian_limit``) and
    parallels every ``step`` degrees, as lon/lat polylines sampled every degree."""
    if not (step > 0 and 180 % step == 0 or step > 0 and 90 % step == 0):
        raise ValueError(f"graticule: the step must divide 90 or 180 degrees, got {step}")
    lines = []
    lim = 90.0 if meridian_limit is None else float(meridian_limit)
    lats = np.linspace(-lim, lim, int(round(2 * lim)) + 1)
    for lon in np.arange(-180.0, 180.0, step):
        # Nudged off the meridians that are seams of the quincuncial layout (0, +-90, 180): a line
        # exactly on a seam has two images, and rounding would flip it between them point by point.
        lines.append(np.column_stack([np.full_like(lats, lon + GRATICULE_NUDGE_DEG), lats]))
    lons = np.linspace(-180.0, 180.0, 361)
    for lat in np.arange(-90.0 + step, 90.0, step):
        lines.append(np.column_stack([lons, np.full_like(lons, lat)]))
    return lines


def project_lines(
    mapping: Union[str, Mapping],
    lines: Iterable[np.ndarray],
    *,
    size: int = 512,
    tol_px: float = 0.2,
) -> List[np.ndarray]:
    """Project lon/lat polylines (degrees) with ``mapping`` onto a ``size`` pixel map: densified
    until straight to ``tol_px`` pixels, cut at the map's discontinuities and at its domain's rim.
    Returns polylines in map coordinates (x, y), each at least two points."""
    m = _mapping(mapping)
    if m.domain == "disc":
        raise ValueError(f"{m.spec} maps the disc, not the sphere: it has no world map")
    tol = tol_px * 2.0 / size
    tol2 = tol * tol
    # Pre-split every segment to at most MAX_STEP_DEG, keeping the parameter t (vertex index).
    lids, ts, lons, lats = [], [], [], []
    for k, line in enumerate(lines):
        line = np.asarray(line, float)
        if len(line) < 2:
            continue
        lon = _unwrap(line[:, 0])
        lat = line[:, 1]
        d = np.maximum(np.abs(np.diff(lon)), np.abs(np.diff(lat)))
        n = np.maximum(np.ceil(d / MAX_STEP_DEG).astype(np.int64), 1)
        seg = np.repeat(np.arange(len(n)), n)
        frac = (np.arange(n.sum()) - np.repeat(np.cumsum(n) - n, n)) / np.repeat(n, n)
        t = np.concatenate([seg + frac, [len(line) - 1.0]])
        lo = np.concatenate([lon[seg] + frac * (lon[seg + 1] - lon[seg]), lon[-1:]])
        la = np.concatenate([lat[seg] + frac * (lat[seg + 1] - lat[seg]), lat[-1:]])
        lids.append(np.full(len(t), k))
        ts.append(t)
        lons.append(lo)
        lats.append(la)
    if not lids:
        return []
    lid = np.concatenate(lids)
    t = np.concatenate(ts)
    lon = np.concatenate(lons)
    lat = np.concatenate(lats)
    x, y = m.forward(lon, lat, degrees=True)
    same = lid[1:] == lid[:-1]
    i0 = np.nonzero(same)[0]
    i1 = i0 + 1
    # Active segments: arrays of endpoints (lon/lat and x/y), their t and line id.
    S = dict(
        lid=lid[i0], t0=t[i0], t1=t[i1],
        lo0=lon[i0], la0=lat[i0], lo1=lon[i1], la1=lat[i1],
        x0=x[i0], y0=y[i0], x1=x[i1], y1=y[i1],
    )
    done = []
    for _level in range(MAX_LEVELS + 1):
        if S["lid"].size == 0:
            break
        lom = 0.5 * (S["lo0"] + S["lo1"])
        lam = 0.5 * (S["la0"] + S["la1"])
        xm, ym = m.forward(lom, lam, degrees=True)
        fin0 = np.isfinite(S["x0"]) & np.isfinite(S["y0"])
        fin1 = np.isfinite(S["x1"]) & np.isfinite(S["y1"])
        finm = np.isfinite(xm) & np.isfinite(ym)
        dx = xm - 0.5 * (S["x0"] + S["x1"])
        dy = ym - 0.5 * (S["y0"] + S["y1"])
        flat = fin0 & fin1 & finm & (dx * dx + dy * dy <= tol2)
        length = np.maximum(np.abs(S["lo1"] - S["lo0"]), np.abs(S["la1"] - S["la0"]))
        tiny = length < CUT_EPS_DEG
        dead = ~fin0 & ~fin1 & ~finm
        if flat.any():
            done.append({k: v[flat] for k, v in S.items()})
        split = ~flat & ~tiny & ~dead
        if not split.any():
            break
        tm = 0.5 * (S["t0"] + S["t1"])
        a = {k: v[split] for k, v in S.items()}
        mid = dict(t=tm[split], lo=lom[split], la=lam[split], x=xm[split], y=ym[split])
        left = dict(a, t1=mid["t"], lo1=mid["lo"], la1=mid["la"], x1=mid["x"], y1=mid["y"])
        right = dict(a, t0=mid["t"], lo0=mid["lo"], la0=mid["la"], x0=mid["x"], y0=mid["y"])
        S = {k: np.concatenate([left[k], right[k]]) for k in S}
    if not done:
        return []
    D = {k: np.concatenate([d[k] for d in done]) for k in done[0]}
    order = np.lexsort((D["t0"], D["lid"]))
    D = {k: v[order] for k, v in D.items()}
    joined = (D["lid"][1:] == D["lid"][:-1]) & (D["t0"][1:] == D["t1"][:-1])
    starts = np.concatenate([[0], np.nonzero(~joined)[0] + 1])
    ends = np.concatenate([starts[1:], [len(D["lid"])]])
    out = []
    for s, e in zip(starts, ends):
        px = np.concatenate([D["x0"][s:e], D["x1"][e - 1 : e]])
        py = np.concatenate([D["y0"][s:e], D["y1"][e - 1 : e]])
        out.append(np.column_stack([px, py]))
    return out


# ---------------------------------------------------------------------------------------------
# Raster layers: land fill through the inverse map
# ---------------------------------------------------------------------------------------------


def pixel_grid(size: int, ss: int = 1) -> Tuple[np.ndarray, np.ndarray]:
    """Map coordinates of the (size*ss)^2 sample centres, row 0 at the top (y = +1)."""
    n = size * ss
    c = -1 + (2 * np.arange(n) + 1) / n
    return np.meshgrid(c, -c)


def _box(a: np.ndarray, ss: int) -> np.ndarray:
    if ss == 1:
        return a.astype(np.float64)
    n = a.shape[0] // ss
    return a.reshape(n, ss, n, ss).mean(axis=(1, 3))


def coverage(mapping: Union[str, Mapping], size: int, world: Optional[World] = None, ss: int = 2):
    """Per pixel: the fraction inside the map's domain and the fraction that is land (0..1)."""
    m = _mapping(mapping)
    x, y = pixel_grid(size, ss)
    lon, lat = m.inverse(x, y, degrees=True)
    inside = np.isfinite(lon) & np.isfinite(lat)
    dom = _box(inside, ss)
    if world is None:
        return dom, None
    land = world.mask.lookup(lon, lat)
    return dom, _box(land, ss)


def _hex(c: str) -> np.ndarray:
    c = c.lstrip("#")
    return np.array([int(c[i : i + 2], 16) for i in (0, 2, 4)], dtype=np.float64)


# ---------------------------------------------------------------------------------------------
# The picture: a raster background plus vector layers, written as SVG or PNG
# ---------------------------------------------------------------------------------------------


@dataclass
class Layer:
    """Polylines (map coordinates) with one style; ``closed`` layers are filled polygons."""

    lines: List[np.ndarray]
    stroke: str = "#000000"
    width: float = 1.0  # pixels
    opacity: float = 1.0
    fill: Optional[str] = None
    fill_opacity: float = 0.0
    closed: bool = False
    name: str = ""


@dataclass
class MapPicture:
    """A square map image: ``background`` (size x size x 4 uint8 RGBA or None) under ``layers``;
    ``outline`` is 'disc' or 'square' (the domain's rim, drawn last)."""

    size: int
    background: Optional[np.ndarray] = None
    layers: List[Layer] = field(default_factory=list)
    outline: Optional[str] = "square"
    outline_color: str = "#333333"
    title: str = ""

    # -- SVG ---------------------------------------------------------------------------------
    def _px(self, pts: np.ndarray) -> np.ndarray:
        s = self.size
        return np.column_stack([(pts[:, 0] + 1.0) * 0.5 * s, (1.0 - pts[:, 1]) * 0.5 * s])

    def to_svg(self) -> str:
        s = self.size
        parts = [
            f'<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" '
            f'width="{s}" height="{s}" viewBox="0 0 {s} {s}">'
        ]
        if self.title:
            parts.append(f"<title>{_esc(self.title)}</title>")
        clip = ""
        if self.outline == "disc":
            parts.append(f'<defs><clipPath id="domain"><circle cx="{s/2}" cy="{s/2}" r="{s/2}"/></clipPath></defs>')
            clip = ' clip-path="url(#domain)"'
        if self.background is not None:
            png = _png_bytes(self.background)
            parts.append(
                f'<image x="0" y="0" width="{s}" height="{s}" preserveAspectRatio="none" '
                f'xlink:href="data:image/png;base64,{base64.b64encode(png).decode()}"/>'
            )
        for layer in self.layers:
            d = _svg_path(self._px, layer.lines, layer.closed)
            if not d:
                continue
            fill = f'fill="{layer.fill}" fill-opacity="{layer.fill_opacity:g}"' if layer.fill else 'fill="none"'
            parts.append(
                f'<path{clip} class="{_esc(layer.name)}" d="{d}" {fill} stroke="{layer.stroke}" '
                f'stroke-width="{layer.width:g}" stroke-opacity="{layer.opacity:g}" '
                f'stroke-linejoin="round" stroke-linecap="round"/>'
            )
        if self.outline == "disc":
            parts.append(f'<circle cx="{s/2}" cy="{s/2}" r="{s/2 - 0.5}" fill="none" stroke="{self.outline_color}" stroke-width="1"/>')
        elif self.outline == "square":
            parts.append(f'<rect x="0.5" y="0.5" width="{s - 1}" height="{s - 1}" fill="none" stroke="{self.outline_color}" stroke-width="1"/>')
        parts.append("</svg>")
        return "\n".join(parts) + "\n"

    # -- PNG ---------------------------------------------------------------------------------
    def to_array(self, ss: int = 4) -> np.ndarray:
        """Render to a size x size x 4 uint8 RGBA array (lines antialiased by ``ss`` x
        supersampling)."""
        from PIL import Image, ImageDraw

        s = self.size
        if self.background is not None:
            img = Image.fromarray(np.ascontiguousarray(self.background), "RGBA")
        else:
            img = Image.new("RGBA", (s, s), (255, 255, 255, 0))
        big = s * ss
        for layer in self.layers:
            if not layer.lines:
                continue
            mask = Image.new("L", (big, big), 0)
            fillmask = Image.new("L", (big, big), 0) if layer.fill else None
            dr = ImageDraw.Draw(mask)
            fd = ImageDraw.Draw(fillmask) if fillmask is not None else None
            w = max(1, int(round(layer.width * ss)))
            for line in layer.lines:
                p = self._px(line) * ss
                pts = [tuple(q) for q in p]
                if len(pts) < 2:
                    continue
                if fd is not None and len(pts) >= 3:
                    fd.polygon(pts, fill=255)
                if layer.closed:
                    pts = pts + [pts[0]]
                dr.line(pts, fill=255, width=w, joint="curve")
            if fillmask is not None:
                a = fillmask.reduce(ss)
                a = a.point(lambda v, o=layer.fill_opacity: int(v * o))
                img = Image.alpha_composite(img, _solid(s, layer.fill, a))
            a = mask.reduce(ss)
            if layer.opacity < 1:
                a = a.point(lambda v, o=layer.opacity: int(v * o))
            img = Image.alpha_composite(img, _solid(s, layer.stroke, a))
        if self.outline:
            dr = ImageDraw.Draw(img)
            col = tuple(int(v) for v in _hex(self.outline_color)) + (255,)
            if self.outline == "disc":
                ring = Image.new("L", (big, big), 0)
                ImageDraw.Draw(ring).ellipse([ss * 0.5, ss * 0.5, big - ss * 0.5, big - ss * 0.5], outline=255, width=ss)
                img = Image.alpha_composite(img, _solid(s, self.outline_color, ring.reduce(ss)))
            else:
                dr.rectangle([0, 0, s - 1, s - 1], outline=col, width=1)
        return np.asarray(img)

    def save(self, path: Union[str, os.PathLike]) -> None:
        """Write ``path``: SVG (``.svg``) or PNG (``.png``)."""
        p = str(path)
        ext = os.path.splitext(p)[1].lower()
        if ext == ".svg":
            with open(p, "w", encoding="utf-8") as f:
                f.write(self.to_svg())
        elif ext == ".png":
            from PIL import Image

            Image.fromarray(self.to_array(), "RGBA").save(p, optimize=False, compress_level=6)
        else:
            raise ValueError(f"cannot write {p}: the file name must end in .svg or .png")


def _solid(size: int, color: str, alpha) -> "Image.Image":
    from PIL import Image

    rgb = tuple(int(v) for v in _hex(color))
    layer = Image.new("RGBA", (size, size), rgb + (0,))
    layer.putalpha(alpha)
    return layer


def _esc(s: str) -> str:
    return s.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace('"', "&quot;")


def _svg_path(px, lines: List[np.ndarray], closed: bool) -> str:
    out = []
    for line in lines:
        if len(line) < 2:
            continue
        p = np.round(px(line), 2)
        # Drop repeated points (after rounding) to keep the file small.
        keep = np.concatenate([[True], np.any(p[1:] != p[:-1], axis=1)])
        p = p[keep]
        if len(p) < 2:
            continue
        out.append("M" + _join_path(p) + ("Z" if closed else ""))
    return "".join(out)


def _join_path(p: np.ndarray) -> str:
    s = [f"{p[0, 0]:g},{p[0, 1]:g}"]
    s.extend(f"{a:g},{b:g}" for a, b in p[1:])
    return s[0] + "L" + " ".join(s[1:])


def _png_bytes(rgba: np.ndarray) -> bytes:
    from PIL import Image

    buf = io.BytesIO()
    mode = "RGBA" if rgba.shape[2] == 4 else "RGB"
    Image.fromarray(np.ascontiguousarray(rgba), mode).save(buf, format="PNG", compress_level=6)
    return buf.getvalue()


# ---------------------------------------------------------------------------------------------
# A world map
# ---------------------------------------------------------------------------------------------

STYLE = {
    "ocean": "#d4e6f4",
    "land": "#f1ead8",
    "coast": "#3d5366",
    "border": "#8c8577",
    "graticule": "#6d8fb0",
    "tissot": "#c0392b",
}


def tissot_ellipses(
    mapping: Union[str, Mapping],
    *,
    step: float = 30.0,
    radius_deg: float = 4.0,
    lats: Optional[Sequence[float]] = None,
) -> List[np.ndarray]:
    """Tissot's indicatrices on a lattice of sphere points, as closed polylines in map coordinates.

    Each ellipse is the image of a circle of ``radius_deg`` under the map's linearisation at its
    centre: the axes' lengths come from the exact Tissot analysis (:func:`sds.tissot`, a and b
    via h, k and theta'), their directions from the mapped meridian and parallel at the centre.
    """
    from .analysis import tissot

    m = _mapping(mapping)
    if lats is None:
        lats = np.arange(-90.0 + step, 90.0, step)
    lons = np.arange(-180.0 + step / 2, 180.0, step)
    LON, LAT = np.meshgrid(lons, np.asarray(lats, float))
    LON, LAT = LON.ravel(), LAT.ravel()
    x, y = m.forward(LON, LAT, degrees=True)
    ok = np.isfinite(x) & np.isfinite(y)
    LON, LAT, x, y = LON[ok], LAT[ok], x[ok], y[ok]
    t = tissot(m, LON, LAT, degrees=True)
    # Directions of the mapped meridian (north) and parallel (east) from tiny steps.
    eps = 1e-5
    xn, yn = m.forward(LON, LAT + eps, degrees=True)
    xe, ye = m.forward(LON + eps, LAT, degrees=True)
    nvec = np.column_stack([xn - x, yn - y])
    evec = np.column_stack([xe - x, ye - y])
    nvec /= np.linalg.norm(nvec, axis=1, keepdims=True)
    evec /= np.linalg.norm(evec, axis=1, keepdims=True)
    rho = math.radians(radius_deg)
    ang = np.linspace(0, 2 * np.pi, 49)[:-1]
    out = []
    for i in range(len(x)):
        h, k = float(t.h[i]), float(t.k[i])
        if not (np.isfinite(h) and np.isfinite(k)) or not np.all(np.isfinite(nvec[i])) or not np.all(np.isfinite(evec[i])):
            continue
        J = np.column_stack([k * evec[i], h * nvec[i]])  # columns: d/d(east), d/d(north) per radian
        pts = (J @ np.vstack([np.cos(ang), np.sin(ang)])).T * rho + [x[i], y[i]]
        out.append(pts)
    return out


def draw_map(
    spec: Union[str, Mapping],
    *,
    size: int = 512,
    data: Union[str, os.PathLike, World, None] = "110m",
    graticule_step: Optional[float] = 30.0,
    raster: Optional[np.ndarray] = None,
    land: bool = True,
    borders: bool = True,
    coastlines: bool = True,
    tissot: bool = False,
    tol_px: float = 0.2,
    style: Optional[dict] = None,
) -> MapPicture:
    """A world map of ``spec``: ocean and land fill (or ``raster``, an RGB(A) image already in the
    map's projection, ``size`` x ``size``), coastlines, borders, a graticule every
    ``graticule_step`` degrees (None: none) and optionally Tissot's indicatrices.

    The picture is written with ``.save(path)`` (.svg or .png), or taken as SVG text or as an
    RGBA array:

    >>> import sds
    >>> pic = sds.draw_map("sphere/lambert", size=64)
    >>> pic.to_svg().startswith("<svg"), pic.to_array().shape
    (True, (64, 64, 4))
    """
    m = _mapping(spec)
    if m.domain == "disc":
        raise ValueError(f"{m.spec} maps the disc, not the sphere: choose a hemisphere/, sphere/ or quincuncial/ spec")
    st = dict(STYLE, **(style or {}))
    world = data if isinstance(data, World) else (load_world(data) if (land or borders or coastlines) else None)
    pic = MapPicture(size, outline="disc" if m.codomain == "disc" else "square", title=m.spec)
    if raster is not None:
        bg = np.asarray(raster)
        if bg.shape[:2] != (size, size):
            raise ValueError(f"draw_map: the raster is {bg.shape[1]}x{bg.shape[0]}, the map {size}x{size}")
        if bg.dtype != np.uint8:
            bg = np.clip(bg.astype(np.float64) * (255.0 if bg.dtype.kind == "f" else 255.0 / np.iinfo(bg.dtype).max), 0, 255).astype(np.uint8)
        if bg.ndim == 2:
            bg = np.repeat(bg[:, :, None], 3, axis=2)
        if bg.shape[2] == 3:
            dom, _ = coverage(m, size, None)
            bg = np.dstack([bg, np.round(dom * 255).astype(np.uint8)])
        pic.background = bg
    else:
        dom, lnd = coverage(m, size, world if land else None)
        ocean, landc = _hex(st["ocean"]), _hex(st["land"])
        frac = np.zeros_like(dom) if lnd is None else np.where(dom > 0, lnd / np.maximum(dom, 1e-12), 0)
        rgb = ocean * (1 - frac[..., None]) + landc * frac[..., None]
        pic.background = np.dstack([np.round(rgb), np.round(dom * 255)]).astype(np.uint8)
    on_raster = raster is not None
    if graticule_step:
        pic.layers.append(Layer(project_lines(m, graticule(graticule_step), size=size, tol_px=tol_px),
                                stroke="#ffffff" if on_raster else st["graticule"], width=0.6,
                                opacity=0.55 if on_raster else 0.7, name="graticule"))
    if world is not None and borders and world.borders:
        pic.layers.append(Layer(project_lines(m, world.borders, size=size, tol_px=tol_px),
                                stroke="#f0e6c8" if on_raster else st["border"], width=0.5,
                                opacity=0.7 if on_raster else 1.0, name="borders"))
    if world is not None and coastlines and world.coastlines:
        pic.layers.append(Layer(project_lines(m, world.coastlines, size=size, tol_px=tol_px),
                                stroke="#ffffff" if on_raster else st["coast"], width=0.7 if on_raster else 0.8,
                                opacity=0.8 if on_raster else 1.0, name="coastlines"))
    if tissot:
        pic.layers.append(Layer(tissot_ellipses(m), stroke=st["tissot"], width=0.8, fill=st["tissot"],
                                fill_opacity=0.35, closed=True, name="tissot"))
    return pic
