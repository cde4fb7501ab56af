//! Elementary functions, inlined and call-free, so that a loop over a mapping is one straight
//! piece of code instead of a chain of libm calls (the libm calls were most of the time of every
//! sphere mapping: hypot alone a quarter, then sincos, atan2, atan). The ground floor of the
//! crate: it uses nothing of it.
//!
//! Our own construction from textbook methods; the coefficients are fitted here
//! (`fit_fastmath.py` beside this file: least squares at 50 digits on Chebyshev nodes):
//! - **hypot**: scaled by a power of two only outside [2^-500, 2^500], then sqrt(a^2 + b^2)
//!   (no overflow or underflow for any finite input; within 1 ulp);
//! - **sin, cos**: Cody and Waite's additive reduction by pi/2 in three parts (33 + 33 + 53
//!   bits, so n * part is exact for |n| < 2^20), the reduction's rounding error carried as a
//!   tail y1; then y + y^3 S(y^2) and 1 - y^2/2 + y^4 C(y^2) on |y| <= pi/4, the 1 - y^2/2 step
//!   with its rounding error added back. Beyond |x| = [`REDUCE_LIMIT`] the platform libm;
//! - **atan2** (and atan = atan2(x, 1)): the ratio min/max of |x|, |y| in [0, 1], reduced to
//!   |s| <= tan(pi/8) by atan t = pi/4 + atan((t - 1)/(t + 1)), then s + s^3 A(s^2); the octant
//!   by pi/2 - a and pi - a with pi/2 and pi in two parts;
//! - **asin, acos, tan**: from those, asin x = atan2(x, sqrt((1 - x)(1 + x))), and so on.
//!
//! Accuracy against the platform libm (glibc, correctly rounded in nearly all cases), asserted by
//! the unit tests below over the arguments the mappings use: sin, cos, hypot within 1 ulp; atan,
//! atan2 within 2 ulp; asin, acos, tan within 3 ulp (a quotient's rounding on top of atan's). Special values follow IEEE 754 (signed
//! zeros, NaN in NaN out); infinite arguments go to the libm.
//!
//! Users: [`crate::real::Fast`], an `f64` whose [`crate::Real`] methods are these, so the same
//! generic mapping code runs through it (one formula source per mapping). The plain `f64` impl
//! keeps the platform libm: the scalar API (`Mapping::forward::<f64>`) uses that; the slice
//! kernels use `Fast`. They agree to a few ulp (about 1e-15 relative), far inside every documented
//! tolerance. [`crate::Dual2`] (the analysis's exact Jacobians) evaluates its values and
//! derivatives with these too: the Tissot field's time was a third libm calls, and its tolerance
//! (1e-11 of 40-digit truth) is four orders above their few ulp. The elliptic functions call
//! [`sin_cos_pio4`]. The kernels' branch-free variants of these functions (the same operations
//! as selects, without the libm fallback) are built from the pieces marked `pub(crate)` here.


// Constants from fit_fastmath.py.
const PIO2_A: f64 = 1.5707963267341256; // pi/2 to 33 bits
const PIO2_B: f64 = 6.077100506303966e-11; // the next 33 bits
const PIO2_C: f64 = 2.0222662487959506e-21; // the rest, to 53 bits
pub(crate) const PIO2_HI: f64 = 1.5707963267948966;
pub(crate) const PIO2_LO: f64 = 6.123233995736766e-17;
pub(crate) const PIO4_HI: f64 = 0.7853981633974483;
pub(crate) const PIO4_LO: f64 = 3.061616997868383e-17;
pub(crate) const PI_HI: f64 = 3.141592653589793;
pub(crate) const PI_LO: f64 = 1.2246467991473532e-16;
pub(crate) const TAN_PI_8: f64 = 0.41421356237309503;
const TWO_OVER_PI: f64 = 0.6366197723675814;

