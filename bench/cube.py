#!/usr/bin/env python3
"""Cube-map throughput (issue 12), side by side in one run: every cube method of the catalogue
(``sds.catalogue().cube_methods``) through the Rust slice kernels (crates/sds/benches/kernels.rs
``--cube``: ``forward_cube_f64`` / ``inverse_cube_f64``, one thread, a cache-resident block), and
PROJ's counterparts through pyproj where PROJ has one: ``+proj=gnom`` (one projection per face,
centred on the face centre, R = 1: each face's points through its own) and ``+proj=qsc`` (the
whole sphere through one projection, PROJ choosing the face).

Run by bench/bench.py (``make bench``) as its section "Cube maps"; alone,

    python bench/cube.py [--quick]

prints the section.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
N = 1 << 20
TITLE = "## Cube maps (issue 12)"
# PROJ's projection of the same formula, by cube method name: pairs of rows, not a list of our
# methods (a method the catalogue does not have is skipped).
PROJ = {"gnomonic": "gnom", "qsc": "qsc"}
# Issue 12's floors (Mpts/s, one thread, f64, both ways), by cube method name: the issue's
# classes (algebraic; with atan or tan; iterative forward), not a list of our methods.
FLOORS = {("gnomonic", "forward"): 100, ("gnomonic", "inverse"): 100, ("everitt", "forward"): 100,
          ("everitt", "inverse"): 100, ("algebraic", "forward"): 100, ("algebraic", "inverse"): 100,
          ("poly5", "forward"): 100, ("poly5", "inverse"): 100, ("smoothstep", "forward"): 100,
          ("smoothstep", "inverse"): 100, ("adjusted", "forward"): 40, ("adjusted", "inverse"): 40,
          ("tangent", "forward"): 40, ("tangent", "inverse"): 40, ("qsc", "forward"): 40,
          ("qsc", "inverse"): 40, ("outerra", "forward"): 20}
# Face centres as PROJ's (lat_0, lon_0), faces +X, -X, +Y, -Y, +Z, -Z (docs/conventions.md).
FACE_CENTRES = [(0, 0), (0, 180), (0, 90), (0, -90), (90, 0), (-90, 0)]


def _median(f, reps: int) -> float:
    f()
    ts = []
    for _ in range(reps):
        t0 = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts))


def cube_specs() -> list:
    import sds

    return [f"cube/{r.name}" for r in sds.catalogue().cube_methods]


def rust(quick: bool) -> list:
    args = ["cargo", "bench", "--quiet", "-p", "sphere-disc-square", "--bench", "kernels", "--",
            "--samples", "5" if quick else "9", "--min-ms", "20" if quick else "60", "--n", "16384", "--cube"]
    out = subprocess.run(args, cwd=ROOT, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"bench: the Rust cube benchmark failed:\n{out.stderr[-3000:]}")
    rows = [json.loads(line) for line in out.stdout.splitlines() if line.startswith("{")]
    return [r for r in rows if "dispatch" not in r and r["threads"] == 1]


def proj(quick: bool) -> dict:
    """PROJ's gnom (per face) and qsc (whole sphere) through pyproj, Mpts/s, forward and inverse."""
    import pyproj
    import sds

    reps = 3 if quick else 5
    have = {r.name for r in sds.catalogue().cube_methods}
    rng = np.random.default_rng(12)
    lon = np.pi * (2 * rng.random(N) - 1)
    lat = np.arcsin(2 * rng.random(N) - 1)
    res = {}
    if "gnomonic" in have:
        face, _, _ = sds.Mapping("cube/gnomonic").forward(lon, lat)
        ts = {"forward": 0.0, "inverse": 0.0}
        for f, (lat0, lon0) in enumerate(FACE_CENTRES):
            t = pyproj.Transformer.from_pipeline(f"+proj=gnom +lat_0={lat0} +lon_0={lon0} +R=1")
            lo, la = lon[face == f], lat[face == f]
            x, y = t.transform(lo, la, radians=True, errcheck=False)
            ts["forward"] += _median(lambda: t.transform(lo, la, radians=True, errcheck=False), reps)
            ts["inverse"] += _median(lambda: t.transform(x, y, radians=True, direction="INVERSE", errcheck=False), reps)
        for d, s in ts.items():
            res[("gnomonic", d)] = N / s / 1e6
    if "qsc" in have:
        t = pyproj.Transformer.from_pipeline("+proj=qsc +lat_0=0 +lon_0=0 +R=1")
        x, y = t.transform(lon, lat, radians=True, errcheck=False)
        res[("qsc", "forward")] = N / _median(lambda: t.transform(lon, lat, radians=True, errcheck=False), reps) / 1e6
        res[("qsc", "inverse")] = N / _median(lambda: t.transform(x, y, radians=True, direction="INVERSE", errcheck=False), reps) / 1e6
    return res


