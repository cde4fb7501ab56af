//! Ellipsoids of revolution and their auxiliary latitudes: how a map of the sphere becomes a map
//! of the ellipsoid that keeps the property it had (`,ellps=NAME` of a spec).
//!
//! A point of the ellipsoid has a geodetic longitude and latitude (lambda, phi). An auxiliary
//! latitude is a function of phi alone that puts the ellipsoid onto a sphere with one property
//! kept; the sphere map then runs on (lambda, aux(phi)):
//!
//! | latitude | symbol | the ellipsoid -> sphere step keeps | so the map stays |
//! |---|---|---|---|
//! | authalic | xi | area (onto the sphere of the ellipsoid's area) | equal-area |
//! | conformal | chi | angles | conformal |
//! | rectifying | mu | distances along the meridians (onto the sphere of the same meridian length) | equidistant along meridians from the pole |
//! | parametric (reduced) | beta | the distance from the axis, a cos(beta) = N cos(phi) | the true orthographic view of the ellipsoid (polar aspect) |
//!
//! Definitions (Karney, "On auxiliary latitudes", Survey Review 56(395), 2024,
//! doi:10.1080/00396265.2023.2217604, eqs. 1-7; Snyder 1987, eqs. 3-1 to 3-18), with e^2 = f(2 - f):
//!
//! ```text
//! chi  = gd(asinh(tan phi) - e atanh(e sin phi))                       (gd = Gudermannian)
//! xi   = asin(q(phi) / q(pi/2)),  q(phi) = (1 - e^2) (sin phi / (1 - e^2 sin^2 phi) + atanh(e sin phi) / e)
//! mu   = (pi/2) M(phi) / M(pi/2),  M(phi) = the meridian arc, int_0^phi (1 - e^2) / (1 - e^2 sin^2)^(3/2)
//! beta = atan((1 - f) tan phi)
//! ```
//!
//! **How they are computed.** Each conversion, both directions, is a Fourier series in the
//! latitude whose coefficients are polynomials in the third flattening n = f / (2 - f):
//! `aux = phi + sum_{k=1..6} C_k(n) sin(2 k phi)`, C_k = O(n^k), summed by Clenshaw's recurrence.
//! With |f| <= 1/150 (every named ellipsoid) the first neglected term is about n^7 < 5e-19 rad,
//! far below an ulp of the latitude, so the conversions are accurate to about an ulp (the tests
//! hold them to 40-digit mpmath values of the definitions above: tests/golden/gen_auxiliary.py).
//! The series form is what Karney recommends for |f| <= 1/150; it is also exact where it must be:
//! phi = 0 gives 0 and phi = +-pi/2 gives +-pi/2 to the bit (sin(2 phi) is then below 1.3e-16 and
//! every C_k below 4e-3), so poles stay poles and the equator the equator, and it is branch-free and
//! generic over [`Real`] (exact Jacobians for the ellipsoid's Tissot analysis). The slice kernels
//! sum the same series in another form that needs no sine or cosine: the sines' Taylor series,
//! folded onto [0, pi/4] by the series' symmetry about pi/4 ([`Auxiliary::from_geodetic_folded`]),
//! held to the same mpmath values and to the Clenshaw sum within an ulp.
//!
//! **Where the coefficients come from.** [`SERIES`] holds C_k(n) as rational coefficients of
//! n^k .. n^6. They were derived for this crate by `tests/golden/derive_auxiliary_series.py`
//! (numerical Fourier analysis of the exact definitions at 110 digits for 14 small n, a
//! polynomial fit, rational recognition with a residual below 1e-22). The authalic rows agree with
//! Karney 2024's eqs. A19 and A20 term by term but one: the n^6 coefficient of sin(10 xi) in
//! xi -> phi comes out +455935736/638512875 here, where a transcription of A20 in circulation has
//! it negative (on WGS84 the two differ by 3e-17 rad, below an ulp; at n = 0.01 the derivation's
//! sign is the one that matches the exact definition, see the derivation script). The rectifying
//! rows begin as Helmert's series does (-3n/2 + 9n^3/16, ...), the conformal rows as the classical
//! one (-2n + 2n^2/3 + 4n^3/3, ...); the parametric rows are exactly (-n)^k / k and n^k / k
//! (tan beta = (1 - n)/(1 + n) tan phi). Every row is held to the exact definitions by the tests.