/// sin y = y + y^3 SIN(y^2) on |y| <= pi/4 (fit error 7e-20 relative).
const SIN: [f64; 7] = [
    -0.16666666666666666,
    0.008333333333333331,
    -0.00019841269841265027,
    2.7557319219312613e-06,
    -2.5052106224154404e-08,
    1.6058530424872803e-10,
    -7.586632631912777e-13,
];
/// cos y = 1 - y^2/2 + y^4 COS(y^2) on |y| <= pi/4 (fit error 2e-20 relative).
const COS: [f64; 7] = [
    0.041666666666666664,
    -0.0013888888888888887,
    2.4801587301584632e-05,
    -2.755731922139311e-07,
    2.0876755788044938e-09,
    -1.1470460450438793e-11,
    4.745848289083854e-14,
];
/// atan s = s + s^3 ATAN(s^2) on |s| <= tan(pi/8) (fit error 4e-18 relative, of the s^3 term).
pub(crate) const ATAN: [f64; 12] = [
    -0.3333333333333333,
    0.19999999999999804,
    -0.14285714285659412,
    0.11111111105117975,
    -0.09090908751763316,
    0.07692296327996745,
    -0.06666424091547113,
    0.058789203820967806,
    -0.05230394206727706,
    0.04551333133935233,
    -0.03456419588045029,
    0.01627902648057774,
];

/// The polynomial with coefficients `c` (lowest first) at z, by Estrin's scheme: pairs
/// c[2i] + c[2i+1] z, then pairs of those with z^2, with z^4, ... (the same operation count as
/// Horner's rule, but a dependency chain of about 2 log2 N operations instead of 2 N, so a loop
/// over many points overlaps them; D. Knuth, TAOCP vol. 2, 4.6.4). The polynomials here enter
/// as s + s z p(z) with |z p(z)| < 0.2, so p's rounding moves the result by well under an ulp
/// either way.
#[inline(always)]
pub(crate) fn polynomial<const N: usize>(c: &[f64; N], z: f64) -> f64 {
    estrin::<N, false>(c, z)
}

/// Estrin's scheme ([`polynomial`]), each pair's c[2i] + c[2i+1] x as a fused multiply-add
/// where `FMA` (one rounding; a libm call on a CPU without FMA), else a product and a sum.
#[inline(always)]
pub(crate) fn estrin<const N: usize, const FMA: bool>(c: &[f64; N], z: f64) -> f64 {
    let mut buf = *c;
    let (mut m, mut x) = (N, z);
    while m > 1 {
        let half = m.div_ceil(2);
        let mut i = 0;
        while i < half {
            buf[i] = match (2 * i + 1 < m, FMA) {
                (true, true) => buf[2 * i + 1].mul_add(x, buf[2 * i]),
                (true, false) => buf[2 * i] + buf[2 * i + 1] * x,
                (false, _) => buf[2 * i],
            };
            i += 1;
        }
        m = half;
        x = x * x;
    }
    buf[0]
}

// --- hypot ------------------------------------------------------------------------------------

pub(crate) const BIG: f64 = 3.273390607896142e150; // 2^500
pub(crate) const SMALL: f64 = 3.054936363499605e-151; // 2^-500
pub(crate) const DOWN: f64 = 2.409919865102884e-181; // 2^-600
pub(crate) const UP: f64 = 4.149515568880993e180; // 2^600

/// sqrt(x^2 + y^2) within 1 ulp, without overflow or underflow; inf if either is infinite.
#[inline(always)]
pub fn hypot(x: f64, y: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let m = ax.max(ay);
    // Powers of two scale exactly, and multiplying back by the inverse power is the same single
    // rounding as dividing (no division in the loop); the common case multiplies by 1.
    let (s, back) = if m > BIG { (DOWN, UP) } else if m < SMALL { (UP, DOWN) } else { (1.0, 1.0) };
    let (a, b) = (ax * s, ay * s);
    let h = (a * a + b * b).sqrt() * back;
    if ax == f64::INFINITY || ay == f64::INFINITY {
        f64::INFINITY
    } else {
        h
    }
}

// --- sin, cos, tan ----------------------------------------------------------------------------

/// Above this |x| the reduction's n * PIO2_A could be inexact: the libm takes over.
pub const REDUCE_LIMIT: f64 = 1.0e5;
/// 1.5 * 2^52: adding it rounds a double of magnitude below 2^51 to an integer.
const ROUND_MAGIC: f64 = 6755399441055744.0;

