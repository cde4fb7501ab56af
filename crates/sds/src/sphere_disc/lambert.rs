//! Lambert azimuthal equal-area projection (Lambers 2016, section 3.1; Snyder 1987, ch. 24).
//!
//! ```text
//! sphere -> disc:  r = sin(theta/2)        disc -> sphere:  theta = 2 asin(r)
//! ```
//! with theta the colatitude. One hemisphere fills the disc with the extra factor sqrt 2
//! (`r = sqrt2 sin(theta/2)`, `theta = 2 asin(r/sqrt2)`).
//!
//! Equal-area (D_A = 1). Whole sphere: the opposite pole is spread over the rim, where
//! dr/dtheta = 0: a disc point one ulp from the rim stands for a band about 3e-8 rad wide, so a
//! round trip that starts on the sphere next to the opposite pole is limited to that.

use crate::real::Real;

/// r(theta) for the whole sphere.
#[inline(always)]
pub fn radius<T: Real>(theta: T) -> T {
    theta.scale(0.5).sin()
}

/// theta(r) for the whole sphere, 0 <= r <= 1.
#[inline(always)]
pub fn colatitude<T: Real>(r: T) -> T {
    r.asin().scale(2.0)
}

/// theta of the disc point (u, v) for the whole sphere, with r = |(u, v)|.
///
/// Next to the rim `2 asin(r)` is ill-conditioned in r, and r = hypot(u, v) has already rounded:
/// the exact input's 1 - r^2 would be lost (an error of up to 1e-8 rad). There we use
/// `theta = 2 atan2(r, sqrt(1 - u^2 - v^2))` with `1 - u^2 - v^2` formed from the exact squares,
/// so theta is right to rounding for the exact f64 disc point.
#[inline]
pub fn colatitude_of_point<T: Real>(u: T, v: T, r: T) -> T {
    super::asin_of_point(u, v, r).scale(2.0)
}

/// `1 - r^2` of the hemisphere radius `sqrt2 sin(theta/2)` as a function of the latitude
/// (`r^2 = 1 - cos theta = 1 - sin(lat)`): `sin(lat)`, 0 exactly on the equator, with its relative
/// precision next to it (for the singular corners, `crate::layout::corner`).
#[inline(always)]
pub fn hemisphere_rim_gap<T: Real>(lat: T) -> T {
    lat.sin()
}

/// `1 - r^2` of the whole-sphere radius `sin(theta/2)` as a function of `p = pi - theta`, the
/// angular distance from the opposite pole: `cos^2(theta/2) = sin^2(p/2)`, 0 exactly at the pole.
#[inline(always)]
pub fn sphere_rim_gap<T: Real>(p: T) -> T {
    p.scale(0.5).sin().sq()
}
