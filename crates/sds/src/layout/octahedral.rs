//! The octahedral map (`octahedral/plain`): a unit vector is pushed radially onto the octahedron
//! |x| + |y| + |z| = 1 (its L1 normalisation), whose upper half is the inner diamond
//! |px| + |py| <= 1 seen from above, and whose lower half is folded out into the square's corners
//! (Praun and Hoppe 2003, "Spherical parametrization and remeshing", doi:10.1145/882262.882276;
//! Cigolle, Donow, Evangelakos, Mara, McGuire and Meyer 2014, "A Survey of Efficient
//! Representations for Independent Unit Vectors", JCGT 3(2), 1-30, their `oct` encoding):
//!
//! ```text
//! forward:  n = |x| + |y| + |z|,  (px, py) = (x, y) / n,
//!           z >= 0: (px, py)          z < 0: fold(px, py) = ((1 - |py|) sign px, (1 - |px|) sign py)
//! inverse:  north iff |x| + |y| <= 1, else (x, y) = fold(x, y) (an involution);
//!           the direction (x, y, +-(1 - |x| - |y|)), normalised
//! ```
//!
//! The square is [-1, 1]^2 with the conventions of the quincuncial layout (docs/conventions.md):
//! the north pole (+z) at the centre, lon 0 (+x) at (1, 0), lon 90 E (+y) at (0, 1), the
//! equator on the inner diamond's edge |x| + |y| = 1, and the fold the quincuncial one
//! ([`crate::layout::quincuncial::fold`]): quadrants by value, ties to the non-negative side,
//! so the south pole goes to the corner (1, 1) and a southern point on a seam meridian (lon 0,
//! 90, -90, 180) goes to one half of its edge: lon 0 -> (1, 1 - t), lon 90 -> (1 - t, 1),
//! lon 180 -> (-1, 1 - t), lon -90 -> (1 - t, -1), with t = |px| + |py| in [0, 1] growing from
//! the equator to the pole. Cigolle's `oct` writes the fold `(1 - |py|) signNotZero(px)` with
//! `signNotZero(0) = +1`: the same map, the same ties (at +-0 too: sign bits are not read).
//!
//! Exactness: the meridians lon = 0, +-90, 180 (as f64 values, after wrapping) and the poles
//! lat = +-pi/2 get their exact sine and cosine (cos(pi/2) rounds to 6e-17, not 0), so those
//! points land exactly on the axes and at the centre or the corners; an equator point (z = 0)
//! is put exactly onto the diamond's edge (|px| + |py| = 1 in f64 arithmetic: the larger
//! coordinate is 1 minus the smaller, which is exact for it), so the inverse's north test sees
//! it as north. Inverse: z = (1 - max(|x|, |y|)) - min(|x|, |y|), which is exact next to the
//! equator (Sterbenz), and a point whose |x| + |y| evaluates to 1 (the north test's predicate)
//! is latitude 0 exactly (within an ulp of 1 of the true edge); the centre is the north
//! pole and a corner the south pole exactly. Everything is written over [`Real`] with branches on
//! values only, so [`crate::real::Dual2`] gives the exact Jacobian (of the piece the tie rule
//! picks on a kink).
//!
//! Kinks and seams: the map is continuous on the closed square but its derivatives jump on the
//! equator (the diamond's edge, where the fold turns) and on the axes x = 0, y = 0 (the meridians
//! lon = 0, +-90, 180, where |x| and |y| turn); the southern halves of those meridians are the
//! square's edges, each glued to itself by a half turn about its midpoint, exactly as the
//! quincuncial layout's. So the map tiles the plane by the same rule
//! ([`crate::layout::quincuncial::tile_quincuncial`]): that rule only uses the fold.

use core::f64::consts::{FRAC_PI_2, PI};

use crate::domain::clamp_square;
use crate::layout::aspect::wrap_lon;
use crate::layout::quincuncial::fold;
use crate::real::Real;

/// `t` with its value replaced by `exact` and its derivative kept.
#[inline(always)]
fn with_value<T: Real>(t: T, exact: f64) -> T {
    t + T::cst(exact - t.value())
}

