//! Elliptical arc map (Lambers 2016, section 2.4; Nowell 2005; inverse after Fong 2015,
//! arXiv:1509.06344).
//!
//! Lines of constant x and of constant y in the square become ellipse arcs in the disc.
//!
//! ```text
//! square -> disc:  u = x sqrt(1 - y^2/2),   v = y sqrt(1 - x^2/2)
//! disc -> square:  x = 1/2 sqrt(2 + u^2 - v^2 + 2 sqrt2 u) - 1/2 sqrt(2 + u^2 - v^2 - 2 sqrt2 u)
//!                  (y likewise with u and v exchanged)
//! ```
//!
//! **Rewritten for precision.** The difference of square roots is rationalised,
//! `x = 2 sqrt2 u / (sqrt(P) + sqrt(M))` with `P = (sqrt2 + |u|)^2 - v^2`, `M = (sqrt2 - |u|)^2 - v^2`,
//! and M is factored as `(sqrt2 - |u| - |v|) (sqrt2 - |u| + |v|)`. The first factor vanishes at the
//! square's corners (the disc points (+-1/sqrt2, +-1/sqrt2)); it is computed with sqrt 2 in two
//! parts and an exact sum |u| + |v|, so it carries full relative precision right up to the corner.
//! What remains next to a corner is the map's own square-root conditioning: an input perturbation
//! d moves the output by about sqrt(d).
//!
//! A disc point on the rim to rounding (within 4 ulp) goes exactly onto the border point it is
//! the image of, so a border point's round trip square -> disc -> square comes back to rounding
//! even next to a corner.
//!
//! Neither equal-area nor conformal. Exact at the centre, on the axes and at the corners.

use core::f64::consts::SQRT_2;

use super::squircle::RIM_ULPS;
use crate::eft::one_minus_norm2;
use crate::real::Real;

/// sqrt 2 = SQRT_2 + SQRT_2_LO to about 2^-106.
pub(crate) const SQRT_2_LO: f64 = -9.667293313452913e-17;

/// |u| + |v| above this is next to a corner (sqrt 2 there); below it a rim point's image is
/// well conditioned and needs no exact rim test.
pub(crate) const NEAR_CORNER_SUM: f64 = 1.3;

/// sqrt2 - (a + b) for a, b >= 0, accurate also when a + b is close to sqrt 2.
#[inline(always)]
fn sqrt2_minus_sum<T: Real>(a: T, b: T) -> T {
    // Knuth's two-sum: s + e == a + b exactly.
    let s = a + b;
    let bb = s - a;
    let e = (a - (s - bb)) + (b - bb);
    // SQRT_2 - s is exact (Sterbenz) where it matters, i.e. when s is close to sqrt 2.
    (T::cst(SQRT_2) - s) + (T::cst(SQRT_2_LO) - e)
}

/// One coordinate of disc -> square: the output along `a`'s axis, `b` being the other input.
#[inline(always)]
fn coordinate<T: Real>(a: T, b: T) -> T {
    a.scale(2.0 * SQRT_2) / denominator(a, b)
}

/// sqrt(P) + sqrt(M) of the coordinate along `a`'s axis (between 2 and 2 sqrt 2 + 1 in the disc).
#[inline(always)]
pub(crate) fn denominator<T: Real>(a: T, b: T) -> T {
    denominator_from(a, b, sqrt2_minus_sum(a.abs(), b.abs()))
}

/// [`denominator`] with `m1 = sqrt2 - |a| - |b|` given.
#[inline(always)]
fn denominator_from<T: Real>(a: T, b: T, m1: T) -> T {
    let (aa, ab) = (a.abs(), b.abs());
    let p = (T::cst(SQRT_2) + aa - ab) * (T::cst(SQRT_2) + aa + ab);
    let m1 = if m1.value() > 0.0 { m1 } else { T::cst(0.0) };
    let m = m1 * (T::cst(SQRT_2) - aa + ab);
    let root_m = if m.value() > 0.0 { m.sqrt() } else { T::cst(0.0) };
    p.sqrt() + root_m
}

/// Disc -> square. Expects a point of the closed unit disc.
#[inline(always)]
pub fn disc_to_square<T: Real>(u: T, v: T) -> (T, T) {
    let (x, y) = (coordinate(u, v), coordinate(v, u));
    // Only next to a corner (|u| + |v| close to sqrt 2) does the rim need the exact test.
    if u.value().abs() + v.value().abs() < NEAR_CORNER_SUM {
        return (x, y);
    }
    onto_border(u, v, x, y, one_minus_norm2(u.value(), v.value()), false)
}

