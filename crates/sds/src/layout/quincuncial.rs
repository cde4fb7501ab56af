//! Peirce's quincuncial arrangement of two squares in one (Lambers 2016, section 4.2, Figure 4;
//! Peirce 1879, doi:10.2307/2369491).
//!
//! Each hemisphere's square (sx, sy) is rotated by -45 degrees and scaled by 1/sqrt 2 into the
//! inner diamond |x| + |y| <= 1:
//!
//! ```text
//! (x, y) = ((sx + sy)/2, (sy - sx)/2)        back: (sx, sy) = (x - y, x + y)
//! ```
//!
//! The southern hemisphere's diamond is then folded out, each quadrant mirrored across its own
//! edge of the diamond: I (x >= 0, y >= 0) -> (1 - y, 1 - x), II (x < 0, y >= 0) -> (y - 1, x + 1),
//! III (x < 0, y < 0) -> (-1 - y, -1 - x), IV (x >= 0, y < 0) -> (y + 1, x - 1). Each fold is an
//! involution, so the same function unfolds a point outside the diamond.
//!
//! Ties go by value, not by sign bit (-0 counts as non-negative), so every point of the diamond
//! folds into the square. (The published code's `x*y >= 0` test sends x = 0, y < 0 to (1 - y, 1),
//! outside the square.) The south pole, the diamond's centre, folds to the corner (1, 1).
//!
//! Seams and kinks of the layout: each edge of the square is glued to itself by a half turn
//! about its midpoint (the two halves of an edge stand for the same equator points), so the
//! layout tiles the plane ([`tile_quincuncial`], the paper's Figure 5) and a map read across an
//! edge continues without a jump. Inside the square the map is continuous but its derivatives
//! jump on the equator |x| + |y| = 1 (the diamond's edge, where the fold turns) and on the axes
//! x = 0, y = 0 (the images of the hemisphere square's diagonals, the seams of the piecewise
//! disc -> square methods).

use core::f64::consts::{FRAC_PI_2, PI};

use crate::domain::clamp_square;
use crate::layout::aspect::wrap_lon;
use crate::real::Real;

/// The hemisphere square (sx, sy) rotated and scaled into the inner diamond.
#[inline(always)]
pub fn square_to_diamond<T: Real>(sx: T, sy: T) -> (T, T) {
    ((sx + sy).scale(0.5), (sy - sx).scale(0.5))
}

/// A diamond point back to its hemisphere square.
#[inline(always)]
pub fn diamond_to_square<T: Real>(x: T, y: T) -> (T, T) {
    (x - y, x + y)
}

/// Is (x, y) in the closed inner diamond (the northern hemisphere's part of the map)?
#[inline(always)]
pub fn in_diamond(x: f64, y: f64) -> bool {
    x.abs() + y.abs() <= 1.0
}

/// A southern point exactly on a seam meridian (lon = 0, +-pi/2, pi, as f64 values; its diamond
/// point is on an axis: x = 0 for 0 and pi, y = 0 for +-pi/2) put exactly onto that axis, so that
/// the fold's tie rule (by value, to the non-negative side) picks its image rather than the
/// rounding of its disc point, which leaves it an ulp to either side. Other points unchanged.
///
/// So the seam images are: lon 0 -> (1 - t, -1) (the right half of the bottom edge), lon 90 ->
/// (1, 1 - t) (the upper half of the right edge), lon -90 -> (-1, 1 - t) (the upper half of the
/// left edge), lon 180 -> (1 - t, 1) (the right half of the top edge), t in [0, 1] growing from
/// the equator to the pole; PROJ's `peirce_q` picks the mirror image on two of the four seams
/// (docs/errors.md, Differences from PROJ).
#[inline(always)]
pub fn onto_seam<T: Real>(x: T, y: T, lon: f64) -> (T, T) {
    let l = wrap_lon(lon);
    if l == 0.0 || l == PI {
        (x - T::cst(x.value()), y)
    } else if l.abs() == FRAC_PI_2 {
        (x, y - T::cst(y.value()))
    } else {
        (x, y)
    }
}

