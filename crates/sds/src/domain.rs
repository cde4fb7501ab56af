//! The closed domains and the two rules for rounding spill-over.
//!
//! Membership tests are on values in `f64`: the disc is `u*u + v*v <= 1` (so `1 + ulp` on an axis
//! is outside), the square `|x| <= 1 && |y| <= 1`. Every forward and inverse output passes through a
//! `clamp_*` here, so every output satisfies the very predicate the opposite direction checks: a
//! forward result always has an inverse.
//!
//! **Inputs: the 4-ulp rule.** An input at most 4 ulp outside a closed domain is rounding, not a
//! user error (cos and sin of 45 degrees give the disc point (0.7071067811865476,
//! -0.7071067811865476), whose `u*u + v*v` is 1 + 2^-52): it is taken as the boundary point.
//! Farther out is NaN. "4 ulp" is, in the input's own dtype (eps = 2^-52 for f64, 2^-23 for f32
//! inputs, whose ulps are those of f32):
//!
//! ```text
//! disc:      u*u + v*v <= (1 + 4 eps)^2  (in f64 arithmetic, 1 + 8 eps for f64 inputs: the radius
//!                                      at most 1 + 4 eps, exact on the axes, elsewhere the sum's
//!                                      own rounding blurs the line by an ulp), pulled onto the
//!                                      rim by clamp_disc
//! square:    |x| <= 1 + 4 eps, |y| <= 1 + 4 eps, clamped to +-1 each
//! latitude:  |lat| <= pi/2 + 4 eps    (radians: the ulp of pi/2 is eps; f32 inputs from the f32
//!                                      pi/2, 1.5707964; in degrees 90 + 4 ulp(90) = 90 + 256 eps),
//!                                      clamped to +-pi/2
//! ```
//!
//! The constants below are the one definition: the generic code ([`snap_disc`], [`snap_square`],
//! [`snap_lat`]) and the slice kernels (which send the points between the closed
//! domain and the slack line to the generic code) use them.

use crate::real::Real;

/// Is (u, v) in the closed unit disc? NaN is not.
#[inline(always)]
pub fn in_disc(u: f64, v: f64) -> bool {
    u * u + v * v <= 1.0
}

/// Is (x, y) in the closed unit square? NaN is not.
#[inline(always)]
pub fn in_square(x: f64, y: f64) -> bool {
    x.abs() <= 1.0 && y.abs() <= 1.0
}

/// How many ulp outside a closed domain an input is still taken as the boundary point.
pub const SLACK_ULPS: f64 = 4.0;

/// The slack line of the disc for inputs with machine epsilon `eps`: `u*u + v*v` at most this,
/// `(1 + 4 eps)^2` rounded to f64 (1 + 8 eps for f64 inputs, 1 + 8 eps + 16 eps^2 for f32).
pub const fn disc_slack(eps: f64) -> f64 {
    square_slack(eps) * square_slack(eps)
}

/// The slack line of the square for inputs with machine epsilon `eps`: `|x|` at most this.
pub const fn square_slack(eps: f64) -> f64 {
    1.0 + SLACK_ULPS * eps
}

/// f64 inputs: `u*u + v*v <= DISC_SLACK`.
pub const DISC_SLACK: f64 = disc_slack(f64::EPSILON);
/// f32 inputs: `u*u + v*v <= DISC_SLACK_F32` (on the widened values).
pub const DISC_SLACK_F32: f64 = disc_slack(f32::EPSILON as f64);
/// f64 inputs: `|x| <= SQUARE_SLACK`.
pub const SQUARE_SLACK: f64 = square_slack(f64::EPSILON);
/// f32 inputs: `|x| <= SQUARE_SLACK_F32`.
pub const SQUARE_SLACK_F32: f64 = square_slack(f32::EPSILON as f64);
/// f64 latitudes in radians: `|lat| <= LAT_SLACK` (pi/2 lies in [1, 2), its ulp is eps).
pub const LAT_SLACK: f64 = core::f64::consts::FRAC_PI_2 + SLACK_ULPS * f64::EPSILON;
/// f32 latitudes in radians, from the f32 pi/2 (1.5707964, above the true pi/2).
pub const LAT_SLACK_F32: f64 = core::f32::consts::FRAC_PI_2 as f64 + SLACK_ULPS * f32::EPSILON as f64;
/// f64 latitudes in degrees (90 lies in [64, 128), its ulp is 64 eps).
pub const LAT_DEG_SLACK: f64 = 90.0 + SLACK_ULPS * 64.0 * f64::EPSILON;
/// f32 latitudes in degrees.
pub const LAT_DEG_SLACK_F32: f64 = 90.0 + SLACK_ULPS * 64.0 * f32::EPSILON as f64;

/// Is (u, v) in the closed disc or within the f64 slack of it? NaN is not.
#[inline(always)]
pub fn near_disc(u: f64, v: f64) -> bool {
    u * u + v * v <= DISC_SLACK
}

