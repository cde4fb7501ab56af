//! Azimuthal equidistant projection (Lambers 2016, section 3.5; Snyder 1987, ch. 25).
//!
//! ```text
//! sphere -> disc:  r = theta / pi            disc -> sphere:  theta = pi r
//! ```
//! with theta the colatitude. One hemisphere fills the disc with the extra factor 2.
//!
//! Distances from the centre are kept; neither equal-area nor conformal.

use core::f64::consts::PI;

use crate::real::Real;

/// r(theta) for the whole sphere.
#[inline(always)]
pub fn radius<T: Real>(theta: T) -> T {
    theta.scale(1.0 / PI)
}

/// theta(r) for the whole sphere, 0 <= r <= 1.
#[inline(always)]
pub fn colatitude<T: Real>(r: T) -> T {
    r.scale(PI)
}

/// `1 - r^2` of the hemisphere radius `2 theta / pi` as a function of the latitude:
/// `1 - r = 2 lat / pi`, `1 - r^2 = (1 - r)(2 - (1 - r))`, 0 exactly on the equator.
#[inline(always)]
pub fn hemisphere_rim_gap<T: Real>(lat: T) -> T {
    let d = lat.scale(2.0 / PI);
    d * (T::cst(2.0) - d)
}

/// `1 - r^2` of the whole-sphere radius `theta / pi` as a function of `p = pi - theta`, the
/// angular distance from the opposite pole: `1 - r = p / pi`, 0 exactly at the pole.
#[inline(always)]
pub fn sphere_rim_gap<T: Real>(p: T) -> T {
    let d = p.scale(1.0 / PI);
    d * (T::cst(2.0) - d)
}