use crate::fastmath::estrin;
use crate::real::Real;

/// A named ellipsoid: PROJ's parameters (`proj -le` / PROJ's `ellps` table).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EllipsoidRow {
    /// The name of `,ellps=NAME` (PROJ's).
    pub name: &'static str,
    /// What it is, for `sds list` and errors.
    pub title: &'static str,
    /// The equatorial radius in metres.
    pub a: f64,
    /// The flattening f = (a - b) / a (0 for the sphere).
    pub f: f64,
}

/// The named ellipsoids, with `sphere` (the default: a spec without `ellps=`) first.
/// Values as PROJ defines them (src/ellps.cpp): WGS84 and GRS80 by a and 1/f; intl (Hayford
/// 1909), bessel (1841), krass (Krassovsky 1942) by a and 1/f; clrk66 (Clarke 1866) by a and b.
pub const ELLIPSOIDS: [EllipsoidRow; 7] = [
    EllipsoidRow { name: "sphere", title: "the sphere (no flattening; today's maps)", a: 6_371_000.0, f: 0.0 },
    EllipsoidRow { name: "WGS84", title: "WGS 84", a: 6_378_137.0, f: 1.0 / 298.257_223_563 },
    EllipsoidRow { name: "GRS80", title: "GRS 1980 (IUGG, 1980)", a: 6_378_137.0, f: 1.0 / 298.257_222_101 },
    EllipsoidRow { name: "intl", title: "International 1924 (Hayford 1909, 1910)", a: 6_378_388.0, f: 1.0 / 297.0 },
    EllipsoidRow { name: "clrk66", title: "Clarke 1866", a: 6_378_206.4, f: 1.0 - 6_356_583.8 / 6_378_206.4 },
    EllipsoidRow { name: "bessel", title: "Bessel 1841", a: 6_377_397.155, f: 1.0 / 299.152_812_8 },
    EllipsoidRow { name: "krass", title: "Krassovsky, 1942", a: 6_378_245.0, f: 1.0 / 298.3 },
];

/// The row of a name, in any case (`wgs84` is `WGS84`: spec strings are parsed lowercased).
pub fn ellipsoid_named(name: &str) -> Option<&'static EllipsoidRow> {
    ELLIPSOIDS.iter().find(|e| e.name.eq_ignore_ascii_case(name))
}

/// The kinds of auxiliary latitude (the table of the module doc).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AuxiliaryLatitude {
    Authalic,
    Conformal,
    Rectifying,
    Parametric,
}

impl AuxiliaryLatitude {
    pub const ALL: [AuxiliaryLatitude; 4] =
        [AuxiliaryLatitude::Authalic, AuxiliaryLatitude::Conformal, AuxiliaryLatitude::Rectifying, AuxiliaryLatitude::Parametric];

    pub fn name(self) -> &'static str {
        match self {
            AuxiliaryLatitude::Authalic => "authalic",
            AuxiliaryLatitude::Conformal => "conformal",
            AuxiliaryLatitude::Rectifying => "rectifying",
            AuxiliaryLatitude::Parametric => "parametric",
        }
    }

    /// The series of this latitude: (geodetic -> auxiliary, auxiliary -> geodetic).
    fn series(self) -> (&'static Series, &'static Series) {
        let s = &SERIES[self as usize];
        (&s.0, &s.1)
    }
}