/// sin and cos of a longitude, exact where the f64 value (wrapped into (-pi, pi]) is 0, +-pi/2
/// or pi: those are the fold's axes, whose points must land exactly on them.
#[inline(always)]
pub(crate) fn sin_cos_lon<T: Real>(lon: T) -> (T, T) {
    let (s, c) = lon.sin_cos();
    let l = wrap_lon(lon.value());
    if l == 0.0 {
        (with_value(s, 0.0), with_value(c, 1.0))
    } else if l == FRAC_PI_2 {
        (with_value(s, 1.0), with_value(c, 0.0))
    } else if l == -FRAC_PI_2 {
        (with_value(s, -1.0), with_value(c, 0.0))
    } else if l == PI {
        (with_value(s, 0.0), with_value(c, -1.0))
    } else {
        (s, c)
    }
}

/// A sphere point (radians, |lat| <= pi/2) to its direction, exact on the seam meridians and at
/// the poles (not normalised beyond the rounding of sin and cos).
#[inline(always)]
pub fn lonlat_to_vector<T: Real>(lon: T, lat: T) -> (T, T, T) {
    let (sl, cl) = sin_cos_lon(lon);
    vector_of(sl, cl, lat)
}

/// [`lonlat_to_vector`] from the longitude's sine and cosine ([`sin_cos_lon`]) and the latitude.
#[inline(always)]
pub(crate) fn vector_of<T: Real>(sl: T, cl: T, lat: T) -> (T, T, T) {
    let (sp, cp) = lat.sin_cos();
    let cp = if lat.value().abs() == FRAC_PI_2 { with_value(cp, 0.0) } else { cp };
    let sp = if lat.value() == 0.0 { with_value(sp, 0.0) } else { sp };
    (cp * cl, cp * sl, sp)
}

/// A direction (any finite non-zero vector) to the square; NaN for the zero vector and for
/// non-finite components.
#[inline(always)]
pub fn vector_to_square<T: Real>(x: T, y: T, z: T) -> (T, T) {
    let mut n = x.abs() + y.abs() + z.abs();
    let (mut x, mut y, mut z) = (x, y, z);
    if n.value().is_infinite() && x.value().is_finite() && y.value().is_finite() && z.value().is_finite() {
        // the L1 norm of huge finite components overflows: quarter them (exact)
        (x, y, z) = (x.scale(0.25), y.scale(0.25), z.scale(0.25));
        n = x.abs() + y.abs() + z.abs();
    }
    let (px, py) = (x / n, y / n);
    if !(px.value().is_finite() && py.value().is_finite()) {
        return (T::nan(), T::nan());
    }
    let (px, py) = if z.value() == 0.0 { onto_diamond_edge(px, py) } else { (px, py) };
    // the equator (z = +-0) belongs to the north
    let (a, b) = if z.value() >= 0.0 { (px, py) } else { fold(px, py) };
    clamp_square(a, b)
}

/// An equator point put exactly onto the diamond's edge: the larger of |px|, |py| (at least 1/2)
/// becomes 1 minus the smaller, exact in f64, and then |px| + |py| evaluates to 1 exactly.
#[inline(always)]
fn onto_diamond_edge<T: Real>(px: T, py: T) -> (T, T) {
    let (ax, ay) = (px.value().abs(), py.value().abs());
    if ax >= ay {
        (with_value(px, (1.0 - ay).copysign(px.value())), py)
    } else {
        (px, with_value(py, (1.0 - ax).copysign(py.value())))
    }
}

