//! Specialised slice kernels for `hemisphere/PROJECTION/METHOD` (one hemisphere on the square,
//! the north pole at the centre; e.g. `hemisphere/lambert/shirley`, the equal-area hemisphere of
//! sampling): the projection's branch-free hemisphere <-> disc step (`with_hemisphere!`) and the
//! method's branch-free disc <-> square step (`with_disc_fast!`) in one main pass, then the rare
//! points it flags through the generic code, as batch/quincuncial.rs does for Peirce's layout.
//! `None` for another aspect and for the stretch method (no main pass of its own): the caller
//! runs the generic loop.
//!
//! The generic chain ([`Mapping::forward`], [`Mapping::inverse`]):
//!
//! ```text
//! forward:  NaN unless lon finite and 0 <= lat <= pi/2 (degrees: to radians first)
//!           r = r_p(pi/2 - lat), (u, v) = (r sin lon, -(r cos lon)), into the disc
//!           (x, y) = the method's disc -> square
//! inverse:  NaN outside the square; (u, v) = the method's square -> disc (into the disc)
//!           r = hypot(u, v) (exactly 1 on the square's border), lon = atan2(u, -v) in (-pi, pi]
//!           lat = pi/2 - theta_p(r); lon 0 at the pole
//! ```
//!
//! Flagged: huge longitudes (|lon| > 8 pi, or |lon| >= 360 in degrees), reduced as the generic
//! code reduces them and then through the main pass again; and, redone by the generic code, a
//! disc point that rounding left outside the disc, a point the method's main pass
//! flags (next to a square corner), and disc points within 2^-500 of the centre. The projection
//! step gives the generic code's bits, the method step is within a few ulp of it
//! (batch/special.rs), and so is the result (the tests below).

use core::f64::consts::FRAC_PI_2;

use super::fastmath::{mask, pick};
use super::sphere::{disc_point, latitude, point_in, polar};
use super::{fast_forward, fast_inverse, run2_two_pass, sphere_out, LengthMismatch};
use crate::disc_square::Method;
use crate::layout::aspect::Aspect;
use crate::mapping::{Layout, Mapping};
use crate::sphere_disc::Projection;


