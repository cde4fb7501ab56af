//! Specialised forms of a few mappings for the slice kernels only, on plain f64 with the
//! [`fastmath`](super::fastmath) functions. Each is the generic code's formula rearranged where
//! the range of an argument is known or a step cancels its neighbour; the derivation is in each
//! doc comment, and the tests below hold each to the generic code (on the platform libm) within a
//! few ulp over millions of points, the seams, diagonals, poles and signed zeros included. The
//! scalar API and [`crate::Dual2`] keep the generic code.

use core::f64::consts::PI;

use super::fastmath::{atan_ratio, mask, pick, sin_cos_pio4};
use crate::disc_square::elliptical::{self, NEAR_CORNER_SUM};
use crate::disc_square::squircle::{NEAR_CORNER, RIM_ULPS};

/// Shirley-Chiu disc -> square ([`crate::disc_square::shirley::disc_to_square`]) for a point of
/// the closed disc. Both pieces written as one: with (p, q) = (v, |u|) on the piece |u| >= |v|
/// and (u, |v|) on the other, the side coordinate is (4/pi) r atan(p/q), |p| <= q, taken by
/// [`atan_ratio`] without forming p/q first; the other coordinate is +-r. The piece is a select
/// of the two coordinates, not a branch around two code paths.
#[inline(always)]
pub fn shirley_disc_to_square(u: f64, v: f64) -> (f64, f64) {
    let r = super::fastmath::hypot(u, v);
    let (au, av) = (u.abs(), v.abs());
    let flat = mask(au >= av);
    let (p, q) = (pick(flat, v, u), pick(flat, au, av));
    let side = r * (atan_ratio(p, q) * (4.0 / PI));
    // sign_nonneg: -0 counts as non-negative
    let rim = pick(mask(pick(flat, u, v) >= 0.0), r, -r);
    // the centre maps to itself (signed zeros kept); elsewhere q > 0
    let centre = mask(r == 0.0);
    (pick(centre, u, pick(flat, rim, side)), pick(centre, v, pick(flat, side, rim)))
}

/// [`shirley_disc_to_square`] for any point: NaN outside the closed disc, by a select, so that a
/// loop over it has no branch (and vectorises).
#[inline(always)]
pub fn shirley_disc_to_square_or_nan(u: f64, v: f64) -> (f64, f64) {
    let (x, y) = shirley_disc_to_square(u, v);
    let out = mask(!crate::domain::in_disc(u, v));
    (pick(out, f64::NAN, x), pick(out, f64::NAN, y))
}

/// Shirley-Chiu square -> disc ([`crate::disc_square::shirley::square_to_disc`]) for a point of
/// the closed square. The angle (pi/4) t has |t| = |y/x| or |x/y| <= 1, so its sine and cosine
/// need no argument reduction ([`sin_cos_pio4`]); the two pieces are one formula with selected
/// operands: with (p, q) = (x, |x|) and t = y/|x| where |x| >= |y|, (y, |y|) and t = x/|y|
/// elsewhere, the point is (p cos, q sin) or (q sin, p cos).
#[inline(always)]
pub fn shirley_square_to_disc(x: f64, y: f64) -> (f64, f64) {
    let (ax, ay) = (x.abs(), y.abs());
    let flat = mask(ax >= ay);
    let (p, n) = (pick(flat, x, y), pick(flat, y, x));
    let q = if ax >= ay { ax } else { ay };
    // at the centre n/q = 0/0; the centre maps to itself (signed zeros kept)
    let centre = mask(q == 0.0);
    let (s, c) = sin_cos_pio4((n / q) * core::f64::consts::FRAC_PI_4);
    let (a, b) = (p * c, q * s);
    (pick(centre, x, pick(flat, a, b)), pick(centre, y, pick(flat, b, a)))
}