/// A point of the closed square to its direction (px, py, pz) on the octahedron
/// |px| + |py| + |pz| = 1 (not normalised).
#[inline(always)]
pub fn square_to_octahedron<T: Real>(x: T, y: T) -> (T, T, T) {
    let north = x.value().abs() + y.value().abs() <= 1.0;
    let (px, py) = if north { (x, y) } else { fold(x, y) };
    let (ax, ay) = (px.abs(), py.abs());
    let (big, small) = if ax.value() >= ay.value() { (ax, ay) } else { (ay, ax) };
    // exact next to the equator, where 1 - big and small are close (Sterbenz)
    let h = (T::cst(1.0) - big) - small;
    // On the diamond's edge by f64 arithmetic (|px| + |py| evaluates to 1, the north test's
    // own predicate; the forward puts the equator there) is the equator, exactly; and a fold's
    // rounding can leave |px| + |py| a hair above 1, also the equator. Either is at most an ulp
    // of 1 from it.
    let h = if h.value() < 0.0 || big.value() + small.value() == 1.0 { with_value(h, 0.0) } else { h };
    // -h is -0 at the equator: +0 instead
    (px, py, if north { h } else { T::cst(0.0) - h })
}

/// A point of the closed square to (lon, lat) in radians, the longitude in [-pi, pi] (0 at the
/// poles is the caller's).
#[inline(always)]
pub fn square_to_lonlat<T: Real>(x: T, y: T) -> (T, T) {
    let (px, py, pz) = square_to_octahedron(x, y);
    let h = px.hypot(py);
    let lat = pz.atan2(h);
    let lon = if h.value() == 0.0 { T::cst(0.0) } else { py.atan2(px) };
    (lon, lat)
}

/// A point of the closed square to its unit vector (exact at the poles, the corners, and the
/// equator's axis points (+-1, 0, 0), (0, +-1, 0)).
#[inline(always)]
pub fn square_to_unit_vector<T: Real>(x: T, y: T) -> (T, T, T) {
    let (px, py, pz) = square_to_octahedron(x, y);
    let n = px.hypot(py).hypot(pz);
    (px / n, py / n, pz / n)
}

/// (lon, lat) in radians (|lat| <= pi/2, lon finite) to the square.
#[inline(always)]
pub fn lonlat_to_square<T: Real>(lon: T, lat: T) -> (T, T) {
    let (x, y, z) = lonlat_to_vector(lon, lat);
    vector_to_square(x, y, z)
}

#[cfg(test)]
mod tests {
    use super::*;

    const D: f64 = core::f64::consts::PI / 180.0;

    fn sq(lon_deg: f64, lat_deg: f64) -> (f64, f64) {
        lonlat_to_square(lon_deg * D, lat_deg * D)
    }

