"""Plain vectorised numpy implementations of the same formulas as the Rust core, for the
side-by-side benchmark (bench/bench.py). Written the way a numpy user would: whole-array
expressions and np.where, float64, no attempt at the core's precision fixes beyond what the
formulas themselves need (the squircle and elliptical inverses use the rationalised forms, as the
core does, so that both compute the same thing). bench.py checks each against sds and prints the
largest difference.

Conventions as docs/conventions.md (section 3): disc polar angle phi = lon - pi/2, (u, v) = r (sin lon, -cos lon);
quincuncial: project each hemisphere with lon + pi/4, rotate the square by -45 degrees, fold the
south. Conformal needs elliptic functions that numpy does not have: not implemented here.
"""

from __future__ import annotations

import numpy as np

SQ2 = np.sqrt(2.0)


# --- disc <-> square ------------------------------------------------------------------------

def stretch_fwd(u, v):
    m = np.maximum(np.abs(u), np.abs(v))
    with np.errstate(invalid="ignore", divide="ignore"):
        f = np.where(m == 0, 1.0, np.hypot(u, v) / m)
    return u * f, v * f


def stretch_inv(x, y):
    m = np.maximum(np.abs(x), np.abs(y))
    with np.errstate(invalid="ignore", divide="ignore"):
        f = np.where(m == 0, 1.0, m / np.hypot(x, y))
    return x * f, y * f


def shirley_fwd(u, v):
    r = np.hypot(u, v)
    au, av = np.abs(u), np.abs(v)
    c = 4.0 / np.pi
    with np.errstate(invalid="ignore", divide="ignore"):
        big_u = au >= av
        x = np.where(big_u, np.copysign(r, u), r * c * np.arctan(u / av))
        y = np.where(big_u, r * c * np.arctan(v / au), np.copysign(r, v))
    z = r == 0
    return np.where(z, u, x), np.where(z, v, y)


def shirley_inv(x, y):
    ax, ay = np.abs(x), np.abs(y)
    with np.errstate(invalid="ignore", divide="ignore"):
        big_x = ax >= ay
        t = np.where(big_x, y / ax, x / ay) * (np.pi / 4)
        s, c = np.sin(t), np.cos(t)
        u = np.where(big_x, x * c, ay * s)
        v = np.where(big_x, ax * s, y * c)
    z = (ax == 0) & (ay == 0)
    return np.where(z, x, u), np.where(z, y, v)


def squircle_fwd(u, v):
    h2 = u * u + v * v
    with np.errstate(invalid="ignore", divide="ignore"):
        q = 4 * (u * v) ** 2 / h2
        g = np.sqrt(2.0 / (1.0 + np.sqrt(np.maximum(1.0 - q, 0.0))))
    g = np.where(h2 == 0, 1.0, g)
    return u * g, v * g


def squircle_inv(x, y):
    t2 = x * x + y * y
    with np.errstate(invalid="ignore", divide="ignore"):
        f = np.sqrt(1.0 - (x * y) ** 2 / t2)
    f = np.where(t2 == 0, 1.0, f)
    return x * f, y * f


def elliptical_fwd(u, v):
    def coord(a, b):
        aa, ab = np.abs(a), np.abs(b)
        p = (SQ2 + aa) ** 2 - ab * ab
        m = np.maximum((SQ2 - aa - ab) * (SQ2 - aa + ab), 0.0)
        return 2 * SQ2 * a / (np.sqrt(p) + np.sqrt(m))

    return coord(u, v), coord(v, u)


def elliptical_inv(x, y):
    return x * np.sqrt(1.0 - 0.5 * y * y), y * np.sqrt(1.0 - 0.5 * x * x)


METHODS = {
    "stretch": (stretch_fwd, stretch_inv),
    "shirley": (shirley_fwd, shirley_inv),
    "squircle": (squircle_fwd, squircle_inv),
    "elliptical": (elliptical_fwd, elliptical_inv),
}


# --- hemisphere / sphere <-> disc ------------------------------------------------------------

def _hemi_radius(p, theta):
    if p == "lambert":
        return SQ2 * np.sin(theta / 2)
    if p == "stereographic":
        return np.tan(theta / 2)
    if p == "harmonic-mean":
        return (1 + SQ2) * np.tan(theta / 4)
    if p == "mixture":
        b = 0.4
        t = np.tan(theta / 2)
        return np.sqrt(1 + b) * t / np.sqrt(1 + b * t * t)
    if p == "equidistant":
        return theta * (2 / np.pi)
    raise KeyError(p)


