#!/usr/bin/env python3
"""Golden values for crates/sds/src/elliptic.rs and crates/sds/src/disc_square/conformal.rs.

Everything here is computed with mpmath at 100 significant digits (and checked at 60); nothing comes from the Rust
code. Inputs are doubles (written with repr, read back exactly); the expected values are the
exact function values at those doubles, written with 21 significant digits (more than enough to
round to the nearest double).

Usage:
    python3 tests/golden/gen_elliptic.py > crates/sds/src/testdata/elliptic_golden.txt
    python3 tests/golden/gen_elliptic.py --constants   # the Rust constants of elliptic.rs

Record kinds (one a line: KIND LABEL numbers...):
    K      -            K(m = 1/2)
    sncndn LABEL u      sn cn dn                      (m = 1/2)
    F      LABEL phi    F(phi | 1/2)
    rf     LABEL xr xi yr yi zr zi   R_F re, R_F im   (mpmath elliprf)
    cn     LABEL zr zi  cn re, cn im                  (complex argument)
    cninv  LABEL wr wi  zr zi          the z in the square with corners 0, K-iK, 2K, K+iK with
                                       cn(z) = w (checked by mpmath's cn)
    s2d    LABEL x y    u v du/dx dv/dx   conformal square -> disc, the paper's formula
                                          (Lambers 2016, section 2.5) with mpmath's complex cn;
                                          (du/dx, dv/dx) is the complex derivative
    d2s    LABEL u v    x y dx/du dy/du   conformal disc -> square: the inverse of the above,
                                          checked against it and against the paper's acos formula

LABEL says where the point lies: rand, axis, diag, rim, edge, near (within 1e-3 of a singular
corner), corner, ...
"""

import os
import random
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)
import oracle  # noqa: E402  (the reference oracle: the paper's conformal formulas)
from mpmath import mp, mpf, mpc, ellipfun, ellipk, ellipf, elliprf, sqrt, exp, pi, acos, nstr

M = mpf(1) / 2
DIGITS = 21
LOW_DPS, HIGH_DPS = 60, 100
mp.dps = LOW_DPS
KF = float(ellipk(M))


class _Consts:
    """K and sqrt 2 at the current working precision."""

    def __getattr__(self, name):
        key = (name, mp.dps)
        if key not in _cache:
            _cache[key] = {"K": lambda: ellipk(M), "SQRT2": lambda: sqrt(2)}[name]()
        return _cache[key]


_cache = {}
C = _Consts()


def stable(f, *args):
    """f(*args) (a list of real numbers) at 60 and at 100 digits: the 100-digit values, after
    checking that the two agree to 45 digits. Values that vanish with the precision (below
    1e-80 at 100 digits and 1e25 times smaller than at 60: mpmath's rounding noise where the
    exact value is 0) are written as exact zeros."""
    with mp.workdps(LOW_DPS):
        lo = [mpf(v) for v in f(*args)]
    with mp.workdps(HIGH_DPS):
        hi = [mpf(v) for v in f(*args)]
        res = []
        for a, b in zip(lo, hi):
            noise = abs(b) < mpf(10) ** -80 and (abs(b) < mpf(10) ** -25 * abs(a) or a == 0)
            if b == 0 or noise:
                res.append(mpf(0))
                continue
            assert abs(a - b) <= mpf(10) ** -45 * abs(b), (f.__name__, args, a, b)
            res.append(b)
        return res


def fmt(x):
    """An expected value: 21 significant digits (exactly 0 as 0)."""
    x = mpf(x)
    if x == 0:
        return "0"
    return nstr(x, DIGITS, min_fixed=1, max_fixed=0)


def inp(x):
    """An input double, written so that it reads back exactly."""
    return repr(float(x))


def out(kind, label, inputs, values):
    print(kind, label, " ".join(inp(v) for v in inputs), " ".join(fmt(v) for v in values))