/// C_1 .. C_6 of one direction: row k holds the coefficients of n^(k+1) .. n^6, as (numerator,
/// denominator).
type Series = [&'static [(i64, i64)]; 6];

/// The series of [`AuxiliaryLatitude::ALL`], in that order: (phi -> aux, aux -> phi). Derived by
/// tests/golden/derive_auxiliary_series.py (see the module doc).
pub const SERIES: [(Series, Series); 4] = [
    // authalic xi (Karney 2024, A19 and A20)
    (
        [
            &[(-4, 3), (-4, 45), (88, 315), (538, 4725), (20824, 467775), (-44732, 2837835)],
            &[(34, 45), (8, 105), (-2482, 14175), (-37192, 467775), (-12467764, 212837625)],
            &[(-1532, 2835), (-898, 14175), (54968, 467775), (100320856, 1915538625)],
            &[(6007, 14175), (24496, 467775), (-5884124, 70945875)],
            &[(-23356, 66825), (-839792, 19348875)],
            &[(570284222, 1915538625)],
        ],
        [
            &[(4, 3), (4, 45), (-16, 35), (-2582, 14175), (60136, 467775), (28112932, 212837625)],
            &[(46, 45), (152, 945), (-11966, 14175), (-21016, 51975), (251310128, 638512875)],
            &[(3044, 2835), (3802, 14175), (-94388, 66825), (-8797648, 10945935)],
            &[(6059, 4725), (41072, 93555), (-1472637812, 638512875)],
            &[(768272, 467775), (455935736, 638512875)],
            &[(4210684958, 1915538625)],
        ],
    ),
    // conformal chi
    (
        [
            &[(-2, 1), (2, 3), (4, 3), (-82, 45), (32, 45), (4642, 4725)],
            &[(5, 3), (-16, 15), (-13, 9), (904, 315), (-1522, 945)],
            &[(-26, 15), (34, 21), (8, 5), (-12686, 2835)],
            &[(1237, 630), (-12, 5), (-24832, 14175)],
            &[(-734, 315), (109598, 31185)],
            &[(444337, 155925)],
        ],
        [
            &[(2, 1), (-2, 3), (-2, 1), (116, 45), (26, 45), (-2854, 675)],
            &[(7, 3), (-8, 5), (-227, 45), (2704, 315), (2323, 945)],
            &[(56, 15), (-136, 35), (-1262, 105), (73814, 2835)],
            &[(4279, 630), (-332, 35), (-399572, 14175)],
            &[(4174, 315), (-144838, 6237)],
            &[(601676, 22275)],
        ],
    ),
    // rectifying mu
    (
        [
            &[(-3, 2), (0, 1), (9, 16), (0, 1), (-3, 32), (0, 1)],
            &[(15, 16), (0, 1), (-15, 32), (0, 1), (135, 2048)],
            &[(-35, 48), (0, 1), (105, 256), (0, 1)],
            &[(315, 512), (0, 1), (-189, 512)],
            &[(-693, 1280), (0, 1)],
            &[(1001, 2048)],
        ],
        [
            &[(3, 2), (0, 1), (-27, 32), (0, 1), (269, 512), (0, 1)],
            &[(21, 16), (0, 1), (-55, 32), (0, 1), (6759, 4096)],
            &[(151, 96), (0, 1), (-417, 128), (0, 1)],
            &[(1097, 512), (0, 1), (-15543, 2560)],
            &[(8011, 2560), (0, 1)],
            &[(293393, 61440)],
        ],
    ),
    // parametric beta: tan beta = (1 - n)/(1 + n) tan phi, so C_k = (-n)^k / k and back n^k / k
    (
        [&[(-1, 1)], &[(1, 2)], &[(-1, 3)], &[(1, 4)], &[(-1, 5)], &[(1, 6)]],
        [&[(1, 1)], &[(1, 2)], &[(1, 3)], &[(1, 4)], &[(1, 5)], &[(1, 6)]],
    ),
];

/// The largest flattening the series are accurate for (Karney 2024, section 6: |f| <= 1/150
/// keeps the neglected n^7 terms below an ulp).
pub const MAX_FLATTENING: f64 = 1.0 / 150.0;

/// One auxiliary latitude of one ellipsoid, its coefficients evaluated once: a small `Copy`
/// value of a [`crate::Mapping`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Auxiliary {
    /// The ellipsoid's row (in [`ELLIPSOIDS`]).
    pub ellipsoid: &'static EllipsoidRow,
    pub latitude: AuxiliaryLatitude,
    to_aux: [f64; 6],
    to_geodetic: [f64; 6],
    to_aux_folded: Folded,
    to_geodetic_folded: Folded,
}

/// The number of Taylor terms of [`Folded`]: x, x^3, ..., x^27.
const FOLDED_TERMS: usize = 14;

/// The series S(phi) = sum_k c_k sin(2 k phi) of one direction as two odd polynomials on
/// [0, pi/4], for the slice kernels ([`Auxiliary::from_geodetic_folded`]): S = A + B there, and
/// S(pi/2 - x) = A(x) - B(x) (sin(2k (pi/2 - x)) = (-1)^(k+1) sin 2kx), where A sums the odd k
/// and B the even k. Each is x P(x^2) with the Taylor coefficients of its sines,
/// P_j = sum_k c_k (-1)^j (2k)^(2j+1) / (2j+1)!. On [0, pi/4] the first term left out is below
/// c_k (k pi/2)^29 / 29!: under 1e-20 rad for k = 1 and under 3e-19 for the highest harmonics
/// (whose c_k are below 1e-13), every named ellipsoid.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Folded {
    odd: [f64; FOLDED_TERMS],
    even: [f64; FOLDED_TERMS],
}

