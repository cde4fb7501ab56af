//! The contract the fuzz targets check (docs/conventions.md), in one place.
//!
//! Every check panics with the whole chain `p -> q -> p'` on a violation, which libFuzzer
//! reports as a crash and saves under fuzz/artifacts/TARGET/.
//!
//! - forward and inverse are total: both outputs NaN, or both finite (never inf, never a panic);
//! - a point of the closed domain gives a finite point of the closed map (by the predicates of
//!   `sds::domain`), whose inverse is a finite point of the domain in normal form (longitude in
//!   (-pi, pi], 0 at a pole, the right hemisphere), and the round trip comes back: 1e-10 (a
//!   looser bound than the property tests' 1e-12, so that the fuzzer hunts wrong numbers, not
//!   last digits), 1e-6 in the documented ill-conditioned places (whole-sphere Lambert next to
//!   the opposite pole, the square-root singular corners);
//! - a point outside the domain (|lat| > pi/2, NaN, inf, outside the disc or square, the other
//!   hemisphere) gives NaN in both outputs;
//! - the batch kernels agree with the per-point functions to rounding (they use their own inlined
//!   elementary functions; see `same_image`), and Tissot's indicatrix never panics.

use std::f64::consts::{FRAC_1_SQRT_2, FRAC_PI_2, PI};
use std::sync::OnceLock;

use sds::domain::{in_disc, in_square};
use sds::layout::aspect::Aspect;
use sds::{Domain, Layout, Mapping};

/// Options beyond the defaults: the catalogue's list (also that of the property tests and the
/// Python tests).
pub use sds::catalogue::OPTION_SPECS;

/// One spec and what the checks need to know about it.
pub struct Case {
    pub spec: String,
    pub m: Mapping,
    centre: [f64; 3],
}

/// Every canonical spec and the option variants, parsed once.
pub fn cases() -> &'static [Case] {
    static CASES: OnceLock<Vec<Case>> = OnceLock::new();
    CASES.get_or_init(|| {
        sds::list_mappings()
            .iter()
            .map(String::as_str)
            .chain(OPTION_SPECS.iter().copied())
            .map(|s| {
                let m = sds::parse(s).expect("a listed spec parses");
                let centre = match m.aspect {
                    Aspect::North => [0.0, 0.0, 1.0],
                    Aspect::South => [0.0, 0.0, -1.0],
                    Aspect::Oblique(r) => unit(r.lon0_deg.to_radians(), r.lat0_deg.to_radians()),
                };
                Case { spec: s.to_string(), m, centre }
            })
            .collect()
    })
}

pub fn unit(lon: f64, lat: f64) -> [f64; 3] {
    let (sl, cl) = lon.sin_cos();
    let (sp, cp) = lat.sin_cos();
    [cp * cl, cp * sl, sp]
}

