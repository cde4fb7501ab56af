//! Elliptic integrals and Jacobi elliptic functions for the one modulus the conformal map needs:
//! k = k' = 1/sqrt 2 (parameter m = k^2 = 1/2, the lemniscatic case, where K' = K).
//!
//! Everything is generic over [`Real`], so the same code gives values (`f64`) and exact
//! derivatives ([`crate::real::Dual2`]). Every loop has a fixed trip count and every branch
//! compares values, so the derivative of a result is the derivative of the very approximation
//! that produced its value.
//!
//! | function            | what                                 | method                         |
//! |---------------------|--------------------------------------|--------------------------------|
//! | [`K`]               | complete integral K(1/2)             | constant (mpmath)              |
//! | [`sncndn`]          | Jacobi sn, cn, dn of a real argument | theta series, q = e^-pi        |
//! | [`ellip_f`]         | incomplete integral F(phi \| 1/2)    | Carlson R_F                    |
//! | [`cn_complex`]      | cn(x + i y)                          | addition theorem, real sn/cn/dn|
//! | [`cn_inv`]          | the inverse of cn on the closed disc | Carlson R_F, complex arguments |
//! | [`carlson_rf`]      | Carlson's R_F, complex arguments     | duplication theorem            |
//! | [`carlson_rf_real`] | Carlson's R_F, real arguments        | duplication theorem            |
//!
//! Accuracy is measured against mpmath at 100 digits (`tests/golden/gen_elliptic.py`, data in
//! `src/testdata/elliptic_golden.txt`, inputs that are doubles and exact values at them); the
//! unit tests at the bottom assert the bounds, and each function's documentation quotes the
//! maximum measured error. An ulp figure is |ours - fl(exact)| / ulp(exact), a whole number
//! (the error from the exact value is within half an ulp of it).
//!
//! References: M. Abramowitz and I. A. Stegun, *Handbook of Mathematical Functions* (A&S), chapters
//! 16 and 17; the NIST Digital Library of Mathematical Functions (DLMF), chapters 19 and 22;
//! B. C. Carlson, "Numerical computation of real or complex elliptic integrals", Numerical
//! Algorithms 10 (1995) 13-26, doi:10.1007/BF02198293.

use core::f64::consts::{FRAC_1_SQRT_2, FRAC_PI_2, PI, SQRT_2};
use core::ops::{Add, Div, Mul, Neg, Sub};

use crate::fastmath as fm;
use crate::real::Real;

/// The parameter m = k^2 = 1/2.
pub const M: f64 = 0.5;

/// The modulus k = 1/sqrt 2, equal to the complementary modulus k' = sqrt(1 - k^2).
pub const MODULUS: f64 = FRAC_1_SQRT_2;

/// The complete elliptic integral of the first kind K(m = 1/2) = Gamma(1/4)^2 / (4 sqrt pi)
/// = 1.85407467730137191843385034719526..., correctly rounded (A&S 17.3.1, DLMF 19.2.8; for
/// m = 1/2 also K' = K). [`K_LO`] carries the rest: `K + K_LO` is K to about 2^-106.
pub const K: f64 = 1.8540746773013719;

/// K(1/2) - [`K`], rounded: the low part of the complete integral, for argument reduction.
pub const K_LO: f64 = 4.2208106329620787e-17;

/// K(1/2) - [`K`] - [`K_LO`], rounded: K in three parts for reducing an argument next to a
/// multiple of K, where the result is tiny and must keep its relative precision.
const K_LO2: f64 = 2.9574838605557973e-33;

/// pi = PI + PI_LO to about 2^-106.
const PI_LO: f64 = 1.2246467991473532e-16;

/// pi / (2K): the factor from the argument u of sn/cn/dn to the theta functions' argument.
const PI_2K: f64 = 0.847213084793979;

/// Duplication steps of Carlson's R_F. After n steps the series variables are about
/// 4^-n / (the limit A_n) in size; five steps leave a truncation error below 6e-19 relative over
/// every argument triple this module passes (worst case: one argument 0 and the others in ratio
/// 2, as in K itself), measured against mpmath.
const RF_STEPS: usize = 5;

// -------------------------------------------------------------------------------------------------
// Small helpers

pub(crate) use crate::eft::two_prod_err;

/// Evaluate c[0] + c[1] s + c[2] s^2 + c[3] s^3 by Horner's rule.
#[inline(always)]
fn poly3<T: Real>(s: T, c: &[f64; 4]) -> T {
    ((s.scale(c[3]) + T::cst(c[2])) * s + T::cst(c[1])) * s + T::cst(c[0])
}

// -------------------------------------------------------------------------------------------------
// Complex numbers

/// A complex number over a [`Real`] scalar, with just the arithmetic this module needs.
///
/// The operations are written so that they commute with conjugation bit for bit
/// (`conj(a op b) == conj(a) op conj(b)`, `conj(z).sqrt() == conj(z.sqrt())`): a real-symmetric
/// computation then returns an imaginary part that is exactly zero, which is how the conformal
/// map keeps its axes exact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Complex<T> {
    pub re: T,
    pub im: T,
}

