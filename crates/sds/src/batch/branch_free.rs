//! Branch-free forms of the elementary functions of [`crate::fastmath`], for the slice kernels
//! only.
//!
//! The ground floor's functions fall back to the libm (a call, behind a branch) for huge or
//! infinite arguments, which keeps a loop over them from being vectorised. The forms here are the
//! same operations, in the same order, with every case a select and the fallback left out: equal
//! to those functions to the bit where they are valid, finite garbage (or NaN) elsewhere, for
//! kernels that flag the invalid points and redo them through the generic code. `mask` and
//! `pick` are the select itself; [`atan_ratio`] is atan of a quotient with the quotient folded
//! into the reduction (one division instead of two).

use crate::fastmath::{cos_kernel, polynomial, BIG, DOWN, SMALL, UP, reduce_pio2, sin_kernel, ATAN, PI_HI, PI_LO, PIO2_HI, PIO2_LO, PIO4_HI, PIO4_LO, TAN_PI_8};

/// atan(num / den) for |num| <= den, den > 0 (finite): the reduction of the ground floor's atan with the
/// quotient folded in, one division instead of two. For a = |num| > tan(pi/8) den,
/// atan(a/den) = pi/4 + atan((a/den - 1)/(a/den + 1)) = pi/4 + atan((a - den)/(a + den)); below,
/// atan(a/den) directly. a - den is exact for a >= den/2 (Sterbenz) and rounds once below, as
/// t - 1 does there. Within 2 ulp of the libm's atan of the exact quotient.
#[inline(always)]
pub fn atan_ratio(num: f64, den: f64) -> f64 {
    let a = num.abs();
    let upper = mask(a > TAN_PI_8 * den);
    let s = pick(upper, a - den, a) / pick(upper, a + den, den);
    let z = s * s;
    let r = s + s * z * polynomial(&ATAN, z);
    pick(upper, PIO4_HI + (r + PIO4_LO), r).copysign(num)
}

/// All ones where `c`, else zero: for `pick`.
#[inline(always)]
pub(crate) fn mask(c: bool) -> u64 {
    (c as u64).wrapping_neg()
}

/// `a` where `m` is all ones, `b` where zero, by bits: the compiler keeps it a blend, where an
/// `if` on an unpredictable condition may become two copies of the code and a branch between
/// them (which also stops the loop from being vectorised).
#[inline(always)]
pub(crate) fn pick(m: u64, a: f64, b: f64) -> f64 {
    f64::from_bits((a.to_bits() & m) | (b.to_bits() & !m))
}

/// [`sin_cos`](crate::fastmath::sin_cos) for |x| < [`REDUCE_LIMIT`](crate::fastmath::REDUCE_LIMIT),
/// without the libm fallback: the same bits there (signed zero included); beyond, and for inf or
/// NaN, garbage (the caller redoes those points). The quadrant's swap and signs are bit selects,
/// so a loop over it vectorises.
#[inline(always)]
pub fn sin_cos_nofallback(x: f64) -> (f64, f64) {
    let (q, y0, y1) = reduce_pio2(x);
    let (s, c) = (sin_kernel(y0, y1), cos_kernel(y0, y1));
    let s = pick(mask(x == 0.0), x, s); // sin(-0) = -0
    // n = 1, 3 (mod 4) swap sin and cos (the new cosine negated); n = 2, 3 negate both.
    let swap = (q & 1).wrapping_neg();
    let (s1, c1) = (pick(swap, c, s), pick(swap, -s, c));
    let flip = (q & 2) << 62;
    (f64::from_bits(s1.to_bits() ^ flip), f64::from_bits(c1.to_bits() ^ flip))
}

/// [`hypot`](crate::fastmath::hypot) with its scalings and its infinity case as selects: the same
/// operations, the same bits for every argument (NaN and infinities included).
#[inline(always)]
pub fn hypot_select(x: f64, y: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let m = ax.max(ay);
    let (big, small) = (mask(m > BIG), mask(m < SMALL));
    let s = pick(big, DOWN, pick(small, UP, 1.0));
    let back = pick(big, UP, pick(small, DOWN, 1.0));
    let (a, b) = (ax * s, ay * s);
    let h = (a * a + b * b).sqrt() * back;
    pick(mask(ax == f64::INFINITY || ay == f64::INFINITY), f64::INFINITY, h)
}

/// The ground floor's `atan_unit` (atan t on [0, 1]) with its two cases as selects (the same operations, the same bits).
#[inline(always)]
fn atan_unit_select(t: f64) -> f64 {
    let upper = mask(t > TAN_PI_8);
    let folded = (t - 1.0) / (t + 1.0);
    let s = pick(upper, folded, t);
    let z = s * s;
    let a = s + s * z * polynomial(&ATAN, z);
    pick(upper, PIO4_HI + (a + PIO4_LO), a)
}

