//! Stereographic projection (Lambers 2016, section 3.2; Snyder 1987, ch. 21).
//!
//! ```text
//! hemisphere -> disc:  r = tan(theta/2)      disc -> hemisphere:  theta = 2 atan(r)
//! ```
//! with theta the colatitude; the equator is the unit circle, so no scale factor is needed.
//!
//! Conformal (D_I = 1). It cannot take the whole sphere (the opposite pole goes to infinity).

use crate::real::Real;

/// r(theta), 0 <= theta <= pi/2.
#[inline(always)]
pub fn radius<T: Real>(theta: T) -> T {
    theta.scale(0.5).tan()
}

/// theta(r), 0 <= r <= 1.
#[inline(always)]
pub fn colatitude<T: Real>(r: T) -> T {
    r.atan().scale(2.0)
}

/// `1 - r^2` as a function of the latitude: with t = tan(lat/2), r = tan(pi/4 - lat/2) =
/// (1 - t)/(1 + t), so `1 - r^2 = 4t / (1 + t)^2`: 0 exactly on the equator, with its relative
/// precision next to it (for the singular corners, `crate::layout::corner`).
#[inline(always)]
pub fn hemisphere_rim_gap<T: Real>(lat: T) -> T {
    let t = lat.scale(0.5).tan();
    t.scale(4.0) / (T::cst(1.0) + t).sq()
}
