//! Fernandez-Guasti squircle map, after Fong (Lambers 2016, section 2.3; Fong 2014, Bridges
//! 2014 pp. 103-110; Fernandez-Guasti 1992, doi:10.1080/0020739920230607).
//!
//! The circle of radius s goes to Fernandez-Guasti's squircle `s^2 x^2 y^2 - (x^2 + y^2) + s^2 = 0`
//! of squareness s (the curve with s = k), so the disc radius of a square point is
//! `r = sqrt(x^2 + y^2 - x^2 y^2)`; rays are kept.
//!
//! ```text
//! square -> disc:  t = sqrt(x^2 + y^2),  k = x y / t,   (u, v) = (x, y) * sqrt(1 - k^2)
//! disc -> square:  A = u^2 + v^2,  q = 4 u^2 v^2 / A,   (x, y) = (u, v) * sqrt(2 / (1 + sqrt(1 - q)))
//! ```
//!
//! **Rewritten for precision.** The paper's disc -> square form
//! `w = sgn(uv)/sqrt2 sqrt(A - sqrt(A (A - 4u^2v^2)))`, `(x, y) = (w/v, w/u)` cancels
//! catastrophically near the axes (the published code is off by up to a whole unit there) and
//! divides 0/0 at the diagonal rim point (1/sqrt 2, 1/sqrt 2). Rationalising the difference,
//! `A - sqrt(D) = 4 A u^2 v^2 / (A + sqrt(D))`, gives the cancellation-free factor above;
//! q is computed as `A sin^2(2 phi)` from the unit direction, which neither underflows nor
//! exceeds 1 by more than rounding.
//!
//! `1 - q` is evaluated as `(1 - A) + ((u - v)(u + v))^2 / A`, a sum of two terms >= 0 with
//! `1 - A` from the exact squares, so it keeps full relative precision next to the corners,
//! where it vanishes.
//!
//! Neither equal-area nor conformal. The corners are square-root singular: next to a corner the
//! forward map amplifies an input perturbation d to about sqrt(d) (about 1e-8 for one rounding
//! of the input); the corners themselves are exact. A disc point on the rim to rounding (within
//! 4 ulp) goes exactly onto the border point of its ray, so a border point's round trip
//! square -> disc -> square comes back to rounding even next to a corner.

use crate::eft::one_minus_norm2;
use crate::real::Real;

/// Disc -> square. Expects a point of the closed unit disc.
#[inline(always)]
pub fn disc_to_square<T: Real>(u: T, v: T) -> (T, T) {
    let h = u.hypot(v);
    if h.value() == 0.0 {
        return (u, v);
    }
    // 1 - q = (1 - h^2) + h^2 cos^2(2 phi): two terms >= 0, so no cancellation next to the
    // corners, where q -> 1; cos(2 phi) h = (u - v)(u + v)/h.
    let c = (u - v) * (u + v) / h;
    let w = T::cst(1.0) - u.sq() - v.sq();
    let one_minus_q = w + c.sq();
    if one_minus_q.value() >= NEAR_CORNER {
        // Away from the corners the rounding of 1 - h^2 (a few eps) moves g by about eps/sqrt(1 - q).
        let g = (T::cst(2.0) / (T::cst(1.0) + one_minus_q.sqrt())).sqrt();
        return (u * g, v * g);
    }
    // Next to a corner: 1 - h^2 from the exact squares (eft), so 1 - q keeps its relative
    // precision as it vanishes.
    let rim = one_minus_norm2(u.value(), v.value());
    let w = w + T::cst(rim.max(0.0) - w.value());
    near_corner(u, v, w, c, rim, false)
}

/// [`disc_to_square`] next to a corner, for a caller that knows the point's distance to the
/// corner better than the point's rounded coordinates do (the sphere layouts,
/// `crate::layout::corner`): `g = 1 - u^2 - v^2` and `e = |v| - |u|`, each to its own relative
/// precision; then `1 - q = g + (e (|u| + |v|) / h)^2` keeps the precision of g and e, and the
/// corner (g = e = 0) is exact.
#[inline]
pub fn disc_to_square_near_corner<T: Real>(u: T, v: T, g: T, e: T) -> (T, T) {
    let h = u.hypot(v);
    let c = -(e * (u.abs() + v.abs())) / h;
    let w = if g.value() > 0.0 { g } else { g + T::cst(-g.value()) };
    // g is exact to its relative precision: only g = 0 is the rim (a g of 1e-20 is a point 5e-11
    // inside the corner, not a rounding of the rim point)
    let rim = if g.value() > 0.0 { f64::INFINITY } else { 0.0 };
    near_corner(u, v, w, c, rim, e.value() == 0.0)
}

/// The factor sqrt(2 / (1 + sqrt(1 - q))) from `w = 1 - h^2 >= 0` and `c = cos(2 phi) h`, and a
/// point with |rim| = |1 - h^2| within 4 ulp onto the border (onto the corner if `diagonal`: the
/// caller knows the point to be on the diagonal exactly, which its rounded coordinates may not
/// be).
#[inline(always)]
fn near_corner<T: Real>(u: T, v: T, w: T, c: T, rim: f64, diagonal: bool) -> (T, T) {
    let root = (w + c.sq()).sqrt();
    let g = (T::cst(2.0) / (T::cst(1.0) + root)).sqrt();
    let (x, y) = (u * g, v * g);
    if rim.abs() > RIM_ULPS {
        return (x, y);
    }
    // A point on the rim to rounding (the inverse image of a border point is one, within
    // [-1, 2.5] ulp): the value is the border point on its ray, (sgn u, v/|u|) or (u/|v|, sgn v),
    // exact; otherwise the rounding of the rim point's radius, amplified by the square root,
    // would move the result along the border by up to 1e-8. The derivative is the formula's.
    let (au, av) = (u.value().abs(), v.value().abs());
    let (bx, by) = if diagonal {
        (u.value().signum(), v.value().signum())
    } else if au >= av {
        (u.value().signum(), v.value() / au)
    } else {
        (u.value() / av, v.value().signum())
    };
    (x + T::cst(bx - x.value()), y + T::cst(by - y.value()))
}

/// 1 - q below this is "next to a corner" (the disc points within about 0.1 of a corner's
/// image): only there is 1 - h^2 evaluated exactly and the rim put on the border.
pub(crate) const NEAR_CORNER: f64 = 1.0 / 16.0;

/// |1 - u^2 - v^2| at most this is the rim (4 ulp of 1).
pub(crate) const RIM_ULPS: f64 = 4.0 * f64::EPSILON;

/// Square -> disc. Expects a point of the closed unit square.
#[inline(always)]
pub fn square_to_disc<T: Real>(x: T, y: T) -> (T, T) {
    let t = x.hypot(y);
    if t.value() == 0.0 {
        return (x, y);
    }
    let k = x * (y / t);
    let f = (T::cst(1.0) - k.sq()).sqrt();
    (x * f, y * f)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn diagonal_rim_point_is_the_corner_not_nan() {
        let s = core::f64::consts::FRAC_1_SQRT_2 * (1.0 - f64::EPSILON);
        let (x, y) = disc_to_square(s, s);
        assert!((x - 1.0).abs() < 1e-7 && (y - 1.0).abs() < 1e-7, "{x} {y}");
        // Near the axis the paper's form cancels; ours keeps full relative precision.
        let (x, y) = disc_to_square(0.5, 1e-9);
        assert!((x - 0.5).abs() < 1e-16 && (y / 1e-9 - 1.0).abs() < 1e-15, "{x} {y}");
    }
}