/// x = n pi/2 + y0 + y1 with |y0| <= pi/4 (about), y1 the rounding error of y0; n mod 4.
#[inline(always)]
pub(crate) fn reduce_pio2(x: f64) -> (u64, f64, f64) {
    let t = x * TWO_OVER_PI + ROUND_MAGIC;
    let quadrant = t.to_bits() & 3; // the integer's low bits (two's complement mod 4)
    let n = t - ROUND_MAGIC;
    // n * PIO2_A and n * PIO2_B are exact (33-bit parts, |n| < 2^20); the first difference is
    // exact (the two are within a factor two), the second rounds once.
    let r = (x - n * PIO2_A) - n * PIO2_B;
    let c = n * PIO2_C;
    let y0 = r - c;
    let y1 = (r - y0) - c;
    (quadrant, y0, y1)
}

/// sin(y0 + y1) for |y0| <= pi/4, y1 tiny.
#[inline(always)]
pub(crate) fn sin_kernel(y0: f64, y1: f64) -> f64 {
    let z = y0 * y0;
    // sin(y0 + y1) = sin y0 + y1 cos y0 + O(y1^2), cos y0 = 1 - z/2 + ...
    y0 + (y0 * z * polynomial(&SIN, z) + y1 * (1.0 - 0.5 * z))
}

/// cos(y0 + y1) for |y0| <= pi/4, y1 tiny.
#[inline(always)]
pub(crate) fn cos_kernel(y0: f64, y1: f64) -> f64 {
    let z = y0 * y0;
    let half = 0.5 * z;
    let w = 1.0 - half;
    // (1 - w) - half is the rounding error of w, exact since half <= 0.31.
    w + (((1.0 - w) - half) + (z * z * polynomial(&COS, z) - y0 * y1))
}

/// (sin x, cos x).
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if !(x.abs() < REDUCE_LIMIT) {
        return libm_sin_cos(x);
    }
    let (q, y0, y1) = reduce_pio2(x);
    let (s, c) = (sin_kernel(y0, y1), cos_kernel(y0, y1));
    let s = if x == 0.0 { x } else { s }; // sin(-0) = -0, which the tail's +0 would lose
    // x = n pi/2 + y: sin x = sin y, cos y, -sin y, -cos y for n = 0, 1, 2, 3 (mod 4).
    let (s1, c1) = if q & 1 == 0 { (s, c) } else { (c, -s) };
    if q & 2 == 0 {
        (s1, c1)
    } else {
        (-s1, -c1)
    }
}

/// (sin y, cos y) for |y| <= pi/4 (a little beyond is fine): the kernels of [`sin_cos`] without
/// the argument reduction, for callers that know the range (the Shirley-Chiu inverse's angle
/// (pi/4) t, |t| <= 1). Equal to `sin_cos(y)` there, to the bit (n = 0, tail 0), signed zero
/// included.
#[inline(always)]
pub fn sin_cos_pio4(y: f64) -> (f64, f64) {
    let z = y * y;
    let half = 0.5 * z;
    let w = 1.0 - half;
    let s = y + y * z * polynomial(&SIN, z);
    let s = if y == 0.0 { y } else { s }; // sin(-0) = -0 (y z SIN(z) is +0 there)
    (s, w + (((1.0 - w) - half) + z * z * polynomial(&COS, z)))
}

#[cold]
#[inline(never)]
fn libm_sin_cos(x: f64) -> (f64, f64) {
    x.sin_cos()
}

// --- atan2, atan, asin, acos --------------------------------------------------------------------

/// atan t for t in [0, 1].
#[inline(always)]
fn atan_unit(t: f64) -> f64 {
    let upper = t > TAN_PI_8;
    // t - 1 is exact for t >= 1/2 and rounds once below; the quotient is within [-tan(pi/8), 0].
    let folded = (t - 1.0) / (t + 1.0); // computed either way: a select, not a mispredicted branch
    let s = if upper { folded } else { t };
    let z = s * s;
    let a = s + s * z * polynomial(&ATAN, z);
    if upper {
        PIO4_HI + (a + PIO4_LO)
    } else {
        a
    }
}