/// [`shirley_square_to_disc`] for any point: NaN outside the closed square, by a select, so that
/// a loop over it has no branch. Not clamped into the disc (see the kernel).
#[inline(always)]
pub fn shirley_square_to_disc_or_nan(x: f64, y: f64) -> (f64, f64) {
    let (u, v) = shirley_square_to_disc(x, y);
    let out = mask(!(x.abs() <= 1.0 && y.abs() <= 1.0));
    (pick(out, f64::NAN, u), pick(out, f64::NAN, v))
}

/// [`shirley_disc_to_square_or_nan`] as a main pass of `run2_two_pass`: nothing to flag.
#[inline(always)]
pub fn shirley_disc_to_square_flagged(u: f64, v: f64) -> (f64, f64, bool) {
    let (x, y) = shirley_disc_to_square_or_nan(u, v);
    (x, y, false)
}

/// [`shirley_square_to_disc_or_nan`] as a main pass of `run2_two_pass`: flagged, the rare point
/// that the rounding of sin^2 + cos^2 left outside the disc (the generic code clamps it).
#[inline(always)]
pub fn shirley_square_to_disc_flagged(x: f64, y: f64) -> (f64, f64, bool) {
    let (u, v) = shirley_square_to_disc_or_nan(x, y);
    (u, v, !crate::domain::in_disc(u, v) & crate::domain::in_square(x, y))
}

// --- squircle and elliptical: the main pass and its flag ------------------------------------------

/// Below this u^2 + v^2 (or x^2 + y^2) the kernels' products of squares could underflow; there
/// the squircle's factor is 1 to rounding (it differs from 1 by about the norm squared), and is
/// taken as 1, signed zeros and subnormals kept, as the generic code does at the centre.
const TINY_NORM2: f64 = 1e-150;

/// A coordinate clamped to [-1, 1] by selects (NaN stays NaN), as [`clamp_square`] does.
#[inline(always)]
fn clamp_unit(x: f64) -> f64 {
    if x > 1.0 {
        1.0
    } else if x < -1.0 {
        -1.0
    } else {
        x
    }
}

/// NaN in both coordinates where `keep` is false, by selects.
#[inline(always)]
fn nan_unless(keep: bool, x: f64, y: f64) -> (f64, f64) {
    let m = mask(keep);
    (pick(m, x, f64::NAN), pick(m, y, f64::NAN))
}

/// `disc/squircle` disc -> square for any point, branch-free: the value of
/// [`crate::disc_square::squircle::disc_to_square`] (clamped into the square) within a few ulp,
/// NaN outside the closed disc, and a flag where the point needs the generic code: next to a
/// corner (1 - q < [`NEAR_CORNER`]), where that code evaluates 1 - h^2 from exact squares and puts
/// the rim exactly on the border.
///
/// With A = u^2 + v^2, 1 - q = N/A with N = A - (2uv)^2, so the factor
/// sqrt(2 / (1 + sqrt(1 - q))) is sqrt(2A / (A + sqrt(A N))): one division and two square roots
/// where the generic code has two and three (hypot included). N cancels only next to the corners,
/// which are flagged; elsewhere N >= A/16 and its rounding moves the factor by a few ulp at most,
/// as the generic code's 1 - h^2 does. On the axes N = A exactly, sqrt(A A) = A, and the factor
/// is 1 exactly: the axes map onto themselves to the bit, as in the generic code.
#[inline(always)]
pub fn squircle_disc_to_square(u: f64, v: f64) -> (f64, f64, bool) {
    let (uu, vv) = (u * u, v * v);
    let a = uu + vv;
    let n = a - (2.0 * u * v) * (2.0 * u * v);
    let g = ((a + a) / (a + (a * n).sqrt())).sqrt();
    let g = if a >= TINY_NORM2 { g } else { 1.0 };
    let inside = a <= 1.0; // crate::domain::in_disc
    let (x, y) = nan_unless(inside, clamp_unit(u * g), clamp_unit(v * g));
    (x, y, inside & !(n >= NEAR_CORNER * a))
}

