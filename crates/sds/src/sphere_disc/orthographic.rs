//! Orthographic projection of one hemisphere (Snyder 1987, ch. 20, eq. 20-3 and 20-14 with R = 1
//! and the polar aspect; PROJ's `+proj=ortho`). Not in Lambers 2016: added for graphics, where it
//! is Malley's method (Pharr, Jakob, Humphreys, "Physically Based Rendering", 3rd ed., sec. 13.6.3):
//! a uniform point of the disc lifted straight up onto the hemisphere is a cosine-weighted
//! direction, so `hemisphere/orthographic/shirley` turns uniform square samples into
//! cosine-weighted hemisphere samples.
//!
//! ```text
//! hemisphere -> disc:  r = sin(theta)          disc -> hemisphere:  theta = asin(r)
//! ```
//! with theta the colatitude; the equator is the unit circle, so no scale factor is needed. In
//! Cartesian form the disc point is the unit vector's horizontal part: (u, v) = (x, y) of the
//! direction up to the disc's turn, and z = cos(theta) = sqrt(1 - u^2 - v^2).
//!
//! Distortion (Tissot): the scale along the parallels is k = r / sin(theta) = 1 and along the
//! meridians h = dr/dtheta = cos(theta), so the area scale of disc over hemisphere is cos(theta)
//! (the area ratio D_A = 2 cos(theta), with R = 1/2 of docs/conventions.md), the cosine weight.
//! Neither equal-area nor conformal. It cannot take the whole sphere (both hemispheres would land
//! on the same disc).
//!
//! Accuracy: the rim is flat (h = 0 at the equator, the catalogue's `flat_at_rim`): one ulp of
//! the disc radius next to the rim stands for about sqrt(2 * 2^-53) = 1.5e-8 rad of latitude, so
//! a round trip started on the hemisphere next to its equator is limited to that by the disc
//! point's rounding, not by these formulas. [`colatitude_of_point`] is right to rounding for the
//! exact f64 disc point.

use core::f64::consts::FRAC_PI_2;

use crate::real::Real;

/// r(theta), 0 <= theta <= pi/2.
#[inline(always)]
pub fn radius<T: Real>(theta: T) -> T {
    theta.sin()
}

/// r of the latitude lat = pi/2 - theta, 0 <= lat <= pi/2: `cos(lat)`. Next to the rim this
/// keeps the relative accuracy of lat, which theta = pi/2 - lat in f64 loses (dr/dlat = -sin(lat)
/// would be off by 1e-16 absolute, 1e-7 relative at lat = 1e-9: Tissot's h and b there). The
/// f64 value pi/2 is the pole: r = 0 there.
#[inline(always)]
pub fn radius_of_latitude<T: Real>(lat: T) -> T {
    let r = lat.cos();
    if lat.value() == FRAC_PI_2 {
        // the f64 pi/2 is the pole (docs/mappings.md): r = 0 exactly, the derivative kept
        r - T::cst(r.value())
    } else {
        r
    }
}

/// theta(r), 0 <= r <= 1.
#[inline(always)]
pub fn colatitude<T: Real>(r: T) -> T {
    r.asin()
}

/// theta of the disc point (u, v), with r = |(u, v)|.
///
/// Next to the rim `asin(r)` is ill-conditioned in r, and r = hypot(u, v) has already rounded:
/// the exact input's 1 - r^2 would be lost (an error of up to 1e-8 rad). There we use
/// `theta = atan2(r, sqrt(1 - u^2 - v^2))` with `1 - u^2 - v^2` formed from the exact squares,
/// so theta is right to rounding for the exact f64 disc point ([`super::asin_of_point`], shared with the
/// whole-sphere Lambert rim).
#[inline]
pub fn colatitude_of_point<T: Real>(u: T, v: T, r: T) -> T {
    super::asin_of_point(u, v, r)
}

/// `1 - r^2` of the radius `sin(theta) = cos(lat)` as a function of the latitude: `sin^2(lat)`,
/// 0 exactly on the equator, with its relative precision next to it (for the singular corners,
/// `crate::layout::corner`).
#[inline(always)]
pub fn hemisphere_rim_gap<T: Real>(lat: T) -> T {
    lat.sin().sq()
}

