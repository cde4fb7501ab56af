//! Breusing harmonic mean of the Lambert and stereographic projections (Lambers 2016,
//! section 3.3; Young 1920).
//!
//! ```text
//! sphere -> disc:  r = tan(theta/4)          disc -> sphere:  theta = 4 atan(r)
//! ```
//! with theta the colatitude. One hemisphere fills the disc with the extra factor
//! 1/(sqrt2 - 1) = sqrt2 + 1 (tan(pi/8) = sqrt2 - 1).
//!
//! Neither equal-area nor conformal; moderate distortion of both.

use crate::real::Real;

/// r(theta) for the whole sphere.
#[inline(always)]
pub fn radius<T: Real>(theta: T) -> T {
    theta.scale(0.25).tan()
}

/// theta(r) for the whole sphere, 0 <= r <= 1.
#[inline(always)]
pub fn colatitude<T: Real>(r: T) -> T {
    r.atan().scale(4.0)
}

/// `1 - r^2` of the hemisphere radius `(1 + sqrt2) tan(theta/4)` as a function of the latitude:
/// with t = tan(lat/4) and tan(pi/8) = sqrt2 - 1, `1 - r = 2 sqrt2 t / (1 + (sqrt2 - 1) t)`, and
/// `1 - r^2 = (1 - r)(2 - (1 - r))`: 0 exactly on the equator, with its relative precision.
#[inline(always)]
pub fn hemisphere_rim_gap<T: Real>(lat: T) -> T {
    use core::f64::consts::SQRT_2;
    let t = lat.scale(0.25).tan();
    let d = t.scale(2.0 * SQRT_2) / (T::cst(1.0) + t.scale(SQRT_2 - 1.0));
    d * (T::cst(2.0) - d)
}

/// `1 - r^2` of the whole-sphere radius `tan(theta/4)` as a function of `p = pi - theta`, the
/// angular distance from the opposite pole: with t = tan(p/4), r = (1 - t)/(1 + t) and
/// `1 - r^2 = 4t / (1 + t)^2`, 0 exactly at the pole.
#[inline(always)]
pub fn sphere_rim_gap<T: Real>(p: T) -> T {
    let t = p.scale(0.25).tan();
    t.scale(4.0) / (T::cst(1.0) + t).sq()
}
