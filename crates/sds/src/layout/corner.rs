//! The singular corners of the sphere layouts, exact for exact inputs.
//!
//! The squircle, elliptical and conformal disc -> square maps have a square-root singularity at
//! the square's corners, the images of the disc points (+-1/sqrt2, +-1/sqrt2): an input moved by
//! d moves the output by about sqrt(d). Where the disc point is itself computed from a sphere
//! point, its rounding (an absolute 1e-16 in u and v, and in the quincuncial layout the rounding
//! of lon + pi/4 before it) would come back as 1e-8 at and next to the corner: `lon 0, lat 0` in
//! `quincuncial/stereographic/conformal` gave (-2.3e-9, -0.99999998988) for (0, -1).
//!
//! So next to a corner ([`near_corner`]) the layouts hand the method the point's distance to the
//! corner in exact form, from the sphere point itself:
//!
//! ```text
//! g = 1 - u^2 - v^2   from the latitude, by each projection's cancellation-free rim gap
//!                     (e.g. stereographic 4t/(1 + t)^2 with t = tan(lat/2); 0 on the equator)
//! e = |v| - |u|       = -+ sqrt2 r sin(delta), delta = lon - (the corner's meridian)
//! ```
//!
//! The corner's meridian is the f64 value of a multiple of pi/4 (hemisphere and pole-at-border
//! layouts: +-pi/4, +-3pi/4; quincuncial: 0, +-pi/2, pi), so `delta` is exact (Sterbenz) next to
//! it: the f64 values of 45, 90, 135 and 180 degrees are those meridians, and a point on them
//! (lat 0, or the opposite pole in the pole-at-border layout) goes exactly onto the corner. Next to a
//! corner the forward error is then the rounding of the input (lon, lat) times the map's
//! conditioning, not 1e-8. The methods' forms taking (g, e) are `disc_to_square_near_corner` in
//! disc_square/{squircle,elliptical,conformal}.rs.
//!
//! The slice kernels flag every point with [`near_corner`] for these methods to
//! the generic code, so that they give its bits there too.

use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI, SQRT_2};

use crate::disc_square::{conformal, elliptical, squircle, Method};
use crate::domain::clamp_square;
use crate::layout::aspect::wrap_lon;
use crate::real::Real;
use crate::sphere_disc::{Projection, FRAC_PI_2_LO};

/// `1 - 2|u||v|` below this is next to a corner (it is `g + e^2`: both parts are small).
pub const NEAR: f64 = 1.0 / 64.0;

/// The f64 value of 3 pi / 4 (that of 135 degrees).
const FRAC_3PI_4: f64 = 2.356194490192345;

/// Is the disc point next to one of the disc corners (+-1/sqrt2, +-1/sqrt2)? The test is on the
/// f64 values as computed, so that the slice kernels can make it too. False for NaN.
#[inline(always)]
pub fn near_corner(u: f64, v: f64) -> bool {
    1.0 - 2.0 * (u.abs() * v.abs()) < NEAR
}

/// Does the method have singular corners (its catalogue row's `singular_corners`: squircle,
/// elliptical, conformal)?
#[inline(always)]
pub fn has_singular_corners(m: Method) -> bool {
    m.row().singular_corners
}

/// Where the disc's polar angle comes from: the longitude itself (hemisphere and pole-at-border
/// layouts), or lon + pi/4 (quincuncial).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Meridians {
    Disc,
    Quincuncial,
}

/// The layouts' disc -> square step: the method's map, or next to a corner its form from the
/// distance to the corner (module documentation). `lon` is the longitude the disc point's angle
/// was computed from (before the quincuncial pi/4), `gap` gives `1 - u^2 - v^2` from the sphere
/// point, asked only next to a corner.
#[inline(always)]
pub fn disc_to_square<T: Real>(m: Method, u: T, v: T, lon: T, meridians: Meridians, gap: impl FnOnce() -> T) -> (T, T) {
    if !(has_singular_corners(m) && near_corner(u.value(), v.value())) {
        return m.disc_to_square(u, v);
    }
    let e = offset(u, v, lon, meridians);
    let g = gap();
    let (x, y) = match m {
        Method::Squircle => squircle::disc_to_square_near_corner(u, v, g, e),
        Method::Elliptical => elliptical::disc_to_square_near_corner(u, v, g, e),
        Method::Conformal => conformal::disc_to_square_near_corner(u, v, g, e),
        // a singular method without a form from the distance to the corner: its own map
        _ => return m.disc_to_square(u, v),
    };
    clamp_square(x, y)
}