    #[test]
    fn poles_axes_and_corners_are_exact() {
        assert_eq!(sq(0.0, 90.0), (0.0, 0.0));
        assert_eq!(sq(123.0, 90.0), (0.0, 0.0));
        assert_eq!(sq(0.0, -90.0), (1.0, 1.0));
        assert_eq!(sq(-77.0, -90.0), (1.0, 1.0));
        assert_eq!(sq(0.0, 0.0), (1.0, 0.0));
        assert_eq!(sq(90.0, 0.0), (0.0, 1.0));
        assert_eq!(sq(180.0, 0.0), (-1.0, 0.0));
        assert_eq!(sq(-180.0, 0.0), (-1.0, 0.0));
        assert_eq!(sq(-90.0, 0.0), (0.0, -1.0));
        assert_eq!(sq(450.0, 0.0), (0.0, 1.0));
        assert_eq!(sq(-0.0, -0.0), (1.0, 0.0));
        // inverse
        assert_eq!(square_to_lonlat(0.0, 0.0), (0.0, FRAC_PI_2));
        for (x, y) in [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)] {
            assert_eq!(square_to_lonlat(x, y).1, -FRAC_PI_2);
            assert_eq!(square_to_unit_vector(x, y), (0.0, 0.0, -1.0));
        }
        assert_eq!(square_to_lonlat(1.0, 0.0), (0.0, 0.0));
        assert_eq!(square_to_lonlat(0.0, 1.0), (FRAC_PI_2, 0.0));
        assert_eq!(square_to_lonlat(-1.0, 0.0), (PI, 0.0));
        assert_eq!(square_to_lonlat(0.0, -1.0), (-FRAC_PI_2, 0.0));
        assert_eq!(square_to_unit_vector(0.0, -1.0), (0.0, -1.0, 0.0));
        assert_eq!(square_to_unit_vector(-0.0, 0.0), (-0.0, 0.0, 1.0));
    }

    #[test]
    fn the_equator_is_the_diamond_edge_both_ways() {
        for k in 0..=720 {
            let lon = -180.0 + 0.5 * k as f64;
            let (x, y) = sq(lon, 0.0);
            assert_eq!(x.abs() + y.abs(), 1.0, "{lon}: {x} {y}");
            let (l2, lat) = square_to_lonlat(x, y);
            assert_eq!(lat, 0.0, "{lon}");
            let want = wrap_lon(lon * D);
            assert!((l2 - want).abs() < 1e-15, "{lon}: {l2}");
            // a southern point near the equator folds into a corner region, next to the edge
            let (a, b) = sq(lon, -1e-9);
            assert!(a.abs() + b.abs() >= 1.0 && a.abs() <= 1.0 && b.abs() <= 1.0);
        }
    }

    #[test]
    fn seam_ties_pick_the_documented_edge_half() {
        for lat in [-1e-9, -10.0, -45.0, -80.0, -89.999] {
            let t = |x: f64, y: f64| (x, y);
            let (x, y) = sq(0.0, lat);
            assert!(x == 1.0 && y >= 0.0 && y < 1.0, "{lat}: {:?}", t(x, y));
            let (x, y) = sq(90.0, lat);
            assert!(y == 1.0 && x >= 0.0 && x < 1.0, "{lat}: {x} {y}");
            let (x, y) = sq(180.0, lat);
            assert!(x == -1.0 && y >= 0.0 && y < 1.0, "{lat}: {x} {y}");
            let (x, y) = sq(-180.0, lat);
            assert!(x == -1.0 && y >= 0.0 && y < 1.0, "{lat}: {x} {y}");
            let (x, y) = sq(-90.0, lat);
            assert!(y == -1.0 && x >= 0.0 && x < 1.0, "{lat}: {x} {y}");
        }
    }

    #[test]
    fn matches_the_vector_formula_and_round_trips() {
        let mut s = 12345u64;
        let mut rnd = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut worst: f64 = 0.0;
        for _ in 0..20000 {
            let lon = (rnd() * 2.0 - 1.0) * PI;
            let lat = (rnd() * 2.0 - 1.0).asin();
            let (x, y) = lonlat_to_square(lon, lat);
            let v = (lat.cos() * lon.cos(), lat.cos() * lon.sin(), lat.sin());
            let n = v.0.abs() + v.1.abs() + v.2.abs();
            let (px, py) = (v.0 / n, v.1 / n);
            let (ex, ey) = if v.2 >= 0.0 { (px, py) } else { ((1.0 - py.abs()) * px.signum(), (1.0 - px.abs()) * py.signum()) };
            assert!((x - ex).abs() < 1e-15 && (y - ey).abs() < 1e-15, "{lon} {lat}: {x} {y} vs {ex} {ey}");
            let (l2, p2) = square_to_lonlat(x, y);
            let u = (p2.cos() * l2.cos(), p2.cos() * l2.sin(), p2.sin());
            worst = worst.max(((u.0 - v.0).powi(2) + (u.1 - v.1).powi(2) + (u.2 - v.2).powi(2)).sqrt());
            let w = square_to_unit_vector(x, y);
            assert!((w.0 - v.0).abs() + (w.1 - v.1).abs() + (w.2 - v.2).abs() < 2e-15);
        }
        assert!(worst < 1e-15, "{worst}");
    }

    #[test]
    fn vectors_of_any_length_and_nan() {
        assert_eq!(vector_to_square(0.0, 0.0, 5.0), (0.0, 0.0));
        assert_eq!(vector_to_square(1e308, 0.0, -1e308), (1.0, 0.5));
        assert_eq!(vector_to_square(1e-320, 0.0, 0.0), (1.0, 0.0));
        assert_eq!(vector_to_square(3e-320, 1e-320, 0.0), (0.75, 0.25));
        assert!(vector_to_square(0.0, 0.0, 0.0).0.is_nan());
        assert!(vector_to_square(f64::INFINITY, 0.0, 0.0).0.is_nan());
        assert!(vector_to_square(f64::NAN, 0.0, 1.0).1.is_nan());
    }
}
