//! Specialised slice kernels for the plain sphere/hemisphere <-> disc mappings (north pole at
//! the centre, no rotation): a branch-free main pass that the compiler vectorises, then the rare
//! points it flags (huge longitudes, a disc point that rounding left outside the disc, disc
//! points next to the centre) through the generic code. `None` where a mapping has no
//! specialised kernel: the caller runs the generic loop.
//!
//! # What the generic code does, and what the main pass does instead
//!
//! For `Layout::Sphere(p, None)` and `Layout::Hemisphere(p, None)` with [`Aspect::North`] the
//! generic chain ([`Mapping::forward`] on [`Fast`], after `sphere_in`) is, per point:
//!
//! ```text
//! forward:  (degrees: NaN unless |lat| <= 90 and lon finite; lon % 360, to radians, lat clamped)
//!           NaN unless lon finite and |lat| <= pi/2          (forward_centre)
//!           lon reduced through libm sin/cos if |lon| > 8 pi (reduce_lon)
//!           hemisphere: NaN if lat < 0
//!           theta = pi/2 - lat (+ the f64 pi/2's tail off the poles)   (colatitude_of)
//!           r = r_p(theta)                                   (the projection's radius)
//!           (u, v) = (r sin lon, -(r cos lon))               (polar_to_disc)
//!           pulled into the disc if u^2 + v^2 > 1            (clamp_disc)
//! inverse:  NaN unless u^2 + v^2 <= 1                        (from_map)
//!           r = hypot(u, v), lon = atan2(u, -v) in (-pi, pi], 0 at the centre   (disc_to_polar)
//!           theta = theta_p(u, v, r), clamped to [0, pi/2] or [0, pi]
//!           lat = pi/2 - theta (+ the tail off the poles)    (latitude_of)
//!           lat clamped, lon = 0 at a pole, else wrapped into (-pi, pi]     (from_centre)
//!           (degrees: to degrees, poles exactly +-90, lon in (-180, 180])   (sphere_out)
//! ```
//!
//! The main pass computes exactly these operations in the same order (so the same bits), with
//! every `if` a select ([`mask`]/[`pick`]) and the elementary functions the branch-free forms of
//! [`super::branch_free`] ([`sin_cos_nofallback`], [`atan2_nofallback`]), whose only difference
//! from the generic ones is the libm fallback for arguments the main pass never gives them
//! valid. A point whose value needs a step the main pass leaves out is flagged and redone by the
//! generic code:
//! - forward: |lon| > 8 pi (radians) or |lon| >= 360 (degrees; below, `lon % 360` is lon), and
//!   a disc point that rounding left outside the disc (the generic code's cold `clamp_disc`);
//! - inverse: max(|u|, |v|) < 2^-500, where the generic hypot scales before squaring (and the
//!   centre, whose longitude is 0 by a test on r), and a longitude outside (-pi, pi] (never, as
//!   atan2's range is [-pi, pi] and -pi is moved to pi, but cheap to keep exact).
//!
//! Out-of-domain points (NaN, inf, |lat| > pi/2, the southern hemisphere, outside the disc) are
//! NaN by a select, not flagged. Every flagged point is a point of the domain, so on uniform
//! inputs the redo pass is practically empty. (The inverse's flag next to the centre is only
//! conservative: there theta rounds to 0, so the latitude is the pole and the longitude 0
//! whichever way r was computed.)
//!
//! The projections' radius r_p and colatitude theta_p are, operation for operation,
//! `Projection::hemisphere_*` (from `with_hemisphere!` in batch.rs, which the quincuncial and
//! hemisphere-square kernels share) and `Projection::sphere_*` (the closures of [`forward_f64`]
//! and [`inverse_f64`]) as `crate::sphere_disc` computes them (the `Real::scale(c)` there is a
//! product by c; fastmath's `atan x` is `atan2(x, 1)`, its `asin x`
//! `atan2(x, sqrt((1 - x)(1 + x)))`, its `tan x` `sin x / cos x`). The steps shared with those
//! kernels are here too: [`point_in`], [`disc_point`], [`polar`], [`latitude`].
//!
//! The tests below hold every specialised spec, both directions, radians and degrees, to the
//! generic kernel bit for bit, over uniform points and the seams (poles, equator, meridians m pi/4
//! and their neighbours, signed zeros, tiny and huge values, NaN, inf, out-of-domain points, the
//! rim, the centre), in both the baseline and the AVX2 copy of the loops.
//!
//! Speed (one thread, 16384 points, f64, on the development machine): 2x the generic loop with
//! baseline SSE2 code, 3.5 to 5x with the AVX2 copy (see [`run`]).