/// `e = |v| - |u|` of a disc point next to a corner, from its longitude: with the disc angle
/// lambda = pi/4 + k pi/2 + delta (u = r sin lambda, v = -r cos lambda), |v| - |u| is
/// `(-1)^(k+1) sqrt2 r sin(delta)`; k is odd where u and v have one sign.
#[inline(always)]
fn offset<T: Real>(u: T, v: T, lon: T, meridians: Meridians) -> T {
    let (pu, pv) = (u.value() >= 0.0, v.value() >= 0.0);
    let lon = wrap_lon(lon);
    let corner = match (meridians, pu, pv) {
        (Meridians::Disc, true, false) => FRAC_PI_4,
        (Meridians::Disc, true, true) => FRAC_3PI_4,
        (Meridians::Disc, false, false) => -FRAC_PI_4,
        (Meridians::Disc, false, true) => -FRAC_3PI_4,
        (Meridians::Quincuncial, true, false) => 0.0,
        (Meridians::Quincuncial, true, true) => FRAC_PI_2,
        (Meridians::Quincuncial, false, false) => -FRAC_PI_2,
        (Meridians::Quincuncial, false, true) => PI.copysign(lon.value()),
    };
    // exact next to the corner (Sterbenz)
    let delta = lon - T::cst(corner);
    let e = (u.hypot(v) * delta.sin()).scale(SQRT_2);
    if pu == pv {
        e
    } else {
        -e
    }
}

/// `1 - r^2` of a hemisphere point's disc radius, from its latitude (>= 0), to its relative
/// precision next to the equator ([`Projection::hemisphere_rim_gap`]).
#[inline(always)]
pub fn hemisphere_gap<T: Real>(p: Projection, lat: T) -> T {
    p.hemisphere_rim_gap(lat)
}

/// `1 - r^2` of a whole-sphere point's disc radius, from its latitude, to its relative
/// precision next to the opposite pole ([`Projection::sphere_rim_gap`] of the distance
/// pi/2 + lat to that pole; the f64 -pi/2 is the pole, as in `colatitude_of`).
#[inline(always)]
pub fn sphere_gap<T: Real>(p: Projection, lat: T) -> T {
    let d = lat + T::cst(FRAC_PI_2); // exact (Sterbenz) next to the pole
    let d = if lat.value() == -FRAC_PI_2 { d } else { d + T::cst(FRAC_PI_2_LO) };
    p.sphere_rim_gap(d)
}

#[cfg(test)]
mod tests {
    use crate::spec::parse;

    use crate::disc_square::METHODS as METHOD_ROWS;
    use crate::sphere_disc::PROJECTIONS;