# ----------------------------------------------------------------------------------------------
# Constants for elliptic.rs


def constants():
    """Print the theta-series coefficients of sncndn_core and the other constants.

    With z = pi u / (2K) and q = e^-pi (the nome for m = 1/2), A&S 16.27 / DLMF 20.2:
      theta1(z) = 2 q^(1/4) sum (-1)^n q^(n(n+1)) sin((2n+1) z)
      theta2(z) = 2 q^(1/4) sum q^(n(n+1)) cos((2n+1) z)
      theta3(z) = 1 + 2 sum q^(n^2) cos(2nz),  theta4(z) = 1 + 2 sum (-1)^n q^(n^2) cos(2nz)
    and sn = (th3(0)/th2(0)) th1(z)/th4(z), cn = (th4(0)/th2(0)) th2(z)/th4(z),
    dn = (th4(0)/th3(0)) th3(z)/th4(z) (DLMF 22.2.4). With sigma = sin^2 z,
    sin((2n+1)z) = sin z * P_n(sigma), cos((2n+1)z) = cos z * Q_n(sigma), cos(2nz) = T_n(sigma)
    (Chebyshev), so each quotient is sin z, cos z or 1 times a ratio of polynomials in sigma.
    All four polynomials are divided by th4(0), so the denominator starts with an exact 1.
    """
    q = exp(-pi)

    def padd(a, b):
        n = max(len(a), len(b))
        a = a + [mpf(0)] * (n - len(a))
        b = b + [mpf(0)] * (n - len(b))
        return [x + y for x, y in zip(a, b)]

    sin_over_s = {1: [1], 3: [3, -4], 5: [5, -20, 16], 7: [7, -56, 112, -64]}
    cos_over_c = {1: [1], 3: [1, -4], 5: [1, -12, 16], 7: [1, -24, 80, -64]}
    cos2n = {1: [1, -2], 2: [1, -8, 8], 3: [1, -18, 48, -32]}
    s_poly, c_poly = [mpf(0)], [mpf(0)]
    for n in range(4):  # q^(n(n+1)): 1, q^2, q^6, q^12; q^20 < 1e-27 is dropped
        w = q ** (n * (n + 1))
        s_poly = padd(s_poly, [w * (-1) ** n * c for c in sin_over_s[2 * n + 1]])
        c_poly = padd(c_poly, [w * c for c in cos_over_c[2 * n + 1]])
    th3, th4 = [mpf(1)], [mpf(1)]
    for n in range(1, 4):  # q^(n^2): q, q^4, q^9; q^16 < 2e-22 is dropped
        th3 = padd(th3, [2 * q ** (n * n) * c for c in cos2n[n]])
        th4 = padd(th4, [2 * (-1) ** n * q ** (n * n) * c for c in cos2n[n]])
    th3_0, th4_0, c_0 = th3[0], th4[0], c_poly[0]
    polys = {
        "TH_SN": [c * th3_0 / (c_0 * th4_0) for c in s_poly],
        "TH_CN": [c / c_0 for c in c_poly],
        "TH_DN": [c / th3_0 for c in th3],
        "TH_DEN": [c / th4_0 for c in th4],
    }
    for name, p in polys.items():
        print(f"const {name}: [f64; 4] = [{', '.join(repr(float(c)) for c in p)}];")
    print(f"pub const K: f64 = {float(C.K)!r};")
    k_lo = float(C.K - mpf(KF))
    print(f"pub const K_LO: f64 = {k_lo!r};")
    print(f"const K_LO2: f64 = {float(C.K - mpf(KF) - mpf(k_lo))!r};")
    print(f"const PI_2K: f64 = {float(pi / (2 * C.K))!r};")
    print(f"const PI_LO: f64 = {float(pi - mpf(float(pi)))!r};")
    print(f"const TWO_OVER_K: f64 = {float(2 / C.K)!r};")


# ----------------------------------------------------------------------------------------------
# Reference functions (mpmath only)