impl Folded {
    fn new(c: &[f64; 6]) -> Folded {
        let (mut odd, mut even) = ([0.0; FOLDED_TERMS], [0.0; FOLDED_TERMS]);
        for (i, &ck) in c.iter().enumerate() {
            let w = 2.0 * (i + 1) as f64;
            // (-1)^j w^(2j+1) / (2j+1)!
            let mut t = w;
            for j in 0..FOLDED_TERMS {
                if j > 0 {
                    t *= -w * w / ((2 * j) * (2 * j + 1)) as f64;
                }
                if i % 2 == 0 {
                    odd[j] += ck * t;
                } else {
                    even[j] += ck * t;
                }
            }
        }
        Folded { odd, even }
    }

    /// phi + S(phi), branch-free: |phi| folded onto [0, pi/4], the two polynomials by Estrin's
    /// scheme with fused multiply-adds ([`crate::fastmath::estrin`]; the series is a small
    /// correction to phi, for WGS84 at most 0.0034 rad, so the evaluation order moves the
    /// latitude by well under an ulp), the sign of phi put back (so -0 stays -0, and phi = 0,
    /// +-pi/2 give phi to the bit: S is 0 there, or below 1e-18 next to the f64 pi/2).
    #[inline(always)]
    fn apply(&self, phi: f64) -> f64 {
        let a = phi.abs();
        let upper = a > core::f64::consts::FRAC_PI_4;
        // pi/2 - a is exact (Sterbenz); + the f64 pi/2's shortfall from pi/2
        let x = blend(upper, (core::f64::consts::FRAC_PI_2 - a) + 6.123233995736766e-17, a);
        let z = x * x;
        let (p, q) = (estrin::<FOLDED_TERMS, true>(&self.odd, z), estrin::<FOLDED_TERMS, true>(&self.even, z));
        let s = x * blend(upper, p - q, p + q);
        let r = phi + f64::from_bits(s.to_bits() ^ (phi.to_bits() & (1u64 << 63)));
        // +-0 gives itself (x P is a zero of P's sign there)
        blend(a == 0.0, phi, r)
    }
}

/// `a` if `c`, else `b`, by bits (a blend in vector code, where an `if` on floats may branch).
#[inline(always)]
fn blend(c: bool, a: f64, b: f64) -> f64 {
    let m = (c as u64).wrapping_neg();
    f64::from_bits((a.to_bits() & m) | (b.to_bits() & !m))
}

/// C_k(n) of a series row, by Horner's rule in n.
fn evaluate(series: &Series, n: f64) -> [f64; 6] {
    let mut c = [0.0; 6];
    for (k, row) in series.iter().enumerate() {
        // row[j] is the coefficient of n^(k + 1 + j)
        let mut p = 0.0;
        for &(num, den) in row.iter().rev() {
            p = p * n + num as f64 / den as f64;
        }
        c[k] = p * n.powi(k as i32 + 1);
    }
    c
}

/// The radius of the sphere with the ellipsoid's area: R_q^2 = (a^2 + b^2 atanh(e)/e) / 2
/// (Karney 2024, eq. 8; oblate, e > 0).
pub fn authalic_radius(a: f64, f: f64) -> f64 {
    let e = (f * (2.0 - f)).sqrt();
    let b = a * (1.0 - f);
    ((a * a + b * b * e.atanh() / e) / 2.0).sqrt()
}

/// [`clenshaw`] on f64 with the sine and cosine of 2 phi given, the -0 case as a select.
#[inline(always)]
fn clenshaw_f64(c: &[f64; 6], phi: f64, s: f64, co: f64) -> f64 {
    let y = co + co;
    let (mut b1, mut b2) = (0.0f64, 0.0f64);
    for &ck in c.iter().rev() {
        let b0 = y * b1 - b2 + ck;
        b2 = b1;
        b1 = b0;
    }
    let r = phi + b1 * s;
    // phi = +-0 gives phi itself (its sign kept; the sum is 0 there)
    if phi == 0.0 { phi } else { r }
}