/// Is (x, y) in the closed square or within the f64 slack of it? NaN is not.
#[inline(always)]
pub fn near_square(x: f64, y: f64) -> bool {
    x.abs() <= SQUARE_SLACK && y.abs() <= SQUARE_SLACK
}

/// A disc input by the 4-ulp rule (f64): itself inside the closed disc, the nearest point of it
/// within the slack, None farther out (and for NaN).
#[inline(always)]
pub fn snap_disc<T: Real>(u: T, v: T) -> Option<(T, T)> {
    if in_disc(u.value(), v.value()) {
        Some((u, v))
    } else if near_disc(u.value(), v.value()) {
        Some(pull_into_disc(u, v))
    } else {
        None
    }
}

/// A square input by the 4-ulp rule (f64): clamped onto the border within the slack, None
/// farther out (and for NaN).
#[inline(always)]
pub fn snap_square<T: Real>(x: T, y: T) -> Option<(T, T)> {
    if near_square(x.value(), y.value()) {
        Some(clamp_square(x, y))
    } else {
        None
    }
}

/// A latitude in radians by the 4-ulp rule (f64): clamped to +-pi/2 within the slack, None
/// farther out (and for NaN).
#[inline(always)]
pub fn snap_lat<T: Real>(lat: T) -> Option<T> {
    let v = lat.value();
    if v.abs() <= core::f64::consts::FRAC_PI_2 {
        Some(lat)
    } else if v.abs() <= LAT_SLACK {
        Some(T::cst(core::f64::consts::FRAC_PI_2.copysign(v)))
    } else {
        None
    }
}

/// An f32 disc input widened to f64 by the f32 4-ulp rule: a point within [`DISC_SLACK_F32`] is
/// pulled onto the rim (then inside the f64 disc); farther out it stays as it is (and is NaN
/// downstream).
#[inline(always)]
pub fn widen_disc_f32(u: f32, v: f32) -> (f64, f64) {
    let (u, v) = (u as f64, v as f64);
    let n2 = u * u + v * v;
    if n2 > 1.0 && n2 <= DISC_SLACK_F32 {
        pull_into_disc(u, v)
    } else {
        (u, v)
    }
}

/// An f32 square input widened to f64 by the f32 4-ulp rule: each coordinate within
/// [`SQUARE_SLACK_F32`] clamped to +-1 (only if both are within it).
#[inline(always)]
pub fn widen_square_f32(x: f32, y: f32) -> (f64, f64) {
    let (x, y) = (x as f64, y as f64);
    if x.abs() <= SQUARE_SLACK_F32 && y.abs() <= SQUARE_SLACK_F32 {
        clamp_square(x, y)
    } else {
        (x, y)
    }
}

/// Put a point that rounding pushed just past the square's edge back on it.
#[inline(always)]
pub fn clamp_square<T: Real>(x: T, y: T) -> (T, T) {
    (clamp_unit(x), clamp_unit(y))
}

/// Clamp one coordinate to [-1, 1], keeping the derivative where it is inside.
#[inline(always)]
pub fn clamp_unit<T: Real>(x: T) -> T {
    let v = x.value();
    if v > 1.0 {
        T::cst(1.0)
    } else if v < -1.0 {
        T::cst(-1.0)
    } else {
        x
    }
}

/// Put a point that rounding pushed just past the unit circle back on (or just inside) it.
#[inline(always)]
pub fn clamp_disc<T: Real>(u: T, v: T) -> (T, T) {
    if in_disc(u.value(), v.value()) {
        return (u, v);
    }
    pull_into_disc(u, v)
}

#[cold]
fn pull_into_disc<T: Real>(u: T, v: T) -> (T, T) {
    let (uv, vv) = (u.value(), v.value());
    if !(uv.is_finite() && vv.is_finite()) {
        return (u, v);
    }
    // Project onto the circle, then step towards the centre one ulp at a time until the f64
    // predicate holds (at most two steps are ever needed).
    let h = uv.hypot(vv);
    let (mut u, mut v) = (u.scale(1.0 / h), v.scale(1.0 / h));
    for _ in 0..8 {
        if in_disc(u.value(), v.value()) {
            break;
        }
        u = u.scale(1.0 - f64::EPSILON);
        v = v.scale(1.0 - f64::EPSILON);
    }
    (u, v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clamp_disc_lands_inside_by_the_same_predicate() {
        let s = std::f64::consts::FRAC_1_SQRT_2;
        for &(u, v) in &[(1.0 + 1e-15, 0.0), (s, s), (0.6, 0.8 + 1e-15), (-s, s * (1.0 + 1e-16))] {
            let (a, b) = clamp_disc(u, v);
            assert!(in_disc(a, b), "{u} {v} -> {a} {b}");
            assert!((a - u).abs() < 1e-14 && (b - v).abs() < 1e-14);
        }
        assert!(!in_disc(1.0 + f64::EPSILON, 0.0));
        assert!(in_disc(1.0, 0.0) && in_disc(-0.0, -1.0));
        assert!(!in_disc(f64::NAN, 0.0));
    }
}