def _hemi_colat(p, r):
    if p == "lambert":
        return 2 * np.arcsin(np.minimum(r / SQ2, 1.0))
    if p == "stereographic":
        return 2 * np.arctan(r)
    if p == "harmonic-mean":
        return 4 * np.arctan(r * (SQ2 - 1))
    if p == "mixture":
        b = 0.4
        return 2 * np.arctan(r / np.sqrt(1 + b * (1 - r * r)))
    if p == "equidistant":
        return r * (np.pi / 2)
    raise KeyError(p)


def _sphere_radius(p, theta):
    if p == "lambert":
        return np.sin(theta / 2)
    if p == "equidistant":
        return theta / np.pi
    if p == "harmonic-mean":
        return np.tan(theta / 4)
    raise KeyError(p)


def _sphere_colat(p, r):
    if p == "lambert":
        return 2 * np.arcsin(np.minimum(r, 1.0))
    if p == "equidistant":
        return r * np.pi
    if p == "harmonic-mean":
        return 4 * np.arctan(r)
    raise KeyError(p)


def _polar_to_disc(r, lon):
    return r * np.sin(lon), -r * np.cos(lon)


def _disc_to_polar(u, v):
    return np.hypot(u, v), np.arctan2(u, -v)


def hemisphere_fwd(p):
    def f(lon, lat):
        r = _hemi_radius(p, np.pi / 2 - lat)
        u, v = _polar_to_disc(r, lon)
        bad = lat < 0
        return np.where(bad, np.nan, u), np.where(bad, np.nan, v)

    return f


def hemisphere_inv(p):
    def f(u, v):
        r, lon = _disc_to_polar(u, v)
        return lon, np.pi / 2 - _hemi_colat(p, r)

    return f


def sphere_fwd(p):
    def f(lon, lat):
        return _polar_to_disc(_sphere_radius(p, np.pi / 2 - lat), lon)

    return f


def sphere_inv(p):
    def f(u, v):
        r, lon = _disc_to_polar(u, v)
        return lon, np.pi / 2 - _sphere_colat(p, r)

    return f


# --- quincuncial -------------------------------------------------------------------------------

def quincuncial_fwd(p, m):
    to_square = METHODS[m][0]

    def f(lon, lat):
        north = lat >= 0
        r = _hemi_radius(p, np.pi / 2 - np.abs(lat))
        u, v = _polar_to_disc(r, lon + np.pi / 4)
        sx, sy = to_square(u, v)
        x, y = (sx + sy) / 2, (sy - sx) / 2
        px, py = x >= 0, y >= 0
        fx = np.where(px, np.where(py, 1 - y, y + 1), np.where(py, y - 1, -1 - y))
        fy = np.where(px, np.where(py, 1 - x, x - 1), np.where(py, x + 1, -1 - x))
        return np.where(north, x, fx), np.where(north, y, fy)

    return f


def quincuncial_inv(p, m):
    to_disc = METHODS[m][1]

    def f(x, y):
        north = np.abs(x) + np.abs(y) <= 1
        px, py = x >= 0, y >= 0
        fx = np.where(px, np.where(py, 1 - y, y + 1), np.where(py, y - 1, -1 - y))
        fy = np.where(px, np.where(py, 1 - x, x - 1), np.where(py, x + 1, -1 - x))
        x, y = np.where(north, x, fx), np.where(north, y, fy)
        sx, sy = np.clip(x - y, -1, 1), np.clip(x + y, -1, 1)
        u, v = to_disc(sx, sy)
        r, lon = _disc_to_polar(u, v)
        lat = np.pi / 2 - _hemi_colat(p, r)
        lon = lon - np.pi / 4
        lon = np.where(lon <= -np.pi, lon + 2 * np.pi, lon)
        return lon, np.where(north, lat, -lat)

    return f


def implementation(spec: str):
    """(forward, inverse) numpy functions for a spec, or None where there is none here."""
    parts = spec.split("/")
    if "conformal" in parts:
        return None
    if parts[0] == "disc":
        return METHODS[parts[1]]
    if parts[0] == "hemisphere" and len(parts) == 2:
        return hemisphere_fwd(parts[1]), hemisphere_inv(parts[1])
    if parts[0] == "sphere" and len(parts) == 2:
        return sphere_fwd(parts[1]), sphere_inv(parts[1])
    if parts[0] == "quincuncial":
        return quincuncial_fwd(parts[1], parts[2]), quincuncial_inv(parts[1], parts[2])
    return None
