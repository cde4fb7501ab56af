"""Coefficients of the polynomials in fastmath.rs: least squares on Chebyshev nodes at 50 digits
(mpmath), then each coefficient rounded to f64. Prints the Rust constants and the fit's relative
error before rounding. Run: .venv/bin/python crates/sds/src/fit_fastmath.py

The three fits, each in z = y^2 over the reduced range of the kernel that uses it:
  SIN:  sin y = y + y^3 S(z),             |y| <= pi/4
  COS:  cos y = 1 - y^2/2 + y^4 C(z),     |y| <= pi/4
  ATAN: atan s = s + s^3 A(z),            |s| <= tan(pi/8)
"""
import mpmath as mp

mp.mp.dps = 50


def fit(g, zmax, deg, nodes=200):
    """Least-squares polynomial of degree deg in z on [0, zmax] for g(z), relative weights."""
    zs = [zmax * (1 - mp.cos(mp.pi * (k + 0.5) / nodes)) / 2 for k in range(nodes)]
    rows = [[z ** j / g(z) for j in range(deg + 1)] for z in zs]
    a = mp.matrix(rows)
    b = mp.matrix([1] * nodes)
    c = mp.lu_solve(a.T * a, a.T * b)
    coef = [c[j] for j in range(deg + 1)]
    err = max(abs(sum(coef[j] * z ** j for j in range(deg + 1)) / g(z) - 1) for z in zs)
    return coef, err


def g_sin(z):
    y = mp.sqrt(z)
    return (mp.sin(y) - y) / y ** 3 if z else mp.mpf(-1) / 6


def g_cos(z):
    y = mp.sqrt(z)
    return (mp.cos(y) - 1 + z / 2) / z ** 2 if z else mp.mpf(1) / 24


def g_atan(z):
    s = mp.sqrt(z)
    return (mp.atan(s) - s) / s ** 3 if z else mp.mpf(-1) / 3


for name, g, zmax, deg in [("SIN", g_sin, (mp.pi / 4) ** 2, 6), ("COS", g_cos, (mp.pi / 4) ** 2, 6),
                           ("ATAN", g_atan, mp.tan(mp.pi / 8) ** 2, 11)]:
    coef, err = fit(g, zmax, deg)
    print(f"// {name}: relative fit error {mp.nstr(err, 3)} (of the y^3 or y^4 term)")
    print(f"const {name}: [f64; {deg + 1}] = [")
    for c in coef:
        print(f"    {float(c)!r},")
    print("];")

# Cody and Waite's pi/2 in three parts: 33, 33 and 53 bits.
pio2 = mp.pi / 2
def round_bits(x, bits):
    e = mp.floor(mp.log(abs(x), 2)) + 1
    return mp.nint(x * 2 ** (bits - e)) / 2 ** (bits - e)
p1 = round_bits(pio2, 33)
p2 = round_bits(pio2 - p1, 33)
p3 = float(pio2 - p1 - p2)
print(f"const PIO2_A: f64 = {float(p1)!r};\nconst PIO2_B: f64 = {float(p2)!r};\nconst PIO2_C: f64 = {p3!r};")
print(f"const PIO2_HI: f64 = {float(pio2)!r};\nconst PIO2_LO: f64 = {float(pio2 - mp.mpf(float(pio2)))!r};")
print(f"const PIO4_HI: f64 = {float(pio2/2)!r};\nconst PIO4_LO: f64 = {float(pio2/2 - mp.mpf(float(pio2/2)))!r};")
print(f"const PI_HI: f64 = {float(mp.pi)!r};\nconst PI_LO: f64 = {float(mp.pi - mp.mpf(float(mp.pi)))!r};")
print(f"const TAN_PI_8: f64 = {float(mp.tan(mp.pi/8))!r};")