def sncndn(u):
    return ellipfun("sn", u, m=M), ellipfun("cn", u, m=M), ellipfun("dn", u, m=M)


def cn_c(z):
    return ellipfun("cn", z, m=M)


def diamond_excess(z):
    """How far z lies outside the square with corners 0, K-iK, 2K, K+iK (<= 0: inside)."""
    return abs(z.real - C.K) + abs(z.imag) - C.K


def cn_inverse(w):
    """The z in the closed square 0, K-iK, 2K, K+iK with cn(z) = w, for |w| <= 1.

    Candidate from the incomplete integral: cn z = cos(am z), so z = F(arccos w | m) on the
    principal branch; the other branches differ by the symmetries of cn. The candidate is
    accepted only if cn(z) reproduces w and z lies in the square.
    """
    w = mpc(w)
    exact = {1: mpc(0), -1: mpc(2 * C.K), 1j: mpc(C.K, -C.K), -1j: mpc(C.K, C.K)}
    for k, z in exact.items():
        if w == k:  # the branch points: cn is quadratic there, Newton would crawl
            return z
    cands = []
    z0 = ellipf(acos(w), M)
    # mpmath's ellipf loses digits next to the branch points: polish by Newton's method
    # (cn' = -sn dn; the roots of cn(z) = w stay sqrt(|w - branch point|) apart, so it converges)
    for _ in range(8):
        z0 = z0 + (cn_c(z0) - w) / (ellipfun("sn", z0, m=M) * ellipfun("dn", z0, m=M))
    for z in (z0, -z0, 2 * C.K - z0, 2 * C.K + z0, z0.conjugate(), 2 * C.K - z0.conjugate()):
        cands.append(z)
    # points of the rim may lie outside the disc by a rounding, their images outside the
    # square by about as much: accept a candidate up to 1e-12 outside, the least outside first
    good = [z for z in cands if abs(cn_c(z) - w) < mpf(10) ** -40 and diamond_excess(z) < 1e-12]
    if not good:
        raise RuntimeError(f"no inverse found for w = {w}")
    return min(good, key=lambda z: max(diamond_excess(z), 0))


def paper_s2d(x, y):
    """Lambers 2016, section 2.5, square -> disc (the reference oracle's conformal_s2d, the
    paper's formula), and the complex derivative d(u+iv)/d(x+iy)."""
    x, y = mpf(x), mpf(y)
    u, v = oracle.conformal_s2d(x, y)
    # u + iv = e^{-i pi/4} cn(z), z = K(1 - x') - i K y' = K - K (1+i) zeta / 2: derivative
    # K sn(z) dn(z) / sqrt 2
    z = C.K * (1 - (x / 2 - y / 2)) - 1j * C.K * (x / 2 + y / 2)
    d = C.K * ellipfun("sn", z, m=M) * ellipfun("dn", z, m=M) / C.SQRT2
    return u, v, d


def paper_d2s_acos(u, v):
    """Lambers 2016, section 2.5, disc -> square by the acos formulation (the reference oracle's
    conformal_seed, in mpmath)."""
    return oracle.conformal_seed(mpf(u), mpf(v))


def d2s(u, v):
    """Disc -> square: the inverse of paper_s2d through the inverse of cn.

    u + iv = e^{-i pi/4} w, z = cn^-1(w) in the square 0, K-iK, 2K, K+iK; then
    x' = 1 - Re z / K, y' = -Im z / K, x = x' + y', y = y' - x'.
    Checked: the paper's forward formula maps the result back to (u, v); the complex derivative
    is 1 / (that of the forward map); it also equals (2/K) / sqrt(1 + (u + iv)^4), the
    Schwarz-Christoffel integrand.
    """
    u, v = mpf(u), mpf(v)
    omega = mpc(u, v)
    w = omega * (1 + 1j) / C.SQRT2
    z = cn_inverse(w)
    xp = 1 - z.real / C.K
    yp = -z.imag / C.K
    x, y = xp + yp, yp - xp
    bu, bv, d = paper_s2d(x, y)
    res = abs(mpc(bu - u, bv - v))
    assert res < mpf(10) ** -38, (u, v, res)
    dd = 1 / d
    sc = (2 / C.K) / sqrt(1 + omega ** 4)
    assert abs(dd - sc) < mpf(10) ** -30 * abs(sc), (u, v, dd, sc)
    return x, y, dd


