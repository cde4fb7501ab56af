//! Specialised slice kernels for the quincuncial layout (Peirce's square, the paper's section
//! 4.2) with the north pole at the centre: a branch-free main pass composed of the projection's
//! branch-free hemisphere <-> disc step (`with_hemisphere!` in batch.rs) and the method's
//! branch-free disc <-> square step (`with_disc_fast!`), then the rare points it flags through
//! the generic code. `None` where there is no such kernel (another aspect; the stretch
//! method): the caller runs the generic loop. With the conformal method on CPUs with AVX-512F the forward runs in
//! three passes a chunk instead (`conformal_staged`), so that the method's step is the
//! hand-written eight-lane kernel of batch/avx512.rs; the same bits.
//!
//! The generic chain ([`Mapping::forward`], [`Mapping::inverse`] on [`super::fastmath::Fast`]):
//!
//! ```text
//! forward:  (degrees: NaN unless |lat| <= 90 and lon finite; to radians, lat clamped)
//!           NaN unless lon finite and |lat| <= pi/2; lon reduced if |lon| > 8 pi
//!           fold the south onto the north: lat -> |lat|
//!           r = r_p(pi/2 - |lat|), (u, v) = (r sin(lon + pi/4), -(r cos(lon + pi/4))), into the disc
//!           (sx, sy) = the method's disc -> square
//!           (x, y) = ((sx + sy)/2, (sy - sx)/2), the diamond; the south folded out of it; clamped
//! inverse:  NaN outside the square; the north is the inner diamond |x| + |y| <= 1, the south
//!           folded into it; (sx, sy) = (x - y, x + y), clamped
//!           (u, v) = the method's square -> disc (clamped into the disc)
//!           r = hypot(u, v), lon = atan2(u, -v), lat = pi/2 - theta_p(r)
//!           (lon - pi/4, +-lat), lon wrapped into (-pi, pi], 0 at a pole
//!           (degrees: poles exactly +-90, lon in (-180, 180])
//! ```
//!
//! The main pass does these steps with selects for the tests. Flagged: huge longitudes
//! (|lon| > 8 pi, or |lon| >= 360 in degrees), which are reduced as the generic code reduces
//! them and then go through the main pass again (so lon and lon + 360 k give the same bits);
//! and, redone by the generic code, a disc point
//! that rounding left outside the disc (either direction), a point the method's main pass
//! flags (next to a square corner, see batch/special.rs), disc points within 2^-500 of the
//! centre (the generic hypot scales there), and a wrapped longitude that rounding put outside
//! (-pi, pi]. The projection step is the generic code's operations (the same bits); the method
//! step is within a few ulp of the generic code's (batch/special.rs); so is the result, which
//! the tests below check over millions of points and the seams.

use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use super::fastmath::{mask, pick};
use super::sphere::{disc_point, latitude, point_in, polar};
use super::{fast_forward, fast_inverse, in_square, run2_two_pass, sphere_out, LengthMismatch};
use crate::disc_square::Method;
use crate::layout::aspect::Aspect;
use crate::mapping::{Layout, Mapping};
use crate::sphere_disc::Projection;