impl<T: Real> Complex<T> {
    #[inline(always)]
    pub fn new(re: T, im: T) -> Self {
        Complex { re, im }
    }
    /// A constant.
    #[inline(always)]
    pub fn cst(re: f64, im: f64) -> Self {
        Complex::new(T::cst(re), T::cst(im))
    }
    /// The complex conjugate.
    #[inline(always)]
    pub fn conj(self) -> Self {
        Complex::new(self.re, -self.im)
    }
    /// `self * c` for a real constant c.
    #[inline(always)]
    pub fn scale(self, c: f64) -> Self {
        Complex::new(self.re.scale(c), self.im.scale(c))
    }
    /// `self * t` for a real t.
    #[inline(always)]
    pub fn mul_real(self, t: T) -> Self {
        Complex::new(self.re * t, self.im * t)
    }
    /// The value parts.
    #[inline(always)]
    pub fn value(self) -> (f64, f64) {
        (self.re.value(), self.im.value())
    }
    /// |z|: `sqrt(re^2 + im^2)` where the squares can neither overflow nor underflow, `hypot`
    /// otherwise (hypot is several times slower, and R_F takes fifteen of these).
    #[inline(always)]
    pub fn abs(self) -> T {
        let n = self.re * self.re + self.im * self.im;
        if n.value() > 1e-290 && n.value() < 1e290 {
            n.sqrt()
        } else {
            self.re.hypot(self.im)
        }
    }
    /// The principal square root (real part >= 0; the cut is the negative real axis, where the
    /// sign of the zero imaginary part picks the side, as C99's `csqrt`). Formula: with r = |z|,
    /// `t = sqrt((r + |re|)/2)`, the root is `(t, im/2t)` for re >= 0 and `(|im|/2t, +-t)`
    /// otherwise: no cancellation anywhere. Exact at 0 (returns `(0, im)`), where a derivative
    /// is infinite.
    #[inline]
    pub fn sqrt(self) -> Self {
        let (a, b) = (self.re, self.im);
        let r = self.abs();
        if a.value() >= 0.0 {
            let t = (r + a).scale(0.5).sqrt();
            if t.value() == 0.0 {
                return Complex::new(t, b);
            }
            Complex::new(t, b / t.scale(2.0))
        } else {
            let t = (r - a).scale(0.5).sqrt();
            let re = b.abs() / t.scale(2.0);
            Complex::new(re, if b.value().is_sign_negative() { -t } else { t })
        }
    }
}

impl<T: Real> Add for Complex<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Complex::new(self.re + o.re, self.im + o.im)
    }
}
impl<T: Real> Sub for Complex<T> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Complex::new(self.re - o.re, self.im - o.im)
    }
}
impl<T: Real> Mul for Complex<T> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Complex::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
}
impl<T: Real> Div for Complex<T> {
    type Output = Self;
    /// Textbook division (no rescaling: this module divides by numbers of moderate size only).
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        let n = o.re * o.re + o.im * o.im;
        Complex::new(
            (self.re * o.re + self.im * o.im) / n,
            (self.im * o.re - self.re * o.im) / n,
        )
    }
}
impl<T: Real> Neg for Complex<T> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Complex::new(-self.re, -self.im)
    }
}

// -------------------------------------------------------------------------------------------------
// Carlson's R_F

/// The duplication algorithm of Carlson (1995), section 2, with [`RF_STEPS`] steps and the
/// square roots of the first step given (so that a caller who knows sqrt(x) exactly, e.g.
/// sqrt(cos^2 phi) = cos phi, keeps finite derivatives where x = 0).
#[inline(always)]
fn rf_complex_core<T: Real>(args: [Complex<T>; 3], roots: [Complex<T>; 3]) -> Complex<T> {
    rf_complex_steps(args, roots, |z| (z.sqrt(), false)).0
}

/// [`rf_complex_core`] with the complex square root `csqrt`, which also says whether its
/// argument was out of its range: the result, and whether any was. The one copy of the
/// duplication steps and the series, for the generic code and the kernels' branch-free form.
#[inline(always)]
fn rf_complex_steps<T: Real>(
    args: [Complex<T>; 3],
    roots: [Complex<T>; 3],
    csqrt: impl Fn(Complex<T>) -> (Complex<T>, bool),
) -> (Complex<T>, bool) {
    let [x0, y0, z0] = args;
    let a0 = {
        let s = (x0 + z0) + y0;
        Complex::new(s.re / T::cst(3.0), s.im / T::cst(3.0))
    };
    let (mut x, mut y, mut z, mut a) = (x0, y0, z0, a0);
    let [mut sx, mut sy, mut sz] = roots;
    let mut off = false;
    for step in 0..RF_STEPS {
        if step > 0 {
            let (rx, ox) = csqrt(x);
            let (ry, oy) = csqrt(y);
            let (rz, oz) = csqrt(z);
            (sx, sy, sz) = (rx, ry, rz);
            off |= ox | oy | oz;
        }
        let lam = sx * sy + sy * sz + sz * sx;
        a = (a + lam).scale(0.25);
        x = (x + lam).scale(0.25);
        y = (y + lam).scale(0.25);
        z = (z + lam).scale(0.25);
    }
    let f = 0.25f64.powi(RF_STEPS as i32);
    let xx = (a0 - x0).scale(f) / a;
    let zz = (a0 - z0).scale(f) / a;
    let yy = -(xx + zz);
    // xx zz first: for conjugate xx, zz that product is exactly real, and so is the result
    let xz = xx * zz;
    let (root_a, oa) = csqrt(a);
    (rf_series(xz - yy * yy, xz * yy, root_a), off | oa)
}