fn chord(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

impl Case {
    /// Is a sphere point in the domain? None: within `band` of an oblique hemisphere's rim.
    fn sphere_member(&self, lon: f64, lat: f64, band: f64) -> Option<bool> {
        if !(lon.is_finite() && lat.abs() <= FRAC_PI_2) {
            return Some(false);
        }
        if self.m.domain() == Domain::Sphere {
            return Some(true);
        }
        match self.m.aspect {
            Aspect::North => Some(lat >= 0.0),
            Aspect::South => Some(lat <= 0.0),
            Aspect::Oblique(_) => {
                let d = dot(self.centre, unit(lon, lat));
                if d.abs() < band {
                    None
                } else {
                    Some(d > 0.0)
                }
            }
        }
    }

    fn in_map(&self, x: f64, y: f64) -> bool {
        match self.m.codomain() {
            Domain::Disc => in_disc(x, y),
            _ => in_square(x, y),
        }
    }

    fn distance(&self, a1: f64, b1: f64, a2: f64, b2: f64) -> f64 {
        match self.m.domain() {
            Domain::Disc => (a1 - a2).abs().max((b1 - b2).abs()),
            _ => chord(unit(a1, b1), unit(a2, b2)),
        }
    }

    /// Is the round trip through map point (x, y) in an ill-conditioned place (see the crate doc)?
    fn ill_conditioned(&self, a: f64, b: f64, x: f64, y: f64, within: f64) -> bool {
        // the square-root singular points of the map (the catalogue's)
        if self.m.singular_map_points().into_iter().any(|(cx, cy)| (x - cx).abs().max((y - cy).abs()) < within) {
            return true;
        }
        if matches!(self.m.layout, Layout::Sphere(p, _) if p.row().flat_at_far_pole) && self.m.domain().is_spherical() {
            let anti = [-self.centre[0], -self.centre[1], -self.centre[2]];
            if a.is_finite() && chord(anti, unit(a, b)) < within.sqrt() {
                return true;
            }
        }
        false
    }

    fn check_domain_output(&self, what: &str, a: f64, b: f64) {
        assert!(a.is_finite() && b.is_finite(), "{what}: not finite");
        match self.m.domain() {
            Domain::Disc => assert!(in_disc(a, b), "{what}: outside the closed disc"),
            _ => {
                assert!(b.abs() <= FRAC_PI_2, "{what}: |lat| > pi/2");
                assert!(a > -PI && a <= PI, "{what}: longitude outside (-pi, pi]");
                if b.abs() == FRAC_PI_2 {
                    assert!(a == 0.0, "{what}: longitude at a pole is not 0");
                }
                assert!(self.sphere_member(a, b, 1e-13) != Some(false), "{what}: in the other hemisphere");
            }
        }
    }
}

/// Forward from (a, b): the contract of the crate doc.
pub fn check_forward(case: &Case, a: f64, b: f64) {
    let m = &case.m;
    let (x, y) = m.forward(a, b);
    let what = format!("{}: forward ({a:e}, {b:e}) -> ({x:e}, {y:e})", case.spec);
    assert!(x.is_nan() == y.is_nan(), "{what}: one output NaN, the other not");
    let member = match m.domain() {
        Domain::Disc => Some(in_disc(a, b)),
        _ => case.sphere_member(a, b, 1e-13),
    };
    if x.is_nan() {
        assert!(member != Some(true), "{what}: NaN for a point of the domain");
        return;
    }
    assert!(member != Some(false), "{what}: a point outside the domain is not NaN");
    assert!(x.is_finite() && y.is_finite(), "{what}: not finite");
    assert!(case.in_map(x, y), "{what}: outside the closed map");
    let (a2, b2) = m.inverse(x, y);
    let what = format!("{what} -> ({a2:e}, {b2:e})");
    case.check_domain_output(&what, a2, b2);
    let err = case.distance(a, b, a2, b2);
    let tol = if case.ill_conditioned(a, b, x, y, 1e-2) { 1e-6 } else { 1e-10 };
    assert!(err <= tol, "{what}: round trip off by {err:e} > {tol:e}");
}

/// Inverse from map point (x, y), then forward and inverse again.
pub fn check_inverse(case: &Case, x: f64, y: f64) {
    let m = &case.m;
    let (a, b) = m.inverse(x, y);
    let what = format!("{}: inverse ({x:e}, {y:e}) -> ({a:e}, {b:e})", case.spec);
    assert!(a.is_nan() == b.is_nan(), "{what}: one output NaN, the other not");
    if !case.in_map(x, y) {
        assert!(a.is_nan(), "{what}: a point outside the map is not NaN");
        return;
    }
    case.check_domain_output(&what, a, b);
    let (x2, y2) = m.forward(a, b);
    let what = format!("{what} -> ({x2:e}, {y2:e})");
    assert!(x2.is_finite() && y2.is_finite() && case.in_map(x2, y2), "{what}: forward of an inverse output is not in the map");
    let (a2, b2) = m.inverse(x2, y2);
    let err = case.distance(a, b, a2, b2);
    let tol = if case.ill_conditioned(a, b, x, y, 1e-2) { 1e-6 } else { 1e-10 };
    assert!(err <= tol, "{what} -> ({a2:e}, {b2:e}): round trip off by {err:e} > {tol:e}");
}

/// Do the slice kernel's and the per-point function's images of (a, b) agree? Since the slice
/// kernels use their own inlined elementary functions (crates/sds/src/batch/fastmath.rs, 1-3 ulp
/// of the libm that the per-point functions call) they agree to rounding, not bit for bit: 1e-13
/// on the map, 1e-6 at the documented ill-conditioned places; and on a seam, where one sphere
/// point has two images, either image is right (both come back to the same point).
fn same_image(case: &Case, a: f64, b: f64, batch: (f64, f64), point: (f64, f64)) -> bool {
    let off = (batch.0 - point.0).abs().max((batch.1 - point.1).abs());
    let tol = if case.ill_conditioned(a, b, point.0, point.1, 1e-2) { 1e-6 } else { 1e-13 };
    if off <= tol {
        return true;
    }
    let (a1, b1) = case.m.inverse(batch.0, batch.1);
    let (a2, b2) = case.m.inverse(point.0, point.1);
    let on_border = |x: f64, y: f64| x.abs().max(y.abs()) >= 1.0 - 1e-12 || (x * x + y * y) >= 1.0 - 1e-12;
    on_border(batch.0, batch.1) && on_border(point.0, point.1) && case.distance(a1, b1, a2, b2) <= 1e-12
}

/// The slice kernels (f64, radians or degrees) against the per-point functions, the unit-vector
/// kernels, and Tissot's indicatrix (no panic, NaN outside the domain).
pub fn check_batch_f64(case: &Case, p: &[f64], q: &[f64], degrees: bool) {
    let m = &case.m;
    let n = p.len();
    let (mut o1, mut o2) = (vec![0.0; n], vec![0.0; n]);
    m.forward_f64(p, q, &mut o1, &mut o2, degrees).unwrap();
    let spherical = m.domain().is_spherical();
    for i in 0..n {
        let (x, y) = (o1[i], o2[i]);
        assert!(x.is_nan() == y.is_nan(), "{}: forward_f64 ({:e}, {:e}) -> ({x:e}, {y:e})", case.spec, p[i], q[i]);
        if !degrees || !spherical {
            let (x1, y1) = m.forward(p[i], q[i]);
            // An oblique hemisphere's rim has a rounding band (sds::mapping::RIM_BAND, 8 eps): a
            // point at its edge may fall either way in the two computations of the rotation.
            let at_band_edge = spherical && case.sphere_member(p[i], q[i], 32.0 * f64::EPSILON).is_none();
            assert!((x1.is_nan() == x.is_nan() || at_band_edge) && (x.is_nan() || x1.is_nan() || same_image(case, p[i], q[i], (x, y), (x1, y1))),
                "{}: forward_f64 ({:e}, {:e}) -> ({x:e}, {y:e}) but forward -> ({x1:e}, {y1:e})", case.spec, p[i], q[i]);
        } else if q[i].abs() <= 90.0 && p[i].is_finite() && m.domain() == Domain::Sphere {
            assert!(x.is_finite(), "{}: forward_f64 degrees ({:e}, {:e}) -> NaN", case.spec, p[i], q[i]);
        }
        if x.is_finite() {
            assert!(case.in_map(x, y), "{}: forward_f64 ({:e}, {:e}) -> ({x:e}, {y:e}) outside the map", case.spec, p[i], q[i]);
        }
    }
    m.inverse_f64(p, q, &mut o1, &mut o2, degrees).unwrap();
    for i in 0..n {
        let (a, b) = (o1[i], o2[i]);
        assert!(a.is_nan() == b.is_nan());
        assert!(a.is_nan() != case.in_map(p[i], q[i]), "{}: inverse_f64 ({:e}, {:e}) -> ({a:e}, {b:e})", case.spec, p[i], q[i]);
        if degrees && spherical && a.is_finite() {
            assert!(a > -180.0 && a <= 180.0 && b.abs() <= 90.0, "{}: inverse_f64 degrees ({:e}, {:e}) -> ({a:e}, {b:e})", case.spec, p[i], q[i]);
        }
    }
    if spherical && n >= 3 {
        let k = n / 3;
        let (x, y, z) = (&p[..k], &q[..k], &p[k..2 * k]);
        let (mut a, mut b) = (vec![0.0; k], vec![0.0; k]);
        m.forward_xyz_f64(x, y, z, &mut a, &mut b).unwrap();
        for i in 0..k {
            assert!(a[i].is_nan() == b[i].is_nan());
            let vector = x[i].is_finite() && y[i].is_finite() && z[i].is_finite() && (x[i] != 0.0 || y[i] != 0.0 || z[i] != 0.0);
            if vector && m.domain() == Domain::Sphere {
                assert!(a[i].is_finite(), "{}: forward_xyz ({:e}, {:e}, {:e}) -> NaN", case.spec, x[i], y[i], z[i]);
            }
            if a[i].is_finite() {
                assert!(case.in_map(a[i], b[i]));
            }
        }
        let (mut ox, mut oy, mut oz) = (vec![0.0; k], vec![0.0; k], vec![0.0; k]);
        m.inverse_xyz_f64(x, y, &mut ox, &mut oy, &mut oz).unwrap();
        for i in 0..k {
            if case.in_map(x[i], y[i]) {
                let len = (ox[i] * ox[i] + oy[i] * oy[i] + oz[i] * oz[i]).sqrt();
                assert!((len - 1.0).abs() < 1e-15, "{}: inverse_xyz ({:e}, {:e}) has length {len}", case.spec, x[i], y[i]);
            } else {
                assert!(ox[i].is_nan() && oy[i].is_nan() && oz[i].is_nan());
            }
        }
    }
    for i in 0..n.min(4) {
        let t = m.tissot(p[i], q[i]);
        let (x, _) = m.forward(p[i], q[i]);
        if x.is_nan() {
            assert!(t.a.is_nan() && t.d_a.is_nan(), "{}: Tissot at ({:e}, {:e}) outside the domain is not NaN", case.spec, p[i], q[i]);
        }
        let _ = m.jacobian(p[i], q[i]);
    }
}

/// The f32 kernels: the same contract on f32 values (the f32 sphere domain is |lat| <= pi/2 as
/// f32; points within f32 rounding of an oblique rim may go either way).
pub fn check_f32(case: &Case, a: f32, b: f32, degrees: bool) {
    let m = &case.m;
    let spherical = m.domain().is_spherical();
    let run = |fwd: bool, p: f32, q: f32, deg: bool| {
        let (mut o1, mut o2) = ([0f32], [0f32]);
        if fwd {
            m.forward_f32(&[p], &[q], &mut o1, &mut o2, deg).unwrap();
        } else {
            m.inverse_f32(&[p], &[q], &mut o1, &mut o2, deg).unwrap();
        }
        (o1[0], o2[0])
    };
    let (lat_max, lon_end) = if degrees { (90.0f32, 180.0f32) } else { (std::f32::consts::FRAC_PI_2, std::f32::consts::PI) };
    let to_rad = |p: f32, q: f32| -> (f64, f64) {
        if degrees {
            ((p as f64 % 360.0).to_radians(), (q as f64).to_radians().clamp(-FRAC_PI_2, FRAC_PI_2))
        } else {
            (p as f64, (q as f64).clamp(-FRAC_PI_2, FRAC_PI_2))
        }
    };
    let member = |p: f32, q: f32| -> Option<bool> {
        if !spherical {
            return Some(in_disc(p as f64, q as f64));
        }
        if !(p.is_finite() && q.abs() <= lat_max) {
            return Some(false);
        }
        let (lon, lat) = to_rad(p, q);
        case.sphere_member(lon, lat, 2e-6)
    };
    // forward
    let (x, y) = run(true, a, b, degrees);
    let what = format!("{} f32{}: forward ({a:e}, {b:e}) -> ({x:e}, {y:e})", case.spec, if degrees { " degrees" } else { "" });
    assert!(x.is_nan() == y.is_nan(), "{what}: one output NaN");
    match member(a, b) {
        Some(true) => assert!(x.is_finite() && y.is_finite(), "{what}: not finite for a point of the domain"),
        Some(false) => assert!(x.is_nan(), "{what}: a point outside the domain is not NaN"),
        None => {}
    }
    if x.is_finite() {
        assert!(case.in_map(x as f64, y as f64), "{what}: outside the closed map");
        let (p, q) = run(false, x, y, degrees);
        let what = format!("{what} -> ({p:e}, {q:e})");
        assert!(p.is_finite() && q.is_finite(), "{what}: no inverse");
        if spherical {
            assert!(p > -lon_end && p <= lon_end && q.abs() <= lat_max, "{what}: not in normal form");
        }
        // and that inverse has a forward image again
        let (x2, y2) = run(true, p, q, degrees);
        assert!(x2.is_finite() && y2.is_finite(), "{what} -> ({x2:e}, {y2:e}): the inverse output has no forward image");
    }
    // inverse from (a, b) as a map point
    let (p, q) = run(false, a, b, degrees);
    let what = format!("{} f32{}: inverse ({a:e}, {b:e}) -> ({p:e}, {q:e})", case.spec, if degrees { " degrees" } else { "" });
    assert!(p.is_nan() == q.is_nan(), "{what}: one output NaN");
    assert!(p.is_nan() != case.in_map(a as f64, b as f64), "{what}: NaN iff outside the map");
    if p.is_finite() {
        if spherical {
            assert!(p > -lon_end && p <= lon_end && q.abs() <= lat_max, "{what}: not in normal form");
        } else {
            assert!(in_disc(p as f64, q as f64), "{what}: outside the disc");
        }
        let (x2, y2) = run(true, p, q, degrees);
        assert!(x2.is_finite() && y2.is_finite() && case.in_map(x2 as f64, y2 as f64), "{what} -> ({x2:e}, {y2:e}): no forward image in the map");
    }
}

/// Reads the fuzzer's bytes as a spec choice and coordinates, with modes that steer values to
/// where the edges are (the rims, the poles, +-0, subnormals) as well as raw bit patterns.
pub struct Bytes<'a>(pub &'a [u8]);

