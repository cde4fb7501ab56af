//! Fong's mixture of the Lambert and stereographic projections (Lambers 2016, section 3.4;
//! Fong 2014), restricted to the hemisphere as in the paper.
//!
//! ```text
//! hemisphere -> disc:  r = sqrt(1 + beta) tan(theta/2) / sqrt(1 + beta tan^2(theta/2))
//! disc -> hemisphere:  theta = 2 atan(r / sqrt(1 + beta (1 - r^2)))
//! ```
//! with theta the colatitude and 0 <= beta <= 1: beta = 0 is the stereographic projection,
//! beta = 1 the hemisphere Lambert projection. The paper uses beta = 0.4 (its Figure 7).
//! `1 - r^2` is computed as `(1 - r)(1 + r)`.

use crate::real::Real;

/// r(theta), 0 <= theta <= pi/2.
#[inline(always)]
pub fn radius<T: Real>(theta: T, beta: f64) -> T {
    let t = theta.scale(0.5).tan();
    t.scale((1.0 + beta).sqrt()) / (T::cst(1.0) + t.sq().scale(beta)).sqrt()
}

/// theta(r), 0 <= r <= 1.
#[inline(always)]
pub fn colatitude<T: Real>(r: T, beta: f64) -> T {
    let one_minus_r2 = (T::cst(1.0) - r) * (T::cst(1.0) + r);
    (r / (T::cst(1.0) + one_minus_r2.scale(beta)).sqrt()).atan().scale(2.0)
}

/// `1 - r^2` as a function of the latitude: with tau = tan(theta/2) (the stereographic radius),
/// `1 - r^2 = (1 - tau^2) / (1 + beta tau^2)`, and `1 - tau^2` in the stereographic projection's
/// cancellation-free form: 0 exactly on the equator, with its relative precision next to it.
#[inline(always)]
pub fn hemisphere_rim_gap<T: Real>(lat: T, beta: f64) -> T {
    let tau = super::stereographic::radius(crate::sphere_disc::colatitude_of(lat));
    super::stereographic::hemisphere_rim_gap(lat) / (T::cst(1.0) + tau.sq().scale(beta))
}