    /// The catalogue's methods with singular corners.
    fn methods() -> Vec<&'static str> {
        METHOD_ROWS.iter().filter(|r| r.singular_corners).map(|r| r.name).collect()
    }

    /// The catalogue's projections (every one maps a hemisphere), or those of the whole sphere.
    fn projections(whole: bool) -> Vec<&'static str> {
        PROJECTIONS.iter().filter(|r| r.whole_sphere || !whole).map(|r| r.name).collect()
    }

    /// (spec, lon, lat in degrees, the exact image): every singular corner of every layout.
    fn corner_points() -> Vec<(String, f64, f64, (f64, f64))> {
        let mut v = Vec::new();
        for m in methods() {
            for p in projections(false) {
                for (lon, img) in [(45.0, (1.0, -1.0)), (135.0, (1.0, 1.0)), (-45.0, (-1.0, -1.0)), (-135.0, (-1.0, 1.0))] {
                    v.push((format!("hemisphere/{p}/{m}"), lon, 0.0, img));
                    v.push((format!("hemisphere/{p}/{m},center=south"), lon, 0.0, img));
                    v.push((format!("hemisphere/{p}/{m},center=south"), lon, -0.0, img));
                }
                // the edge midpoints of Peirce's square (the hemisphere squares' corners)
                for (lon, img) in [(0.0, (0.0, -1.0)), (90.0, (1.0, 0.0)), (-90.0, (-1.0, 0.0)), (180.0, (0.0, 1.0)), (-180.0, (0.0, 1.0))] {
                    v.push((format!("quincuncial/{p}/{m}"), lon, 0.0, img));
                    v.push((format!("quincuncial/{p}/{m}"), lon, -0.0, img));
                    v.push((format!("quincuncial/{p}/{m},center=south"), lon, 0.0, img));
                    v.push((format!("quincuncial/{p}/{m}"), lon + 360.0, 0.0, img));
                }
            }
            for p in projections(true) {
                // the opposite pole is the border; on the corner meridians its corners
                for (lon, img) in [(45.0, (1.0, -1.0)), (135.0, (1.0, 1.0)), (-45.0, (-1.0, -1.0)), (-135.0, (-1.0, 1.0))] {
                    v.push((format!("sphere/{p}/{m}"), lon, -90.0, img));
                    v.push((format!("pole-at-border/{p}/{m},center=south"), lon, 90.0, img));
                }
            }
        }
        v
    }

    /// The corners are exact for exact inputs: the scalar API in radians (the f64 values of the
    /// corner meridians), and the slice kernels in radians and in degrees.
    #[test]
    fn corners_are_exact() {
        for (spec, lon, lat, want) in corner_points() {
            let m = parse(&spec).unwrap();
            let (l, t) = (lon.to_radians(), lat.to_radians());
            let got = m.forward(l, t);
            assert_eq!(got, want, "{spec} ({lon}, {lat}) scalar");
            let (mut x, mut y) = ([0.0; 1], [0.0; 1]);
            m.forward_f64(&[lon], &[lat], &mut x, &mut y, true).unwrap();
            assert_eq!((x[0], y[0]), want, "{spec} ({lon}, {lat}) degrees");
            m.forward_f64(&[l], &[t], &mut x, &mut y, false).unwrap();
            assert_eq!((x[0], y[0]), want, "{spec} ({lon}, {lat}) radians");
            let (mut x, mut y) = ([0f32; 1], [0f32; 1]);
            m.forward_f32(&[lon as f32], &[lat as f32], &mut x, &mut y, true).unwrap();
            assert_eq!((x[0] as f64, y[0] as f64), want, "{spec} ({lon}, {lat}) f32 degrees");
        }
    }

    /// The issue's cases by name (issue 17, finding 1).
    #[test]
    fn the_reported_corners() {
        let q = parse("quincuncial/stereographic/conformal").unwrap();
        assert_eq!(q.forward(0.0, 0.0), (0.0, -1.0));
        assert_eq!(q.forward(core::f64::consts::PI, 0.0), (0.0, 1.0));
        let h = parse("hemisphere/stereographic/conformal").unwrap();
        assert_eq!(h.forward(core::f64::consts::FRAC_PI_4, 0.0), (1.0, -1.0));
    }

    /// Next to a corner the output moves with the input's own size, not with the square root of
    /// the rounding: a point d rad from the corner (in latitude or longitude) maps within about
    /// sqrt(d) of it, plus the output's own rounding (a few ulp of 1: the quincuncial diamond is
    /// (sx + sy)/2 of two coordinates next to +-1), where the old code was 1e-8 off at any d.
    /// (The error against mpmath is tests/test_singular_points.py.)
    #[test]
    fn next_to_the_corner_the_image_moves_continuously() {
        for m in methods() {
            for p in projections(false) {
                let spec = format!("quincuncial/{p}/{m}");
                let map = parse(&spec).unwrap();
                for &d in &[1e-300, 1e-200, 1e-100, 1e-32, 1e-20] {
                    for &(lon, lat) in &[(0.0, d), (d, 0.0), (-d, 0.0), (d, d)] {
                        let (x, y) = map.forward(lon, lat);
                        let dist = x.hypot(y + 1.0);
                        // the map near the corner is about sqrt(distance) (times a constant < 4)
                        assert!(dist <= 4.0 * d.sqrt() + 4.0 * f64::EPSILON, "{spec} ({lon}, {lat}) -> ({x}, {y}): {dist:e}");
                        assert!(x.abs() <= 1.0 && y >= -1.0);
                    }
                }
            }
        }
    }
}