/// `disc/squircle` square -> disc for any point, branch-free: the value of
/// [`crate::disc_square::squircle::square_to_disc`] within a few ulp, NaN outside the closed
/// square, and a flag where rounding left the result outside the disc (the generic code's clamp).
///
/// The generic k^2 = (x y / hypot(x, y))^2 is x^2 y^2 / (x^2 + y^2) <= 1/2 here, so
/// f = sqrt(1 - k^2) is one division and one square root (no hypot), without cancellation.
#[inline(always)]
pub fn squircle_square_to_disc(x: f64, y: f64) -> (f64, f64, bool) {
    let (xx, yy) = (x * x, y * y);
    let a = xx + yy;
    let f = (1.0 - xx * yy / a).sqrt();
    let f = if a >= TINY_NORM2 { f } else { 1.0 };
    let (u, v) = (x * f, y * f);
    let inside = x.abs() <= 1.0 && y.abs() <= 1.0; // crate::domain::in_square
    let (u, v) = nan_unless(inside, u, v);
    (u, v, inside & !(u * u + v * v <= 1.0))
}

/// `disc/elliptical` disc -> square for any point, branch-free: the generic code's formula
/// (x = 2 sqrt2 u / d_x, y = 2 sqrt2 v / d_y with d = sqrt(P) + sqrt(M) from
/// [`elliptical::denominator`], already free of branches) with the two divisions made one,
/// x = u d_y r and y = v d_x r with r = 2 sqrt2 / (d_x d_y) (2 <= d <= 2 sqrt2: nothing overflows; two
/// roundings more, within 3 ulp of the generic value), clamped into the square, NaN outside
/// the closed disc, and a flag for the points that may be on the rim next to a corner
/// (|u| + |v| >= [`NEAR_CORNER_SUM`] and |1 - u^2 - v^2| within 8 ulp, a superset of the generic
/// code's exact 4-ulp rim test), where the generic code puts the rim exactly on the border.
#[inline(always)]
pub fn elliptical_disc_to_square(u: f64, v: f64) -> (f64, f64, bool) {
    let (dx, dy) = (elliptical::denominator(u, v), elliptical::denominator(v, u));
    let r = (2.0 * core::f64::consts::SQRT_2) / (dx * dy);
    let (x, y) = (u * (dy * r), v * (dx * r));
    let (uu, vv) = (u * u, v * v);
    let inside = uu + vv <= 1.0;
    let (x, y) = nan_unless(inside, clamp_unit(x), clamp_unit(y));
    let rim = ((1.0 - uu) - vv).abs() <= 2.0 * RIM_ULPS;
    (x, y, inside & rim & (u.abs() + v.abs() >= NEAR_CORNER_SUM))
}

/// `disc/elliptical` square -> disc for any point, branch-free: the generic formula, NaN outside
/// the closed square, and a flag where rounding left the result outside the disc.
#[inline(always)]
pub fn elliptical_square_to_disc(x: f64, y: f64) -> (f64, f64, bool) {
    let (u, v) = elliptical::square_to_disc(x, y);
    let inside = x.abs() <= 1.0 && y.abs() <= 1.0;
    let (u, v) = nan_unless(inside, u, v);
    (u, v, inside & !(u * u + v * v <= 1.0))
}

/// `disc/conformal` square -> disc for any point, branch-free: the generic
/// [`crate::disc_square::conformal::square_to_disc`],
/// `u = slh(p) slh'(q) / (1 + slh(p)^2 slh(q)^2)`, `v = slh(q) slh'(p) / (...)` with p = Kx/2,
/// q = Ky/2, through [`crate::elliptic::slh_quarter`] (|p|, |q| <= K/2: no reduction, one
/// division each) and one division for the common denominator; NaN outside the closed square,
/// and a flag at the corners (the generic code puts them exactly on 1/sqrt 2) and where
/// rounding left the disc. Within a few ulp of the generic code.
#[inline(always)]
pub fn conformal_square_to_disc(x: f64, y: f64) -> (f64, f64, bool) {
    let half_k = 0.5 * crate::elliptic::K;
    let (hp, dp) = crate::elliptic::slh_quarter(x * half_k);
    let (hq, dq) = crate::elliptic::slh_quarter(y * half_k);
    let r = 1.0 / (1.0 + (hp * hp) * (hq * hq));
    let (u, v) = (hp * dq * r, hq * dp * r);
    let inside = x.abs() <= 1.0 && y.abs() <= 1.0;
    let (u, v) = nan_unless(inside, u, v);
    let corner = x.abs() == 1.0 && y.abs() == 1.0;
    (u, v, inside & (corner | !(u * u + v * v <= 1.0)))
}