/// The angle of the point (x, y), as `f64::atan2(y, x)`.
#[inline(always)]
pub fn atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    if ax == f64::INFINITY || ay == f64::INFINITY {
        return libm_atan2(y, x);
    }
    let steep = ay > ax;
    let (num, den) = if steep { (ax, ay) } else { (ay, ax) };
    // 0/0 at the origin: the angle of (+-0, +-0) is 0 or pi by the signs, as the libm's.
    let q = num / den;
    let t = if den == 0.0 { 0.0 } else { q };
    let a = atan_unit(t);
    // The four cases, each with its constant in two parts: a, pi/2 - a, pi/2 + a, pi - a.
    let west = x.is_sign_negative();
    let a = match (steep, west) {
        (false, false) => a,
        (true, false) => PIO2_HI + (PIO2_LO - a),
        (true, true) => PIO2_HI + (PIO2_LO + a),
        (false, true) => PI_HI + (PI_LO - a),
    };
    // NaN anywhere: t (or den) is NaN and so is a.
    a.copysign(y)
}

#[cold]
#[inline(never)]
fn libm_atan2(y: f64, x: f64) -> f64 {
    y.atan2(x)
}

/// atan x.
#[inline(always)]
pub fn atan(x: f64) -> f64 {
    atan2(x, 1.0)
}

/// asin x for |x| <= 1 (NaN beyond).
#[inline(always)]
pub fn asin(x: f64) -> f64 {
    // (1 - x)(1 + x) keeps its relative precision next to |x| = 1, where 1 - x^2 would not.
    let c = ((1.0 - x) * (1.0 + x)).sqrt();
    if x.abs() > 1.0 {
        f64::NAN
    } else {
        atan2(x, c)
    }
}

/// acos x for |x| <= 1 (NaN beyond).
#[inline(always)]
pub fn acos(x: f64) -> f64 {
    let s = ((1.0 - x) * (1.0 + x)).sqrt();
    if x.abs() > 1.0 {
        f64::NAN
    } else {
        atan2(s, x)
    }
}