/// The Clenshaw sum T = b1 of sum_k c_k sin(2 k phi) = T sin(2 phi), and sin(2 phi).
#[inline(always)]
fn clenshaw_sum<T: Real>(c: &[f64; 6], phi: T) -> (T, T) {
    let (s, co) = (phi + phi).sin_cos();
    let y = co + co;
    let (mut b1, mut b2) = (T::cst(0.0), T::cst(0.0));
    for &ck in c.iter().rev() {
        let b0 = y * b1 - b2 + T::cst(ck);
        b2 = b1;
        b1 = b0;
    }
    (b1, s)
}

/// (phi + T sin(2 phi), T): the series and its Clenshaw sum.
#[inline(always)]
fn clenshaw_parts<T: Real>(c: &[f64; 6], phi: T) -> (T, T) {
    let (t, _) = clenshaw_sum(c, phi);
    (clenshaw(c, phi), t)
}

/// phi + sum_k c_k sin(2 k phi), by Clenshaw's recurrence on y = 2 cos(2 phi).
#[inline(always)]
fn clenshaw<T: Real>(c: &[f64; 6], phi: T) -> T {
    let (b1, s) = clenshaw_sum(c, phi);
    let d = b1 * s;
    if phi.value() == 0.0 && phi.value().is_sign_negative() {
        // -0 + +0 would be +0: keep the sign of a -0 latitude (the derivative is unchanged)
        -((-phi) - d)
    } else {
        phi + d
    }
}

impl Auxiliary {
    /// The latitude of an ellipsoid; None for the sphere (no conversion) and for a flattening
    /// beyond [`MAX_FLATTENING`].
    pub fn new(ellipsoid: &'static EllipsoidRow, latitude: AuxiliaryLatitude) -> Option<Auxiliary> {
        if ellipsoid.f == 0.0 || ellipsoid.f.abs() > MAX_FLATTENING {
            return None;
        }
        let n = ellipsoid.f / (2.0 - ellipsoid.f);
        let (fwd, inv) = latitude.series();
        let (to_aux, to_geodetic) = (evaluate(fwd, n), evaluate(inv, n));
        Some(Auxiliary {
            ellipsoid,
            latitude,
            to_aux,
            to_geodetic,
            to_aux_folded: Folded::new(&to_aux),
            to_geodetic_folded: Folded::new(&to_geodetic),
        })
    }

    /// Geodetic latitude (radians, [-pi/2, pi/2]) -> the auxiliary latitude.
    #[inline(always)]
    pub fn from_geodetic<T: Real>(&self, phi: T) -> T {
        clenshaw(&self.to_aux, phi)
    }

    /// The auxiliary latitude -> geodetic latitude.
    #[inline(always)]
    pub fn to_geodetic<T: Real>(&self, aux: T) -> T {
        clenshaw(&self.to_geodetic, aux)
    }

    /// The evaluated series C_1 .. C_6: (geodetic -> auxiliary, auxiliary -> geodetic), for code
    /// generators (the shaders) that sum them themselves.
    pub fn coefficients(&self) -> (&[f64; 6], &[f64; 6]) {
        (&self.to_aux, &self.to_geodetic)
    }

    /// [`Self::from_geodetic`] on f64 with sin(2 phi) and cos(2 phi) given (a caller's own,
    /// e.g. branch-free, sine and cosine): the same operations, so the same bits as
    /// `from_geodetic::<T>` where T's sin_cos gives those values. Branch-free.
    #[inline(always)]
    pub fn from_geodetic_sin_cos(&self, phi: f64, sin2: f64, cos2: f64) -> f64 {
        clenshaw_f64(&self.to_aux, phi, sin2, cos2)
    }

    /// [`Self::to_geodetic`] likewise.
    #[inline(always)]
    pub fn to_geodetic_sin_cos(&self, aux: f64, sin2: f64, cos2: f64) -> f64 {
        clenshaw_f64(&self.to_geodetic, aux, sin2, cos2)
    }