/// `disc/conformal` disc -> square for any point, branch-free:
/// [`crate::disc_square::conformal::disc_to_square`]'s operations,
/// `x + iy = (2/K) omega R_F(1 - i omega^2, 1, 1 + i omega^2)` for (|u|, |v|) with the signs
/// put back, through [`crate::elliptic::rf_complex_select`] (R_F's complex square roots as
/// selects), so the same bits; NaN outside the closed disc. Flagged for the generic code: the
/// corners (exactly (+-1, +-1) there), the rim (within 8 ulp: the generic code may snap a
/// result onto the border), and a square root whose modulus needed hypot.
#[inline(always)]
pub fn conformal_disc_to_square(u: f64, v: f64) -> (f64, f64, bool) {
    use crate::elliptic::{rf_complex_select, two_prod_err, Complex};
    let (a, b) = (u.abs(), v.abs());
    // c = 1 - 2ab with ab's rounding error put back; past the corner by a rounding: 0
    let p = a * b;
    let e = two_prod_err(a, b, p);
    let c = (1.0 - p * 2.0) - 2.0 * e;
    let c = if c < 0.0 { 0.0 } else { c };
    let d = (a - b) * (a + b);
    let one = Complex::cst(1.0, 0.0);
    let (x1, z1) = (Complex::new(2.0 - c, -d), Complex::new(c, d));
    let (rx1, o1) = crate::elliptic::csqrt_select(x1);
    let (rz1, o2) = crate::elliptic::csqrt_select(z1);
    let (r, o3) = rf_complex_select([x1, one, z1], [rx1, one, rz1]);
    let k = crate::disc_square::conformal::TWO_OVER_K;
    let x = (a * r.re - b * r.im) * k;
    let y = (a * r.im + b * r.re) * k;
    let (x, y) = (pick(mask(u.is_sign_negative()), -x, x), pick(mask(v.is_sign_negative()), -y, y));
    let inside = a * a + b * b <= 1.0;
    let (x, y) = nan_unless(inside, clamp_unit(x), clamp_unit(y));
    let corner = c == 0.0 && d == 0.0;
    let rim = ((1.0 - a * a) - b * b).abs() <= 2.0 * RIM_ULPS;
    (x, y, inside & (corner | rim | o1 | o2 | o3))
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::disc_square::shirley;

    pub(crate) struct Lcg(pub u64);
    impl Lcg {
        pub fn unit(&mut self) -> f64 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// |got - want| in units of 2^-52 of max(|want|, floor): a few ulp of the output's scale.
    pub(crate) fn err(got: f64, want: f64, floor: f64) -> f64 {
        if got.to_bits() == want.to_bits() {
            return 0.0;
        }
        (got - want).abs() / (want.abs().max(floor) * f64::EPSILON)
    }

    /// Disc points: uniform, on the axes, diagonals, rim, tiny, signed zeros.
    pub(super) fn disc_points(n: usize) -> Vec<(f64, f64)> {
        let mut g = Lcg(2024);
        let mut v = Vec::with_capacity(n + 10_000);
        for _ in 0..n {
            let (r, t) = (g.unit().sqrt(), 2.0 * PI * g.unit());
            v.push((r * t.cos(), r * t.sin()));
        }
        let s = core::f64::consts::FRAC_1_SQRT_2;
        for i in 0..1000 {
            let a = g.unit();
            let e = 10f64.powi(-(i % 320));
            for (p, q) in [(a, a), (-a, a), (a, -a), (a, a * (1.0 + 1e-16)), (a * e, a), (a, a * e), (0.0, a), (-0.0, -a), (a, 0.0), (-a, -0.0)] {
                v.push((p * s, q * s));
            }
        }
        v.extend([(0.0, 0.0), (-0.0, 0.0), (0.0, -0.0), (-0.0, -0.0), (1.0, 0.0), (0.0, -1.0), (s, s), (-s, -s), (5e-324, 0.0), (5e-324, -5e-324)]);
        v
    }

    #[test]
    fn shirley_forward_matches_the_generic_code() {
        let mut worst = 0.0f64;
        for (u, v) in disc_points(2_000_000) {
            let (x, y) = shirley_disc_to_square(u, v);
            let (a, b) = shirley::disc_to_square(u, v);
            let r = u.hypot(v);
            let e = err(x, a, r).max(err(y, b, r));
            assert!(e <= 4.0, "({u}, {v}): ({x}, {y}) vs ({a}, {b}), {e}");
            if a == 0.0 || b == 0.0 {
                assert_eq!((x.to_bits(), y.to_bits()), (a.to_bits(), b.to_bits()), "({u}, {v})");
            }
            worst = worst.max(e);
        }
        assert!(worst <= 4.0);
    }

    #[test]
    fn shirley_inverse_matches_the_generic_code() {
        let mut g = Lcg(77);
        let mut pts: Vec<(f64, f64)> = (0..2_000_000).map(|_| (2.0 * g.unit() - 1.0, 2.0 * g.unit() - 1.0)).collect();
        for i in 0..1000 {
            let a = g.unit();
            let e = 10f64.powi(-(i % 320));
            pts.extend([(a, a), (-a, a), (a, -a), (a * e, a), (a, a * e), (0.0, a), (-0.0, -a), (a, 0.0), (-a, -0.0), (1.0, a), (a, -1.0), (1.0, 1.0)]);
        }
        pts.extend([(0.0, 0.0), (-0.0, 0.0), (0.0, -0.0), (-0.0, -0.0), (5e-324, 0.0), (1.0, -1.0)]);
        for (x, y) in pts {
            let (u, v) = shirley_square_to_disc(x, y);
            let (a, b) = shirley::square_to_disc(x, y);
            let r = x.abs().max(y.abs());
            let e = err(u, a, r).max(err(v, b, r));
            assert!(e <= 4.0, "({x}, {y}): ({u}, {v}) vs ({a}, {b}), {e}");
            if a == 0.0 || b == 0.0 {
                assert_eq!((u.to_bits(), v.to_bits()), (a.to_bits(), b.to_bits()), "({x}, {y})");
            }
        }
    }
}

/// The squircle and elliptical kernels (the branch-free pass and its exact second pass) against
/// the generic code on the platform libm, and the AVX2 copies of the loops against the baseline.
#[cfg(test)]
pub(super) mod disc_kernel_tests {
    use super::tests::{disc_points, err, Lcg};
    use crate::spec::parse;

    /// Square points: uniform, the border, axes, diagonals, next to the corners, tiny, signed
    /// zeros, and a few outside or not numbers.
    pub(in crate::batch) fn square_points(n: usize) -> Vec<(f64, f64)> {
        let mut g = Lcg(97);
        let mut pts: Vec<(f64, f64)> = (0..n).map(|_| (2.0 * g.unit() - 1.0, 2.0 * g.unit() - 1.0)).collect();
        for i in 0..2000 {
            let a = 2.0 * g.unit() - 1.0;
            let e = 10f64.powi(-(i % 320));
            let c = 1.0 - e;
            pts.extend([(a, a), (-a, a), (a * e, a), (a, a * e), (0.0, a), (-0.0, -a), (a, 0.0), (1.0, a), (a, -1.0), (c, 1.0), (c, c), (-1.0, -c), (e, e), (-e, e)]);
        }
        pts.extend([(0.0, 0.0), (-0.0, 0.0), (0.0, -0.0), (-0.0, -0.0), (1.0, 1.0), (-1.0, 1.0), (5e-324, 0.0), (5e-324, -5e-324), (1e-160, 1e-160)]);
        pts.extend([(1.0 + 1e-16, 0.0), (0.0, -1.0000000000000002), (f64::NAN, 0.0), (0.5, f64::INFINITY), (2.0, 2.0)]);
        pts
    }

    /// Disc points: [`disc_points`], plus the rim next to the corners, tiny and outside.
    pub(in crate::batch) fn disc_points_all(n: usize) -> Vec<(f64, f64)> {
        let mut v = disc_points(n);
        let mut g = Lcg(5);
        for _ in 0..20_000 {
            // rim points within 0.05 rad of a diagonal, and the square border's exact images
            let t = core::f64::consts::FRAC_PI_4 * (1.0 + 0.06 * (2.0 * g.unit() - 1.0));
            v.push(t.sin_cos());
            let y = 1.0 - 1e-3 * g.unit();
            let (a, b) = crate::disc_square::Method::Squircle.square_to_disc(1.0, y);
            v.push((a, b));
            let (a, b) = crate::disc_square::Method::Elliptical.square_to_disc(y, -1.0);
            v.push((a, b));
        }
        v.extend([(1e-160, 1e-160), (1e-76, -1e-76), (1.0 + 1e-16, 0.0), (0.8, 0.6000000000000001), (f64::NAN, 0.0), (f64::INFINITY, 0.0)]);
        v
    }

    /// The kernel (forward or inverse on slices) against the generic scalar code: within 4 ulp of
    /// the output's scale, NaN exactly where the generic code has NaN, and zeros to the bit.
    fn check(spec: &str, forward: bool, pts: &[(f64, f64)]) {
        let m = parse(spec).unwrap();
        let (a, b): (Vec<f64>, Vec<f64>) = pts.iter().copied().unzip();
        let (mut x, mut y) = (vec![0.0; a.len()], vec![0.0; a.len()]);
        if forward {
            m.forward_f64(&a, &b, &mut x, &mut y, false).unwrap();
        } else {
            m.inverse_f64(&a, &b, &mut x, &mut y, false).unwrap();
        }
        for i in 0..a.len() {
            let (p, q) = if forward { m.forward(a[i], b[i]) } else { m.inverse(a[i], b[i]) };
            if p.is_nan() {
                assert!(x[i].is_nan() && y[i].is_nan(), "{spec} ({}, {}): ({}, {}) not NaN", a[i], b[i], x[i], y[i]);
                continue;
            }
            let e = err(x[i], p, 1.0).max(err(y[i], q, 1.0));
            assert!(e <= 4.0, "{spec} {forward} ({}, {}): ({}, {}) vs ({p}, {q}), {e} ulp", a[i], b[i], x[i], y[i]);
            for (got, want) in [(x[i], p), (y[i], q)] {
                if want == 0.0 {
                    assert_eq!(got.to_bits(), want.to_bits(), "{spec} {forward} ({}, {}): ({}, {}) vs ({p}, {q})", a[i], b[i], x[i], y[i]);
                }
            }
            if forward {
                assert!(x[i].abs() <= 1.0 && y[i].abs() <= 1.0);
            } else {
                assert!(crate::domain::in_disc(x[i], y[i]), "{spec} ({}, {}) left the disc", a[i], b[i]);
            }
        }
    }

    #[test]
    fn squircle_and_elliptical_kernels_match_the_generic_code() {
        let (disc, square) = (disc_points_all(1_000_000), square_points(1_000_000));
        for spec in ["disc/squircle", "disc/elliptical", "disc/shirley"] {
            check(spec, true, &disc);
            check(spec, false, &square);
        }
        check("disc/conformal", false, &square);
        check("disc/conformal", true, &disc);
    }

    /// The rim next to a corner goes exactly onto the border (the flagged second pass), as in the
    /// generic code: the round trip of border points stays on the border to the bit.
    #[test]
    fn border_points_round_trip_onto_the_border() {
        let mut g = Lcg(11);
        for spec in ["disc/squircle", "disc/elliptical"] {
            let m = parse(spec).unwrap();
            let ys: Vec<f64> = (0..50_000).map(|i| if i % 2 == 0 { 1.0 - 1e-6 * g.unit() } else { 2.0 * g.unit() - 1.0 }).collect();
            let xs = vec![1.0; ys.len()];
            let (mut u, mut v) = (vec![0.0; ys.len()], vec![0.0; ys.len()]);
            m.inverse_f64(&xs, &ys, &mut u, &mut v, false).unwrap();
            let (mut x, mut y) = (vec![0.0; ys.len()], vec![0.0; ys.len()]);
            m.forward_f64(&u, &v, &mut x, &mut y, false).unwrap();
            for i in 0..ys.len() {
                // next to the corner exactly on the border; elsewhere within rounding
                if ys[i] > 0.999 {
                    assert_eq!(x[i], 1.0, "{spec} y = {}", ys[i]);
                } else {
                    assert!((x[i] - 1.0).abs() <= 4.0 * f64::EPSILON, "{spec} y = {}: {}", ys[i], x[i]);
                }
                assert!((y[i] - ys[i]).abs() <= 4.0 * f64::EPSILON, "{spec} y = {}: {}", ys[i], y[i]);
            }
        }
    }

    /// The AVX2 + FMA copies of the loops give the same bits as the baseline loops, f64 and f32,
    /// for every kernel that has a copy.
    #[test]
    fn simd_copies_agree_with_the_baseline_to_the_bit() {
        let disc = disc_points_all(200_000);
        let square = square_points(200_000);
        let (da, db): (Vec<f64>, Vec<f64>) = disc.iter().copied().unzip();
        let (sa, sb): (Vec<f64>, Vec<f64>) = square.iter().copied().unzip();
        // On this thread, in calls below the parallel threshold, with the thread's baseline switch
        // (not the process-wide simd::set_enabled, which would turn the SIMD copies off under
        // the AVX-512 tests running beside this one).
        let run = |spec: &str, simd: bool| {
            crate::batch::simd::BASELINE.with(|b| b.set(!simd));
            let m = parse(spec).unwrap();
            let mut out = Vec::new();
            for (a, b, fwd) in [(&da, &db, true), (&sa, &sb, false)] {
                for (a, b) in a.chunks(10_007).zip(b.chunks(10_007)) {
                    let (mut x, mut y) = (vec![0.0; a.len()], vec![0.0; a.len()]);
                    let (a32, b32): (Vec<f32>, Vec<f32>) = (a.iter().map(|&t| t as f32).collect(), b.iter().map(|&t| t as f32).collect());
                    let (mut x32, mut y32) = (vec![0f32; a.len()], vec![0f32; a.len()]);
                    if fwd {
                        m.forward_f64(a, b, &mut x, &mut y, false).unwrap();
                        m.forward_f32(&a32, &b32, &mut x32, &mut y32, false).unwrap();
                    } else {
                        m.inverse_f64(a, b, &mut x, &mut y, false).unwrap();
                        m.inverse_f32(&a32, &b32, &mut x32, &mut y32, false).unwrap();
                    }
                    out.extend(x.iter().chain(&y).map(|t| t.to_bits()));
                    out.extend(x32.iter().chain(&y32).map(|t| t.to_bits() as u64));
                }
            }
            crate::batch::simd::BASELINE.with(|b| b.set(false));
            out
        };
        for spec in ["disc/squircle", "disc/elliptical", "disc/shirley", "disc/conformal"] {
            let (fast, base) = (run(spec, true), run(spec, false));
            assert!(fast == base, "{spec}: the AVX2 copy (or AVX-512 kernel) differs from the baseline");
        }
    }
}