/// [`Complex::sqrt`] on plain f64 without a branch, for the slice kernels: the same operations
/// (t = sqrt((r + |re|)/2) is what both of its cases compute, r - re being r + |re| for re < 0),
/// the cases a select; and whether [`Complex::abs`] would have taken hypot (the squares out of
/// [1e-290, 1e290]), where the caller must redo the point with the generic code.
#[inline(always)]
pub(crate) fn csqrt_select(z: Complex<f64>) -> (Complex<f64>, bool) {
    let (a, b) = (z.re, z.im);
    let n = a * a + b * b;
    let off = !(n > 1e-290 && n < 1e290);
    let r = n.sqrt();
    let t = ((r + a.abs()) * 0.5).sqrt();
    let q = b / (t * 2.0);
    let east = a >= 0.0;
    let re = if east { t } else { q.abs() };
    let im = if east { if t == 0.0 { b } else { q } } else { t.copysign(b) };
    (Complex::new(re, im), off)
}

/// [`rf_complex_core`] on plain f64 with [`csqrt_select`]: the same operations, no branch; the
/// flag says a square root's modulus needed hypot (redo the point with the generic code).
#[inline(always)]
pub(crate) fn rf_complex_select(args: [Complex<f64>; 3], roots: [Complex<f64>; 3]) -> (Complex<f64>, bool) {
    rf_complex_steps(args, roots, csqrt_select)
}

/// Carlson's series, truncated after the fifth-order terms:
/// `(1 - E2/10 + E3/14 + E2^2/24 - 3 E2 E3/44) / sqrt(A)`.
#[inline(always)]
fn rf_series<T: Real>(e2: Complex<T>, e3: Complex<T>, root_a: Complex<T>) -> Complex<T> {
    let one = Complex::cst(1.0, 0.0);
    let s = one
        + e2 * (e2.scale(1.0 / 24.0) - e3.scale(3.0 / 44.0) - Complex::cst(0.1, 0.0))
        + e3.scale(1.0 / 14.0);
    s / root_a
}

/// Carlson's symmetric elliptic integral of the first kind,
/// `R_F(x, y, z) = 1/2 int_0^inf dt / sqrt((t + x)(t + y)(t + z))`, for complex arguments
/// (DLMF 19.16.1), by the duplication theorem (DLMF 19.26.18; Carlson 1995, section 2) with a
/// fixed five steps and the fifth-order series (Carlson 1995, eq. 2.2).
///
/// Domain: x, y, z in the complex plane cut along the negative real axis, at most one of them
/// zero; the result is the principal value. The fixed step count is sized for arguments of
/// comparable size: |x - y|, |y - z|, |z - x| at most about twice |x + y + z|/3 (every use in
/// this crate; the truncation error then stays below 6e-19 relative). For widely different
/// magnitudes it loses accuracy, as a fixed-step method must.
///
/// Accuracy: at most 1.96 eps relative (|error| / |R_F|, eps = 2^-52) against mpmath's
/// `elliprf` over 182 argument triples: those of the conformal map (|omega| <= 1), those of
/// [`cn_inv`] near w = 1, and real ones. Singular (infinite) when two arguments are zero.
///
/// Conjugation symmetric bit for bit: `carlson_rf(conj x, conj y, conj z) == conj(...)`.
pub fn carlson_rf<T: Real>(x: Complex<T>, y: Complex<T>, z: Complex<T>) -> Complex<T> {
    rf_complex_core([x, y, z], [x.sqrt(), y.sqrt(), z.sqrt()])
}

/// [`carlson_rf`] with the principal square roots of the arguments supplied by the caller (who
/// may know one exactly, e.g. sqrt(1) = 1, or sqrt(w^2) = w, which also keeps a derivative
/// finite where an argument is 0).
#[inline]
pub(crate) fn carlson_rf_with_roots<T: Real>(
    args: [Complex<T>; 3],
    roots: [Complex<T>; 3],
) -> Complex<T> {
    rf_complex_core(args, roots)
}

/// The real-argument R_F, as [`rf_complex_core`] in real arithmetic.
#[inline(always)]
fn rf_real_core<T: Real>(args: [T; 3], roots: [T; 3]) -> T {
    let [x0, y0, z0] = args;
    let a0 = ((x0 + z0) + y0) / T::cst(3.0);
    let (mut x, mut y, mut z, mut a) = (x0, y0, z0, a0);
    let [mut sx, mut sy, mut sz] = roots;
    for step in 0..RF_STEPS {
        if step > 0 {
            sx = x.sqrt();
            sy = y.sqrt();
            sz = z.sqrt();
        }
        let lam = sx * sy + sy * sz + sz * sx;
        a = (a + lam).scale(0.25);
        x = (x + lam).scale(0.25);
        y = (y + lam).scale(0.25);
        z = (z + lam).scale(0.25);
    }
    let f = 0.25f64.powi(RF_STEPS as i32);
    let xx = (a0 - x0).scale(f) / a;
    let zz = (a0 - z0).scale(f) / a;
    let yy = -(xx + zz);
    let xz = xx * zz;
    let (e2, e3) = (xz - yy * yy, xz * yy);
    let s = T::cst(1.0)
        + e2 * (e2.scale(1.0 / 24.0) - e3.scale(3.0 / 44.0) - T::cst(0.1))
        + e3.scale(1.0 / 14.0);
    s / a.sqrt()
}