use core::f64::consts::{FRAC_PI_2, PI};

use super::branch_free::{atan2_nofallback, mask, pick, sin_cos_nofallback};
use super::hemi::{atan, sin, tan};
use super::{fast_forward, fast_inverse, sphere_in, sphere_out, LengthMismatch};
use crate::layout::aspect::Aspect;
use crate::mapping::{Layout, Mapping};
use crate::sphere_disc::Projection;

#[cfg(doc)]
use crate::real::Fast;

/// The f64 pi/2's shortfall from the true pi/2 (`crate::sphere_disc`'s FRAC_PI_2_LO).
pub(super) const PIO2_LO: f64 = 6.123233995736766e-17;
/// Below this max(|u|, |v|) (2^-500) the generic hypot scales its arguments: redone there.
pub(super) const HYPOT_SMALL: f64 = 3.054936363499605e-151;

/// Forward on f64 slices, where specialised; `None` otherwise.
pub(super) fn forward_f64(m: &Mapping, a: &[f64], b: &[f64], oa: &mut [f64], ob: &mut [f64], degrees: bool) -> Option<Result<(), LengthMismatch>> {
    if m.aspect != Aspect::North {
        return None;
    }
    // r(theta) of each projection, as crate::sphere_disc computes it on Fast.
    let done = match m.layout {
        Layout::Sphere(Projection::Lambert, None) => forward_with::<false>(m, a, b, oa, ob, degrees, #[inline(always)] |t| sin(t * 0.5)),
        Layout::Sphere(Projection::HarmonicMean, None) => forward_with::<false>(m, a, b, oa, ob, degrees, #[inline(always)] |t| tan(t * 0.25)),
        Layout::Sphere(Projection::Equidistant, None) => forward_with::<false>(m, a, b, oa, ob, degrees, #[inline(always)] |t| t * (1.0 / PI)),
        Layout::Hemisphere(p, None) => with_hemisphere!(p, radius, _colat => forward_with::<true>(m, a, b, oa, ob, degrees, radius); else return None),
        _ => return None,
    };
    Some(done)
}

/// Inverse on f64 slices, where specialised; `None` otherwise.
pub(super) fn inverse_f64(m: &Mapping, a: &[f64], b: &[f64], oa: &mut [f64], ob: &mut [f64], degrees: bool) -> Option<Result<(), LengthMismatch>> {
    if m.aspect != Aspect::North {
        return None;
    }
    // theta of each projection from (u, v, u^2 + v^2, r), clamped as Projection::*_colatitude
    // and the sphere layout's clamp_colatitude do.
    let done = match m.layout {
        Layout::Sphere(Projection::Lambert, None) => inverse_with(m, a, b, oa, ob, degrees, #[inline(always)] |u, v, n2, r| {
            // lambert::colatitude_of_point: 2 asin r for r <= 0.7, else
            // 2 atan2(r, sqrt(1 - u^2 - v^2)) with 1 - u^2 - v^2 from the exact squares (as the
            // generic code: w + (exact - w)). Both are atan2(r, sqrt(c)), c selected.
            let w = 1.0 - n2;
            let exact = crate::eft::one_minus_norm2(u, v).max(0.0);
            let c = pick(mask(r <= 0.7), (1.0 - r) * (1.0 + r), w + (exact - w));
            upto(atan2_nofallback(r, c.sqrt()) * 2.0, PI)
        }),
        Layout::Sphere(Projection::HarmonicMean, None) => inverse_with(m, a, b, oa, ob, degrees, #[inline(always)] |_, _, _, r| upto(atan(r) * 4.0, PI)),
        Layout::Sphere(Projection::Equidistant, None) => inverse_with(m, a, b, oa, ob, degrees, #[inline(always)] |_, _, _, r| upto(r * PI, PI)),
        Layout::Hemisphere(p, None) => {
            with_hemisphere!(p, _radius, colat => inverse_with(m, a, b, oa, ob, degrees, #[inline(always)] move |_, _, _, r| colat(r)); else return None)
        }
        _ => return None,
    };
    Some(done)
}

/// `theta`, or `top` where it is above (the colatitude clamps).
#[inline(always)]
fn upto(theta: f64, top: f64) -> f64 {
    pick(mask(theta > top), top, theta)
}

/// The forward of one spec: the main pass with the radius `radius`, in radians or degrees.
#[inline(always)]
fn forward_with<const HEMI: bool>(
    m: &Mapping,
    a: &[f64],
    b: &[f64],
    oa: &mut [f64],
    ob: &mut [f64],
    degrees: bool,
    radius: impl Fn(f64) -> f64 + Sync,
) -> Result<(), LengthMismatch> {
    let slow = |p: f64, q: f64| {
        let (lon, lat) = sphere_in(p, q, degrees);
        fast_forward(m, lon, lat)
    };
    if degrees {
        run(a, b, oa, ob, #[inline(always)] |p, q| forward_point::<true, HEMI>(p, q, &radius), slow)
    } else {
        run(a, b, oa, ob, #[inline(always)] |p, q| forward_point::<false, HEMI>(p, q, &radius), slow)
    }
}

/// The inverse of one spec: the main pass with the colatitude `colat`, in radians or degrees.
#[inline(always)]
fn inverse_with(
    m: &Mapping,
    a: &[f64],
    b: &[f64],
    oa: &mut [f64],
    ob: &mut [f64],
    degrees: bool,
    colat: impl Fn(f64, f64, f64, f64) -> f64 + Sync,
) -> Result<(), LengthMismatch> {
    let slow = |x: f64, y: f64| {
        let (lon, lat) = fast_inverse(m, x, y);
        sphere_out(lon, lat, degrees)
    };
    // two steps: the polar coordinates, then the colatitude and the rest
    if degrees {
        super::run2_two_step(a, b, oa, ob, #[inline(always)] |u, v| polar3(u, v), #[inline(always)] |u, v, n2, r, lon| inverse_rest::<true>(u, v, n2, r, lon, &colat), slow)
    } else {
        super::run2_two_step(a, b, oa, ob, #[inline(always)] |u, v| polar3(u, v), #[inline(always)] |u, v, n2, r, lon| inverse_rest::<false>(u, v, n2, r, lon, &colat), slow)
    }
}

/// One sphere point (lon, lat) -> (u, v) and whether to redo it (see the module comment): the
/// generic forward's steps with selects for its tests.
#[inline(always)]
fn forward_point<const DEG: bool, const HEMI: bool>(p: f64, q: f64, radius: &impl Fn(f64) -> f64) -> (f64, f64, bool) {
    let (lon, lat, ok, far) = point_in::<DEG>(p, q);
    let ok = if HEMI { ok & !(lat < 0.0) } else { ok };
    let (u, v, outside) = disc_point(lon, lat, radius);
    let redo = ok & (far | outside);
    let ok = mask(ok);
    (pick(ok, u, f64::NAN), pick(ok, v, f64::NAN), redo)
}

/// The caller's sphere point as the generic code takes it (`sphere_in`, `forward_centre`): lon
/// and lat in radians, whether it is in the domain (finite lon, |lat| <= pi/2, or 90 degrees),
/// and whether its longitude needs the reduction the main pass leaves out (|lon| > 8 pi,
/// `reduce_lon`; in degrees |lon| >= 360, below which `lon % 360` is lon).
#[inline(always)]
pub(super) fn point_in<const DEG: bool>(p: f64, q: f64) -> (f64, f64, bool, bool) {
    // |lat| up to 4 ulp beyond the pole is the pole (crate::domain): clamped, as the generic code
    if DEG {
        let ok = (q.abs() <= crate::domain::LAT_DEG_SLACK) & p.is_finite();
        (p.to_radians(), q.to_radians().clamp(-FRAC_PI_2, FRAC_PI_2), ok, !(p.abs() < 360.0))
    } else {
        let ok = p.is_finite() & (q.abs() <= crate::domain::LAT_SLACK);
        (p, q.clamp(-FRAC_PI_2, FRAC_PI_2), ok, !(p.abs() <= 8.0 * PI))
    }
}

/// The disc point of (lon, lat) for the projection's radius r(theta): `colatitude_of`, the
/// radius, `polar_to_disc`; and whether rounding left it outside the disc (the generic code's
/// rare `clamp_disc` pull, which the main pass leaves to the redo).
#[inline(always)]
pub(super) fn disc_point(lon: f64, lat: f64, radius: &impl Fn(f64) -> f64) -> (f64, f64, bool) {
    let t = FRAC_PI_2 - lat;
    let theta = pick(mask(lat.abs() == FRAC_PI_2), t, t + PIO2_LO);
    let r = radius(theta);
    let (s, c) = sin_cos_nofallback(lon);
    let (u, v) = (r * s, -(r * c));
    (u, v, !(u * u + v * v <= 1.0))
}

/// `disc_to_polar` of a disc point: u^2 + v^2, the radius (hypot unscaled, which it is for
/// max(|u|, |v|) >= 2^-500), the longitude atan2(u, -v) in (-pi, pi], and whether the point is
/// that close to the centre (then the generic code's scaling and its longitude 0 there: redo).
#[inline(always)]
pub(super) fn polar(u: f64, v: f64) -> (f64, f64, f64, bool) {
    let n2 = u * u + v * v;
    let tiny = u.abs().max(v.abs()) < HYPOT_SMALL;
    let lon = atan2_nofallback(u, -v);
    (n2, n2.sqrt(), pick(mask(lon <= -PI), lon + 2.0 * PI, lon), tiny)
}

/// [`polar`] without its flag (the second step recomputes it): (u^2 + v^2, r, lon).
#[inline(always)]
fn polar3(u: f64, v: f64) -> (f64, f64, f64) {
    let (n2, r, lon, _) = polar(u, v);
    (n2, r, lon)
}

/// `latitude_of` a colatitude in [0, pi], then `clamp_lat`.
#[inline(always)]
pub(super) fn latitude(theta: f64) -> f64 {
    let lat = FRAC_PI_2 - theta;
    let lat = pick(mask((theta == 0.0) | (theta == PI)), lat, lat + PIO2_LO);
    pick(mask(lat > FRAC_PI_2), FRAC_PI_2, pick(mask(lat < -FRAC_PI_2), -FRAC_PI_2, lat))
}

/// One disc point (u, v) -> (lon, lat) and whether to redo it (see the module comment), after
/// [`polar`] (the first step, in a loop of its own): the generic inverse's steps with selects for
/// its tests.
#[inline(always)]
fn inverse_rest<const DEG: bool>(u: f64, v: f64, n2: f64, r: f64, lon: f64, colat: &impl Fn(f64, f64, f64, f64) -> f64) -> (f64, f64, bool) {
    let tiny = u.abs().max(v.abs()) < HYPOT_SMALL;
    // within the 4-ulp slack outside the disc (crate::domain): the generic code's rim point
    let ok = n2 <= crate::domain::DISC_SLACK;
    let lat = latitude(colat(u, v, n2, r));
    // from_centre: longitude 0 at a pole, wrap_lon (redone if it would act)
    let wrap = (lon > PI) | (lon <= -PI);
    let lon = pick(mask(lat.abs() == FRAC_PI_2), 0.0, lon);
    let (lon, lat) = if DEG { degrees_out(lon, lat) } else { (lon, lat) };
    let redo = ok & (tiny | wrap | !(n2 <= 1.0));
    let ok = mask(ok);
    (pick(ok, lon, f64::NAN), pick(ok, lat, f64::NAN), redo)
}

/// A sphere point in the caller's units to radians with its longitude reduced as the generic
/// code reduces it (degrees mod 360 exactly, by `sphere_in`; radians beyond 8 pi through the
/// libm's sine and cosine, as `reduce_lon`): for a kernel's redo of a huge longitude, which then
/// runs its main pass again, so that lon and lon + 360 k give the same bits.
#[inline]
pub(super) fn reduced(lon: f64, lat: f64, degrees: bool) -> (f64, f64) {
    let (lon, lat) = super::sphere_in(lon, lat, degrees);
    if lon.abs() > 8.0 * PI && lon.is_finite() {
        let (s, c) = lon.sin_cos();
        (s.atan2(c), lat)
    } else {
        (lon, lat)
    }
}

/// `batch::sphere_out` for degrees with selects: poles exactly +-90, longitude in (-180, 180].
#[inline(always)]
pub(super) fn degrees_out(lon: f64, lat: f64) -> (f64, f64) {
    let lat_d = pick(mask(lat.abs() == FRAC_PI_2), 90f64.copysign(lat), lat.to_degrees().clamp(-90.0, 90.0));
    let l = lon.to_degrees();
    (pick(mask(l <= -180.0), l + 360.0, pick(mask(l > 180.0), l - 360.0, l)), lat_d)
}

/// The two passes of [`super::run2_two_pass`]: the branch-free `fast` over every point, writing a
/// flag per point, then `slow` (the generic code) over the flagged ones; on x86-64 CPUs with
/// AVX2 + FMA the loops run from their copy compiled for it, the same IEEE operations four lanes
/// wide, so the same bits, faster (`simd::set_enabled(false)` and the benchmark's `--no-simd`
/// turn the copy off).
#[inline(always)]
fn run<K, S>(a: &[f64], b: &[f64], oa: &mut [f64], ob: &mut [f64], fast: K, slow: S) -> Result<(), LengthMismatch>
where
    K: Fn(f64, f64) -> (f64, f64, bool) + Sync,
    S: Fn(f64, f64) -> (f64, f64) + Sync,
{
    super::run2_two_pass(a, b, oa, ob, fast, slow)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::in_disc;
    use crate::spec::parse;

    use super::super::simd::BASELINE;

    struct Lcg(u64);
    impl Lcg {
        fn unit(&mut self) -> f64 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Every spec with a specialised kernel (mixture at its default beta and at two others).
    const SPECS: [&str; 10] = [
        "sphere/lambert",
        "sphere/harmonic-mean",
        "sphere/equidistant",
        "hemisphere/lambert",
        "hemisphere/stereographic",
        "hemisphere/harmonic-mean",
        "hemisphere/mixture",
        "hemisphere/mixture,beta=0",
        "hemisphere/mixture,beta=1",
        "hemisphere/equidistant",
    ];

    fn nudge(x: f64, k: i64) -> f64 {
        if x == 0.0 {
            (k as f64) * 5e-324
        } else {
            f64::from_bits((x.to_bits() as i64 + k) as u64)
        }
    }

    /// Sphere points in radians (or degrees): uniform over the sphere, then the seams: poles,
    /// equator, the meridians m pi/4 nudged by a few ulp, signed zeros, tiny and huge values,
    /// the reduction limits, NaN, inf and out-of-range latitudes.
    fn sphere_points(n: usize, degrees: bool) -> Vec<(f64, f64)> {
        let mut g = Lcg(2016);
        let mut v: Vec<(f64, f64)> = (0..n).map(|_| (PI * (2.0 * g.unit() - 1.0), (2.0 * g.unit() - 1.0).asin())).collect();
        let h = FRAC_PI_2;
        let mut lats = vec![0.0, -0.0, h, -h, 1e-300, -1e-300, 5e-324, -5e-324, 1e-17, -1e-17, 1e-8, 0.5, -0.5, 1.0, -1.0];
        lats.extend([h - 1e-15, 1e-15 - h, h - 1e-8, 1e-8 - h, nudge(h, -1), nudge(-h, -1), nudge(h, -2), nudge(h, 1), nudge(-h, 1), 2.0, -2.0]);
        lats.extend([f64::NAN, f64::INFINITY, f64::NEG_INFINITY]);
        let mut lons = vec![1e-300, -1e-300, 5e-324, -5e-324, 1e6, -1e6, 1e17, -1e17, 1e300, f64::MAX, f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
        for m in -9..=9 {
            for k in -3..=3 {
                lons.push(nudge(m as f64 * core::f64::consts::FRAC_PI_4, k));
            }
        }
        for w in [8.0 * PI, -8.0 * PI, REDUCE_LIMIT_PROBE, -REDUCE_LIMIT_PROBE, 2.0 * PI, -2.0 * PI] {
            lons.extend([nudge(w, -1), w, nudge(w, 1)]);
        }
        for &lon in &lons {
            for &lat in &lats {
                v.push((lon, lat));
            }
            for _ in 0..50 {
                v.push((lon, (2.0 * g.unit() - 1.0).asin()));
            }
        }
        for &lat in &lats {
            for _ in 0..50 {
                v.push((PI * (2.0 * g.unit() - 1.0), lat));
            }
        }
        if degrees {
            let mut d: Vec<(f64, f64)> = v.iter().map(|&(lon, lat)| (lon.to_degrees(), lat.to_degrees())).collect();
            let mut dl = vec![0.0, -0.0, 90.0, -90.0, nudge(90.0, 1), nudge(-90.0, 1), nudge(90.0, -1), 90.0 + 1e-13, 45.0, -45.0, 1e-300, -5e-324];
            dl.extend([f64::NAN, f64::INFINITY]);
            let mut dn = vec![1e6, -1e6, 1e17, -1e17, 1e300, -1e300, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 5e-324, -5e-324];
            for m in -9..=9 {
                for k in -2..=2 {
                    dn.push(nudge(m as f64 * 45.0, k));
                }
            }
            for w in [360.0f64, -360.0, 720.0, -720.0, 540.0] {
                dn.extend([nudge(w, -1), w, nudge(w, 1)]);
            }
            for &lon in &dn {
                for &lat in &dl {
                    d.push((lon, lat));
                }
                for _ in 0..50 {
                    d.push((lon, (2.0 * g.unit() - 1.0).asin().to_degrees()));
                }
            }
            return d;
        }
        v
    }

    /// A longitude near fastmath's REDUCE_LIMIT (there the fast sin_cos would need the libm).
    const REDUCE_LIMIT_PROBE: f64 = crate::fastmath::REDUCE_LIMIT;

    /// Disc points: area-uniform, then the seams: the centre with signed zeros, the axes, the
    /// rim (on, an ulp in, an ulp out), tiny points around hypot's scaling bound, the whole-sphere
    /// Lambert's switch at r = 0.7, directions next to (-0, -1) (the longitude's -pi/pi seam),
    /// NaN and inf.
    fn disc_points(n: usize) -> Vec<(f64, f64)> {
        let mut g = Lcg(1989);
        let mut v = Vec::with_capacity(n + 100_000);
        for _ in 0..n {
            let (r, t) = (g.unit().sqrt(), 2.0 * PI * g.unit());
            v.push((r * t.cos(), r * t.sin()));
        }
        let z = [0.0, -0.0];
        for a in z {
            for b in z {
                v.push((a, b));
            }
        }
        let mut radii = vec![1.0, nudge(1.0, -1), nudge(1.0, -2), nudge(1.0, 1), 0.7, nudge(0.7, 1), nudge(0.7, -1), 0.5, 1e-8];
        radii.extend([5e-324, 1e-320, 1e-300, HYPOT_SMALL, nudge(HYPOT_SMALL, -1), nudge(HYPOT_SMALL, 1), 1e-150, 1e-160, 1e-200]);
        for &r in &radii {
            for (a, b) in [(r, 0.0), (-r, 0.0), (0.0, r), (0.0, -r), (r, -0.0), (-r, -0.0), (-0.0, r), (-0.0, -r), (5e-324, -r), (-5e-324, -r)] {
                v.push((a, b));
            }
            let s = core::f64::consts::FRAC_1_SQRT_2;
            for (a, b) in [(r * s, r * s), (-r * s, r * s), (r * s, -r * s), (-r * s, -r * s)] {
                v.push((a, b));
            }
            for _ in 0..200 {
                let t = 2.0 * PI * g.unit();
                v.push((r * t.cos(), r * t.sin()));
            }
        }
        // points on and next to the rim, and next to r = 0.7, in every direction
        for _ in 0..20_000 {
            let t = 2.0 * PI * g.unit();
            let (c, s) = (t.cos(), t.sin());
            for k in -2..=2 {
                v.push((nudge(c, k), s));
                v.push((0.7 * c, nudge(0.7 * s, k)));
            }
            let e = 10f64.powi(-((g.unit() * 17.0) as i32));
            v.push((c * (1.0 - e), s * (1.0 - e)));
        }
        v.extend([(f64::NAN, 0.0), (0.0, f64::NAN), (f64::INFINITY, 0.0), (0.0, f64::NEG_INFINITY), (2.0, 0.0), (0.8, 0.8)]);
        v
    }

    /// The generic kernel's forward, as batch.rs runs it for these specs without this module.
    fn generic_forward(m: &Mapping, p: f64, q: f64, degrees: bool) -> (f64, f64) {
        let (lon, lat) = sphere_in(p, q, degrees);
        fast_forward(m, lon, lat)
    }

    fn generic_inverse(m: &Mapping, x: f64, y: f64, degrees: bool) -> (f64, f64) {
        let (lon, lat) = fast_inverse(m, x, y);
        sphere_out(lon, lat, degrees)
    }

    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    /// The kernel over `pts` on this thread, in calls below the parallel threshold, with the
    /// baseline loops or (where the CPU has it) the AVX2 copy.
    fn kernel(pts: &[(f64, f64)], baseline: bool, f: impl Fn(&[f64], &[f64], &mut [f64], &mut [f64])) -> Vec<(f64, f64)> {
        BASELINE.with(|b| b.set(baseline));
        let mut out = Vec::with_capacity(pts.len());
        for c in pts.chunks(10_007) {
            let (a, b): (Vec<f64>, Vec<f64>) = c.iter().copied().unzip();
            let (mut x, mut y) = (vec![0.0; c.len()], vec![0.0; c.len()]);
            f(&a, &b, &mut x, &mut y);
            out.extend(x.into_iter().zip(y));
        }
        BASELINE.with(|b| b.set(false));
        out
    }

    #[test]
    fn forward_is_the_generic_kernel_to_the_bit() {
        for spec in SPECS {
            let m = parse(spec).unwrap();
            for degrees in [false, true] {
                let pts = sphere_points(300_000, degrees);
                for baseline in [true, false] {
                    let got = kernel(&pts, baseline, |a, b, x, y| {
                        forward_f64(&m, a, b, x, y, degrees).expect("specialised").unwrap();
                    });
                    for (&(p, q), &(u, v)) in pts.iter().zip(&got) {
                        let (a, b) = generic_forward(&m, p, q, degrees);
                        assert!(same(u, a) && same(v, b), "{spec} deg={degrees} base={baseline} ({p:e}, {q:e}): ({u:e}, {v:e}) vs ({a:e}, {b:e})");
                        assert!(u.is_nan() || in_disc(u, v), "{spec} ({p}, {q}): ({u}, {v}) outside the disc");
                    }
                }
            }
        }
    }

    #[test]
    fn inverse_is_the_generic_kernel_to_the_bit() {
        let pts = disc_points(300_000);
        for spec in SPECS {
            let m = parse(spec).unwrap();
            for degrees in [false, true] {
                let end = if degrees { 180.0 } else { PI };
                for baseline in [true, false] {
                    let got = kernel(&pts, baseline, |a, b, x, y| {
                        inverse_f64(&m, a, b, x, y, degrees).expect("specialised").unwrap();
                    });
                    for (&(p, q), &(lon, lat)) in pts.iter().zip(&got) {
                        let (a, b) = generic_inverse(&m, p, q, degrees);
                        assert!(same(lon, a) && same(lat, b), "{spec} deg={degrees} base={baseline} ({p:e}, {q:e}): ({lon:e}, {lat:e}) vs ({a:e}, {b:e})");
                        assert!(lon.is_nan() || (lon > -end && lon <= end && lat.abs() <= end / 2.0), "{spec} ({p}, {q})");
                    }
                }
            }
        }
    }

    #[test]
    fn whole_slices_through_the_public_api() {
        // Millions of uniform points, in parallel, through Mapping::{forward,inverse}_f64: the same
        // bits as the generic kernel, and the libm scalar API within a few ulp of the output scale.
        let mut g = Lcg(7);
        let n = 2_000_000;
        let (lon, lat): (Vec<f64>, Vec<f64>) = (0..n).map(|_| (PI * (2.0 * g.unit() - 1.0), (2.0 * g.unit() - 1.0).asin())).unzip();
        let (du, dv): (Vec<f64>, Vec<f64>) = (0..n)
            .map(|_| {
                let (r, t) = (g.unit().sqrt(), 2.0 * PI * g.unit());
                (r * t.cos(), r * t.sin())
            })
            .unzip();
        let (mut x, mut y) = (vec![0.0; n], vec![0.0; n]);
        for spec in SPECS {
            let m = parse(spec).unwrap();
            let hemi = spec.starts_with("hemisphere");
            m.forward_f64(&lon, &lat, &mut x, &mut y, false).unwrap();
            for i in 0..n {
                let (a, b) = generic_forward(&m, lon[i], lat[i], false);
                assert!(same(x[i], a) && same(y[i], b), "{spec} forward ({}, {})", lon[i], lat[i]);
                if i % 16 == 0 && !(hemi && lat[i] < 0.0) {
                    let (a, b) = m.forward(lon[i], lat[i]);
                    assert!((x[i] - a).abs() <= 4.0 * f64::EPSILON && (y[i] - b).abs() <= 4.0 * f64::EPSILON, "{spec}");
                }
            }
            m.inverse_f64(&du, &dv, &mut x, &mut y, false).unwrap();
            for i in 0..n {
                let (a, b) = generic_inverse(&m, du[i], dv[i], false);
                assert!(same(x[i], a) && same(y[i], b), "{spec} inverse ({}, {})", du[i], dv[i]);
                if i % 16 == 0 {
                    // the scalar API keeps the libm; lon to 4 ulp of pi (it wraps at +-pi)
                    let (a, b) = m.inverse(du[i], dv[i]);
                    let d = (x[i] - a).abs();
                    assert!(d.min((d - 2.0 * PI).abs()) <= 4.0 * PI * f64::EPSILON && (y[i] - b).abs() <= 4.0 * f64::EPSILON, "{spec}");
                }
            }
        }
    }

    #[test]
    fn other_aspects_and_square_layouts_are_left_to_the_generic_loop() {
        let (a, b, mut x, mut y) = ([0.1], [0.2], [0.0], [0.0]);
        for spec in ["sphere/lambert,center=south", "hemisphere/lambert,lat0=45", "sphere/lambert/shirley", "hemisphere/equidistant,lon0=10", "disc/squircle", "quincuncial/lambert/shirley"] {
            let m = parse(spec).unwrap();
            assert!(forward_f64(&m, &a, &b, &mut x, &mut y, false).is_none(), "{spec}");
            assert!(inverse_f64(&m, &a, &b, &mut x, &mut y, false).is_none(), "{spec}");
        }
        let m = parse("hemisphere/lambert,lat0=90,lon0=0").unwrap();
        assert!(forward_f64(&m, &a, &b, &mut x, &mut y, false).is_some());
        assert_eq!(forward_f64(&m, &a, &b[..0], &mut x, &mut y, false), Some(Err(LengthMismatch)));
    }

    #[test]
    fn exact_values_at_the_seams() {
        // Poles, the centre and the rim: exactly what the generic code gives (checked bit for bit
        // above); spelled out here for a few.
        let m = parse("sphere/lambert").unwrap();
        let (mut x, mut y) = ([0.0; 4], [0.0; 4]);
        m.forward_f64(&[0.3, -2.0, 0.0, 1e17], &[FRAC_PI_2, -FRAC_PI_2, 0.0, FRAC_PI_2], &mut x, &mut y, false).unwrap();
        assert_eq!((x[0], y[0]), (0.0, -0.0));
        assert!(in_disc(x[1], y[1]) && (x[1].hypot(y[1]) - 1.0).abs() <= f64::EPSILON);
        assert_eq!(x[2], 0.0);
        let m = parse("hemisphere/stereographic").unwrap();
        let (u, v) = ([0.0, -0.0, 1.0, 0.0], [0.0, -1.0, 0.0, 1.0 + 1e-15]);
        m.inverse_f64(&u, &v, &mut x, &mut y, true).unwrap();
        assert_eq!((x[0], y[0]), (0.0, 90.0));
        for i in 1..3 {
            // the rim: lat 6e-17 rad (the f64 pi/2's shortfall), as the generic code has it
            let (a, b) = generic_inverse(&m, u[i], v[i], true);
            assert_eq!((x[i].to_bits(), y[i].to_bits()), (a.to_bits(), b.to_bits()));
            assert!(y[i].abs() < 1e-14);
        }
        assert!(x[3].is_nan() && y[3].is_nan());
    }
}