/// [`atan2`](crate::fastmath::atan2) for finite arguments, without the libm fallback for infinite
/// ones: the same bits for finite (y, x), signed zeros and the origin included; NaN for NaN. The
/// octant is a select of the constant and the sign of a: a, pi/2 - a, pi/2 + a, pi - a (with
/// pi/2 - a computed as PIO2_HI + (PIO2_LO + (-a)), which is the same rounding as
/// PIO2_HI + (PIO2_LO - a)).
#[inline(always)]
pub fn atan2_nofallback(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let steep = mask(ay > ax);
    let (num, den) = (pick(steep, ax, ay), pick(steep, ay, ax));
    let q = num / den;
    let t = pick(mask(den == 0.0), 0.0, q);
    let a = atan_unit_select(t);
    let west = mask(x.is_sign_negative());
    let hi = pick(steep, PIO2_HI, PI_HI);
    let lo = pick(steep, PIO2_LO, PI_LO);
    // + a only in the steep west octant; - a in the other two that add a constant
    let sa = pick(steep & west, a, -a);
    let turned = hi + (lo + sa);
    pick(steep | west, turned, a).copysign(y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fastmath::tests::{args, ulps, Lcg};
    use crate::fastmath::{atan, atan2, sin_cos, REDUCE_LIMIT};

    #[test]
    fn atan_ratio_within_two_ulp() {
        // atan_ratio(p, q) against the libm's atan of the exactly rounded quotient and of atan2.
        let mut g = Lcg(5);
        for _ in 0..400_000 {
            let q = g.unit() * 10f64.powi((g.unit() * 20.0) as i32 - 10);
            let p = q * (2.0 * g.unit() - 1.0);
            let e = ulps(atan_ratio(p, q), p.atan2(q));
            assert!(e <= 2.0, "atan_ratio({p}, {q}): {e} ulp");
        }
        assert_eq!(atan_ratio(-0.0, 1.0).to_bits(), (-0.0f64).to_bits());
        assert_eq!(atan_ratio(1.0, 1.0), core::f64::consts::FRAC_PI_4);
    }

    #[test]
    fn branch_free_forms_are_the_same_bits() {
        // sin_cos_nofallback is sin_cos wherever the latter does not fall back to the libm.
        for r in [1.0, 4.0, 30.0, 1000.0, 0.999 * REDUCE_LIMIT] {
            for x in args(r, 200_000) {
                let (a, b) = (sin_cos_nofallback(x), sin_cos(x));
                assert_eq!((a.0.to_bits(), a.1.to_bits()), (b.0.to_bits(), b.1.to_bits()), "sin_cos({x})");
            }
        }
        for k in -2000..2000 {
            let x = k as f64 * core::f64::consts::FRAC_PI_4;
            for x in [x, f64::from_bits(x.to_bits() + 1), f64::from_bits(x.to_bits().max(1) - 1)] {
                let (a, b) = (sin_cos_nofallback(x), sin_cos(x));
                assert_eq!((a.0.to_bits(), a.1.to_bits()), (b.0.to_bits(), b.1.to_bits()), "sin_cos({x})");
            }
        }
        // atan2_nofallback is atan2 for finite arguments, at every scale and octant.
        let mut g = Lcg(123);
        for _ in 0..400_000 {
            let (y, x) = (2.0 * g.unit() - 1.0, 2.0 * g.unit() - 1.0);
            let s = 10f64.powi((g.unit() * 600.0) as i32 - 300);
            for (y, x) in [(y, x), (y * s, x), (y, x * s), (y, y), (-y, y), (y, 0.0), (0.0, x), (-0.0, x), (y, -0.0)] {
                assert_eq!(atan2_nofallback(y, x).to_bits(), atan2(y, x).to_bits(), "atan2({y}, {x})");
                assert_eq!(atan2_nofallback(y, 1.0).to_bits(), atan(y).to_bits(), "atan({y})");
            }
        }
        let z = [0.0, -0.0, 1.0, -1.0, 5e-324, -5e-324, f64::MAX, -f64::MAX, TAN_PI_8, -TAN_PI_8];
        for y in z {
            for x in z {
                assert_eq!(atan2_nofallback(y, x).to_bits(), atan2(y, x).to_bits(), "atan2({y}, {x})");
            }
        }
        assert!(atan2_nofallback(f64::NAN, 1.0).is_nan() && atan2_nofallback(1.0, f64::NAN).is_nan());
        // hypot_select is hypot everywhere, the scaled ranges and infinities included.
        let mut g = Lcg(77);
        for _ in 0..200_000 {
            let (a, b) = (2.0 * g.unit() - 1.0, 2.0 * g.unit() - 1.0);
            let s = 10f64.powi((g.unit() * 640.0) as i32 - 320);
            for (a, b) in [(a, b), (a * s, b), (a, b * s), (a * s, b * s), (a, 0.0), (-0.0, b)] {
                assert_eq!(hypot_select(a, b).to_bits(), crate::fastmath::hypot(a, b).to_bits(), "hypot({a}, {b})");
            }
        }
        for a in [0.0, -0.0, 1.0, f64::MAX, -f64::MAX, 5e-324, f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
            for b in [0.0, -1.0, f64::MAX, 5e-324, f64::INFINITY, f64::NAN] {
                assert_eq!(hypot_select(a, b).to_bits(), crate::fastmath::hypot(a, b).to_bits(), "hypot({a}, {b})");
            }
        }
    }
}