    /// [`Self::from_geodetic`] on f64 for the slice kernels: the same series without a sine or
    /// cosine, as two odd polynomials in the latitude folded onto [0, pi/4] (`Folded`: Taylor
    /// coefficients of the sines, 14 terms each, fused multiply-adds), branch-free. Within 1 ulp
    /// of the definitions as the Clenshaw sum is (tests/auxiliary.rs holds both to the mpmath
    /// values), and within 1 ulp of the Clenshaw sum, not always the same bits; 0, -0 and
    /// +-pi/2 give themselves. A NaN gives NaN; |phi| > pi/2 gives garbage (the caller selects).
    /// Meant for code compiled with FMA (the AVX2 + FMA loop copies): without hardware FMA
    /// `mul_add` is the libm's and slow.
    #[inline(always)]
    pub fn from_geodetic_folded(&self, phi: f64) -> f64 {
        self.to_aux_folded.apply(phi)
    }

    /// [`Self::to_geodetic`] likewise ([`Self::from_geodetic_folded`]).
    #[inline(always)]
    pub fn to_geodetic_folded(&self, aux: f64) -> f64 {
        self.to_geodetic_folded.apply(aux)
    }

    /// The scale factors (k along the parallel, h along the meridian) of the step from the
    /// ellipsoid, scaled to the area of the unit sphere (lengths in units of the authalic radius
    /// R_q), onto the unit auxiliary sphere at geodetic latitude `phi`:
    ///
    /// ```text
    /// k = R_q cos(aux) / (N cos(phi)),   h = R_q aux'(phi) / M,
    /// N = a / sqrt(1 - e^2 sin^2 phi),   M = a (1 - e^2) / (1 - e^2 sin^2 phi)^(3/2)
    /// ```
    /// (Snyder 1987, eqs. 4-18, 4-19). cos(aux)/cos(phi) is computed without the 0/0 at the
    /// poles: aux = phi + S with S = 2 sin(phi) cos(phi) T (T the Clenshaw sum b1), so
    /// cos(aux)/cos(phi) = cos S - 2 sin^2(phi) T sin(S)/S, which at the poles is the limit. The
    /// authalic step gives h k = 1 (to rounding), the conformal one h = k.
    pub fn scale_factors(&self, phi: f64) -> (f64, f64) {
        let (a, f) = (self.ellipsoid.a, self.ellipsoid.f);
        let e2 = f * (2.0 - f);
        let rq = authalic_radius(a, f);
        let d = crate::real::Dual2::var0(phi);
        let aux = clenshaw_parts(&self.to_aux, d);
        let (sp, _) = phi.sin_cos();
        let s = aux.1.v * 2.0 * sp * phi.cos();
        let sinc = if s == 0.0 { 1.0 } else { s.sin() / s };
        let ratio = s.cos() - 2.0 * sp * sp * aux.1.v * sinc;
        let w = 1.0 - e2 * sp * sp;
        let k = rq * ratio * w.sqrt() / a;
        let h = rq * aux.0.d[0] * w * w.sqrt() / (a * (1.0 - e2));
        (k, h)
    }