/// Carlson's R_F(x, y, z) for real x, y, z >= 0, at most one of them zero (DLMF 19.16.1), by the
/// duplication theorem with five steps, as [`carlson_rf`]; the same size condition applies.
///
/// Accuracy: as [`carlson_rf`] (through [`ellip_f`] and K: at most 3 ulp). Where an argument
/// is 0 its square root has an infinite derivative: [`ellip_f`] supplies the root itself to
/// avoid that.
pub fn carlson_rf_real<T: Real>(x: T, y: T, z: T) -> T {
    rf_real_core([x, y, z], [x.sqrt(), y.sqrt(), z.sqrt()])
}

// -------------------------------------------------------------------------------------------------
// The incomplete integral F

/// The incomplete elliptic integral of the first kind for m = 1/2,
/// `F(phi | 1/2) = int_0^phi dt / sqrt(1 - sin^2(t)/2)`.
///
/// Formula: `F(phi) = sin(phi) R_F(cos^2 phi, 1 - sin^2(phi)/2, 1)` for |phi| <= pi/2
/// (DLMF 19.25(i) with the homogeneity of R_F), extended by `F(phi + n pi) = F(phi) + 2 n K`
/// (A&S 17.4.3; the reduction uses pi in two parts). The first duplication step takes
/// sqrt(cos^2 phi) = |cos phi| directly, so the derivative `1/sqrt(1 - sin^2(phi)/2)` is finite
/// at phi = +-pi/2 too.
///
/// Domain: every finite phi (radians); NaN for NaN or infinite phi. Odd in phi (signed zero
/// kept). Accuracy: at most 3 ulp against mpmath's `ellipf` over 294 arguments in [-20, 20]
/// (tiny ones, next to pi/2, multiples of pi). No singular points for m = 1/2.
pub fn ellip_f<T: Real>(phi: T) -> T {
    let pv = phi.value();
    if !pv.is_finite() {
        return T::nan();
    }
    if pv.abs() <= FRAC_PI_2 {
        return f_principal(phi);
    }
    let n = (pv / PI).round();
    let p = n * PI;
    let e = two_prod_err(n, PI, p);
    let psi = ((phi - T::cst(p)) - T::cst(e)) - T::cst(n * PI_LO);
    let kk = 2.0 * n * K;
    let kk_e = two_prod_err(2.0 * n, K, kk) + 2.0 * n * K_LO;
    T::cst(kk) + (f_principal(psi) + T::cst(kk_e))
}

/// F(phi | 1/2) for |phi| <= pi/2 (a little beyond is harmless).
#[inline]
fn f_principal<T: Real>(phi: T) -> T {
    let (s, c) = phi.sin_cos();
    let c = c.abs();
    let y = T::cst(1.0) - (s * s).scale(0.5);
    let one = T::cst(1.0);
    s * rf_real_core([c * c, y, one], [c, y.sqrt(), one])
}

// -------------------------------------------------------------------------------------------------
// Jacobi sn, cn, dn of a real argument

/// Coefficients, in sigma = sin^2 z with z = pi u / (2K), of the theta-function numerators and
/// the common denominator (all divided by theta_4(0), so that cn, dn and the denominator start
/// with an exact 1). Printed by `python3 tests/golden/gen_elliptic.py --constants`, which
/// explains their derivation; the terms kept are q^n(n+1) up to q^12 and q^(n^2) up to q^9,
/// q = e^-pi; the first omitted terms are below 1e-21 relative.
const TH_SN: [f64; 4] = [
    1.1803405990160962,
    0.008866392303888925,
    1.2368273269437973e-07,
    3.221891864565633e-15,
];
const TH_CN: [f64; 4] = [
    1.0,
    -0.007455925513314551,
    1.0400437467931928e-07,
    -2.7092773192483475e-15,
];
const TH_DN: [f64; 4] = [
    1.0,
    -0.15915494309189535,
    5.135837656903509e-05,
    -3.095915629661965e-11,
];
const TH_DEN: [f64; 4] = [
    1.0,
    0.18914603932952387,
    6.107563638033873e-05,
    3.6816848942421385e-11,
];

/// sn, cn, dn for |t| <= K/2 (a little beyond is harmless), from the theta quotients
/// (DLMF 22.2.4-22.2.6):
/// `sn = (theta3/theta2) theta1(z)/theta4(z)`, `cn = (theta4/theta2) theta2(z)/theta4(z)`,
/// `dn = (theta4/theta3) theta3(z)/theta4(z)`, z = pi t/(2K), nome q = e^(-pi K'/K) = e^-pi.
/// Each theta series (A&S 16.27, DLMF 20.2) is a polynomial in sin^2 z times sin z, cos z or 1:
/// sin(nz) and cos(nz) written out by Chebyshev's polynomials, so only one `sin_cos` is needed.
#[inline(always)]
fn sncndn_core<T: Real>(t: T) -> (T, T, T) {
    let neg = t.value().is_sign_negative();
    let t = if neg { -t } else { t };
    let (s, c) = t.scale(PI_2K).sin_cos();
    let sigma = s * s;
    let den = poly3(sigma, &TH_DEN);
    let sn = s * poly3(sigma, &TH_SN) / den;
    let cn = c * poly3(sigma, &TH_CN) / den;
    let dn = poly3(sigma, &TH_DN) / den;
    (if neg { -sn } else { sn }, cn, dn)
}

