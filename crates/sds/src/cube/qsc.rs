//! The quadrilateralized spherical cube (`cube/qsc`; E. M. O'Neill and R. E. Laubscher,
//! "Extended studies of a quadrilateralized spherical cube Earth data base", NEPRF tech. report
//! 3-76, 1976; Lambers 2020): equal-area, the same map as PROJ's `+proj=qsc` (Lambers wrote
//! both; tests/test_cube_qsc_proj.py compares the two on all six faces). Not the COBE sky cube (CSC, Chan and O'Neill 1975), which is a polynomial
//! approximation of an equal-area cube: FITS names the two CSC and QSC.
//!
//! The formulas here are the closed forms of Calabretta and Greisen, "Representations of
//! celestial coordinates in FITS" (A&A 395, 2002, sec. 5.6, the quad-cube projections), written
//! on a face's gnomonic point (s, t): the face's direction is (1, s, t) / n with n = sqrt(1 + s^2 + t^2) (normal
//! component zeta = 1/n), and in the quarter |s| >= |t| of the face, with omega = t / s,
//!
//! ```text
//! x = s sqrt(q (q + 1) / (n (n + 1))),         q = sqrt(2 + omega^2)
//! y = x (12/pi) (atan(omega) - asin(omega / sqrt(2 (1 + omega^2))))
//!   = x (12/pi) atan(omega (1 + omega^2) / ((q + 1) (q + omega^2)))
//! ```
//!
//! (the printed x = sign(s) sqrt((1 - zeta) / (1 - 1/sqrt(2 + omega^2))) with both differences
//! rationalised: 1 - 1/n = (s^2 + t^2) / (n (n + 1)), so nothing cancels near the centre); the
//! other quarter |t| > |s| by swapping the roles of s and t. Inverse, for |x| >= |y|
//! (O'Neill's inverse as in the FITS mail Lambers cites for PROJ's qsc.cpp):
//!
//! ```text
//! b = (pi/12) y / x,   omega = sin b / (cos b - 1/sqrt 2)          (t / s)
//!   (the difference as 2 sin(pi/8 + b/2) sin(pi/8 - b/2))
//! d = x^2 (1 - 1/q) = x^2 (1 + omega^2) / (q (q + 1))              (1 - zeta)
//! s = x sqrt((2 - d) / (q (q + 1))) / (1 - d),   t = omega s
//! ```
//!
//! Equal-area: the Jacobian determinant of (s, t) -> (x, y) is (6/pi) / n^3, the sphere's area
//! element over the face (a test checks it with Dual2 to 1e-13). Symmetric under the square's
//! eight symmetries, so orientation does not matter and edges match from both faces; the map
//! has kinks on the face diagonals (the two quarters are separate formulas). Exact at the
//! centre, on the edges (|s| = 1 <=> |x| = 1) and on the diagonals (|s| = |t| <=> |x| = |y|),
//! hence at the corners: those values are put back where rounding moves them by an ulp.

use core::f64::consts::{FRAC_1_SQRT_2, PI};

use super::snapped;
use crate::real::Real;

/// dx/ds at the centre along the axis (omega = 0, q = sqrt 2, n = 1): sqrt((2 + sqrt 2) / 2).
const CENTRE_DX: f64 = 1.3065629648763766;
/// dy/dt at the centre on the axis: CENTRE_DX (12/pi) (1 - 1/sqrt 2).
const CENTRE_DY: f64 = CENTRE_DX * (12.0 / PI) * (1.0 - FRAC_1_SQRT_2);
/// sin(pi/8) and cos(pi/8), sqrt(2 -+ sqrt 2) / 2 (the tests check them against the libm).
const SIN_PI_8: f64 = 0.3826834323650898;
const COS_PI_8: f64 = 0.9238795325112867;

/// The quarter |s| >= |t| of the face (s the major coordinate).
/// The quarter |s| >= |t| of a face. Every case is computed and the answer selected (the centre
/// s = 0, the edge |s| = 1, the diagonal |s| = |t|), so the slice kernels' loops vectorise;
/// the selected value is the same as with branches.
#[inline(always)]
fn forward_quarter<T: Real>(s: T, t: T) -> (T, T) {
    let (sa, ta) = (s.value().abs(), t.value().abs());
    let one = T::cst(1.0);
    let omega = t / s;
    let n = (one + s.sq() + t.sq()).sqrt();
    let q = (T::cst(2.0) + omega.sq()).sqrt();
    let x = s * (q * (q + one) / (n * (n + one))).sqrt();
    let x = if sa == 1.0 { snapped(x, s.value()) } else { x };
    // atan(omega) - asin(omega / sqrt(2 (1 + omega^2))) as one atan (no cancellation)
    let w2 = omega.sq();
    let r = (omega * (one + w2) / ((q + one) * (q + w2))).atan().scale(12.0 / PI);
    let r = if sa == ta { snapped(r, omega.value().signum()) } else { r };
    let y = x * r;
    if sa == 0.0 {
        // the centre: the one-sided linear map along the axis (its value is exact)
        (s.scale(CENTRE_DX), t.scale(CENTRE_DY))
    } else {
        (x, y)
    }
}