def load() -> str:
    try:
        return " ".join(Path("/proc/loadavg").read_text().split()[:3])
    except OSError:
        return "?"


def cpu() -> str:
    """The CPU line of bench/bench.py (cpu_line; imported here: bench.py imports this file)."""
    from bench import cpu_line

    return cpu_line()


def run(quick: bool) -> dict:
    d = {"date": time.strftime("%Y-%m-%d %H:%M"), "cpu": cpu(), "load_start": load()}
    d["rust"] = rust(quick)
    try:
        d["proj"] = proj(quick)
    except ImportError:
        d["proj"] = {}
    d["load_end"] = load()
    return d


def section(d: dict) -> list:
    import sds

    L = [TITLE, ""]
    w = L.append
    w(f"Written by bench/cube.py on {d['date']} (part of `make bench`). CPU: {d['cpu']}. Load average at the start "
      f"{d['load_start']}, at the end {d['load_end']}. Millions of points per second (Mpts/s), one thread, f64 unless "
      "said; Rust: a 16384-point block (cache resident), sphere points uniform on the sphere, map points uniform over "
      "the six faces, through the slices from and to (lon, lat) in radians (`forward_cube_f64`, `_f32`) and from and "
      "to unit vectors (`forward_cube_xyz_f64`, `inverse_cube_xyz_f64`: a cube map's natural input in graphics, no "
      "sine or cosine of lon and lat, no atan2 back); PROJ: pyproj's `Transformer.transform` on 2^20 points uniform "
      "on the sphere, (lon, lat) in radians as ours (`gnom`: each face's points through the projection centred on "
      "that face, the six calls' times added; `qsc`: one call). *Floor*: issue 12's, read on each of the two "
      "f64 columns.")
    w("")
    by = {(r["spec"], r["dir"], r["dtype"], r["n"]): r["mpts"] for r in d["rust"]}
    block = min((r["n"] for r in d["rust"]), default=0)
    fmt = lambda v: f"{v:.3g}" if v else "—"  # noqa: E731
    w("| mapping | dir | Rust 1T f64 (lon, lat) | Rust 1T f64 unit vectors | Rust 1T f32 (lon, lat) | PROJ (pyproj) "
      "| Rust (lon, lat) / PROJ | floor |")
    w("|---|---|---|---|---|---|---|---|")
    for r in sds.catalogue().cube_methods:
        spec = f"cube/{r.name}"
        for dr in ("forward", "inverse"):
            a64, v64, a32 = (by.get((spec, dr, t, block)) for t in ("f64", "xyz", "f32"))
            p = d["proj"].get((r.name, dr))
            pname = f"{p:.3g} (`{PROJ[r.name]}`)" if p else "—"
            ratio = f"{a64 / p:.1f}x" if p and a64 else "—"
            fl = FLOORS.get((r.name, dr))
            if fl is None:
                floor = "—"
            else:
                met = [name for name, v in (("(lon, lat)", a64), ("vectors", v64)) if v and v >= fl]
                floor = f"{fl}: " + (f"met ({' and '.join(met)})" if met else "not met")
            w(f"| {spec} | {dr[:3]} | {fmt(a64)} | {fmt(v64)} | {fmt(a32)} | {pname} | {ratio} | {floor} |")
    w("")
    return L


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer repeats")
    a = ap.parse_args()
    print("\n".join(section(run(a.quick))))


if __name__ == "__main__":
    os.chdir(ROOT)
    main()