/// slh(t) = sn dn / cn and slh'(t) = 1 + (sn^2/cn)^2 / 2 (m = 1/2) for |t| <= K/2, on plain
/// f64 without a branch or an argument reduction, for the slice kernels (the conformal square
/// -> disc): [`sncndn_core`]'s theta quotients with z = pi t/(2K), |z| <= pi/4, so
/// [`fm::sin_cos_pio4`] needs no reduction, and sn, cn, dn share their denominator D:
/// with sn = s P_sn/D, cn = c P_cn/D, dn = P_dn/D, slh = s P_sn P_dn R and sn^2/cn = s^2 P_sn^2 R
/// with R = 1/(D c P_cn), one division where the quotients take five (cn > 0 here). The
/// signs come out right without a branch (s odd; c, the P and D even). Within a few ulp of
/// the generic code (held to it by the tests of the conformal square -> disc kernel).
#[inline(always)]
pub(crate) fn slh_quarter(t: f64) -> (f64, f64) {
    let (s, c) = fm::sin_cos_pio4(t * PI_2K);
    let sigma = s * s;
    let p_sn = s * poly3(sigma, &TH_SN);
    let r = 1.0 / (poly3(sigma, &TH_DEN) * (c * poly3(sigma, &TH_CN)));
    let g = p_sn * p_sn * r;
    (p_sn * poly3(sigma, &TH_DN) * r, 1.0 + 0.5 * (g * g))
}

/// The Jacobi elliptic functions (sn u, cn u, dn u) for m = 1/2 and real u.
///
/// Method: u is reduced to u = n K + r with |r| <= K/2 (K in two parts, n K formed exactly, so
/// r keeps its relative precision next to every multiple of K); sn, cn, dn of r come from the
/// theta-function quotients with nome q = e^-pi (DLMF 22.2.4-22.2.6, series A&S 16.27 and
/// DLMF 20.2), four terms of each series, which converge like q^(n^2); then the quarter-period
/// shifts (A&S 16.8; DLMF Table 22.4.3), with k' = 1/sqrt 2:
/// `sn(K + r) = cn r / dn r`, `cn(K + r) = -k' sn r / dn r`, `dn(K + r) = k' / dn r`,
/// `(sn, cn, dn)(2K + r) = (-sn r, -cn r, dn r)`, and sn odd, cn and dn even.
/// So cn keeps full relative precision next to its zeros (2j + 1) K, and sn next to 2 j K.
///
/// Domain: every finite u; NaN for NaN or infinite u. For large |u| the reduction is exact
/// but the result is only as meaningful as u itself (the periods are 4K, 4K and 2K).
/// Accuracy, relative, against mpmath's `ellipfun` over 489 arguments (random on [-2K, 2K] and
/// [-30, 30], tiny ones, the doubles next to K and 2K, points next to jK for j up to 5, and
/// 1000.5, -12345.678): at most 2 ulp for sn, 3 ulp for cn, 2 ulp for dn, also at the zeros of
/// sn and cn. No singular points on the real line. Signed zeros: sn(-0) = -0.
pub fn sncndn<T: Real>(u: T) -> (T, T, T) {
    let neg = u.value().is_sign_negative();
    let a = if neg { -u } else { u };
    let av = a.value();
    if !av.is_finite() {
        return (T::nan(), T::nan(), T::nan());
    }
    let (s, c, d) = if av <= 0.5 * K {
        sncndn_core(a)
    } else {
        let n = (av / K).round();
        let p = n * K;
        let e = two_prod_err(n, K, p);
        // r = a - n K with n K = p + e + pl + el + n K_LO2 (p, pl the rounded products, e, el
        // their exact errors): the first three differences are exact or nearly so
        let pl = n * K_LO;
        let el = two_prod_err(n, K_LO, pl);
        let r = (((a - T::cst(p)) - T::cst(e)) - T::cst(pl)) - T::cst(el + n * K_LO2);
        let (s, c, d) = sncndn_core(r);
        match (n % 4.0) as u8 {
            0 => (s, c, d),
            1 => (c / d, -(s / d).scale(MODULUS), T::cst(MODULUS) / d),
            2 => (-s, -c, d),
            _ => (-(c / d), (s / d).scale(MODULUS), T::cst(MODULUS) / d),
        }
    };
    (if neg { -s } else { s }, c, d)
}

/// sn(u | 1/2); see [`sncndn`] (domain, method and accuracy are the same).
pub fn sn<T: Real>(u: T) -> T {
    sncndn(u).0
}

/// cn(u | 1/2); see [`sncndn`] (domain, method and accuracy are the same).
pub fn cn<T: Real>(u: T) -> T {
    sncndn(u).1
}

/// dn(u | 1/2); see [`sncndn`] (domain, method and accuracy are the same).
pub fn dn<T: Real>(u: T) -> T {
    sncndn(u).2
}

// -------------------------------------------------------------------------------------------------
// Complex cn and its inverse

/// cn(x + i y | 1/2) for complex argument, by the addition theorem with the imaginary
/// transformation (A&S 16.21.2); since k' = k the functions of y have the same modulus:
///
/// `cn(x + iy) = (cn x cn y - i sn x dn x sn y dn y) / (cn^2 y + k^2 sn^2 x sn^2 y)`
///
/// with sn, cn, dn of x and y from [`sncndn`]. The denominator is the paper's
/// `1 - dn^2(x) sn^2(y)` (Lambers 2016, section 2.5) written as a sum of squares, which cannot
/// cancel. Poles at x = 2jK, y = (2l + 1)K (where the denominator vanishes; the result is then
/// infinite or NaN).
///
/// Domain: every finite z. Accuracy: at most 3 eps = 6.7e-16 absolute in each part, against
/// mpmath's `ellipfun` at 322 points of the square with corners 0, K - iK, 2K, K + iK (random,
/// its vertices, and points 1e-3 to 1e-15 from them).
pub fn cn_complex<T: Real>(z: Complex<T>) -> Complex<T> {
    let (s, c, d) = sncndn(z.re);
    let (s1, c1, d1) = sncndn(z.im);
    let den = c1 * c1 + (s * s1).sq().scale(M);
    Complex::new(c * c1 / den, -((s * d) * (s1 * d1)) / den)
}