/// The quarter |x| >= |y| of the map square back to the gnomonic point, with selects as
/// [`forward_quarter`].
#[inline(always)]
fn inverse_quarter<T: Real>(x: T, y: T) -> (T, T) {
    let (xa, ya) = (x.value().abs(), y.value().abs());
    let one = T::cst(1.0);
    // omega = sin b / (cos b - cos(pi/4)), the difference as 2 sin(pi/8 + b/2) sin(pi/8 - b/2);
    // with (sh, ch) = (sin, cos)(b/2): sin b = 2 sh ch, and sin(pi/8 +- b/2) = S8 ch +- C8 sh,
    // each at least sin(pi/12) for |b| <= pi/12 (nothing cancels)
    let b = (y / x).scale(PI / 12.0);
    let (sh, ch) = b.scale(0.5).sin_cos();
    let (s8, c8) = (ch.scale(SIN_PI_8), sh.scale(COS_PI_8));
    let omega = sh * ch / ((s8 + c8) * (s8 - c8));
    let omega = if xa == ya { snapped(omega, (y.value() / x.value()).signum()) } else { omega };
    // d = x^2 (1 - 1/q) = x^2 (1 + omega^2) / (q (q + 1)) (q^2 - 1 = 1 + omega^2): one
    // reciprocal of q (q + 1) for both quotients
    let w2 = omega.sq();
    let q = (T::cst(2.0) + w2).sqrt();
    let inv = one / (q * (q + one));
    let d = x.sq() * (one + w2) * inv;
    let s = x * ((T::cst(2.0) - d) * inv).sqrt() / (one - d);
    let s = if xa == 1.0 { snapped(s, x.value()) } else { s };
    let t = omega * s;
    if xa == 0.0 {
        (x.scale(1.0 / CENTRE_DX), y.scale(1.0 / CENTRE_DY))
    } else {
        (s, t)
    }
}

/// The face's gnomonic point -> the map point: the quarter of the larger coordinate, by
/// swapping the roles.
#[inline(always)]
pub fn forward<T: Real>(s: T, t: T) -> (T, T) {
    let swap = !(s.value().abs() >= t.value().abs());
    let (a, b) = if swap { (t, s) } else { (s, t) };
    let (x, y) = forward_quarter(a, b);
    if swap {
        (y, x)
    } else {
        (x, y)
    }
}

/// The map point -> the face's gnomonic point.
#[inline(always)]
pub fn inverse<T: Real>(x: T, y: T) -> (T, T) {
    let swap = !(x.value().abs() >= y.value().abs());
    let (a, b) = if swap { (y, x) } else { (x, y) };
    let (s, t) = inverse_quarter(a, b);
    if swap {
        (t, s)
    } else {
        (s, t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cube::test_lcg as lcg;
    use crate::real::Dual2;

    #[test]
    fn constants_are_their_formulas() {
        assert!((CENTRE_DX - ((2.0 + 2f64.sqrt()) / 2.0).sqrt()).abs() < 1e-16);
        // equal area at the centre: the product of the axis derivatives is 6/pi
        assert!((CENTRE_DX * CENTRE_DY - 6.0 / PI).abs() < 1e-15);
        assert_eq!(SIN_PI_8, (PI / 8.0).sin());
        assert_eq!(COS_PI_8, (PI / 8.0).cos());
    }

    #[test]
    fn round_trips_on_random_points() {
        let mut st = 12;
        let mut worst: f64 = 0.0;
        for _ in 0..100_000 {
            let (s, t) = (lcg(&mut st), lcg(&mut st));
            let (x, y) = forward(s, t);
            assert!(x.abs() <= 1.0 && y.abs() <= 1.0);
            let (s1, t1) = inverse(x, y);
            worst = worst.max((s1 - s).abs()).max((t1 - t).abs());
        }
        // about 5 ulps: the inverse's denominator as a product of sums (one sin_cos for three sines)
        assert!(worst < 2e-15, "{worst:e}");
    }

    #[test]
    fn singular_points_are_exact() {
        for (s, t, x, y) in [
            (0.0, 0.0, 0.0, 0.0),
            (1.0, 1.0, 1.0, 1.0),
            (-1.0, 1.0, -1.0, 1.0),
            (1.0, 0.0, 1.0, 0.0),
        ] {
            assert_eq!(forward(s, t), (x, y));
            assert_eq!(inverse(x, y), (s, t));
        }
        let mut st = 5;
        for _ in 0..1000 {
            let a = lcg(&mut st);
            // diagonals stay diagonals, edges stay edges
            let (x, y) = forward(a, -a);
            assert_eq!(x, -y);
            assert_eq!(inverse(x, y).0, -inverse(x, y).1);
            assert_eq!(forward(1.0, a).0, 1.0);
            assert_eq!(forward(a, -1.0).1, -1.0);
            assert_eq!(inverse(-1.0, a).0, -1.0);
        }
    }

    #[test]
    fn equal_area_jacobian_is_constant() {
        let mut st = 99;
        let mut worst: f64 = 0.0;
        for _ in 0..20_000 {
            let (s, t) = (lcg(&mut st), lcg(&mut st));
            let (x, y) = forward(Dual2::var0(s), Dual2::var1(t));
            let det = x.d[0] * y.d[1] - x.d[1] * y.d[0];
            let n3 = (1.0 + s * s + t * t).powf(1.5);
            worst = worst.max((det * n3 / (6.0 / PI) - 1.0).abs());
            // the inverse's Jacobian is the reciprocal
            let (a, b) = inverse(Dual2::var0(x.v), Dual2::var1(y.v));
            let det_inv = a.d[0] * b.d[1] - a.d[1] * b.d[0];
            worst = worst.max((det * det_inv - 1.0).abs());
        }
        assert!(worst < 1e-13, "{worst:e}");
    }
}