/// [`disc_to_square`] next to a corner, for a caller that knows the point's distance to the
/// corner better than the point's rounded coordinates do (the sphere layouts,
/// `crate::layout::corner`): `g = 1 - u^2 - v^2` and `e = |v| - |u|`, each to its own relative
/// precision. The vanishing factor is then `sqrt2 - |u| - |v| = (2g + e^2) / (sqrt2 + |u| + |v|)`
/// (as (|u| + |v|)^2 = 2(1 - g) - e^2), with the precision of g and e; the corner is exact.
#[inline]
pub fn disc_to_square_near_corner<T: Real>(u: T, v: T, g: T, e: T) -> (T, T) {
    let (au, av) = (u.abs(), v.abs());
    let m1 = (g.scale(2.0) + e.sq()) / ((T::cst(SQRT_2) + au) + av);
    let coordinate = |a: T, b: T| a.scale(2.0 * SQRT_2) / denominator_from(a, b, m1);
    let (x, y) = (coordinate(u, v), coordinate(v, u));
    // g is exact to its relative precision: only g = 0 is the rim (a tiny g is a point inside
    // the corner by about sqrt(g), not a rounding of the rim point)
    let rim = if g.value() > 0.0 { f64::INFINITY } else { 0.0 };
    onto_border(u, v, x, y, rim, e.value() == 0.0)
}

/// A point on the rim to rounding (|rim| = |1 - u^2 - v^2| within 4 ulp) next to a corner
/// exactly onto the border (onto the corner if `diagonal`: the caller knows the point to be on
/// the diagonal exactly, which its rounded coordinates may not be).
#[inline(always)]
fn onto_border<T: Real>(u: T, v: T, x: T, y: T, rim: f64, diagonal: bool) -> (T, T) {
    if rim.abs() > RIM_ULPS {
        return (x, y);
    }
    // A point on the rim to rounding (the inverse image of a border point is one, within
    // [-1, 2.5] ulp): the value is the border point whose image it is, (sgn u, sqrt2 v) for
    // |u| >= |v| (the border x = +-1 goes to u = sqrt(1 - y^2/2), v = y/sqrt2), else
    // (sqrt2 u, sgn v); otherwise next to a corner the rounding of the rim point's radius,
    // amplified by the square root, would move the result along the border by up to 1e-8.
    // The derivative is the formula's.
    let (uv, vv) = (u.value(), v.value());
    let root2 = |t: f64| (t * SQRT_2 + t * SQRT_2_LO).clamp(-1.0, 1.0);
    let (bx, by) = if diagonal {
        (uv.signum(), vv.signum())
    } else if uv.abs() >= vv.abs() { (uv.signum(), root2(vv)) } else { (root2(uv), vv.signum()) };
    (x + T::cst(bx - x.value()), y + T::cst(by - y.value()))
}

/// Square -> disc. Expects a point of the closed unit square.
#[inline(always)]
pub fn square_to_disc<T: Real>(x: T, y: T) -> (T, T) {
    let u = x * (T::cst(1.0) - y.sq().scale(0.5)).sqrt();
    let v = y * (T::cst(1.0) - x.sq().scale(0.5)).sqrt();
    (u, v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sqrt2_split_is_right() {
        // SQRT_2^2 + 2 SQRT_2 SQRT_2_LO == 2 to about 1e-32: check with an exact product split.
        let hi = SQRT_2;
        let err = hi.mul_add(hi, -2.0) + 2.0 * hi * SQRT_2_LO;
        assert!(err.abs() < 1e-31, "{err}");
    }

    #[test]
    fn corners_axes_centre() {
        let s = core::f64::consts::FRAC_1_SQRT_2;
        let (x, y) = disc_to_square(s, -s);
        assert!((x - 1.0).abs() < 1e-8 && (y + 1.0).abs() < 1e-8, "{x} {y}");
        // Raw formula: 1 + ulp here; Method::disc_to_square puts it back on the edge.
        let (x, y) = disc_to_square(1.0, 0.0);
        assert!((x - 1.0).abs() <= 2.0 * f64::EPSILON && y == 0.0);
        assert_eq!(disc_to_square(0.0, 0.0), (0.0, 0.0));
        let (u, v) = square_to_disc(1.0, 1.0);
        assert!((u - s).abs() < 2e-16 && (v - s).abs() < 2e-16);
    }
}