/// Forward on f64 slices, where specialised; `None` otherwise.
pub(super) fn forward_f64(m: &Mapping, a: &[f64], b: &[f64], oa: &mut [f64], ob: &mut [f64], degrees: bool) -> Option<Result<(), LengthMismatch>> {
    let Layout::Hemisphere(p, Some(method)) = m.layout else { return None };
    if m.aspect != Aspect::North {
        return None;
    }
    Some(with_hemisphere!(p, radius, _colat => with_disc_fast!(forward method, to_square => {
        // a flagged point: its longitude reduced, then the main pass again (lon and lon + 360 k
        // give the same bits); the generic code where the reduced point is flagged too
        let slow = |lon: f64, lat: f64| {
            let (lon, lat) = super::sphere::reduced(lon, lat, degrees);
            match forward_point::<false>(lon, lat, &radius, &to_square) {
                (x, y, false) => (x, y),
                _ => fast_forward(m, lon, lat),
            }
        };
        if degrees {
            run2_two_pass(a, b, oa, ob, #[inline(always)] |p, q| forward_point::<true>(p, q, &radius, &to_square), slow)
        } else {
            run2_two_pass(a, b, oa, ob, #[inline(always)] |p, q| forward_point::<false>(p, q, &radius, &to_square), slow)
        }
    }; else return None); else return None))
}

/// Inverse on f64 slices, where specialised; `None` otherwise.
pub(super) fn inverse_f64(m: &Mapping, a: &[f64], b: &[f64], oa: &mut [f64], ob: &mut [f64], degrees: bool) -> Option<Result<(), LengthMismatch>> {
    let Layout::Hemisphere(p, Some(method)) = m.layout else { return None };
    if m.aspect != Aspect::North {
        return None;
    }
    let slow = |x: f64, y: f64| {
        let (lon, lat) = fast_inverse(m, x, y);
        sphere_out(lon, lat, degrees)
    };
    Some(with_hemisphere!(p, _radius, colat => with_disc_fast!(inverse method, to_disc => {
        if degrees {
            run2_two_pass(a, b, oa, ob, #[inline(always)] |x, y| inverse_point::<true>(x, y, &colat, &to_disc), slow)
        } else {
            run2_two_pass(a, b, oa, ob, #[inline(always)] |x, y| inverse_point::<false>(x, y, &colat, &to_disc), slow)
        }
    }; else return None); else return None))
}

/// One sphere point -> (x, y) on the square, and whether to redo it (see the module comment).
#[inline(always)]
fn forward_point<const DEG: bool>(
    p: f64,
    q: f64,
    radius: &impl Fn(f64) -> f64,
    to_square: &impl Fn(f64, f64) -> (f64, f64, bool),
) -> (f64, f64, bool) {
    let (lon, lat, ok, far) = point_in::<DEG>(p, q);
    let ok = ok & !(lat < 0.0);
    let (u, v, outside) = disc_point(lon, lat, radius);
    let (x, y, corner) = to_square(u, v);
    let redo = ok & (far | outside | corner);
    let ok = mask(ok);
    (pick(ok, x, f64::NAN), pick(ok, y, f64::NAN), redo)
}

/// One square point -> (lon, lat), and whether to redo it (see the module comment).
#[inline(always)]
fn inverse_point<const DEG: bool>(
    a: f64,
    b: f64,
    colat: &impl Fn(f64) -> f64,
    to_disc: &impl Fn(f64, f64) -> (f64, f64, bool),
) -> (f64, f64, bool) {
    let ok = a.abs() <= 1.0 && b.abs() <= 1.0; // in_square
    let (u, v, flagged) = to_disc(a, b);
    // disc_to_polar (the centre, where the longitude is 0, is among the tiny points redone)
    let (_, r, lon, tiny) = polar(u, v);
    // rim_exact: the square's border is the rim, r = 1 exactly
    let r = pick(mask(a.abs() == 1.0 || b.abs() == 1.0), 1.0, r);
    // latitude_of the colatitude, then from_centre: longitude 0 at the pole
    let lat = latitude(colat(r));
    let lon = pick(mask(lat == FRAC_PI_2), 0.0, lon);
    let (lon, lat) = if DEG { super::sphere::degrees_out(lon, lat) } else { (lon, lat) };
    let redo = ok & (flagged | tiny);
    let ok = mask(ok);
    (pick(ok, lon, f64::NAN), pick(ok, lat, f64::NAN), redo)
}

#[cfg(test)]
mod tests {
    use super::super::special::tests::{err, Lcg};
    use crate::spec::parse;
    use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

    /// The kernels against the generic scalar code (on the platform libm): NaN at the same
    /// points; the square within 64 ulp of 1 (the methods' square-root conditioning next to the
    /// corners amplifies the elementary functions' ulp differences; the worst seen are printed);
    /// latitudes within 64 ulp of pi/2 and longitudes within 64 ulp of pi, off the pole.
    #[test]
    fn hemisphere_square_kernels_match_the_generic_code() {
        let mut g = Lcg(777);
        let mut sph: Vec<(f64, f64)> = (0..300_000).map(|_| (PI * (2.0 * g.unit() - 1.0), g.unit().asin())).collect();
        for m in -8..=8 {
            let l = m as f64 * FRAC_PI_4;
            sph.extend([(l, 0.0), (l, -0.0), (l, FRAC_PI_2), (l, 1e-300), (l, FRAC_PI_2 - 1e-15), (l, -1e-3)]);
        }
        sph.extend([(1e6, 0.3), (-1e17, 0.2), (f64::NAN, 0.0), (0.0, f64::NAN), (f64::INFINITY, 0.1), (0.0, 1.6), (0.0, -0.2)]);
        let mut sq: Vec<(f64, f64)> = (0..300_000).map(|_| (2.0 * g.unit() - 1.0, 2.0 * g.unit() - 1.0)).collect();
        for _ in 0..10_000 {
            let a = 2.0 * g.unit() - 1.0;
            sq.extend([(1.0, a), (a, -1.0), (a, a), (a, -a), (0.0, a), (a, 0.0), (-0.0, a)]);
        }
        sq.extend([(0.0, 0.0), (-0.0, -0.0), (1.0, 1.0), (-1.0, 1.0), (1e-300, 0.0), (1.0 + 1e-15, 0.0), (f64::NAN, 0.0)]);
        for p in ["lambert", "stereographic", "harmonic-mean", "mixture", "equidistant"] {
            for meth in ["shirley", "squircle", "elliptical", "conformal"] {
                let spec = format!("hemisphere/{p}/{meth}");
                let m = parse(&spec).unwrap();
                let (lon, lat): (Vec<f64>, Vec<f64>) = sph.iter().copied().unzip();
                let (mut x, mut y) = (vec![0.0; lon.len()], vec![0.0; lon.len()]);
                m.forward_f64(&lon, &lat, &mut x, &mut y, false).unwrap();
                let mut worst = 0.0f64;
                for i in 0..lon.len() {
                    let (a, b) = if meth == "conformal" { super::super::fast_forward(&m, lon[i], lat[i]) } else { m.forward(lon[i], lat[i]) };
                    assert_eq!(a.is_nan(), x[i].is_nan(), "{spec} ({}, {})", lon[i], lat[i]);
                    if a.is_nan() {
                        continue;
                    }
                    let e = err(x[i], a, 1.0).max(err(y[i], b, 1.0));
                    worst = worst.max(e);
                    assert!(e <= 64.0, "{spec} ({}, {}): ({}, {}) vs ({a}, {b}), {e} ulp", lon[i], lat[i], x[i], y[i]);
                }
                let (sa, sb): (Vec<f64>, Vec<f64>) = sq.iter().copied().unzip();
                let (mut lo, mut la) = (vec![0.0; sa.len()], vec![0.0; sa.len()]);
                m.inverse_f64(&sa, &sb, &mut lo, &mut la, false).unwrap();
                let mut worst_inv = 0.0f64;
                for i in 0..sa.len() {
                    let (a, b) = m.inverse(sa[i], sb[i]);
                    assert_eq!(a.is_nan(), lo[i].is_nan(), "{spec} ({}, {})", sa[i], sb[i]);
                    if a.is_nan() {
                        continue;
                    }
                    let d = (lo[i] - a).abs();
                    let dl = d.min((d - 2.0 * PI).abs());
                    let el = dl / (PI * f64::EPSILON);
                    let et = err(la[i], b, FRAC_PI_2);
                    let near_pole = FRAC_PI_2 - b < 1e-6;
                    assert!(et <= 64.0 && (el <= 64.0 || near_pole), "{spec} ({}, {}): ({}, {}) vs ({a}, {b})", sa[i], sb[i], lo[i], la[i]);
                    if !near_pole {
                        worst_inv = worst_inv.max(el.max(et));
                    }
                }
                eprintln!("{spec}: worst {worst} ulp forward, {worst_inv} ulp inverse");
            }
        }
    }
}