/// tan x.
#[inline(always)]
pub fn tan(x: f64) -> f64 {
    let (s, c) = sin_cos(x);
    s / c
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// The distance from `got` to `want` in units of the last place of `want`.
    pub(crate) fn ulps(got: f64, want: f64) -> f64 {
        if got == want || (got.is_nan() && want.is_nan()) {
            return 0.0;
        }
        let ulp = if want == 0.0 { f64::from_bits(1) } else { (f64::from_bits(want.abs().to_bits() + 1)) - want.abs() };
        (got - want).abs() / ulp
    }

    pub(crate) struct Lcg(pub(crate) u64);
    impl Lcg {
        pub(crate) fn unit(&mut self) -> f64 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Random arguments in [-r, r], plus a logarithmic sweep of tiny and special ones.
    pub(crate) fn args(r: f64, n: usize) -> Vec<f64> {
        let mut g = Lcg(12345);
        let mut v: Vec<f64> = (0..n).map(|_| r * (2.0 * g.unit() - 1.0)).collect();
        for e in -330..=0 {
            let x = 10f64.powi(e) * r;
            v.extend([x, -x, x * 0.7]);
        }
        v.extend([0.0, -0.0, r, -r, core::f64::consts::FRAC_PI_4, core::f64::consts::FRAC_PI_2]);
        v
    }

    fn worst(f: impl Fn(f64) -> f64, g: impl Fn(f64) -> f64, xs: &[f64]) -> (f64, f64) {
        xs.iter().map(|&x| (ulps(f(x), g(x)), x)).fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a })
    }

    #[test]
    fn sin_cos_within_one_ulp() {
        for r in [1.0, 4.0, 30.0, 1000.0, REDUCE_LIMIT] {
            let xs = args(r, 200_000);
            let (e, x) = worst(|x| sin_cos(x).0, f64::sin, &xs);
            assert!(e <= 1.0, "sin({x}): {e} ulp");
            let (e, x) = worst(|x| sin_cos(x).1, f64::cos, &xs);
            assert!(e <= 1.0, "cos({x}): {e} ulp");
            let (e, x) = worst(tan, f64::tan, &xs);
            assert!(e <= 3.0, "tan({x}): {e} ulp");
        }
        // Multiples of pi/2 as doubles: the worst cancellation of the reduction in range.
        for k in 1..2000 {
            let x = k as f64 * core::f64::consts::FRAC_PI_2;
            let (s, c) = sin_cos(x);
            assert!(ulps(s, x.sin()) <= 1.0 && ulps(c, x.cos()) <= 1.0, "{k} pi/2");
        }
        assert_eq!(sin_cos(-0.0).0.to_bits(), (-0.0f64).to_bits());
        assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(f64::INFINITY).1.is_nan());
        assert_eq!(sin_cos(1e300), 1e300f64.sin_cos());
    }

    #[test]
    fn atan_family_within_two_ulp() {
        let xs = args(1.0, 200_000);
        for (name, e, bound) in [
            ("atan", worst(atan, f64::atan, &args(50.0, 200_000)), 2.0),
            ("asin", worst(asin, f64::asin, &xs), 3.0),
            ("acos", worst(acos, f64::acos, &xs), 3.0),
        ] {
            assert!(e.0 <= bound, "{name}({}): {} ulp", e.1, e.0);
        }
        let mut g = Lcg(99);
        let mut max = 0.0f64;
        for _ in 0..400_000 {
            let (y, x) = (2.0 * g.unit() - 1.0, 2.0 * g.unit() - 1.0);
            let s = 10f64.powi((g.unit() * 40.0) as i32 - 20);
            let e = ulps(atan2(y * s, x), (y * s).atan2(x)).max(ulps(atan2(y, x * s), y.atan2(x * s)));
            assert!(e <= 2.0, "atan2 at ({y}, {x}) scaled by {s}: {e} ulp");
            max = max.max(e);
        }
        assert!(max <= 2.0, "atan2: {max} ulp");
        for (y, x) in [(0.0, 0.0), (-0.0, 0.0), (0.0, -0.0), (-0.0, -0.0), (1.0, 0.0), (-1.0, -0.0), (0.0, -1.0), (-0.0, -1.0)] {
            assert_eq!(atan2(y, x).to_bits(), y.atan2(x).to_bits(), "atan2({y}, {x})");
        }
        assert_eq!(atan2(1.0, f64::NEG_INFINITY), 1.0f64.atan2(f64::NEG_INFINITY));
        assert!(atan2(f64::NAN, 1.0).is_nan() && atan2(1.0, f64::NAN).is_nan() && asin(1.0 + 1e-15).is_nan());
        assert_eq!(asin(1.0), core::f64::consts::FRAC_PI_2);
        assert_eq!(acos(-1.0), core::f64::consts::PI);
    }

    #[test]
    fn reduced_range_form_agrees() {
        // sin_cos_pio4 is sin_cos without the reduction: the same bits on [-pi/4, pi/4].
        for x in args(core::f64::consts::FRAC_PI_4, 400_000).into_iter().filter(|x| x.abs() <= core::f64::consts::FRAC_PI_4) {
            let (a, b) = (sin_cos_pio4(x), sin_cos(x));
            assert_eq!((a.0.to_bits(), a.1.to_bits()), (b.0.to_bits(), b.1.to_bits()), "{x}");
        }
    }

    #[test]
    fn hypot_within_one_ulp_and_safe_at_the_extremes() {
        let mut g = Lcg(7);
        let mut max = 0.0f64;
        for _ in 0..400_000 {
            let (a, b) = (2.0 * g.unit() - 1.0, 2.0 * g.unit() - 1.0);
            let s = 10f64.powi((g.unit() * 600.0) as i32 - 300);
            max = max.max(ulps(hypot(a, b * s), a.hypot(b * s))).max(ulps(hypot(a * s, b * s), (a * s).hypot(b * s)));
        }
        assert!(max <= 1.0, "hypot: {max} ulp");
        assert_eq!(hypot(3e-320, 4e-320), 5e-320);
        assert_eq!(hypot(f64::MAX, f64::MAX), f64::MAX.hypot(f64::MAX));
        assert_eq!(hypot(f64::NAN, f64::INFINITY), f64::INFINITY);
        assert!(hypot(f64::NAN, 1.0).is_nan());
    }
}