/// The inverse of cn on the closed unit disc: for |w| <= 1 the z with cn(z | 1/2) = w in the
/// closed square with corners 0, K - iK, 2K, K + iK (which cn maps one to one onto the disc:
/// 0 -> 1, K - iK -> i, 2K -> -1, K + iK -> -i, K -> 0).
///
/// Formulas (all principal branches; none of the R_F arguments leaves the closed right half
/// plane, so no cut is ever crossed):
/// - near w = 1 (Re w > |Im w|): `z = sqrt(1 - w^2) R_F(w^2, (1 + w^2)/2, 1)`, i.e.
///   cn^-1(w) = F(arccos w) in Carlson's form (DLMF 19.25.5 with sin^2 phi = 1 - w^2; the first
///   duplication step takes sqrt(w^2) = w exactly);
/// - near w = -1 (Re w < -|Im w|): `z = 2K - cn^-1(-w)` (A&S 16.8: cn(2K - z) = -cn z);
/// - elsewhere: `z = K - sqrt2 w R_F(1 - w^2, 1, 1 + w^2)`, from cn(K - s) = k' sd(s)
///   (A&S 16.8) and sd^-1(t) = t R_F(1 - k'^2 t^2, 1, 1 + k^2 t^2) (DLMF 19.25(v); it follows
///   from F = sin phi R_F(cos^2 phi, 1 - k^2 sin^2 phi, 1) with sin^2 phi = t^2/(1 + k^2 t^2)
///   and the homogeneity of R_F), here with k^2 = k'^2 = 1/2 and t = sqrt2 w.
///
/// The differences 1 - w^2 and 1 + w^2 are formed as (1 - a)(1 + a) + b^2 and
/// (1 - b)(1 + b) + a^2 (w = a + ib), which keep their relative precision next to the four
/// branch points w = +-1, +-i, so z stays accurate right up to them.
///
/// Domain: |w| <= 1 (slightly beyond works away from the branch points). Singular points (a
/// derivative is infinite): w = +-1, +-i, the images of the square's corners. Accuracy: at most
/// 4 eps = 8.9e-16 absolute in each part, against mpmath (z = F(arccos w) polished by Newton's
/// method and verified by cn(z) = w) at 347 points of the closed disc: random, the rim, the
/// axes, and points 1e-3 to 1e-15 from each branch point.
pub fn cn_inv<T: Real>(w: Complex<T>) -> Complex<T> {
    let (a, b) = (w.re.value(), w.im.value());
    if a > b.abs() {
        cn_inv_near_one(w)
    } else if -a > b.abs() {
        let z = cn_inv_near_one(-w);
        Complex::new((T::cst(2.0 * K) - z.re) + T::cst(2.0 * K_LO), -z.im)
    } else {
        let (a, b) = (w.re, w.im);
        let one = T::cst(1.0);
        let ab2 = (a * b).scale(2.0);
        let one_minus_w2 = Complex::new((one - a) * (one + a) + b * b, -ab2);
        let one_plus_w2 = Complex::new((one - b) * (one + b) + a * a, ab2);
        let r = carlson_rf(one_minus_w2, Complex::cst(1.0, 0.0), one_plus_w2);
        let s = (w * r).scale(SQRT_2);
        Complex::new((T::cst(K) - s.re) + T::cst(K_LO), -s.im)
    }
}