impl Bytes<'_> {
    pub fn u8(&mut self) -> Option<u8> {
        let (&b, rest) = self.0.split_first()?;
        self.0 = rest;
        Some(b)
    }
    pub fn u64(&mut self) -> Option<u64> {
        if self.0.len() < 8 {
            return None;
        }
        let (head, rest) = self.0.split_at(8);
        self.0 = rest;
        Some(u64::from_le_bytes(head.try_into().unwrap()))
    }
    /// One coordinate: a mode byte, then 8 bytes.
    pub fn f64(&mut self) -> Option<f64> {
        let mode = self.u8()?;
        let bits = self.u64()?;
        let frac = (bits >> 11) as f64 / (1u64 << 53) as f64; // [0, 1)
        let sign = if mode & 0x80 != 0 { -1.0 } else { 1.0 };
        let near = |x: f64| {
            // within 2^16 ulp of x, either side
            let k = (bits & 0xffff) as i64 - 0x8000;
            f64::from_bits((x.to_bits() as i64).wrapping_add(k) as u64)
        };
        Some(match mode & 0x7f {
            0..=31 => f64::from_bits(bits),
            32..=47 => sign * frac,
            48..=55 => sign * near(1.0),
            56..=63 => sign * near(FRAC_PI_2),
            64..=71 => sign * near(FRAC_1_SQRT_2),
            72..=79 => sign * near(PI),
            80..=87 => sign * f64::from_bits(bits & 0x000f_ffff_ffff_ffff), // subnormal or 0
            88..=95 => sign * [0.0, 1.0, 0.5, FRAC_PI_2, PI, f64::INFINITY, f64::NAN, 90.0, 180.0, 1e300][(bits % 10) as usize],
            96..=111 => sign * frac * PI,
            _ => sign * near(if frac < 0.5 { 90.0 } else { 180.0 }),
        })
    }
    pub fn f32(&mut self) -> Option<f32> {
        let mode = *self.0.first()?;
        if mode & 0x70 == 0 {
            // raw f32 bits
            self.u8();
            return Some(f32::from_bits(self.u64()? as u32));
        }
        let v = self.f64()?;
        // also just beside the rounded value, by up to 4 f32 ulp
        let k = (mode & 0x07) as i32 - 4;
        let r = v as f32;
        Some(if r.is_finite() { f32::from_bits((r.to_bits() as i32).wrapping_add(k) as u32) } else { r })
    }
}