/// Forward on f64 slices, where specialised; `None` otherwise.
pub(super) fn forward_f64(m: &Mapping, a: &[f64], b: &[f64], oa: &mut [f64], ob: &mut [f64], degrees: bool) -> Option<Result<(), LengthMismatch>> {
    let Layout::Quincuncial(p, method) = m.layout else { return None };
    if m.aspect != Aspect::North {
        return None;
    }
    Some(with_hemisphere!(p, radius, _colat => with_disc_fast!(forward method, to_square => {
        // A flagged point: its longitude reduced as the generic code reduces it (degrees mod 360
        // exactly; radians beyond 8 pi through the libm's sine and cosine), then the main pass
        // again, so that lon and lon + 360 k give the same bits; the generic code only where the
        // main pass flags the reduced point too.
        let slow = |lon: f64, lat: f64| {
            let (lon, lat) = super::sphere::reduced(lon, lat, degrees);
            match forward_point::<false>(lon, lat, &radius, &to_square) {
                (x, y, false) => (x, y),
                _ => fast_forward(m, lon, lat),
            }
        };
        #[cfg(target_arch = "x86_64")]
        if method == crate::disc_square::Method::Conformal && super::simd::avx512() {
            return Some(conformal_staged(a, b, oa, ob, degrees, &radius, &slow));
        }
        if degrees {
            run2_two_pass(a, b, oa, ob, #[inline(always)] |p, q| forward_point::<true>(p, q, &radius, &to_square), slow)
        } else {
            run2_two_pass(a, b, oa, ob, #[inline(always)] |p, q| forward_point::<false>(p, q, &radius, &to_square), slow)
        }
    }; else return None); else return None))
}

/// Inverse on f64 slices, where specialised; `None` otherwise.
pub(super) fn inverse_f64(m: &Mapping, a: &[f64], b: &[f64], oa: &mut [f64], ob: &mut [f64], degrees: bool) -> Option<Result<(), LengthMismatch>> {
    let Layout::Quincuncial(p, method) = m.layout else { return None };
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

/// Clamp to [-1, 1] by selects, NaN kept (`clamp_square`).
#[inline(always)]
fn unit(x: f64) -> f64 {
    pick(mask(x > 1.0), 1.0, pick(mask(x < -1.0), -1.0, x))
}

/// Mirror across the quadrant's edge of the diamond, as `layout::quincuncial::fold`.
#[inline(always)]
fn fold(x: f64, y: f64) -> (f64, f64) {
    let sx = pick(mask(x >= 0.0), 1.0, -1.0);
    let sy = pick(mask(y >= 0.0), 1.0, -1.0);
    let p = sx * sy;
    (sx - y * p, sy - x * p)
}

/// One sphere point -> (x, y) on the square, and whether to redo it (see the module comment).
#[inline(always)]
fn forward_point<const DEG: bool>(
    p: f64,
    q: f64,
    radius: &impl Fn(f64) -> f64,
    to_square: &impl Fn(f64, f64) -> (f64, f64, bool),
) -> (f64, f64, bool) {
    let (u, v, north, ok, redo) = to_disc_point::<DEG>(p, q, radius);
    let (sx, sy, corner) = to_square(u, v);
    let (x, y) = from_square_point(sx, sy, north, ok);
    (x, y, ok & (redo | corner))
}

/// The first half of [`forward_point`]: the sphere point to the disc point of its hemisphere,
/// (u, v, north, in the domain, to redo).
#[inline(always)]
fn to_disc_point<const DEG: bool>(p: f64, q: f64, radius: &impl Fn(f64) -> f64) -> (f64, f64, bool, bool, bool) {
    let (lon, lat, ok, far) = point_in::<DEG>(p, q);
    let north = lat >= 0.0;
    let lat = pick(mask(north), lat, -lat);
    let (u, v, outside) = disc_point(lon + FRAC_PI_4, lat, radius);
    (u, v, north, ok, ok & (far | outside))
}

/// The second half of [`forward_point`]: the hemisphere square point to the map, NaN where the
/// sphere point was not in the domain.
#[inline(always)]
fn from_square_point(sx: f64, sy: f64, north: bool, ok: bool) -> (f64, f64) {
    // square_to_diamond, the south folded out of the diamond, clamp_square
    let (x, y) = ((sx + sy) * 0.5, (sy - sx) * 0.5);
    let (fx, fy) = fold(x, y);
    let n = mask(north);
    let (x, y) = (unit(pick(n, x, fx)), unit(pick(n, y, fy)));
    let ok = mask(ok);
    (pick(ok, x, f64::NAN), pick(ok, y, f64::NAN))
}

/// The forward with the conformal method on CPUs with AVX-512 (F, DQ), three passes a chunk: the
/// sphere points to their disc points ([`to_disc_point`]), the disc points to the hemisphere
/// square by the hand-written AVX-512 kernel (batch/avx512.rs, the baseline's bits), then the
/// square points onto the map ([`from_square_point`]), and the flagged points through `slow`.
/// The same bits as [`forward_point`] with `special::conformal_disc_to_square`.
#[cfg(target_arch = "x86_64")]
#[allow(clippy::too_many_arguments)]
fn conformal_staged(
    a: &[f64],
    b: &[f64],
    oa: &mut [f64],
    ob: &mut [f64],
    degrees: bool,
    radius: &(impl Fn(f64) -> f64 + Sync),
    slow: &(impl Fn(f64, f64) -> (f64, f64) + Sync),
) -> Result<(), LengthMismatch> {
    use crate::disc_square::Method;
    let method = |u: f64, v: f64| match super::special::conformal_disc_to_square(u, v) {
        (x, y, false) => (x, y),
        _ => super::disc_forward(Method::Conformal, u, v),
    };
    super::run2_chunks(a, b, oa, ob, |a, b, oa, ob| {
        let n = a.len();
        let mut buf = vec![0.0f64; 4 * n];
        let (u, rest) = buf.split_at_mut(n);
        let (v, rest) = rest.split_at_mut(n);
        let (sx, sy) = rest.split_at_mut(n);
        let (mut north, mut ok, mut redo) = (vec![false; n], vec![false; n], vec![false; n]);
        // SAFETY: the caller checked AVX-512F and DQ (simd::avx512).
        unsafe {
            if degrees {
                disc_points_avx512::<true>(a, b, u, v, &mut north, &mut ok, &mut redo, radius);
            } else {
                disc_points_avx512::<false>(a, b, u, v, &mut north, &mut ok, &mut redo, radius);
            }
            super::avx512::conformal_disc_to_square(u, v, sx, sy, &method);
            onto_map_avx512(sx, sy, &north, &ok, oa, ob);
        }
        for i in 0..n {
            if redo[i] {
                (oa[i], ob[i]) = slow(a[i], b[i]);
            }
        }
    })
}

/// The first pass of [`conformal_staged`], compiled for AVX-512 (the compiler vectorises it).
///
/// # Safety
/// The CPU must have AVX-512F and DQ.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq")]
#[allow(clippy::too_many_arguments)]
unsafe fn disc_points_avx512<const DEG: bool>(
    a: &[f64],
    b: &[f64],
    u: &mut [f64],
    v: &mut [f64],
    north: &mut [bool],
    ok: &mut [bool],
    redo: &mut [bool],
    radius: &impl Fn(f64) -> f64,
) {
    for i in 0..a.len().min(b.len()).min(u.len()).min(v.len()).min(north.len()).min(ok.len()).min(redo.len()) {
        (u[i], v[i], north[i], ok[i], redo[i]) = to_disc_point::<DEG>(a[i], b[i], radius);
    }
}

/// The last pass of [`conformal_staged`], compiled for AVX-512.
///
/// # Safety
/// The CPU must have AVX-512F and DQ.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq")]
unsafe fn onto_map_avx512(sx: &[f64], sy: &[f64], north: &[bool], ok: &[bool], oa: &mut [f64], ob: &mut [f64]) {
    for i in 0..sx.len().min(sy.len()).min(north.len()).min(ok.len()).min(oa.len()).min(ob.len()) {
        (oa[i], ob[i]) = from_square_point(sx[i], sy[i], north[i], ok[i]);
    }
}

/// One square point -> (lon, lat), and whether to redo it (see the module comment).
#[inline(always)]
fn inverse_point<const DEG: bool>(
    a: f64,
    b: f64,
    colat: &impl Fn(f64) -> f64,
    to_disc: &impl Fn(f64, f64) -> (f64, f64, bool),
) -> (f64, f64, bool) {
    let ok = in_square(a, b);
    let north = a.abs() + b.abs() <= 1.0; // in_diamond
    let (fx, fy) = fold(a, b);
    let n = mask(north);
    let (x, y) = (pick(n, a, fx), pick(n, b, fy));
    let (sx, sy) = (unit(x - y), unit(x + y));
    let (u, v, flagged) = to_disc(sx, sy);
    // disc_to_polar (the centre, where the longitude is 0, is among the tiny points redone) and
    // latitude_of the projection's colatitude, then the layout's longitude offset and hemisphere
    let (_, r, lon, tiny) = polar(u, v);
    let lat = latitude(colat(r));
    let lat = pick(n, lat, -lat);
    let lon = lon - FRAC_PI_4;
    // from_centre: longitude 0 at a pole, wrap_lon: lon - pi/4 lies in (-5pi/4, 3pi/4], so the
    // wrap adds 2 pi below -pi (wrap_lon's k = -1); its rounding fix-ups are redone
    let low = lon <= -PI;
    let w = pick(mask(low), lon - (-2.0 * PI), lon);
    let odd = (w <= -PI) | (w > PI);
    let lon = pick(mask(lat.abs() == FRAC_PI_2), 0.0, w);
    let (lon, lat) = if DEG { super::sphere::degrees_out(lon, lat) } else { (lon, lat) };
    let redo = ok & (flagged | tiny | odd);
    let ok = mask(ok);
    (pick(ok, lon, f64::NAN), pick(ok, lat, f64::NAN), redo)
}

#[cfg(test)]
mod tests {
    use super::super::special::tests::{err, Lcg};
    use crate::spec::parse;
    use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

    /// Every quincuncial spec with a kernel here.
    fn specs() -> Vec<String> {
        let mut v = Vec::new();
        for p in ["lambert", "stereographic", "harmonic-mean", "mixture", "equidistant"] {
            for m in ["shirley", "squircle", "elliptical", "conformal"] {
                v.push(format!("quincuncial/{p}/{m}"));
            }
        }
        v
    }

    /// Sphere points: uniform, then the seams (poles, equator, the meridians m pi/4 and their
    /// neighbours), signed zeros, tiny and huge values, NaN, inf, beyond the poles.
    fn sphere_points(n: usize, degrees: bool) -> Vec<(f64, f64)> {
        let mut g = Lcg(4242);
        let mut v: Vec<(f64, f64)> = (0..n).map(|_| (PI * (2.0 * g.unit() - 1.0), (2.0 * g.unit() - 1.0).asin())).collect();
        for m in -8..=8 {
            let l = m as f64 * FRAC_PI_4;
            for k in -2i64..=2 {
                let l = if l == 0.0 { k as f64 * 1e-300 } else { f64::from_bits((l.to_bits() as i64 + k) as u64) };
                for _ in 0..100 {
                    v.push((l, (2.0 * g.unit() - 1.0).asin()));
                }
                v.extend([(l, 0.0), (l, -0.0), (l, FRAC_PI_2), (l, -FRAC_PI_2), (l, 1e-300), (l, FRAC_PI_2 - 1e-15), (l, 1e-15 - FRAC_PI_2)]);
            }
        }
        v.extend([(1e6, 0.3), (-1e17, -0.2), (f64::NAN, 0.0), (0.0, f64::NAN), (f64::INFINITY, 0.1), (0.0, 1.6), (0.0, -1.6)]);
        if degrees {
            for p in v.iter_mut() {
                *p = (p.0.to_degrees(), p.1.to_degrees());
            }
            v.extend([(359.9, 10.0), (-360.0, 0.0), (720.5, -45.0), (180.0, 90.0), (-180.0, -90.0), (0.0, 90.000001)]);
        }
        v
    }

    /// Square points: uniform, the diamond's edges (the equator), its axes and diagonals, the
    /// corners, the centre, signed zeros, and a few outside or not numbers.
    fn square_points(n: usize) -> Vec<(f64, f64)> {
        let mut g = Lcg(4343);
        let mut v: Vec<(f64, f64)> = (0..n).map(|_| (2.0 * g.unit() - 1.0, 2.0 * g.unit() - 1.0)).collect();
        for _ in 0..10_000 {
            let a = 2.0 * g.unit() - 1.0;
            let b = 1.0 - a.abs();
            v.extend([(a, b), (a, -b), (a, 0.0), (0.0, a), (a, a), (a, -a), (1.0, a), (a, -1.0), (-0.0, a), (a, -0.0)]);
        }
        v.extend([(0.0, 0.0), (-0.0, -0.0), (1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0), (1.0, 0.0), (0.0, -1.0), (1e-300, 0.0)]);
        v.extend([(1.0 + 1e-15, 0.0), (f64::NAN, 0.0), (0.0, f64::INFINITY)]);
        v
    }

    /// The kernel against the generic scalar code (on the platform libm): NaN at the same
    /// points; the square within 64 ulp of 1; latitudes within 64 ulp of pi/2 and longitudes
    /// within 64 ulp of pi (the libm's and the kernels' elementary functions differ by an ulp
    /// or two; the chain's derivatives amplify that a few times, and the methods' square-root
    /// conditioning next to the hemisphere square's corners, which are the quincuncial square's
    /// edge midpoints, up to a few tens of times: the worst seen are printed), the same
    /// where one side wraps to +-pi; where a square coordinate is +-1 the other may be either
    /// copy of the border point (x, +-1) = (-x, +-1) (the southern antimeridian is the border
    /// twice; within 8 ulp of the border either copy counts).
    fn check(spec: &str, degrees: bool) {
        let m = parse(spec).unwrap();
        let scale = if degrees { 180.0 / PI } else { 1.0 };
        let sph = sphere_points(300_000, degrees);
        let (lon, lat): (Vec<f64>, Vec<f64>) = sph.iter().copied().unzip();
        let (mut x, mut y) = (vec![0.0; lon.len()], vec![0.0; lon.len()]);
        m.forward_f64(&lon, &lat, &mut x, &mut y, degrees).unwrap();
        let mut worst = 0.0f64;
        // The conformal forward: at the hemisphere square's corners its square-root singularity
        // turns the kernels' and the libm's ulp differences (in sin and cos) into 1e-8, so it is
        // held to the generic code on the kernels' own elementary functions instead, which its
        // main pass reproduces to the bit.
        if spec.ends_with("/conformal") {
            for i in 0..lon.len() {
                let (l, t) = if degrees { super::super::sphere_in(lon[i], lat[i], true) } else { (lon[i], lat[i]) };
                let (a, b) = super::super::fast_forward(&m, l, t);
                assert_eq!((x[i].to_bits(), y[i].to_bits()), (a.to_bits(), b.to_bits()), "{spec} ({}, {})", lon[i], lat[i]);
            }
        }
        let vs_libm = !spec.ends_with("/conformal");
        for i in 0..if vs_libm { lon.len() } else { 0 } {
            let (l, t) = if degrees { super::super::sphere_in(lon[i], lat[i], true) } else { (lon[i], lat[i]) };
            let (a, b) = m.forward(l, t);
            if a.is_nan() {
                assert!(x[i].is_nan() && y[i].is_nan(), "{spec} ({}, {}): ({}, {}) not NaN", lon[i], lat[i], x[i], y[i]);
                continue;
            }
            let mut e = err(x[i], a, 1.0).max(err(y[i], b, 1.0));
            if b.abs() >= 1.0 - 8.0 * f64::EPSILON {
                e = e.min(err(x[i], -a, 1.0).max(err(y[i], b, 1.0)));
            }
            if a.abs() >= 1.0 - 8.0 * f64::EPSILON {
                e = e.min(err(x[i], a, 1.0).max(err(y[i], -b, 1.0)));
            }
            worst = worst.max(e);
            assert!(e <= 64.0, "{spec} ({}, {}): ({}, {}) vs ({a}, {b}), {e} ulp", lon[i], lat[i], x[i], y[i]);
            assert!(x[i].abs() <= 1.0 && y[i].abs() <= 1.0);
        }
        let sq = square_points(300_000);
        let (sa, sb): (Vec<f64>, Vec<f64>) = sq.iter().copied().unzip();
        let (mut lo, mut la) = (vec![0.0; sa.len()], vec![0.0; sa.len()]);
        m.inverse_f64(&sa, &sb, &mut lo, &mut la, degrees).unwrap();
        let mut worst_inv = 0.0f64;
        for i in 0..sa.len() {
            let (a, b) = m.inverse(sa[i], sb[i]);
            if a.is_nan() {
                assert!(lo[i].is_nan() && la[i].is_nan(), "{spec} ({}, {}) not NaN", sa[i], sb[i]);
                continue;
            }
            let (a, b) = super::super::sphere_out(a, b, degrees);
            let d = (lo[i] - a).abs();
            let dl = d.min((d - 2.0 * PI * scale).abs());
            let e = (dl / (PI * scale * f64::EPSILON)).max(err(la[i], b, FRAC_PI_2 * scale));
            // the longitude is undefined at a pole (0 there); next to one it is ill-conditioned
            let near_pole = (FRAC_PI_2 * scale - b.abs()) < 1e-6 * scale;
            if !near_pole {
                worst_inv = worst_inv.max(e);
            }
            assert!(e <= 64.0 || near_pole && err(la[i], b, FRAC_PI_2 * scale) <= 64.0, "{spec} {degrees} ({}, {}): ({}, {}) vs ({a}, {b}), {e}", sa[i], sb[i], lo[i], la[i]);
            let end = PI * scale;
            assert!(lo[i] > -end && lo[i] <= end && la[i].abs() <= FRAC_PI_2 * scale);
        }
        eprintln!("{spec} degrees {degrees}: worst {worst} ulp forward, {worst_inv} ulp inverse");
    }

    #[test]
    fn quincuncial_kernels_match_the_generic_code() {
        for spec in specs() {
            check(&spec, false);
        }
    }

    /// The conformal forward's AVX-512 path ([`super::conformal_staged`]: three passes a chunk,
    /// the hand-written kernel in the middle) gives the bits of the baseline loop, every
    /// projection, radians and degrees.
    #[test]
    #[cfg(target_arch = "x86_64")]
    #[cfg_attr(sds_no_avx512, ignore = "no AVX-512F/DQ on this CPU, or SDS_NO_AVX512=1 (SDS_REQUIRE_AVX512=1 makes this a failure)")]
    fn conformal_avx512_path_gives_the_baseline_bits() {
        use super::super::avx512::tests::{can_run, on_this_thread};
        if !can_run("conformal_avx512_path_gives_the_baseline_bits") {
            return;
        }
        for p in crate::sphere_disc::Projection::ALL {
            let spec = format!("quincuncial/{}/conformal", p.name());
            let m = parse(&spec).unwrap();
            for degrees in [false, true] {
                let pts = sphere_points(50_000, degrees);
                let fwd = |a: &[f64], b: &[f64], x: &mut [f64], y: &mut [f64]| m.forward_f64(a, b, x, y, degrees).unwrap();
                assert!(super::super::simd::avx512(), "the AVX-512 dispatch is off");
                let (fast, base) = (on_this_thread(&pts, false, fwd), on_this_thread(&pts, true, fwd));
                let first = fast.iter().zip(&base).position(|(f, b)| f != b);
                assert!(first.is_none(), "{spec} degrees={degrees}: the AVX-512 path differs from the baseline at output {first:?}");
            }
        }
    }

    #[test]
    fn quincuncial_kernels_in_degrees() {
        for spec in ["quincuncial/harmonic-mean/elliptical", "quincuncial/stereographic/conformal", "quincuncial/mixture/squircle"] {
            check(spec, true);
        }
    }
}