/// Mirror a point across its quadrant's edge of the diamond (the fold, and also its inverse).
#[inline(always)]
pub fn fold<T: Real>(x: T, y: T) -> (T, T) {
    // The four cases in one, with the quadrant's signs sx, sy = +-1 and p = sx sy:
    // (sx - p y, sy - p x) is (1 - y, 1 - x), (y - 1, x + 1), (-1 - y, -1 - x), (y + 1, x - 1),
    // the same operations and roundings, but no branch for the slice kernels to mispredict.
    let sx = if x.value() >= 0.0 { 1.0 } else { -1.0 };
    let sy = if y.value() >= 0.0 { 1.0 } else { -1.0 };
    let p = sx * sy;
    (T::cst(sx) - y.scale(p), T::cst(sy) - x.scale(p))
}

/// Continue a point of the plane outside the quincuncial square [-1, 1]^2 to the point of the
/// map that it stands for (the paper's Figure 5): the layout tiles the plane with copies of the
/// square, the copy centred at (2i, 2j) being the map itself when i + j is even and the map
/// rotated by 180 degrees when i + j is odd. So the upper-left and lower-right quarters of the
/// 2 x 2 tiling [-1, 3] x [-3, 1] are the original map, the other two rotated by 180 degrees.
///
/// Derivation from the fold ([`fold`]): the square's edge x = 1 holds, for y >= 0, the southern
/// diamond's points (1 - y, 0) (quadrant I's fold) and for y < 0 the points (1 + y, 0) (quadrant
/// IV's). Leaving the square at (1 + d, y), y > 0, quadrant I's fold continued gives the southern
/// diamond point (1 - y, -d), which lies in quadrant IV and folds to (1 - d, -y): the half turn
/// about the edge's midpoint (1, 0). The same holds at every edge; two half turns about (1, 0)
/// and (0, 1) compose to the translation (-2, 2), which gives the lattice above.
///
/// Points of the closed square are returned unchanged; a point on a tile's edge gets one of its
/// two images (they stand for the same sphere point); NaN and inf give NaN.
#[inline]
pub fn tile_quincuncial<T: Real>(x: T, y: T) -> (T, T) {
    let (xv, yv) = (x.value(), y.value());
    if xv.abs() <= 1.0 && yv.abs() <= 1.0 {
        return (x, y);
    }
    if !(xv.is_finite() && yv.is_finite()) {
        return (T::nan(), T::nan());
    }
    let i = (xv * 0.5).round();
    let j = (yv * 0.5).round();
    let (ci, cj) = (T::cst(2.0 * i), T::cst(2.0 * j));
    let (a, b) = if (i + j).rem_euclid(2.0) == 0.0 { (x - ci, y - cj) } else { (ci - x, cj - y) };
    // Rounding in 2i - x cannot leave [-1, 1] for |x| < 2^52, but keep the contract exact.
    clamp_square(a, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fold_is_an_involution_and_stays_in_the_square() {
        for &(x, y) in &[(0.0, 0.0), (0.0, -0.5), (-0.0, -0.5), (-0.3, 0.0), (0.25, -0.75), (-0.5, -0.5)] {
            let (a, b) = fold(x, y);
            assert!(a.abs() <= 1.0 && b.abs() <= 1.0 && a.abs() + b.abs() >= 1.0, "{x} {y} -> {a} {b}");
            let (c, d) = fold(a, b);
            assert!((c - x).abs() < 1e-16 && (d - y).abs() < 1e-16);
        }
        assert_eq!(fold(0.0, 0.0), (1.0, 1.0));
        assert_eq!(fold(0.0, -0.5), (0.5, -1.0));
    }

    /// The seam ties (`onto_seam`'s documentation): a southern point on lon = 0, 90, -90, 180
    /// degrees goes to the half of its edge the tie rule names, whatever the rounding of its disc
    /// point, for every quincuncial spec, radians and degrees, the scalar API and the kernels.
    #[test]
    fn seam_ties_pick_the_documented_image() {
        use crate::spec::parse;
        for p in crate::sphere_disc::PROJECTIONS.iter().map(|r| r.name) {
            for m in crate::disc_square::METHODS.iter().map(|r| r.name) {
                let spec = format!("quincuncial/{p}/{m}");
                let map = parse(&spec).unwrap();
                for lat in [-1e-9, -10.0, -45.0, -80.0, -89.999] {
                    for (lon, edge) in [(0.0, 0), (90.0, 1), (-90.0, 2), (180.0, 3), (-180.0, 3), (360.0, 0)] {
                        let (mut x, mut y) = ([0.0; 1], [0.0; 1]);
                        map.forward_f64(&[lon], &[lat], &mut x, &mut y, true).unwrap();
                        let (a, b) = map.forward(f64::to_radians(lon % 360.0), f64::to_radians(lat));
                        for (x, y) in [(x[0], y[0]), (a, b)] {
                            let ok = match edge {
                                0 => y == -1.0 && x >= 0.0 && x < 1.0,
                                1 => x == 1.0 && y >= 0.0 && y < 1.0,
                                2 => x == -1.0 && y >= 0.0 && y < 1.0,
                                _ => y == 1.0 && x >= 0.0 && x < 1.0,
                            };
                            assert!(ok, "{spec} ({lon}, {lat}) -> ({x}, {y})");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn tiling_matches_figure_5_and_is_continuous_across_every_edge() {
        // Upper-left and lower-right quarters of the 2 x 2 tiling are the map, the others turned.
        let close = |(a, b): (f64, f64), (c, d): (f64, f64)| (a - c).abs() < 1e-15 && (b - d).abs() < 1e-15;
        assert_eq!(tile_quincuncial(0.3, 0.4), (0.3, 0.4));
        assert!(close(tile_quincuncial(2.25, 0.5), (-0.25, -0.5)));
        assert!(close(tile_quincuncial(0.25, -1.5), (-0.25, -0.5)));
        assert!(close(tile_quincuncial(2.25, -1.5), (0.25, 0.5)));
        assert!(close(tile_quincuncial(4.25, 0.5), (0.25, 0.5)));
        assert!(close(tile_quincuncial(-1.75, 2.5), (0.25, 0.5)));
        assert!(tile_quincuncial(f64::NAN, 0.0).0.is_nan());
        assert!(tile_quincuncial(f64::INFINITY, 0.0).0.is_nan());
        let m = crate::spec::parse("quincuncial/lambert/shirley").unwrap();
        let unit = |lon: f64, lat: f64| [lat.cos() * lon.cos(), lat.cos() * lon.sin(), lat.sin()];
        let eps = 1e-9;
        // Crossing points on the edges of several tiles, in both directions.
        let mut worst: f64 = 0.0;
        for k in 1..40 {
            let t = -1.0 + 2.0 * k as f64 / 40.0;
            for &(x, y, dx, dy) in &[
                (1.0, t, 1.0, 0.0),
                (-1.0, t, 1.0, 0.0),
                (t, 1.0, 0.0, 1.0),
                (t, -1.0, 0.0, 1.0),
                (3.0, t + 2.0, 1.0, 0.0),
                (t - 2.0, -3.0, 0.0, 1.0),
                (5.0, t - 4.0, 1.0, 0.0),
            ] {
                let (a, b) = tile_quincuncial(x - eps * dx, y - eps * dy);
                let (c, d) = tile_quincuncial(x + eps * dx, y + eps * dy);
                let (lon1, lat1) = m.inverse(a, b);
                let (lon2, lat2) = m.inverse(c, d);
                let (p1, p2) = (unit(lon1, lat1), unit(lon2, lat2));
                let dist = ((p1[0] - p2[0]).powi(2) + (p1[1] - p2[1]).powi(2) + (p1[2] - p2[2]).powi(2)).sqrt();
                worst = worst.max(dist);
                assert!(dist < 1e-6, "({x} {y}): {a} {b} -> {lon1} {lat1} vs {c} {d} -> {lon2} {lat2}");
            }
        }
        assert!(worst > 0.0);
    }
}