/// cn^-1(w) for Re w > |Im w| (the sector around w = 1).
#[inline]
fn cn_inv_near_one<T: Real>(w: Complex<T>) -> Complex<T> {
    let (a, b) = (w.re, w.im);
    let one = T::cst(1.0);
    let ab2 = (a * b).scale(2.0);
    let w2 = Complex::new((a - b) * (a + b), ab2);
    let one_minus_w2 = Complex::new((one - a) * (one + a) + b * b, -ab2);
    let y = Complex::new((w2.re + one).scale(0.5), w2.im.scale(0.5));
    let c1 = Complex::cst(1.0, 0.0);
    let r = rf_complex_core([w2, y, c1], [w, y.sqrt(), c1]);
    one_minus_w2.sqrt() * r
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::real::Dual2;

    const GOLDEN: &str = include_str!("testdata/elliptic_golden.txt");

    /// The records of one kind in the golden file: (label, numbers).
    pub(crate) fn records(kind: &str) -> Vec<(String, Vec<f64>)> {
        let mut out = Vec::new();
        for line in GOLDEN.lines() {
            let line = line.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let mut it = line.split_whitespace();
            if it.next() != Some(kind) {
                continue;
            }
            let label = it.next().expect("label").to_string();
            let nums = it.map(|s| s.parse::<f64>().expect("number")).collect();
            out.push((label, nums));
        }
        assert!(!out.is_empty(), "no golden records of kind {kind}");
        out
    }

    /// The spacing of doubles at x (the ulp of |x|; the smallest normal spacing at 0).
    fn ulp(x: f64) -> f64 {
        let x = x.abs();
        if x < f64::MIN_POSITIVE {
            return f64::MIN_POSITIVE * f64::EPSILON;
        }
        let e = x.log2().floor();
        let mut u = 2f64.powf(e) * f64::EPSILON;
        // guard the rare floor/log2 rounding at powers of two
        if x < 2f64.powf(e) {
            u *= 0.5;
        }
        u
    }

    fn ulps(got: f64, want: f64) -> f64 {
        if got == want {
            0.0
        } else {
            (got - want).abs() / ulp(want)
        }
    }

    #[test]
    fn k_matches_mpmath_and_r_f() {
        let k = records("K");
        assert_eq!(K, k[0].1[0]);
        assert_eq!(K + K_LO, K); // K_LO is below half an ulp of K
        let rf: f64 = carlson_rf_real(0.0, 0.5, 1.0);
        assert!(ulps(rf, K) <= 1.0, "R_F(0, 1/2, 1) = {rf} vs K = {K}");
        let f: f64 = ellip_f(FRAC_PI_2);
        assert!(ulps(f, K) <= 1.0, "F(pi/2) = {f}");
    }

    #[test]
    fn sncndn_against_mpmath() {
        let mut worst = [0.0f64; 3];
        let mut worst_in = [0.0f64; 3];
        for (label, r) in records("sncndn") {
            let u = r[0];
            let (s, c, d) = sncndn(u);
            for (i, (got, want)) in [(s, r[1]), (c, r[2]), (d, r[3])].into_iter().enumerate() {
                let e = ulps(got, want);
                assert!(
                    e <= 4.0,
                    "{label} u={u}: function {i}: {got} vs {want} ({e} ulp)"
                );
                if e > worst[i] {
                    worst[i] = e;
                    worst_in[i] = u;
                }
            }
        }
        eprintln!(
            "sncndn max ulp: sn {} (u={}), cn {} (u={}), dn {} (u={})",
            worst[0], worst_in[0], worst[1], worst_in[1], worst[2], worst_in[2]
        );
    }

    #[test]
    fn ellip_f_against_mpmath() {
        let mut worst = 0.0f64;
        for (label, r) in records("F") {
            let got = ellip_f(r[0]);
            let e = ulps(got, r[1]);
            assert!(
                e <= 4.0,
                "{label} F({}) = {got} vs {} ({e} ulp)",
                r[0],
                r[1]
            );
            worst = worst.max(e);
        }
        eprintln!("F max ulp: {worst}");
    }

    #[test]
    fn carlson_rf_against_mpmath() {
        let mut worst = 0.0f64;
        for (label, r) in records("rf") {
            let c = |i: usize| Complex::<f64>::cst(r[i], r[i + 1]);
            let got = carlson_rf(c(0), c(2), c(4));
            let want = Complex::<f64>::cst(r[6], r[7]);
            let e = (got - want).abs() / want.abs() / f64::EPSILON;
            assert!(e <= 3.0, "{label} {r:?}: {got:?} ({e} eps)");
            worst = worst.max(e);
        }
        eprintln!("complex R_F max relative error: {worst} eps");
    }

    #[test]
    fn cn_complex_against_mpmath() {
        let mut worst = 0.0f64;
        for (label, r) in records("cn") {
            let got = cn_complex(Complex::<f64>::cst(r[0], r[1]));
            let e = (got.re - r[2]).abs().max((got.im - r[3]).abs()) / f64::EPSILON;
            assert!(
                e <= 4.0,
                "{label} cn({} + {}i) = {got:?} vs {} {} ({e} eps)",
                r[0],
                r[1],
                r[2],
                r[3]
            );
            worst = worst.max(e);
        }
        eprintln!("complex cn max abs error: {worst} eps");
    }

    #[test]
    fn cn_inv_against_mpmath() {
        let mut worst = 0.0f64;
        for (label, r) in records("cninv") {
            let got = cn_inv(Complex::<f64>::cst(r[0], r[1]));
            let e = (got.re - r[2]).abs().max((got.im - r[3]).abs()) / f64::EPSILON;
            assert!(
                e <= 6.0,
                "{label} cn_inv({} + {}i) = {got:?} vs {} {} ({e} eps)",
                r[0],
                r[1],
                r[2],
                r[3]
            );
            worst = worst.max(e);
        }
        eprintln!("cn_inv max abs error: {worst} eps");
    }

    #[test]
    fn identities_hold() {
        // sn, cn, dn are each within 3 ulp, so a sum of squares is within about 7e-16 of 1
        let mut worst = 0.0f64;
        for i in 0..=2000 {
            let u = -9.0 + 18.0 * i as f64 / 2000.0;
            let (s, c, d) = sncndn(u);
            let (e1, e2) = (
                (s * s + c * c - 1.0).abs(),
                (d * d + 0.5 * s * s - 1.0).abs(),
            );
            assert!(e1 < 8e-16 && e2 < 8e-16, "u={u}: {e1:e} {e2:e}");
            worst = worst.max(e1).max(e2);
            // F inverts am on [-K, K]: F(atan2(sn, cn)) = u
            if u.abs() <= K {
                let f = ellip_f(s.atan2(c));
                assert!(
                    (f - u).abs() < 4e-16 * (1.0 + u.abs()),
                    "u={u}: F(am u) = {f}"
                );
            }
        }
        eprintln!("sn^2 + cn^2 - 1, dn^2 + sn^2/2 - 1: max {worst:e}");
        for i in 0..=40 {
            for j in 0..=40 {
                // cn_inv(cn(z)) = z over the square with corners 0, K - iK, 2K, K + iK
                let (p, q) = (i as f64 / 40.0, j as f64 / 40.0);
                let z = Complex::<f64>::new(K * (p + q), K * (q - p));
                let back = cn_inv(cn_complex(z));
                let err = (back - z).abs();
                let corner = [(0.0, 0.0), (K, -K), (2.0 * K, 0.0), (K, K)]
                    .iter()
                    .map(|&(a, b)| (z.re - a).hypot(z.im - b))
                    .fold(f64::INFINITY, f64::min);
                // next to a corner cn is quadratic, so one rounding of w becomes sqrt(eps)-ish
                let tol = if corner < 1e-9 {
                    1e-7
                } else {
                    2e-15 / corner.min(1.0)
                };
                assert!(err <= tol, "z = {z:?}: cn_inv(cn z) = {back:?} ({err})");
            }
        }
    }

    #[test]
    fn special_values_and_signed_zeros() {
        let (s, c, d) = sncndn(0.0f64);
        assert_eq!((s, c, d), (0.0, 1.0, 1.0));
        let (s, c, d) = sncndn(-0.0f64);
        assert!(s == 0.0 && s.is_sign_negative() && c == 1.0 && d == 1.0);
        assert!(sn(f64::NAN).is_nan() && cn(f64::INFINITY).is_nan());
        assert!(ellip_f(f64::NAN).is_nan());
        assert!(ellip_f(-0.0f64).is_sign_negative());
        let z = cn_inv(Complex::<f64>::cst(1.0, 0.0));
        assert_eq!((z.re, z.im), (0.0, 0.0));
        let z = cn_inv(Complex::<f64>::cst(0.0, 0.0));
        assert_eq!(z.re, K);
        let z = cn_inv(Complex::<f64>::cst(-1.0, 0.0));
        assert_eq!(z.re, 2.0 * K);
        let z = cn_inv(Complex::<f64>::cst(0.0, 1.0));
        assert!(
            (z.re - K).abs() < 1e-15 && (z.im + K).abs() < 1e-15,
            "{z:?}"
        );
    }

    #[test]
    fn conjugation_is_exact() {
        for &(a, b) in &[(0.3, 0.4), (0.9, -0.1), (-0.2, 0.7), (0.01, 0.999)] {
            let x = Complex::<f64>::cst(1.0 - a, b);
            let z = Complex::<f64>::cst(1.0 + a, -b);
            let y = Complex::<f64>::cst(1.0, 0.0);
            let r = carlson_rf(x, y, z);
            let rc = carlson_rf(x.conj(), y, z.conj());
            assert_eq!((r.re, -r.im), (rc.re, rc.im));
            // real-symmetric arguments give an exactly real result
            let r = carlson_rf(x, y, x.conj());
            assert_eq!(r.im, 0.0);
            let w = Complex::<f64>::cst(a, b);
            let (p, q) = (cn_inv(w), cn_inv(w.conj()));
            assert_eq!((p.re, -p.im), (q.re, q.im));
        }
    }

    /// Dual numbers through sncndn and F give the known derivatives (sn' = cn dn, cn' = -sn dn,
    /// dn' = -m sn cn, F' = 1/sqrt(1 - m sin^2)), also where an argument of R_F is zero.
    #[test]
    fn dual_derivatives() {
        for i in 0..=400 {
            let u = -8.0 + 16.0 * i as f64 / 400.0;
            let (s, c, d) = sncndn(Dual2::var0(u));
            let tol = 4e-15;
            assert!((s.d[0] - c.v * d.v).abs() < tol, "sn'({u})");
            assert!((c.d[0] + s.v * d.v).abs() < tol, "cn'({u})");
            assert!((d.d[0] + 0.5 * s.v * c.v).abs() < tol, "dn'({u})");
            let f = ellip_f(Dual2::var0(u));
            let want = 1.0 / (1.0 - 0.5 * u.sin().powi(2)).sqrt();
            assert!(
                (f.d[0] - want).abs() < tol,
                "F'({u}) = {} vs {want}",
                f.d[0]
            );
        }
        let f = ellip_f(Dual2::var0(FRAC_PI_2));
        assert!((f.d[0] - SQRT_2).abs() < 4e-15, "F'(pi/2) = {}", f.d[0]);
        // the complex inverse is analytic: its Jacobian satisfies the Cauchy-Riemann equations
        for &(a, b) in &[
            (0.3, 0.4),
            (0.9, -0.1),
            (-0.6, 0.7),
            (0.0, 0.0),
            (-0.95, 0.01),
        ] {
            let z = cn_inv(Complex::new(Dual2::var0(a), Dual2::var1(b)));
            let (xa, xb, ya, yb) = (z.re.d[0], z.re.d[1], z.im.d[0], z.im.d[1]);
            let n = xa.hypot(xb);
            assert!(
                (xa - yb).abs() < 1e-14 * n && (xb + ya).abs() < 1e-14 * n,
                "{a} {b}: {z:?}"
            );
            // and it is the reciprocal of cn'(z) = -sn dn
            let zv = Complex::<f64>::cst(z.re.v, z.im.v);
            let h = 1e-6;
            let dw = cn_complex(zv + Complex::cst(h, 0.0)) - cn_complex(zv - Complex::cst(h, 0.0));
            let dz_da = Complex::<f64>::cst(2.0 * h, 0.0) / dw;
            assert!((dz_da.re - xa).abs() < 1e-8 && (dz_da.im - ya).abs() < 1e-8);
        }
    }
}