    /// The radius of the auxiliary sphere in metres: the sphere onto which this latitude maps
    /// the ellipsoid (authalic: the same area; rectifying: the same meridian length; conformal:
    /// the equatorial radius, where the conformal step's scale is 1 at the equator; parametric:
    /// the equatorial radius).
    pub fn sphere_radius(&self) -> f64 {
        let (a, f) = (self.ellipsoid.a, self.ellipsoid.f);
        let n = f / (2.0 - f);
        match self.latitude {
            AuxiliaryLatitude::Authalic => authalic_radius(a, f),
            // the meridian quadrant / (pi/2) = a/(1 + n) (1 + n^2/4 + n^4/64 + n^6/256)
            AuxiliaryLatitude::Rectifying => {
                let n2 = n * n;
                a / (1.0 + n) * (1.0 + n2 * (0.25 + n2 * (1.0 / 64.0 + n2 / 256.0)))
            }
            AuxiliaryLatitude::Conformal | AuxiliaryLatitude::Parametric => a,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::FRAC_PI_2;

    fn wgs84(l: AuxiliaryLatitude) -> Auxiliary {
        Auxiliary::new(ellipsoid_named("WGS84").unwrap(), l).unwrap()
    }

    #[test]
    fn poles_and_equator_are_exact() {
        for l in AuxiliaryLatitude::ALL {
            let a = wgs84(l);
            for x in [0.0, -0.0, FRAC_PI_2, -FRAC_PI_2] {
                assert_eq!(a.from_geodetic(x), x, "{l:?} {x}");
                assert_eq!(a.to_geodetic(x), x, "{l:?} {x}");
            }
            assert!(a.from_geodetic(-0.0f64).is_sign_negative());
        }
    }

    #[test]
    fn the_folded_form_is_the_clenshaw_sum_to_an_ulp() {
        for l in AuxiliaryLatitude::ALL {
            for e in &ELLIPSOIDS[1..] {
                let a = Auxiliary::new(e, l).unwrap();
                for x in [0.0, -0.0, FRAC_PI_2, -FRAC_PI_2] {
                    assert_eq!(a.from_geodetic_folded(x).to_bits(), x.to_bits(), "{l:?} {x}");
                    assert_eq!(a.to_geodetic_folded(x).to_bits(), x.to_bits(), "{l:?} {x}");
                }
                assert!(a.from_geodetic_folded(f64::NAN).is_nan());
                for i in -100_000..=100_000 {
                    let phi = i as f64 / 100_000.0 * FRAC_PI_2;
                    for (f, c) in [(a.from_geodetic_folded(phi), a.from_geodetic(phi)), (a.to_geodetic_folded(phi), a.to_geodetic(phi))] {
                        let ulp = (c.abs().next_up() - c.abs()).max(f64::MIN_POSITIVE);
                        assert!((f - c).abs() <= ulp, "{l:?} {} {phi}: {f} vs {c}", e.name);
                    }
                }
            }
        }
    }

    #[test]
    fn the_parametric_series_is_the_closed_form() {
        let a = wgs84(AuxiliaryLatitude::Parametric);
        let f = a.ellipsoid.f;
        for i in -89..=89 {
            let phi = (i as f64).to_radians();
            let beta = ((1.0 - f) * phi.sin()).atan2(phi.cos());
            assert!((a.from_geodetic(phi) - beta).abs() < 4e-16, "{i}");
            assert!((a.to_geodetic(beta) - phi).abs() < 4e-16, "{i}");
        }
    }

    #[test]
    fn round_trips() {
        for l in AuxiliaryLatitude::ALL {
            for e in &ELLIPSOIDS[1..] {
                let a = Auxiliary::new(e, l).unwrap();
                for i in -900..=900 {
                    let phi = (i as f64 / 10.0).to_radians();
                    let back = a.to_geodetic(a.from_geodetic(phi));
                    assert!((back - phi).abs() < 5e-16, "{l:?} {} {i}: {}", e.name, back - phi);
                }
            }
        }
    }

    #[test]
    fn the_sphere_and_too_flat_ellipsoids_have_no_series() {
        assert!(Auxiliary::new(&ELLIPSOIDS[0], AuxiliaryLatitude::Authalic).is_none());
        static FLAT: EllipsoidRow = EllipsoidRow { name: "flat", title: "", a: 1.0, f: 0.01 };
        assert!(Auxiliary::new(&FLAT, AuxiliaryLatitude::Conformal).is_none());
    }

    #[test]
    fn scale_factors_keep_area_and_angles() {
        let (q, c) = (wgs84(AuxiliaryLatitude::Authalic), wgs84(AuxiliaryLatitude::Conformal));
        for i in 0..=900 {
            let phi = (i as f64 / 10.0).to_radians().min(FRAC_PI_2);
            let (k, h) = q.scale_factors(phi);
            assert!((h * k - 1.0).abs() < 1e-15, "authalic {i}: h k - 1 = {}", h * k - 1.0);
            let (k, h) = c.scale_factors(phi);
            assert!((h / k - 1.0).abs() < 1e-15, "conformal {i}: h / k - 1 = {}", h / k - 1.0);
        }
        // at the pole the limit: k = h
        let (k, h) = wgs84(AuxiliaryLatitude::Rectifying).scale_factors(FRAC_PI_2);
        assert!(k.is_finite() && (k / h - 1.0).abs() < 1e-15, "{k} {h}");
    }

    #[test]
    fn authalic_radius_of_wgs84() {
        // GeographicLib's published authalic radius of WGS84: 6371007.180918475 m
        let r = wgs84(AuxiliaryLatitude::Authalic).sphere_radius();
        assert!((r - 6_371_007.180_918_475).abs() < 1e-6, "{r}");
        // and the rectifying radius (the meridian quadrant 10001965.729 m over pi/2)
        let m = wgs84(AuxiliaryLatitude::Rectifying).sphere_radius();
        assert!((m * FRAC_PI_2 - 10_001_965.729).abs() < 1e-3, "{m}");
    }
}