# ----------------------------------------------------------------------------------------------
# Points


def corner_distance_square(x, y):
    return min(abs(mpc(x - a, y - b)) for a in (-1, 1) for b in (-1, 1))


def corner_distance_disc(u, v):
    s = 1 / C.SQRT2
    return min(abs(mpc(u - a, v - b)) for a in (-s, s) for b in (-s, s))


def main():
    rng = random.Random(20160501)
    print("# Golden values for elliptic.rs and disc_square/conformal.rs, from mpmath only.")
    print("# Generated by: python3 tests/golden/gen_elliptic.py > crates/sds/src/testdata/elliptic_golden.txt")
    import mpmath

    print(f"# mpmath {mpmath.__version__}, {HIGH_DPS} digits (checked against {LOW_DPS}); see the generator's docstring for the record kinds.")
    print("K -", fmt(C.K))

    # --- real sn, cn, dn
    us = [("zero", 0.0), ("tiny", 1e-300), ("tiny", 1e-20), ("tiny", 1e-8), ("small", 1e-3)]
    us += [("rand", rng.uniform(0, 2 * KF)) for _ in range(300)]
    us += [("neg", -rng.uniform(0, 2 * KF)) for _ in range(40)]
    us += [("far", rng.uniform(-30, 30)) for _ in range(60)]
    us += [("far", 1000.5), ("far", -12345.678)]
    for j, c in enumerate((0.5 * KF, KF, 1.5 * KF, 2 * KF, 3 * KF, 4 * KF, 5 * KF)):
        for d in (0.0, 1e-16, -1e-16, 1e-12, -1e-12, 1e-6, -1e-6, 1e-3, -1e-3):
            us.append((f"near{j}", c + d))
        us.append((f"near{j}", float(mpf(c) - 0)))
    # the doubles next to K and 2K themselves
    import math

    for c in (KF, 2 * KF):
        x = c
        for _ in range(3):
            x = math.nextafter(x, math.inf)
            us.append(("ulp", x))
        x = c
        for _ in range(3):
            x = math.nextafter(x, -math.inf)
            us.append(("ulp", x))
    for label, u in us:
        out("sncndn", label, [u], stable(lambda t: sncndn(mpf(t)), u))

    # --- F
    phis = [("zero", 0.0), ("tiny", 1e-300), ("tiny", 1e-10), ("half", float(pi / 2)), ("half", -float(pi / 2))]
    phis += [("rand", rng.uniform(0, float(pi / 2))) for _ in range(200)]
    phis += [("neg", -rng.uniform(0, float(pi / 2))) for _ in range(30)]
    phis += [("near", float(pi / 2) - 10.0 ** -k) for k in range(1, 16)]
    phis += [("far", rng.uniform(-20, 20)) for _ in range(40)]
    phis += [("far", float(pi) * k) for k in (1, 2, -3, 10)]
    for label, p in phis:
        out("F", label, [p], stable(lambda t: [ellipf(mpf(t), M)], p))

    # --- complex R_F over the argument triples the crate passes
    def rf_out(label, x, y, z):
        x, y, z = mpc(x), mpc(y), mpc(z)
        # inputs rounded to doubles first, so that the expected value is exact for them
        xs = [complex(float(t.real), float(t.imag)) for t in (x, y, z)]
        def f(xs):
            r = elliprf(*[mpc(t.real, t.imag) for t in xs])
            return [r.real, r.imag]

        nums = []
        for t in xs:
            nums += [t.real, t.imag]
        out("rf", label, nums, stable(f, xs))

    rf_out("k", 0, 0.5, 1)
    rf_out("corner", 2, 1, 0)
    for _ in range(100):
        # the conformal map's arguments: 1 - i omega^2, 1, 1 + i omega^2 with |omega| <= 1
        r, t = sqrt(mpf(rng.random())), rng.uniform(0, 2 * float(pi))
        om2 = (r * exp(1j * t)) ** 2
        rf_out("conformal", 1 - 1j * om2, 1, 1 + 1j * om2)
    for _ in range(40):
        r, t = sqrt(mpf(rng.random())), rng.uniform(-float(pi) / 4, float(pi) / 4)
        w = r * exp(1j * t)
        rf_out("cninv", w * w, (1 + w * w) / 2, 1)
    for _ in range(40):
        rf_out("real", rng.random(), rng.random(), rng.random())

    # --- complex cn over the square with corners 0, K-iK, 2K, K+iK
    zs = []
    for _ in range(300):
        p, q = rng.random(), rng.random()
        zs.append(("rand", KF * (p + q), KF * (q - p)))
    for a, b in ((0, 0), (KF, -KF), (2 * KF, 0), (KF, KF), (KF, 0), (KF / 2, KF / 2), (KF / 2, -KF / 2)):
        zs.append(("special", a, b))
    for k in (3, 6, 9, 12, 15):
        e = 10.0 ** -k
        zs += [("nearvertex", e, e / 2), ("nearvertex", KF - e, -KF + e), ("nearvertex", 2 * KF - e, 0.0)]
    def cn_parts(a, b):
        w = cn_c(mpc(a, b))
        return [w.real, w.imag]

    for label, a, b in zs:
        out("cn", label, [a, b], stable(cn_parts, a, b))

    # --- inverse cn over the closed unit disc
    ws = []
    for _ in range(300):
        r, t = math.sqrt(rng.random()), rng.uniform(-math.pi, math.pi)
        ws.append(("rand", r * math.cos(t), r * math.sin(t)))
    for t in [rng.uniform(-math.pi, math.pi) for _ in range(40)]:
        ws.append(("rim", math.cos(t), math.sin(t)))
    ws += [("special", 0.0, 0.0), ("special", 1.0, 0.0), ("special", -1.0, 0.0), ("special", 0.0, 1.0),
           ("special", 0.0, -1.0), ("axis", 0.5, 0.0), ("axis", 0.0, -0.5)]
    for k in (3, 6, 9, 12, 15):
        e = 10.0 ** -k
        ws += [("nearbranch", 1 - e, e / 3), ("nearbranch", -1 + e, -e / 3), ("nearbranch", e / 3, 1 - e),
               ("nearbranch", -e / 3, -1 + e)]
    for label, a, b in ws:
        if mpf(a) ** 2 + mpf(b) ** 2 > 1:
            continue
        def inv_parts(a, b):
            z = cn_inverse(mpc(a, b))
            return [z.real, z.imag]

        out("cninv", label, [a, b], stable(inv_parts, a, b))

    # --- conformal square -> disc
    pts = []
    for _ in range(400):
        pts.append(("rand", rng.uniform(-1, 1), rng.uniform(-1, 1)))
    for _ in range(30):
        t = rng.uniform(-1, 1)
        pts += [("axis", t, 0.0), ("axis", 0.0, t), ("diag", t, t), ("diag", t, -t)]
        pts += [("edge", 1.0, t), ("edge", t, -1.0)]
    pts += [("center", 0.0, 0.0), ("edgemid", 1.0, 0.0), ("edgemid", 0.0, 1.0), ("edgemid", -1.0, 0.0),
            ("edgemid", 0.0, -1.0)]
    pts += [("corner", a, b) for a in (-1.0, 1.0) for b in (-1.0, 1.0)]
    for k in range(3, 17):
        e = 10.0 ** -k
        for a, b in ((e, e), (e, 0.0), (0.0, e), (e, 3 * e), (rng.random() * e, rng.random() * e)):
            sx, sy = rng.choice((-1, 1)), rng.choice((-1, 1))
            pts.append(("near", sx * (1 - a), sy * (1 - b)))
    def s2d_parts(x, y):
        u, v, d = paper_s2d(x, y)
        return [u, v, d.real, d.imag]

    for label, x, y in pts:
        out("s2d", label, [x, y], stable(s2d_parts, x, y))

    # --- conformal disc -> square
    dpts = []
    for _ in range(400):
        r, t = math.sqrt(rng.random()), rng.uniform(-math.pi, math.pi)
        dpts.append(("rand", r * math.cos(t), r * math.sin(t)))
    for _ in range(30):
        t = rng.uniform(-1, 1)
        dpts += [("axis", t, 0.0), ("axis", 0.0, t), ("diag", t * 0.7, t * 0.7), ("diag", t * 0.7, -t * 0.7)]
        a = rng.uniform(-math.pi, math.pi)
        dpts.append(("rim", math.cos(a), math.sin(a)))
    dpts += [("center", 0.0, 0.0), ("rimmid", 1.0, 0.0), ("rimmid", 0.0, 1.0), ("rimmid", -1.0, 0.0),
             ("rimmid", 0.0, -1.0)]
    s = 1 / C.SQRT2
    for k in range(3, 17):
        e = mpf(10) ** -k
        for da, dr in ((e, 0), (0, e), (e, e), (-e, e), (e, e * e), (rng.random() * e, rng.random() * e)):
            # angle pi/4 + da, radius 1 - dr, around each of the four corners
            q = rng.randrange(4)
            ang = pi / 4 + q * pi / 2 + da
            u, v = float((1 - dr) * mp.cos(ang)), float((1 - dr) * mp.sin(ang))
            dpts.append(("near", u, v))
    # the doubles closest to the corner (1/sqrt2, 1/sqrt2) that lie in the closed disc
    c = float(s)
    for a in range(-3, 1):
        for b in range(-3, 1):
            u = c
            for _ in range(-a):
                u = math.nextafter(u, 0)
            v = c
            for _ in range(-b):
                v = math.nextafter(v, 0)
            dpts.append(("near", u, v))
    for label, u, v in dpts:
        if mpf(u) ** 2 + mpf(v) ** 2 > 1:
            if corner_distance_disc(u, v) < mpf("1e-3"):
                continue  # outside the disc next to a branch point: no continuous value
            # outside by a rounding of cos/sin: the map continues analytically there
        def d2s_parts(u, v):
            x, y, d = d2s(u, v)
            return [x, y, d.real, d.imag]

        x, y, dre, dim = stable(d2s_parts, u, v)
        if corner_distance_disc(u, v) > mpf("1e-6") and abs(u) > 1e-30 and abs(v) > 1e-30 and abs(u) != abs(v):
            # the paper's own formula agrees (it is only ill-conditioned, not wrong)
            px, py = paper_d2s_acos(u, v)
            assert abs(px - x) + abs(py - y) < mpf(10) ** -20, (u, v, px, py, x, y)
        if mpf(u) ** 2 + mpf(v) ** 2 <= 1 and corner_distance_disc(u, v) > mpf("1e-9"):
            # and the oracle's Newton inverse (another route to the same root)
            ox, oy = oracle.conformal_d2s(mpf(u), mpf(v))
            assert abs(ox - x) + abs(oy - y) < mpf(10) ** -40, (u, v, ox, oy, x, y)
        out("d2s", label, [u, v], [x, y, dre, dim])


if __name__ == "__main__":
    if sys.argv[1:] == ["--constants"]:
        constants()
    else:
        main()
