#!/usr/bin/env python3
"""`make bench`: every speed figure side by side, in one run, written to docs/BENCHMARKS.md.

Measured here, in this one process and one run:
- the Rust core (crates/sds/benches/kernels.rs, run through `cargo bench`): one thread on a
  cache-resident 2^14-point block and on 2^21 points, all threads on 2^21 points, f64 and f32;
- the Python API (sds.Mapping) on 2^21-point float64 arrays, outputs allocated as users do;
- a plain vectorised numpy implementation of the same formula (bench/numpy_ref.py);
- pyproj (laea, stere, aeqd with lat_0=90, R=1; peirce_q +shape=square), with its failures;
- the `squircle` package on images, against the same per-pixel transform through sds;
- small calls (one point), the parallel threshold sweep, out= against a numpy copy.
- the cube maps (bench/cube.py): every cube method of the catalogue, Rust one thread, beside
  PROJ's gnom and qsc through pyproj.
Quoted: the paper's published C++ code (g++ -O2, one thread), from issue 5. Also measured in
the same run when `--paper-bin PATH` names a timing binary built from that code (it is not
shipped here: see docs/BENCHMARKS.md for how one was built); it prints JSON lines
{"spec", "dir", "mpts"}, one thread, on the same kind of inputs.

Every figure is the median of several repeats (the minimum and maximum are in the JSON written
next to the report). Ratios compare figures of this same run.

    python bench/bench.py [--quick] [--out docs/BENCHMARKS.md] [--json target/bench/bench.json]
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import subprocess
import sys
import time
import timeit
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))

import encoding as bench_encoding  # noqa: E402  (bench/encoding.py: the unit-vector encodings)
import cube as bench_cube  # noqa: E402  (bench/cube.py: the cube maps)
import numpy_ref  # noqa: E402
import sds  # noqa: E402

N = 1 << 21

# The paper's published C++ code, compiled with g++ -O2, one thread, Mpts/s (forward, inverse):
# quoted from issue 5 (`--paper-bin` adds a measurement of that code in the same run). Forward is disc -> square for
# disc/..., sphere -> square for quincuncial/...
PAPER = {
    "disc/stretch": (47, 45),
    "disc/shirley": (28, 57),
    "disc/squircle": (140, 250),
    "disc/elliptical": (170, 340),
    "disc/conformal": (3.2, 3.4),
    "quincuncial/lambert/shirley": (15, 15),
    "quincuncial/stereographic/conformal": (2.4, 2.7),
    "quincuncial/harmonic-mean/elliptical": (27, 21),
    "quincuncial/mixture/squircle": (24, 18),
    "quincuncial/equidistant/elliptical": (24, 23),
}
# Issue 5's floor on Rust one thread against the paper's code.
PAPER_FLOOR = {s: (1.5 if s in ("disc/squircle", "disc/elliptical") else 2.0) for s in PAPER}

# pyproj counterparts (same formula up to the radius scale), and the floor on our Python API.
PYPROJ = {
    "sphere/lambert": ("+proj=laea +lat_0=90 +R=1", "laea", 10.0),
    "hemisphere/stereographic": ("+proj=stere +lat_0=90 +R=1", "stere", 10.0),
    "sphere/equidistant": ("+proj=aeqd +lat_0=90 +R=1", "aeqd", 10.0),
    "quincuncial/stereographic/conformal": ("+proj=peirce_q +shape=square +lat_0=90 +R=1", "peirce_q", 50.0),
}

SPECS = list(PAPER) + ["sphere/lambert", "hemisphere/stereographic", "sphere/equidistant"]


def median_time(f, repeats: int, min_s: float = 0.0) -> dict:
    """Median (and min, max) seconds per call of f() over `repeats` samples."""
    f()  # warm up
    t0 = time.perf_counter()
    f()
    once = max(time.perf_counter() - t0, 1e-9)
    reps = max(1, int(np.ceil(min_s / once)))
    v = []
    for _ in range(repeats):
        t = time.perf_counter()
        for _ in range(reps):
            f()
        v.append((time.perf_counter() - t) / reps)
    v.sort()
    return {"s_median": v[len(v) // 2], "s_min": v[0], "s_max": v[-1]}


def rng_points(domain: str, n: int, seed: int = 5):
    rng = np.random.default_rng(seed)
    if domain == "disc":
        r, t = np.sqrt(rng.random(n)), 2 * np.pi * rng.random(n)
        return r * np.cos(t), r * np.sin(t)
    if domain == "square":
        return 2 * rng.random(n) - 1, 2 * rng.random(n) - 1
    lon = np.pi * (2 * rng.random(n) - 1)
    if domain == "hemisphere":
        return lon, np.arcsin(rng.random(n))
    return lon, np.arcsin(2 * rng.random(n) - 1)


def machine() -> dict:
    info = {"python": platform.python_version(), "numpy": np.__version__}
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
        for line in out.splitlines():
            k, _, v = line.partition(":")
            if k.strip() in ("Model name", "Vendor ID", "CPU family", "Model", "Stepping", "CPU(s)", "Thread(s) per core",
                             "Core(s) per socket", "Hypervisor vendor"):
                info[k.strip()] = v.strip()
            if k.strip() == "Flags":
                flags = v.split()
                info["simd"] = " ".join(f for f in ("sse4_2", "avx2", "fma", "avx512f", "avx512dq") if f in flags)
    except OSError:
        pass
    info["cpu_kind"], info["cpu_kind_name"] = cpu_kind(info)
    try:
        import pyproj

        info["pyproj"] = f"{pyproj.__version__} (PROJ {pyproj.proj_version_str})"
    except ImportError:
        pass
    info["rustc"] = subprocess.run(["rustc", "--version"], capture_output=True, text=True).stdout.strip()
    return info


def cpu_line(m: dict = None) -> str:
    """The CPU in one line, for the benchmark files' headers: kind, model name, family/model, SIMD
    flags (from :func:`machine`)."""
    m = machine() if m is None else m
    return (f"{m.get('cpu_kind_name', '?')} ({m.get('Model name', platform.processor() or '?')}, family "
            f"{m.get('CPU family', '?')}, model {m.get('Model', '?')}; {m.get('simd', '')})")


def cpu_kind(info: dict) -> tuple[str, str]:
    """The kind of CPU, for its own section of the report: (a key, a name). AMD by family and model
    (the microarchitecture decides the speed of division, square root and 256/512-bit operations);
    Intel and others by vendor and whether AVX-512 is there."""
    vendor = info.get("Vendor ID", "")
    try:
        fam, model = int(info.get("CPU family", "-1")), int(info.get("Model", "-1"))
    except ValueError:
        fam, model = -1, -1
    simd = info.get("simd", "").split()
    wide = "avx512f" in simd
    if vendor == "AuthenticAMD":
        zen = {23: "1" if model < 0x30 else "2", 26: "5"}.get(fam)
        if fam == 25:
            zen = "4" if 0x10 <= model <= 0x1F or 0x60 <= model <= 0xAF else "3"
        if zen:
            return f"amd-zen{zen}", f"AMD Zen {zen}"
        return f"amd-family{fam}", f"AMD family {fam}"
    if vendor == "GenuineIntel":
        return ("intel-avx512", "Intel with AVX-512") if wide else ("intel-avx2", "Intel without AVX-512")
    return (vendor or "unknown").lower(), vendor or "an unknown CPU"


def _autogroup() -> bool:
    try:
        return Path("/proc/sys/kernel/sched_autogroup_enabled").read_text().strip() == "1"
    except OSError:
        return False


def load() -> str:
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


# --- Rust ----------------------------------------------------------------------------------------

def run_paper(path, quick: bool = False) -> dict:
    """The paper's own code, timed by an external binary (bench/paper/paper_bench.cpp, `make
    paper-bench`): {(spec, dir): Mpts/s}."""
    if not path:
        return {}
    out = subprocess.run([path, *(["--samples", "5", "--min-ms", "10"] if quick else [])], capture_output=True, text=True)
    if out.returncode != 0 and quick:  # a binary of another harness, without these options
        out = subprocess.run([path], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"bench: {path} failed:\n{out.stderr[-2000:]}")
    rows = [json.loads(line) for line in out.stdout.splitlines() if line.startswith("{")]
    return {(r["spec"], r["dir"]): r["mpts"] for r in rows}


def paper_agreement(path, specs, k: int = 256) -> dict:
    """Does each row call the paper's counterpart of our mapping? The largest difference between
    the paper's code and sds.Mapping on the harness's first k inputs (`--dump k`; longitudes mod
    2 pi; points where either is not finite are counted apart). {} where the binary cannot dump."""
    out = subprocess.run([path, "--dump", str(k), *specs], capture_output=True, text=True)
    if out.returncode != 0:
        return {}
    rows = {}
    for line in out.stdout.splitlines():
        if line.startswith("{"):
            r = json.loads(line.replace("nan", "NaN").replace("-NaN", "NaN"))
            rows.setdefault((r["spec"], r["dir"]), []).append(r)
    res = {}
    for (spec, d), pts in rows.items():
        m = sds.Mapping(spec)
        a, b = np.array([p["a"] for p in pts]), np.array([p["b"] for p in pts])
        x, y = np.array([p["x"] for p in pts]), np.array([p["y"] for p in pts])
        gx, gy = (m.forward if d == "forward" else m.inverse)(a, b)
        ok = np.isfinite(x) & np.isfinite(y) & np.isfinite(gx) & np.isfinite(gy)
        dx = np.abs(gx - x)
        if d == "inverse" and m.domain != "disc":
            dx = np.abs(np.angle(np.exp(1j * (gx - x))))  # longitudes: mod 2 pi
        res[(spec, d)] = {"max_diff": float(np.max(np.maximum(dx, np.abs(gy - y))[ok])) if ok.any() else None,
                          "not_finite": int(np.count_nonzero(~ok)), "n": len(pts)}
    return res


DISPATCH = {}  # the kernel paths of each run of the kernels benchmark, by its label


def run_rust(specs, quick: bool, extra=(), env=None, label="default") -> list[dict]:
    args = ["cargo", "bench", "--quiet", "-p", "sphere-disc-square", "--bench", "kernels", "--"]
    args += ["--samples", "5" if quick else "9", "--min-ms", "20" if quick else "60", *extra, *specs]
    out = subprocess.run(args, cwd=ROOT, capture_output=True, text=True, env=None if env is None else {**os.environ, **env})
    if out.returncode != 0:
        sys.exit(f"bench: the Rust benchmark failed:\n{out.stderr[-3000:]}")
    rows = [json.loads(line) for line in out.stdout.splitlines() if line.startswith("{")]
    for r in rows:
        if "dispatch" in r:
            DISPATCH[label] = r["dispatch"]
    return [r for r in rows if "dispatch" not in r]


def paths(d: dict | None) -> str:
    """The kernel paths one run of the kernels benchmark took, in words."""
    if not d:
        return "not recorded"
    if d["avx512"]:
        return "AVX2 + FMA copies and the AVX-512 kernels"
    if d["avx2_fma"]:
        why = "SDS_NO_AVX512=1" if d["sds_no_avx512"] and d["cpu_avx512f"] and d["cpu_avx512dq"] else "no AVX-512F/DQ on this CPU"
        return f"AVX2 + FMA copies (AVX-512 kernels off: {why})"
    return "baseline x86-64 loops only" + ("" if d["cpu_avx2"] and d["cpu_fma"] else " (no AVX2 + FMA on this CPU)")


# --- Python side ---------------------------------------------------------------------------------

def bench_python(specs, quick: bool) -> dict:
    reps = 5 if quick else 9
    res = {}
    for spec in specs:
        m = sds.Mapping(spec)
        impl = numpy_ref.implementation(spec)
        for d, dom in (("forward", m.domain), ("inverse", m.codomain)):
            a, b = rng_points(dom, N)
            f = m.forward if d == "forward" else m.inverse
            r = {"sds": median_time(lambda: f(a, b), reps)}
            x, y = f(a, b)
            r["sds_nan"] = int(np.count_nonzero(np.isnan(x) | np.isnan(y)))
            if impl is not None:
                g = impl[0 if d == "forward" else 1]
                with np.errstate(all="ignore"):
                    gx, gy = g(a, b)
                    r["numpy"] = median_time(lambda: g(a, b), max(3, reps // 2))
                dx = np.abs(gx - x)
                if dom in ("square", "disc") and m.domain != "disc" and d == "inverse":
                    dx = np.abs(np.angle(np.exp(1j * (gx - x))))  # longitudes: mod 2 pi
                r["numpy_max_diff"] = float(np.nanmax(np.maximum(dx, np.abs(gy - y))))
            res[(spec, d)] = r
    return res


def bench_pyproj(quick: bool) -> dict:
    import pyproj

    reps = 3 if quick else 5
    res = {}
    for spec, (pipe, name, _) in PYPROJ.items():
        t = pyproj.Transformer.from_pipeline(pipe)
        dom = "hemisphere" if spec.startswith("hemisphere") else "sphere"
        lon, lat = rng_points(dom, N, seed=7)
        fwd = lambda: t.transform(lon, lat, radians=True, errcheck=False)  # noqa: E731
        x, y = fwd()
        inv = lambda: t.transform(x, y, radians=True, direction="INVERSE", errcheck=False)  # noqa: E731
        lo, la = inv()
        bad_f = ~(np.isfinite(x) & np.isfinite(y))
        err = np.abs(np.angle(np.exp(1j * (lo - lon)))) * np.cos(lat) + np.abs(la - lat)
        bad_i = ~(np.isfinite(lo) & np.isfinite(la)) | (err > 1e-6)
        res[(spec, "forward")] = {"time": median_time(fwd, reps), "failures": int(np.count_nonzero(bad_f)), "name": name}
        res[(spec, "inverse")] = {"time": median_time(inv, reps), "failures": int(np.count_nonzero(bad_i)), "name": name}
    return res


def bench_small() -> dict:
    m = sds.Mapping("quincuncial/lambert/shirley")
    d = sds.Mapping("disc/elliptical")
    one_a, one_b = np.array([0.1]), np.array([0.2])
    out = (np.empty(1), np.empty(1))

    def per_call(stmt, glb):
        n = 20000
        return min(timeit.repeat(stmt, globals=glb, number=n, repeat=7)) / n

    g = {"m": m, "d": d, "a": one_a, "b": one_b, "out": out, "np": np}
    return {
        "m.forward(0.1, 0.2)": per_call("m.forward(0.1, 0.2)", g),
        "m.inverse(0.1, 0.2)": per_call("m.inverse(0.1, 0.2)", g),
        "d.forward(0.1, 0.2)  (disc/elliptical)": per_call("d.forward(0.1, 0.2)", g),
        "m.forward(a, b), 1-element arrays": per_call("m.forward(a, b)", g),
        "m.forward(a, b, out=out), 1-element": per_call("m.forward(a, b, out=out)", g),
        "reference: np.add(a, b), 1-element": per_call("np.add(a, b)", g),
        "reference: a Python function call, f(0.1, 0.2)": per_call("f(0.1, 0.2)", {"f": lambda p, q: (p, q)}),
    }


def bench_out_copy(quick: bool) -> dict:
    m = sds.Mapping("disc/elliptical")
    x, y = rng_points("square", N)
    oa, ob = np.empty(N), np.empty(N)
    reps = 7 if quick else 15
    kern = median_time(lambda: m.inverse(x, y, out=(oa, ob)), reps)
    copy = median_time(lambda: (np.copyto(oa, x), np.copyto(ob, y)), reps)
    return {"sds_out": kern, "numpy_copy": copy}


def bench_images(quick: bool) -> dict:
    """squircle.to_circle / to_square (pure Python, per pixel) against the same transform through
    sds: every output pixel mapped through the API at once, then a nearest-pixel gather."""
    try:
        import squircle
    except ImportError:
        return {"error": "the squircle package is not installed (pip install squircle)"}
    size = 128 if quick else 256
    rng = np.random.default_rng(1)
    img = rng.integers(0, 255, (size, size, 3), dtype=np.uint8)
    idx = np.arange(size) / size * 2 - 1
    gx, gy = np.meshgrid(idx, idx, indexing="ij")

    def ours(spec, to_square):
        m = sds.Mapping(spec)

        def run():
            # to_square: each output (square) pixel's disc point is square -> disc = inverse.
            u, v = (m.inverse if to_square else m.forward)(gx, gy)
            ok = np.isfinite(u) & np.isfinite(v)
            iu = np.clip(np.floor((np.where(ok, u, -1) + 1) / 2 * size), 0, size - 1).astype(np.intp)
            iv = np.clip(np.floor((np.where(ok, v, -1) + 1) / 2 * size), 0, size - 1).astype(np.intp)
            out = img[iu, iv]
            out[~ok] = 0
            return out

        return run

    res = {"size": size}
    for method, spec in (("fgs", "disc/squircle"), ("elliptical", "disc/elliptical"), ("stretch", "disc/stretch")):
        for name, to_sq in (("to_square", True), ("to_circle", False)):
            fn = getattr(squircle, name)
            theirs = lambda: fn(img, method=method)  # noqa: E731
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                ref = theirs()
                t_theirs = median_time(theirs, 3)
            mine = ours(spec, to_sq)
            got = mine()
            agree = float(np.mean(np.all(got == ref, axis=-1)))
            res[(method, name)] = {"squircle": t_theirs, "sds": median_time(mine, 7), "same_pixels": agree, "spec": spec}
    return res


# --- the report ------------------------------------------------------------------------------------

def mpts(n, t):
    return n / t / 1e6


def fmt(x, digits=3):
    if x is None:
        return "—"
    if x >= 100:
        return f"{x:.0f}"
    if x >= 10:
        return f"{x:.1f}"
    return f"{x:.{digits - 1}f}"


def ratio(a, b):
    return None if (a is None or b is None or b == 0) else a / b


def rx(r):
    return "—" if r is None else f"{r:.1f}x"


# Issue 3's field benchmark: every sphere -> square layout and method family, conformal apart.
FIELD_SPECS = [
    "quincuncial/lambert/shirley",
    "quincuncial/harmonic-mean/elliptical",
    "quincuncial/mixture/squircle",
    "quincuncial/equidistant/elliptical",
    "sphere/lambert/stretch",
    "quincuncial/stereographic/conformal",
    "sphere/lambert/conformal",
]
FIELD_GRID = 1024
FD_STEP = 1e-5


def fd_tissot(m, p, q, step=FD_STEP):
    """D_A and D_I by central differences (step 1e-5, as the paper's code and PROJ's proj_factors),
    through the same fast kernels: four forward calls, then the semi-axes from the Jacobian."""
    x1, y1 = m.forward(p + step, q)
    x0, y0 = m.forward(p - step, q)
    x3, y3 = m.forward(p, q + step)
    x2, y2 = m.forward(p, q - step)
    c = np.cos(q) * (2 * step)
    j11, j21, j12, j22 = (x1 - x0) / c, (y1 - y0) / c, (x3 - x2) / (2 * step), (y3 - y2) / (2 * step)
    h1, h2 = np.hypot(j11 + j22, j21 - j12) / 2, np.hypot(j11 - j22, j21 + j12) / 2
    a, b = h1 + h2, np.abs(h1 - h2)
    return a * b / m._m.area_ratio, a / b


def bench_field(quick: bool) -> dict:
    """Issue 3: D_A and D_I on a 1024 x 1024 grid of the map (inverse of the pixel centres, then the
    indicatrix there), exact (dual numbers, sds.tissot) against central differences, in one run."""
    reps = 3 if quick else 5
    res = {}
    for spec in FIELD_SPECS:
        m = sds.Mapping(spec)
        x, y = sds.analysis.map_grid(m, FIELD_GRID)

        def exact():
            p, q = m.inverse(x, y)
            t = sds.tissot(m, p, q)
            return t.D_A, t.D_I

        def fd():
            p, q = m.inverse(x, y)
            with np.errstate(all="ignore"):
                return fd_tissot(m, p, q)

        (da, di), (fa, fi) = exact(), fd()
        ok = np.isfinite(da) & np.isfinite(di) & np.isfinite(fa) & np.isfinite(fi)
        with np.errstate(all="ignore"):
            dev = float(np.max(np.maximum(np.abs(fa[ok] / da[ok] - 1), np.abs(fi[ok] / di[ok] - 1))))
        res[spec] = {"exact": median_time(exact, reps), "fd": median_time(fd, reps),
                     "analyze": median_time(lambda: sds.analyze(spec, grid=FIELD_GRID), max(2, reps - 2)),
                     "fd_max_rel_dev": dev}
    return res


def write_report(path: Path, data: dict):
    rust = data["rust"]
    byk = {(r["spec"], r["dir"], r["dtype"], r["threads"], r["n"]): r["mpts"] for r in rust}
    allt = max(r["threads"] for r in rust)
    block = min(r["n"] for r in rust)
    py, pp = data["python"], data["pyproj"]
    L = []
    w = L.append
    mc = data["machine"]
    w(f"Written by `make bench` (bench/bench.py) on {data['date']}{' (`--quick`: fewer repeats)' if data.get('quick') else ''}. "
      "Millions of points per second (Mpts/s), medians of")
    w("several repeats of one run; ratios compare figures of this same run, **all measured on this one CPU**, except the *paper (quoted)* column and the ratios to it (issue 5's figures, from the issue's machine). Regenerate with `make bench`.")
    w("")
    w(f"Machine: {mc.get('Model name', '?')} ({mc.get('Vendor ID', '?')}, family {mc.get('CPU family', '?')}, model "
      f"{mc.get('Model', '?')}, stepping {mc.get('Stepping', '?')}), {mc.get('CPU(s)', '?')} CPUs ({mc.get('Core(s) per socket', '?')} cores/socket, "
      f"{mc.get('Thread(s) per core', '?')} thread/core, hypervisor {mc.get('Hypervisor vendor', 'none')}), SIMD: {mc.get('simd', '?')}; "
      f"{mc.get('rustc', '')}; Python {mc['python']}, numpy {mc['numpy']}, pyproj {mc.get('pyproj', '—')}.")
    w("")
    disp = data.get("dispatch", {})
    w(f"Kernel paths (sds::batch::simd, decided at run time): the main run: {paths(disp.get('default'))}; "
      f"the baseline run (`--no-simd`): {paths(disp.get('baseline'))}"
      + (f"; the AVX2 run (`SDS_NO_AVX512=1`): {paths(disp.get('avx2'))}" if "avx2" in disp else "")
      + ". The AVX-512 kernels (batch/avx512.rs) are those of `disc/elliptical` (f64, both ways), the `disc/conformal` "
      "forward and the conformal quincuncial forward; every other vectorised loop is the AVX2 + FMA copy.")
    w("")
    w(f"Load average (1, 5, 15 min) at the start: {data['load_start']}, at the end: {data['load_end']}. "
      "**This machine is shared** (other builds and tests ran beside the benchmark), so figures can be "
      "lower than on an idle machine, thread scaling most of all." + (
          " The kernel's autogroup scheduling is on, so other sessions' processes take their full share of the "
          "cores even when they run under `nice`: a load above 2 here means the second core was not ours and the "
          "2T/1T ratios measure contention, not the kernels." if _autogroup() else ""))
    w("")
    w("## Main table")
    w("")
    w(f"Rust: the core's slice kernels. *1T* one thread on a {block}-point block (cache resident: the compute speed), "
      f"*1T big* and *{allt}T* on 2^21 points. *Py*: `sds.Mapping.forward/inverse` on 2^21 float64 points "
      "(outputs allocated). *paper (quoted)*: the paper's published C++ code, g++ -O2, one thread, **as quoted in "
      "issue 5**; *paper (here)*, where present, is that code measured in this run (`--paper-bin`, see below). "
      "*numpy*: the same formula in plain vectorised numpy "
      "(bench/numpy_ref.py). *pyproj*: the PROJ projection of the same formula (radius scale aside).")
    w("")
    pm = data.get("paper_measured", {})
    if pm:
        w("")
        w("*paper (here)*: the paper's code **measured in this run** on this machine (g++ -O2, one thread, a "
          f"{block}-point block as ours, the same inputs; `--paper-bin`, bench/paper/paper_bench.cpp), for every row "
          "the paper's code has.")
        w("")
    w(f"| mapping | dir | paper (quoted) |{' paper (here) | Rust vs paper (here) |' if pm else ''} Rust 1T f64 | vs paper | Rust 1T f32 | Rust 1T big f64 | Rust {allt}T f64 | Rust {allt}T f32 | {allt}T/1T | Py f64 | numpy | Py vs numpy | pyproj | Py vs pyproj |")
    w("|---|---|---|" + ("---|---|" if pm else "") + "---|---|---|---|---|---|---|---|---|---|---|---|")
    for spec in data["specs"]:
        for di, d in enumerate(("forward", "inverse")):
            paper = PAPER.get(spec, (None, None))[di]
            r1 = byk.get((spec, d, "f64", 1, block))
            r1f = byk.get((spec, d, "f32", 1, block))
            r1b = byk.get((spec, d, "f64", 1, N))
            ra = byk.get((spec, d, "f64", allt, N))
            raf = byk.get((spec, d, "f32", allt, N))
            p = py.get((spec, d), {})
            pys = mpts(N, p["sds"]["s_median"]) if "sds" in p else None
            npy = mpts(N, p["numpy"]["s_median"]) if "numpy" in p else None
            q = pp.get((spec, d))
            pj = mpts(N, q["time"]["s_median"]) if q else None
            pj_s = f"{fmt(pj)} ({q['name']}{', ' + str(q['failures']) + ' failed' if q['failures'] else ''})" if q else "—"
            here = pm.get((spec, d))
            here_s = f" {fmt(here)} | {rx(ratio(r1, here))} |" if pm else ""
            w(f"| {spec} | {d[:3]} | {fmt(paper)} |{here_s} {fmt(r1)} | {rx(ratio(r1, paper))} | {fmt(r1f)} | {fmt(r1b)} | {fmt(ra)} | {fmt(raf)} "
              f"| {rx(ratio(ra, r1b))} | {fmt(pys)} | {fmt(npy)} | {rx(ratio(pys, npy))} | {pj_s} | {rx(ratio(pys, pj))} |")
    w("")
    w("numpy agreement (largest |numpy - sds| over the 2^21 points, radians or plane units): " + ", ".join(
        f"{s} {d[:3]} {v['numpy_max_diff']:.1e}" for (s, d), v in py.items() if "numpy_max_diff" in v) + ".")
    w("")
    # floors
    w("## Floors of issue 5")
    w("")
    w("| floor | measured | met |")
    w("|---|---|---|")
    for spec in PAPER:
        for di, d in enumerate(("forward", "inverse")):
            r1 = byk.get((spec, d, "f64", 1, block))
            if r1 is None:
                continue  # a --specs run without this row
            need = PAPER_FLOOR[spec]
            r = ratio(r1, PAPER[spec][di])
            # the quote was measured on the machine: a floor is judged on it only where
            # no measurement of the paper's code on this CPU is in the run, and then said so
            here = pm.get((spec, d))
            quoted = "yes" if r and r >= need else "**no**"
            if not here:
                quoted += " (against the quote, measured on another machine; `PAPER_BIN` measures it here)"
            w(f"| Rust 1T {spec} {d} >= {need}x paper, quoted ({need * PAPER[spec][di]:.1f} Mpts/s) | {fmt(r1)} Mpts/s = {rx(r)} | {quoted} |")
            if here:
                rh = ratio(r1, here)
                w(f"| ... the same against the paper's code measured here ({fmt(here)} Mpts/s) | {rx(rh)} | {'yes' if rh and rh >= need else '**no**'} |")
    for spec, (_, name, need) in PYPROJ.items():
        for d in ("forward", "inverse"):
            if name == "peirce_q" and d == "forward":
                continue
            if (spec, d) not in py or (spec, d) not in pp:
                continue  # a --specs run without this row
            p = py[(spec, d)]
            q = pp[(spec, d)]
            r = ratio(mpts(N, p["sds"]["s_median"]), mpts(N, q["time"]["s_median"]))
            extra = ""
            ok = r is not None and r >= need
            if name == "peirce_q":
                extra = f"; failures: sds {p['sds_nan']}, peirce_q {q['failures']} of {N}"
                ok = ok and p["sds_nan"] == 0
            w(f"| Py {spec} {d} >= {need:.0f}x pyproj {name} | {rx(r)}{extra} | {'yes' if ok else '**no**'} |")
    p = py.get(("disc/shirley", "forward"))
    if p:
        r = ratio(p["numpy"]["s_median"], p["sds"]["s_median"])
        w(f"| Py disc/shirley forward >= 5x numpy | {rx(r)} | {'yes' if r and r >= 5 else '**no**'} |")
    oc = data["out_copy"]
    r = ratio(oc["numpy_copy"]["s_median"], oc["sds_out"]["s_median"])
    w(f"| Py disc/elliptical inverse into out= >= a numpy copy of the same arrays | sds {oc['sds_out']['s_median'] * 1e3:.2f} ms, "
      f"copy {oc['numpy_copy']['s_median'] * 1e3:.2f} ms = {rx(r)} | {'yes' if r and r >= 1 else '**no**'} |")
    sc = [ratio(byk.get((s, d, "f64", allt, N)), byk.get((s, d, "f64", 1, N))) for s in data["specs"] for d in ("forward", "inverse")]
    sc = [x for x in sc if x]
    heavy = [ratio(byk.get((s, d, "f64", allt, N)), byk.get((s, d, "f64", 1, N))) for s in data["specs"] for d in ("forward", "inverse")
             if (byk.get((s, d, "f64", 1, N)) or 1e9) < 60]
    heavy = [x for x in heavy if x]
    if sc:
        w(f"| {allt} threads >= 1.8x one thread on 2^21 points | median {np.median(sc):.2f}x over all rows "
          f"(min {min(sc):.2f}x, max {max(sc):.2f}x); compute-bound rows (< 60 Mpts/s on one thread): median "
          f"{np.median(heavy) if heavy else float('nan'):.2f}x | {'yes' if heavy and np.median(heavy) >= 1.8 else '**no**'} |")
    w("")
    # small calls
    w("## Small calls (Python, one point)")
    w("")
    w("| call | time per call |")
    w("|---|---|")
    for k, v in data["small"].items():
        w(f"| `{k}` | {v * 1e6:.2f} µs |")
    w("")
    # threshold
    if data.get("sweep"):
        w("## Parallel threshold")
        w("")
        w("Rust f64, Mpts/s by array size, one thread against all threads (`batch::PARALLEL_THRESHOLD` is where "
          "the second starts to win).")
        w("")
        sizes = sorted({r["n"] for r in data["sweep"]})
        keys = sorted({(r["spec"], r["dir"]) for r in data["sweep"]})
        w("| mapping | dir | threads | " + " | ".join(f"2^{int(np.log2(n))}" for n in sizes) + " |")
        w("|---|---|---|" + "---|" * len(sizes))
        sw = {(r["spec"], r["dir"], r["threads"], r["n"]): r["mpts"] for r in data["sweep"] if r["dtype"] == "f64"}
        for s, d in keys:
            for t in sorted({r["threads"] for r in data["sweep"]}):
                w(f"| {s} | {d[:3]} | {t} | " + " | ".join(fmt(sw.get((s, d, t, n))) for n in sizes) + " |")
        w("")
    # issue 3's field
    if "field" in data:
        fld = data["field"]
        w(f"## Distortion fields (issue 3): D_A and D_I on a {FIELD_GRID}x{FIELD_GRID} map grid")
        w("")
        w(f"Wall time on all cores ({data['machine'].get('CPU(s)', '?')} here) for the whole field: the grid's pixel centres "
          "through the inverse, then Tissot's indicatrix at each sphere point. *exact*: `sds.tissot` (dual numbers "
          f"through the mapping code). *central differences*: step {FD_STEP:g} as the paper's code and PROJ's "
          "`proj_factors`, four calls of our own (fast) forward kernel plus numpy for the semi-axes; *largest "
          "deviation*: of the central differences from the exact values (relative, D_A or D_I, over the finite "
          "pixels). *sds.analyze*: the field plus the area-weighted statistics. Floor: under 0.3 s, under 1 s "
          "with the conformal method.")
        w("")
        w("| mapping | exact (s) | central differences (s) | exact / differences | largest deviation of the differences | sds.analyze (s) | floor | met |")
        w("|---|---|---|---|---|---|---|---|")
        for spec, r in fld.items():
            te, tf = r["exact"]["s_median"], r["fd"]["s_median"]
            floor = 1.0 if "conformal" in spec else 0.3
            w(f"| {spec} | {te:.3f} | {tf:.3f} | {te / tf:.2f} | {r['fd_max_rel_dev']:.1e} | "
              f"{r['analyze']['s_median']:.3f} | < {floor} s | {'yes' if te < floor else '**no**'} |")
        w("")
    # images
    im = data["images"]
    w("## Images: the `squircle` package")
    w("")
    if "error" in im:
        w(im["error"])
    else:
        w(f"`squircle.to_square` / `to_circle` on a {im['size']}x{im['size']} RGB image (pure Python, per pixel, nearest "
          "pixel), against the same transform through sds (every pixel through the API at once, then a numpy "
          "nearest-pixel gather). *same pixels*: the share of output pixels that agree exactly (squircle's own "
          "formulas differ near the axes and the corners, see docs/mappings.md).")
        w("")
        w("| method | call | squircle (ms) | sds (ms) | speed-up | same pixels |")
        w("|---|---|---|---|---|---|")
        for k, v in im.items():
            if k == "size":
                continue
            w(f"| {k[0]} ({v['spec']}) | {k[1]} | {v['squircle']['s_median'] * 1e3:.1f} | {v['sds']['s_median'] * 1e3:.2f} "
              f"| {v['squircle']['s_median'] / v['sds']['s_median']:.0f}x | {v['same_pixels'] * 100:.2f} % |")
    w("")
    w("## Threads, dask workers and small calls")
    w("")
    w("- The kernels use rayon's global pool above `batch::PARALLEL_THRESHOLD` (2^15) points; smaller calls run "
      "on the calling thread (the sweep above places that threshold). `RAYON_NUM_THREADS=N` sets the pool size "
      "for the whole process.")
    w("- **dask**: `sds.Mapping.forward/inverse` take dask arrays and return lazy dask arrays, block by block. "
      "Each worker *process* has one rayon pool, shared by all its tasks (blocks of 2^15 points or more run on "
      "it): set `RAYON_NUM_THREADS` to the cores that worker should use, usually its dask thread count, e.g. "
      "`RAYON_NUM_THREADS=4 dask worker ... --nthreads 4`, or "
      "`LocalCluster(n_workers=W, threads_per_worker=T, env={\"RAYON_NUM_THREADS\": str(T)})` with W x T = the "
      "cores. Without it every worker's pool has one thread per core of the machine, and W workers oversubscribe "
      "it W-fold. Not 1 with several dask threads: their large blocks would queue on the one pool thread. Blocks "
      "of a few 10^5 points or more keep the per-block overhead (tens of microseconds) negligible.")
    w("- One point: Python scalars take a scalar fast path (`forward_scalar`, no arrays, no allocation); the Rust "
      "scalar API is `Mapping::forward(a, b) -> (f64, f64)` (generic over `Real`, no allocation).")
    w("")
    w("## What the kernels do, and what was tried")
    w("")
    w("- The mappings' one generic formula source runs on `real::Fast`, an f64 whose sin, cos, atan2, "
      "asin, hypot are inlined polynomials of our own (Cody-Waite reduction, coefficients fitted by "
      "crates/sds/src/fit_fastmath.py), within 1 to 3 ulp of the libm (unit-tested); before, libm calls "
      "(hypot alone a quarter) were most of the time. The scalar API keeps the libm; the two agree to a few ulp. "
      "The golden tests (1e-12 of mpmath) and the property tests run on the kernels.")
    w("- `disc/METHOD` loops are specialised per method (the method a constant inside the loop), so the small "
      "methods inline into straight-line code; the elliptical inverse vectorises.")
    w("- Branch-free main passes: `disc/shirley`, `disc/squircle`, `disc/elliptical`, `disc/conformal` both ways "
      "(batch/special.rs), the plain sphere/hemisphere <-> disc maps (batch/sphere.rs), and the quincuncial and "
      "`hemisphere/P/M` layouts composed of the two (batch/quincuncial.rs, batch/hemisphere_square.rs), all with "
      "the north pole at the centre; unit-vector input goes through a branch-free direction pass into them. They "
      "compute every point with selects instead of branches, so the loops vectorise, and flag the rare points "
      "(next to a corner, the rim, a pole, huge or non-finite input, a rounding that left the domain) for a second "
      "pass through the generic code; the unit tests hold each to the generic code within a few ulp over millions "
      "of points and the seams.")
    w("- Run-time CPU dispatch: those loops are compiled twice, for baseline x86-64 and for AVX2 + FMA, and the "
      "copy is chosen when the CPU has it (`is_x86_feature_detected!`, no dependency; "
      "`sds::batch::simd::set_enabled(false)` or the kernels benchmark's `--no-simd` turns it off). The copy does "
      "the same IEEE operations in wider registers (Rust never contracts `a * b + c` into an FMA by itself), so "
      "the results are the same to the bit, which a unit test checks. One wheel is then fast on both kinds of "
      "CPU. Where a loop does not vectorise (the generic code), the AVX2 copy gains nothing, which is why the "
      "earlier whole-crate `-C target-cpu=x86-64-v3` trial found no gain.")
    w("- `disc/elliptical` is bound by its square roots (two a point inverse, four forward), which cost the same "
      "per lane at every register width; on CPUs with AVX-512 (F and DQ) it runs hand-written kernels "
      "(crates/sds/src/batch/avx512.rs) whose square root is the 14-bit reciprocal estimate, two Newton steps and "
      "one fused correction: correctly rounded on every one of 2^24 tested arguments (a unit test), and the "
      "kernels give the baseline's bits (the dispatch test). So does the `disc/conformal` forward there: Carlson's "
      "R_F with complex arguments, eight lanes written out by hand, since its long chain of square roots and "
      "divisions does not vectorise by itself.")
    base = {(r["spec"], r["dir"], r["dtype"]): r["mpts"] for r in data.get("rust_baseline", [])
            if r["threads"] == 1 and r["n"] == block}
    mid = {(r["spec"], r["dir"], r["dtype"]): r["mpts"] for r in data.get("rust_avx2", [])
           if r["threads"] == 1 and r["n"] == block}
    if base:
        w("")
        w(f"The dispatch, one thread, a {block}-point block, Mpts/s (the runs are separate, minutes apart; "
          f"*SIMD*: what the main run took here, {paths(disp.get('default'))}"
          + ("; *AVX2*: the same with `SDS_NO_AVX512=1`, the path of a CPU with AVX2 and no AVX-512" if mid else "") + "):")
        w("")
        w("| mapping | dir | f64 baseline loops |" + (" f64 AVX2 |" if mid else "") + " f64 SIMD | gain | f32 baseline |"
          + (" f32 AVX2 |" if mid else "") + " f32 SIMD | gain |")
        w("|---|---|---|---|---|---|---|---|" + ("---|---|" if mid else ""))
        for spec in data["specs"]:
            for d in ("forward", "inverse"):
                b64, b32 = base.get((spec, d, "f64")), base.get((spec, d, "f32"))
                f64_, f32_ = byk.get((spec, d, "f64", 1, block)), byk.get((spec, d, "f32", 1, block))
                m64 = f" {fmt(mid.get((spec, d, 'f64')))} |" if mid else ""
                m32 = f" {fmt(mid.get((spec, d, 'f32')))} |" if mid else ""
                w(f"| {spec} | {d[:3]} | {fmt(b64)} |{m64} {fmt(f64_)} | {rx(ratio(f64_, b64))} | {fmt(b32)} |{m32} {fmt(f32_)} | {rx(ratio(f32_, b32))} |")
        w("")
    w("- f32 is computed in f64 and rounded once (correctly rounded to about 1 ulp of the f64 result); it is "
      "not faster than f64 here because the work is the same f64 arithmetic plus the conversions.")
    w("")
    if data.get("paper_measured"):
        w("## The paper's code, measured here")
        w("")
        w("The timing binary: our harness bench/paper/paper_bench.cpp compiled with the paper's published libproj "
          "(marlam/mappings-sphere-disc-square, a checkout the user supplies; not shipped here), `make paper-bench "
          "PAPER_SRC=checkout` (`g++ -O2`, one thread). It calls the disc <-> square functions of disk-square.hpp and, "
          "for the quincuncial and sphere maps, `Projection::Context::forward/inverse` (north pole at the centre, "
          "beta = 0.4 for the mixture), on the inputs of crates/sds/benches/kernels.rs (the same generator and seeds, "
          "a 16384-point block repeated until a sample lasts 30 ms, median of 9 samples). `make bench PAPER_SRC=checkout` "
          "builds and runs it; `make bench PAPER_BIN=path` runs a binary built before.")
        ag = data.get("paper_agreement", {})
        if ag:
            w("")
            w("That each row calls the paper's counterpart of our mapping: the largest difference between the paper's "
              "code and `sds.Mapping` on the harness's first 256 inputs (radians or plane units; longitudes mod 2 pi): "
              + ", ".join(f"{sp} {d[:3]} {v['max_diff']:.1e}" + (f" ({v['not_finite']} not finite)" if v['not_finite'] else "")
                          for (sp, d), v in ag.items() if v["max_diff"] is not None) + ". A difference far above rounding "
              "is a different formula, not a wrong call: the paper's published `disk_to_square_stretch` and "
              "`square_to_disk_stretch` multiply by sign(u) and sign(v) and by the ratio v/u (or u/v), which flips the "
              "sign of the smaller coordinate in the quadrants II and IV (the ray is not kept; ours keeps it, "
              "crates/sds/src/disc_square/stretch.rs); the work per point is the same.")
        w("")
    if "encoding" in data:
        L.extend(bench_encoding.section(data["encoding"]))
    if "cube" in data:
        L.extend(bench_cube.section(data["cube"]))
    w("## How it is measured")
    w("")
    w("- Inputs: uniform over the domain (area-uniform on disc, square and sphere), fixed seeds.")
    w("- Rust: crates/sds/benches/kernels.rs (`cargo bench -p sphere-disc-square --bench kernels -- SPEC...`), a plain harness: each "
      "sample repeats the call until it lasts tens of ms; JSON lines on stdout.")
    w("- Python: `time.perf_counter` medians; small calls: `timeit`, best of 7 x 20000.")
    w("- pyproj: `Transformer.from_pipeline(...).transform(..., radians=True, errcheck=False)`; failures: non-finite "
      "output, or an inverse more than 1e-6 rad from the point its own forward came from.")
    w("- Raw figures (min, median, max of every cell): the JSON written next to this run (`--json`).")
    heading = (f"## {mc['cpu_kind_name']}: {mc.get('Model name', '?')} (family {mc.get('CPU family', '?')}, model "
               f"{mc.get('Model', '?')}; {mc.get('simd', '?')}), measured {data['date'].split()[0]}")
    body = [("#" + line) if line.startswith("## ") else line for line in L]
    splice(path, mc["cpu_kind"], [heading, "", *body])


BEGIN, END = "<!-- bench:cpu {} begin -->", "<!-- bench:cpu {} end -->"
HEADER = """# Benchmarks

One section per kind of CPU measured, each written by `make bench` (bench/bench.py) on that CPU
and dated: the figures of a section, and the ratios and floors computed from them, were all
measured on that CPU in one run, and no claim in a section stands for another CPU. A run replaces
its own CPU kind's section and leaves the others as they were.
"""


def splice(path: Path, key: str, section: list[str]):
    """Write `section` as CPU kind `key`'s part of the report at `path`: in place of that kind's
    earlier section, or else at the end; a new file gets
    the header first."""
    text = path.read_text() if path.exists() else HEADER
    block = "\n".join([BEGIN.format(key), *section, END.format(key)])
    b, e = BEGIN.format(key), END.format(key)
    if b in text and e in text:
        i, j = text.index(b), text.index(e) + len(e)
        text = text[:i] + block + text[j:]
    else:
        text = text.rstrip("\n") + "\n\n" + block + "\n"
    path.write_text(text if text.endswith("\n") else text + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer repeats, smaller images")
    ap.add_argument("--out", default=str(ROOT / "docs" / "BENCHMARKS.md"))
    ap.add_argument("--json", default=str(ROOT / "target" / "bench" / "bench.json"))
    ap.add_argument("--specs", nargs="*", default=SPECS)
    ap.add_argument("--no-sweep", action="store_true")
    ap.add_argument("--paper-bin", default=os.environ.get("SDS_PAPER_BENCH", ""),
                    help="a timing binary built from the paper's published code (JSON lines spec, dir, mpts)")
    a = ap.parse_args()
    data = {"date": datetime.datetime.now().strftime("%Y-%m-%d %H:%M"), "machine": machine(), "load_start": load(),
            "specs": a.specs, "quick": a.quick}
    step = lambda s: print(f"bench: {s} (load {load()})", file=sys.stderr, flush=True)  # noqa: E731
    step("Rust kernels")
    data["rust"] = run_rust(a.specs, a.quick)
    step("Rust kernels, baseline loops only (--no-simd)")
    data["rust_baseline"] = run_rust(a.specs, True, ["--no-simd", "--n", "16384"], label="baseline")
    if DISPATCH.get("default", {}).get("avx512"):
        step("Rust kernels, AVX2 + FMA without the AVX-512 kernels (SDS_NO_AVX512=1)")
        data["rust_avx2"] = run_rust(a.specs, True, ["--n", "16384"], env={"SDS_NO_AVX512": "1"}, label="avx2")
    data["dispatch"] = dict(DISPATCH)
    if a.paper_bin:
        step("the paper's code")
        data["paper_measured"] = run_paper(a.paper_bin, a.quick)
        data["paper_agreement"] = paper_agreement(a.paper_bin, a.specs)
    if not a.no_sweep:
        step("Rust thread sweep")
        data["sweep"] = run_rust(["disc/elliptical", "quincuncial/lambert/shirley"], True, ["--threads-sweep"])
    step("Python API and numpy")
    data["python"] = bench_python(a.specs, a.quick)
    step("pyproj")
    data["pyproj"] = bench_pyproj(a.quick)
    step("small calls")
    data["small"] = bench_small()
    data["out_copy"] = bench_out_copy(a.quick)
    step("distortion fields")
    data["field"] = bench_field(a.quick)
    step("images")
    data["images"] = bench_images(a.quick)
    step("unit-vector encodings")
    data["encoding"] = bench_encoding.run(a.quick)
    step("cube maps")
    data["cube"] = bench_cube.run(a.quick)
    data["load_end"] = load()
    out = Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    write_report(out, data)
    js = Path(a.json)
    js.parent.mkdir(parents=True, exist_ok=True)

    def keyed(d):
        if isinstance(d, dict):
            return {("/".join(k) if isinstance(k, tuple) else k): keyed(v) for k, v in d.items()}
        if isinstance(d, list):
            return [keyed(x) for x in d]
        return d

    js.write_text(json.dumps(keyed(data), indent=1))
    print(out.read_text())
    print(f"bench: wrote the {data['machine']['cpu_kind_name']} section of {out}, and {js}", file=sys.stderr)


if __name__ == "__main__":
    main()
