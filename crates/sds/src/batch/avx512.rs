//! Hand-written AVX-512 kernels, for the mappings whose loops are bound by the square-root unit
//! however wide the registers: `disc/elliptical`, square -> disc
//! `u = x sqrt(1 - y^2/2)`, `v = y sqrt(1 - x^2/2)` (two square roots and four products a
//! point), and disc -> square (four square roots and a division a point); vsqrtpd costs the same
//! per lane at every width, so the AVX2 copy of the generic loop gains little or nothing there.
//! And `disc/conformal` disc -> square: Carlson's R_F with complex arguments, about thirty
//! square roots and twenty divisions a point in one long dependent chain, which the compiler
//! does not vectorise by itself; eight lanes of it, [`C8`], written out here.
//!
//! The square root here is [`sqrt_rounded`]: the 14-bit reciprocal square root of AVX-512
//! (`vrsqrt14pd`), two Newton steps to about 56 bits, then one correction with a fused residual,
//! `s + (x - s^2) y/2` with s = x y, which rounds correctly: the tests below compare it with the
//! IEEE square root to the bit over 2^24 arguments in the map's range [1/2, 1] and beyond, and the
//! kernel with the baseline loop to the bit. Everything else is the baseline's operations
//! (1 - y^2/2 is exact in its product, so the fused form rounds as the separate one does).
//!
//! Chosen at run time where the CPU has AVX-512F and DQ, unless `simd::set_enabled(false)`.

use core::arch::x86_64::*;

/// The lanes of `mask` among the eight points from `i`, through `scalar`.
#[inline(always)]
fn redo_lanes(mask: __mmask8, i: usize, a: &[f64], b: &[f64], oa: &mut [f64], ob: &mut [f64], scalar: &dyn Fn(f64, f64) -> (f64, f64)) {
    if mask != 0 {
        for j in 0..8 {
            if mask & (1 << j) != 0 {
                (oa[i + j], ob[i + j]) = scalar(a[i + j], b[i + j]);
            }
        }
    }
}

/// The points from `full` on (fewer than eight), through `scalar`.
#[inline(always)]
fn redo_tail(full: usize, a: &[f64], b: &[f64], oa: &mut [f64], ob: &mut [f64], scalar: &dyn Fn(f64, f64) -> (f64, f64)) {
    for j in full..a.len().min(b.len()).min(oa.len()).min(ob.len()) {
        (oa[j], ob[j]) = scalar(a[j], b[j]);
    }
}

/// sqrt(x) for x > 0 (finite), correctly rounded in every case tested; see the module comment.
///
/// # Safety
/// The CPU must have AVX-512F and DQ.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
unsafe fn sqrt_rounded(x: __m512d) -> __m512d {
    let half = _mm512_set1_pd(0.5);
    let three_halves = _mm512_set1_pd(1.5);
    let hx = _mm512_mul_pd(half, x);
    let mut y = _mm512_rsqrt14_pd(x);
    for _ in 0..2 {
        y = _mm512_mul_pd(y, _mm512_fnmadd_pd(hx, _mm512_mul_pd(y, y), three_halves));
    }
    let s = _mm512_mul_pd(x, y);
    let r = _mm512_fnmadd_pd(s, s, x);
    _mm512_fmadd_pd(r, _mm512_mul_pd(half, y), s)
}

/// `disc/elliptical` square -> disc over one chunk: eight points a step, NaN outside the closed
/// square; a point that rounding left outside the disc (and the tail) through `scalar`, the
/// baseline's main pass and generic code.
///
/// # Safety
/// The CPU must have AVX-512F and DQ.
#[target_feature(enable = "avx512f,avx512dq")]
pub(super) unsafe fn elliptical_square_to_disc(a: &[f64], b: &[f64], oa: &mut [f64], ob: &mut [f64], scalar: &dyn Fn(f64, f64) -> (f64, f64)) {
    let n = a.len().min(b.len()).min(oa.len()).min(ob.len());
    let full = n / 8 * 8;
    let one = _mm512_set1_pd(1.0);
    let half = _mm512_set1_pd(0.5);
    let nan = _mm512_set1_pd(f64::NAN);
    let mut i = 0;
    while i < full {
        // SAFETY: i + 8 <= n for every slice.
        let x = _mm512_loadu_pd(a.as_ptr().add(i));
        let y = _mm512_loadu_pd(b.as_ptr().add(i));
        let u = _mm512_mul_pd(x, sqrt_rounded(_mm512_fnmadd_pd(_mm512_mul_pd(y, y), half, one)));
        let v = _mm512_mul_pd(y, sqrt_rounded(_mm512_fnmadd_pd(_mm512_mul_pd(x, x), half, one)));
        // inside the closed square: |x| <= 1 and |y| <= 1 (false for NaN)
        let inside = _mm512_cmp_pd_mask::<_CMP_LE_OQ>(_mm512_abs_pd(x), one) & _mm512_cmp_pd_mask::<_CMP_LE_OQ>(_mm512_abs_pd(y), one);
        let u = _mm512_mask_blend_pd(inside, nan, u);
        let v = _mm512_mask_blend_pd(inside, nan, v);
        _mm512_storeu_pd(oa.as_mut_ptr().add(i), u);
        _mm512_storeu_pd(ob.as_mut_ptr().add(i), v);
        // u^2 + v^2 <= 1 as the baseline computes it; the rare point outside goes to `scalar`
        let n2 = _mm512_add_pd(_mm512_mul_pd(u, u), _mm512_mul_pd(v, v));
        let out = inside & !_mm512_cmp_pd_mask::<_CMP_LE_OQ>(n2, one);
        redo_lanes(out, i, a, b, oa, ob, scalar);
        i += 8;
    }
    redo_tail(full, a, b, oa, ob, scalar);
}

/// sqrt(P) + sqrt(M) of the elliptical map's coordinate along `a` (`elliptical::denominator`,
/// the same operations in the same order; the radicand M, 0 next to a corner, gives 0).
///
/// # Safety
/// The CPU must have AVX-512F and DQ.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
unsafe fn elliptical_denominator(a: __m512d, b: __m512d) -> __m512d {
    use crate::disc_square::elliptical::SQRT_2_LO;
    let r2 = _mm512_set1_pd(core::f64::consts::SQRT_2);
    let zero = _mm512_setzero_pd();
    let (aa, ab) = (_mm512_abs_pd(a), _mm512_abs_pd(b));
    let s2a = _mm512_add_pd(r2, aa);
    let p = _mm512_mul_pd(_mm512_sub_pd(s2a, ab), _mm512_add_pd(s2a, ab));
    // sqrt2 - (aa + ab) with the sum's error (Knuth's two-sum) and sqrt 2's low part
    let s = _mm512_add_pd(aa, ab);
    let bb = _mm512_sub_pd(s, aa);
    let e = _mm512_add_pd(_mm512_sub_pd(aa, _mm512_sub_pd(s, bb)), _mm512_sub_pd(ab, bb));
    let m1 = _mm512_add_pd(_mm512_sub_pd(r2, s), _mm512_sub_pd(_mm512_set1_pd(SQRT_2_LO), e));
    let m1 = _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_GT_OQ>(m1, zero), zero, m1);
    let m = _mm512_mul_pd(m1, _mm512_add_pd(_mm512_sub_pd(r2, aa), ab));
    let positive = _mm512_cmp_pd_mask::<_CMP_GT_OQ>(m, zero);
    let root_m = _mm512_mask_blend_pd(positive, zero, sqrt_rounded(m));
    _mm512_add_pd(sqrt_rounded(p), root_m)
}

/// `x` clamped to [-1, 1], NaN kept (`clamp_square`).
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
unsafe fn clamp_unit(x: __m512d) -> __m512d {
    let one = _mm512_set1_pd(1.0);
    let x = _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_GT_OQ>(x, one), x, one);
    _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_LT_OQ>(x, _mm512_set1_pd(-1.0)), x, _mm512_set1_pd(-1.0))
}

/// `disc/elliptical` disc -> square over one chunk, eight points a step: the operations of
/// `special::elliptical_disc_to_square` (its two divisions made one) with [`sqrt_rounded`], NaN
/// outside the closed disc; the rim next to a corner (which the generic code puts exactly on the
/// border) and the tail through `scalar`.
///
/// # Safety
/// The CPU must have AVX-512F and DQ.
#[target_feature(enable = "avx512f,avx512dq")]
pub(super) unsafe fn elliptical_disc_to_square(a: &[f64], b: &[f64], oa: &mut [f64], ob: &mut [f64], scalar: &dyn Fn(f64, f64) -> (f64, f64)) {
    use crate::disc_square::elliptical::NEAR_CORNER_SUM;
    use crate::disc_square::squircle::RIM_ULPS;
    let n = a.len().min(b.len()).min(oa.len()).min(ob.len());
    let full = n / 8 * 8;
    let one = _mm512_set1_pd(1.0);
    let nan = _mm512_set1_pd(f64::NAN);
    let k = _mm512_set1_pd(2.0 * core::f64::consts::SQRT_2);
    let mut i = 0;
    while i < full {
        // SAFETY: i + 8 <= n for every slice.
        let u = _mm512_loadu_pd(a.as_ptr().add(i));
        let v = _mm512_loadu_pd(b.as_ptr().add(i));
        let (dx, dy) = (elliptical_denominator(u, v), elliptical_denominator(v, u));
        let r = _mm512_div_pd(k, _mm512_mul_pd(dx, dy));
        let x = clamp_unit(_mm512_mul_pd(u, _mm512_mul_pd(dy, r)));
        let y = clamp_unit(_mm512_mul_pd(v, _mm512_mul_pd(dx, r)));
        let (uu, vv) = (_mm512_mul_pd(u, u), _mm512_mul_pd(v, v));
        let inside = _mm512_cmp_pd_mask::<_CMP_LE_OQ>(_mm512_add_pd(uu, vv), one);
        _mm512_storeu_pd(oa.as_mut_ptr().add(i), _mm512_mask_blend_pd(inside, nan, x));
        _mm512_storeu_pd(ob.as_mut_ptr().add(i), _mm512_mask_blend_pd(inside, nan, y));
        // the rim next to a corner, as the baseline flags it
        let w = _mm512_abs_pd(_mm512_sub_pd(_mm512_sub_pd(one, uu), vv));
        let rim = _mm512_cmp_pd_mask::<_CMP_LE_OQ>(w, _mm512_set1_pd(2.0 * RIM_ULPS));
        let sum = _mm512_add_pd(_mm512_abs_pd(u), _mm512_abs_pd(v));
        let corner = _mm512_cmp_pd_mask::<_CMP_GE_OQ>(sum, _mm512_set1_pd(NEAR_CORNER_SUM));
        let redo = inside & rim & corner;
        redo_lanes(redo, i, a, b, oa, ob, scalar);
        i += 8;
    }
    redo_tail(full, a, b, oa, ob, scalar);
}

/// A complex number, eight lanes: the operations of `elliptic::Complex` on plain f64, in the same
/// order, so the same bits.
#[derive(Clone, Copy)]
struct C8 {
    re: __m512d,
    im: __m512d,
}

/// The complex arithmetic of `elliptic::Complex`, lane by lane (each function the same
/// operations as the scalar one).
mod c8 {
    use super::*;

    #[inline]
    #[target_feature(enable = "avx512f,avx512dq")]
    pub(super) unsafe fn cst(re: f64, im: f64) -> C8 {
        C8 { re: _mm512_set1_pd(re), im: _mm512_set1_pd(im) }
    }
    /// -z, by the sign bits (as the scalar negation: -0 stays distinct from 0).
    #[inline]
    #[target_feature(enable = "avx512f,avx512dq")]
    pub(super) unsafe fn neg(z: C8) -> C8 {
        let sign = _mm512_set1_pd(-0.0);
        C8 { re: _mm512_xor_pd(z.re, sign), im: _mm512_xor_pd(z.im, sign) }
    }
    #[inline]
    #[target_feature(enable = "avx512f,avx512dq")]
    pub(super) unsafe fn add(a: C8, b: C8) -> C8 {
        C8 { re: _mm512_add_pd(a.re, b.re), im: _mm512_add_pd(a.im, b.im) }
    }
    #[inline]
    #[target_feature(enable = "avx512f,avx512dq")]
    pub(super) unsafe fn sub(a: C8, b: C8) -> C8 {
        C8 { re: _mm512_sub_pd(a.re, b.re), im: _mm512_sub_pd(a.im, b.im) }
    }
    #[inline]
    #[target_feature(enable = "avx512f,avx512dq")]
    pub(super) unsafe fn mul(a: C8, b: C8) -> C8 {
        C8 {
            re: _mm512_sub_pd(_mm512_mul_pd(a.re, b.re), _mm512_mul_pd(a.im, b.im)),
            im: _mm512_add_pd(_mm512_mul_pd(a.re, b.im), _mm512_mul_pd(a.im, b.re)),
        }
    }
    #[inline]
    #[target_feature(enable = "avx512f,avx512dq")]
    pub(super) unsafe fn div(a: C8, b: C8) -> C8 {
        let n = _mm512_add_pd(_mm512_mul_pd(b.re, b.re), _mm512_mul_pd(b.im, b.im));
        C8 {
            re: _mm512_div_pd(_mm512_add_pd(_mm512_mul_pd(a.re, b.re), _mm512_mul_pd(a.im, b.im)), n),
            im: _mm512_div_pd(_mm512_sub_pd(_mm512_mul_pd(a.im, b.re), _mm512_mul_pd(a.re, b.im)), n),
        }
    }
    #[inline]
    #[target_feature(enable = "avx512f,avx512dq")]
    pub(super) unsafe fn scale(a: C8, c: f64) -> C8 {
        let c = _mm512_set1_pd(c);
        C8 { re: _mm512_mul_pd(a.re, c), im: _mm512_mul_pd(a.im, c) }
    }
    /// `elliptic::csqrt_select`: the principal root, and the lanes whose modulus would have
    /// needed hypot (squares outside [1e-290, 1e290]).
    #[inline]
    #[target_feature(enable = "avx512f,avx512dq")]
    pub(super) unsafe fn sqrt(z: C8) -> (C8, __mmask8) {
        let (a, b) = (z.re, z.im);
        let n = _mm512_add_pd(_mm512_mul_pd(a, a), _mm512_mul_pd(b, b));
        let fine = _mm512_cmp_pd_mask::<_CMP_GT_OQ>(n, _mm512_set1_pd(1e-290)) & _mm512_cmp_pd_mask::<_CMP_LT_OQ>(n, _mm512_set1_pd(1e290));
        let zero = _mm512_setzero_pd();
        // sqrt_rounded wants x > 0: the modulus 0 (z = 0) gives 0 by a select
        let r = _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_GT_OQ>(n, zero), zero, sqrt_rounded(n));
        let h = _mm512_mul_pd(_mm512_add_pd(r, _mm512_abs_pd(a)), _mm512_set1_pd(0.5));
        let t = _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_GT_OQ>(h, zero), zero, sqrt_rounded(h));
        let q = _mm512_div_pd(b, _mm512_mul_pd(t, _mm512_set1_pd(2.0)));
        let east = _mm512_cmp_pd_mask::<_CMP_GE_OQ>(a, zero);
        let t_zero = _mm512_cmp_pd_mask::<_CMP_EQ_OQ>(t, zero);
        let sign = _mm512_set1_pd(-0.0);
        let t_signed = _mm512_or_pd(_mm512_andnot_pd(sign, t), _mm512_and_pd(sign, b)); // copysign(t, b)
        let re = _mm512_mask_blend_pd(east, _mm512_abs_pd(q), t);
        let im_east = _mm512_mask_blend_pd(t_zero, q, b);
        let im = _mm512_mask_blend_pd(east, t_signed, im_east);
        (C8 { re, im }, !fine)
    }
}

/// `elliptic::rf_complex_select`, eight lanes: Carlson's R_F by five duplication steps and the
/// fifth-order series, the same operations; the lanes any of whose square roots needed hypot.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
unsafe fn rf_complex(args: [C8; 3], roots: [C8; 3]) -> (C8, __mmask8) {
    use c8::{add, cst, div, mul, scale, sqrt, sub};
    let [x0, y0, z0] = args;
    let a0 = {
        let s = add(add(x0, z0), y0);
        let three = _mm512_set1_pd(3.0);
        C8 { re: _mm512_div_pd(s.re, three), im: _mm512_div_pd(s.im, three) }
    };
    let (mut x, mut y, mut z, mut a) = (x0, y0, z0, a0);
    let [mut sx, mut sy, mut sz] = roots;
    let mut off: __mmask8 = 0;
    for step in 0..5 {
        if step > 0 {
            let (rx, ox) = sqrt(x);
            let (ry, oy) = sqrt(y);
            let (rz, oz) = sqrt(z);
            (sx, sy, sz) = (rx, ry, rz);
            off |= ox | oy | oz;
        }
        let lam = add(add(mul(sx, sy), mul(sy, sz)), mul(sz, sx));
        a = scale(add(a, lam), 0.25);
        x = scale(add(x, lam), 0.25);
        y = scale(add(y, lam), 0.25);
        z = scale(add(z, lam), 0.25);
    }
    let f = 0.25f64.powi(5);
    let xx = div(scale(sub(a0, x0), f), a);
    let zz = div(scale(sub(a0, z0), f), a);
    let yy = c8::neg(add(xx, zz));
    let xz = mul(xx, zz);
    let (e2, e3) = (sub(xz, mul(yy, yy)), mul(xz, yy));
    let s = add(add(cst(1.0, 0.0), mul(e2, sub(sub(scale(e2, 1.0 / 24.0), scale(e3, 3.0 / 44.0)), cst(0.1, 0.0)))), scale(e3, 1.0 / 14.0));
    let (root_a, oa) = sqrt(a);
    (div(s, root_a), off | oa)
}

/// `disc/conformal` disc -> square over one chunk, eight points a step: the operations of
/// `special::conformal_disc_to_square` (so of the generic code), NaN outside the closed disc;
/// the corners, the rim and the lanes whose square roots needed hypot, and the tail, through
/// `scalar`.
///
/// # Safety
/// The CPU must have AVX-512F and DQ.
#[target_feature(enable = "avx512f,avx512dq")]
pub(super) unsafe fn conformal_disc_to_square(a: &[f64], b: &[f64], oa: &mut [f64], ob: &mut [f64], scalar: &dyn Fn(f64, f64) -> (f64, f64)) {
    use crate::disc_square::squircle::RIM_ULPS;
    let n = a.len().min(b.len()).min(oa.len()).min(ob.len());
    let full = n / 8 * 8;
    let one = _mm512_set1_pd(1.0);
    let two = _mm512_set1_pd(2.0);
    let zero = _mm512_setzero_pd();
    let sign = _mm512_set1_pd(-0.0);
    let nan = _mm512_set1_pd(f64::NAN);
    let k = _mm512_set1_pd(crate::disc_square::conformal::TWO_OVER_K);
    let mut i = 0;
    while i < full {
        // SAFETY: i + 8 <= n for every slice.
        let u = _mm512_loadu_pd(a.as_ptr().add(i));
        let v = _mm512_loadu_pd(b.as_ptr().add(i));
        let (pa, pb) = (_mm512_abs_pd(u), _mm512_abs_pd(v));
        // c = 1 - 2ab with ab's exact rounding error (the fused product's, which is Dekker's)
        let p = _mm512_mul_pd(pa, pb);
        let e = _mm512_fmsub_pd(pa, pb, p);
        let c = _mm512_sub_pd(_mm512_sub_pd(one, _mm512_mul_pd(p, two)), _mm512_mul_pd(two, e));
        let c = _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_LT_OQ>(c, zero), c, zero);
        let d = _mm512_mul_pd(_mm512_sub_pd(pa, pb), _mm512_add_pd(pa, pb));
        let one_c = c8::cst(1.0, 0.0);
        let x1 = C8 { re: _mm512_sub_pd(two, c), im: _mm512_xor_pd(d, sign) };
        let z1 = C8 { re: c, im: d };
        let (rx1, o1) = c8::sqrt(x1);
        let (rz1, o2) = c8::sqrt(z1);
        let (r, o3) = rf_complex([x1, one_c, z1], [rx1, one_c, rz1]);
        let x = _mm512_mul_pd(_mm512_sub_pd(_mm512_mul_pd(pa, r.re), _mm512_mul_pd(pb, r.im)), k);
        let y = _mm512_mul_pd(_mm512_add_pd(_mm512_mul_pd(pa, r.im), _mm512_mul_pd(pb, r.re)), k);
        // the signs of (u, v) back: -x where u is negative (its sign bit), as the generic code
        let x = _mm512_xor_pd(x, _mm512_and_pd(sign, u));
        let y = _mm512_xor_pd(y, _mm512_and_pd(sign, v));
        let (aa, bb) = (_mm512_mul_pd(pa, pa), _mm512_mul_pd(pb, pb));
        let inside = _mm512_cmp_pd_mask::<_CMP_LE_OQ>(_mm512_add_pd(aa, bb), one);
        _mm512_storeu_pd(oa.as_mut_ptr().add(i), _mm512_mask_blend_pd(inside, nan, clamp_unit(x)));
        _mm512_storeu_pd(ob.as_mut_ptr().add(i), _mm512_mask_blend_pd(inside, nan, clamp_unit(y)));
        let corner = _mm512_cmp_pd_mask::<_CMP_EQ_OQ>(c, zero) & _mm512_cmp_pd_mask::<_CMP_EQ_OQ>(d, zero);
        let w = _mm512_abs_pd(_mm512_sub_pd(_mm512_sub_pd(one, aa), bb));
        let rim = _mm512_cmp_pd_mask::<_CMP_LE_OQ>(w, _mm512_set1_pd(2.0 * RIM_ULPS));
        let redo = inside & (corner | rim | o1 | o2 | o3);
        redo_lanes(redo, i, a, b, oa, ob, scalar);
        i += 8;
    }
    redo_tail(full, a, b, oa, ob, scalar);
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::batch::simd::{self, BASELINE};
    use crate::batch::special;
    use crate::disc_square::Method;
    use crate::spec::parse;

    /// What an AVX-512 test does on a CPU with (`cpu`) or without AVX-512F and DQ, with
    /// `SDS_NO_AVX512=1` (`forced_off`) and `SDS_REQUIRE_AVX512=1` (`require`) or not: run
    /// (`Ok(None)`), skip for the reason given (`Ok(Some(why))`), or fail with the message (`Err`).
    pub(in crate::batch) fn decide(test: &str, cpu: bool, forced_off: bool, require: bool) -> Result<Option<&'static str>, String> {
        if cpu && !forced_off {
            return Ok(None);
        }
        let why = if forced_off { "SDS_NO_AVX512=1 turns the AVX-512 kernels off" } else { "no AVX-512F/DQ on this CPU" };
        if require {
            return Err(format!("{test}: SDS_REQUIRE_AVX512=1, but {why}: the AVX-512 kernels cannot be tested here"));
        }
        Ok(Some(why))
    }

    /// Whether an AVX-512 test can run here ([`decide`] on this CPU and environment). Where the
    /// build machine lacks AVX-512 (or `SDS_NO_AVX512=1` at build time) the tests are `ignore`d
    /// (see build.rs) and cargo reports them so; this catches a binary run on another CPU than it
    /// was built on, or `SDS_NO_AVX512=1` set only at run time: it prints "skipped" and the
    /// reason, and panics (a failure) with `SDS_REQUIRE_AVX512=1`.
    pub(in crate::batch) fn can_run(test: &str) -> bool {
        let cpu = std::arch::is_x86_feature_detected!("avx512f") && std::arch::is_x86_feature_detected!("avx512dq");
        let require = std::env::var("SDS_REQUIRE_AVX512").is_ok_and(|v| v == "1");
        match decide(test, cpu, simd::avx512_forced_off(), require) {
            Ok(None) => true,
            Ok(Some(why)) => {
                eprintln!("{test}: skipped: {why} (SDS_REQUIRE_AVX512=1 makes this a failure)");
                false
            }
            Err(message) => panic!("{message}"),
        }
    }

    /// The skip logic on every CPU: runs only with AVX-512 and no `SDS_NO_AVX512=1`; otherwise
    /// a skip with the reason, or, with `SDS_REQUIRE_AVX512=1`, a failure that names the test and
    /// the reason. (Not ignored without AVX-512: this is the part that runs there.)
    #[test]
    fn the_skip_decision() {
        assert_eq!(decide("t", true, false, false), Ok(None));
        assert_eq!(decide("t", true, false, true), Ok(None));
        assert_eq!(decide("t", false, false, false), Ok(Some("no AVX-512F/DQ on this CPU")));
        assert_eq!(decide("t", true, true, false), Ok(Some("SDS_NO_AVX512=1 turns the AVX-512 kernels off")));
        assert_eq!(decide("t", false, true, false), Ok(Some("SDS_NO_AVX512=1 turns the AVX-512 kernels off")));
        for (cpu, off) in [(false, false), (true, true), (false, true)] {
            let e = decide("kernel_test", cpu, off, true).unwrap_err();
            assert!(e.starts_with("kernel_test: SDS_REQUIRE_AVX512=1, but ") && e.ends_with("cannot be tested here"), "{e}");
        }
        // The dispatch agrees: with SDS_NO_AVX512=1 no AVX-512 kernel is chosen.
        if simd::avx512_forced_off() {
            assert!(!simd::avx512());
        }
    }

    /// Points per call in these tests: below the parallel threshold, and not a multiple of 8 (a
    /// tail every call).
    const PART: usize = 10_007;

    /// `f` over `pts` in calls below the parallel threshold on this thread (chunks of [`PART`]
    /// points; the bits of x then y of each): with `baseline`, the baseline loops (no AVX2, no
    /// AVX-512), else what the dispatch picks on this CPU.
    pub(in crate::batch) fn on_this_thread(pts: &[(f64, f64)], baseline: bool, f: impl Fn(&[f64], &[f64], &mut [f64], &mut [f64])) -> Vec<u64> {
        BASELINE.with(|b| b.set(baseline));
        let mut out = Vec::with_capacity(2 * pts.len());
        for c in pts.chunks(PART) {
            let (a, b): (Vec<f64>, Vec<f64>) = c.iter().copied().unzip();
            let (mut x, mut y) = (vec![0.0; c.len()], vec![0.0; c.len()]);
            f(&a, &b, &mut x, &mut y);
            out.extend(x.iter().chain(&y).map(|t| t.to_bits()));
        }
        BASELINE.with(|b| b.set(false));
        out
    }

    #[test]
    #[cfg_attr(sds_no_avx512, ignore = "no AVX-512F/DQ on this CPU, or SDS_NO_AVX512=1 (SDS_REQUIRE_AVX512=1 makes this a failure)")]
    fn sqrt_rounds_correctly() {
        if !can_run("sqrt_rounds_correctly") {
            return;
        }
        let mut s = 7u64;
        let mut unit = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let n = 1 << 24;
        let mut x: Vec<f64> = (0..n).map(|i| if i % 2 == 0 { 0.5 + 0.5 * unit() } else { 1e-3 + 4.0 * unit() }).collect();
        x.extend([0.5, 1.0, 0.25, 4.0, 0.5000000000000001, 0.9999999999999999, 2.0, 1e-300, 1e300, 0.75, 0.5 + f64::EPSILON / 4.0, 1.0 - f64::EPSILON / 2.0]);
        while x.len() % 8 != 0 {
            x.push(0.6);
        }
        let mut o = vec![0.0; x.len()];
        for (c, r) in x.chunks(8).zip(o.chunks_mut(8)) {
            // SAFETY: AVX-512F and DQ checked above; c and r hold 8 values.
            unsafe { _mm512_storeu_pd(r.as_mut_ptr(), sqrt_rounded(_mm512_loadu_pd(c.as_ptr()))) };
        }
        let bad: Vec<_> = x.iter().zip(&o).filter(|(a, b)| a.sqrt().to_bits() != b.to_bits()).take(5).collect();
        assert!(bad.is_empty(), "{bad:?}");
    }

    /// Each kernel, called directly, gives the bits of the baseline loop (the mapping on slices
    /// with no AVX2 and no AVX-512) on the awkward point sets of special.rs, and computes the
    /// points itself: of uniform points in the domain, under 1 % go to its scalar fallback.
    #[test]
    #[cfg_attr(sds_no_avx512, ignore = "no AVX-512F/DQ on this CPU, or SDS_NO_AVX512=1 (SDS_REQUIRE_AVX512=1 makes this a failure)")]
    fn kernels_give_the_baseline_bits() {
        if !can_run("kernels_give_the_baseline_bits") {
            return;
        }
        type Main = fn(f64, f64) -> (f64, f64, bool);
        let mut g = special::tests::Lcg(11);
        let mut uniform = |disc: bool| -> Vec<(f64, f64)> {
            let pts = (0..100_000).map(|_| (2.0 * g.unit() - 1.0, 2.0 * g.unit() - 1.0));
            pts.filter(|&(a, b)| !disc || a * a + b * b <= 1.0).collect()
        };
        let (disc_uniform, square_uniform) = (uniform(true), uniform(false));
        let disc = special::disc_kernel_tests::disc_points_all(200_000);
        let square = special::disc_kernel_tests::square_points(200_000);
        let cases: [(&str, bool, super::super::Avx512Kernel, Main, &[(f64, f64)], &[(f64, f64)]); 3] = [
            ("disc/elliptical", true, elliptical_disc_to_square, special::elliptical_disc_to_square, &disc, &disc_uniform),
            ("disc/conformal", true, conformal_disc_to_square, special::conformal_disc_to_square, &disc, &disc_uniform),
            ("disc/elliptical", false, elliptical_square_to_disc, special::elliptical_square_to_disc, &square, &square_uniform),
        ];
        for (spec, forward, kernel, main, awkward, uniform) in cases {
            let m = parse(spec).unwrap();
            let method = if spec.ends_with("conformal") { Method::Conformal } else { Method::Elliptical };
            let redone = core::cell::Cell::new(0usize);
            let scalar = |p: f64, q: f64| {
                redone.set(redone.get() + 1);
                match main(p, q) {
                    (x, y, false) => (x, y),
                    _ if forward => super::super::disc_forward(method, p, q),
                    _ => super::super::disc_inverse(method, p, q),
                }
            };
            for (pts, what) in [(awkward, "awkward"), (uniform, "uniform")] {
                let base = on_this_thread(pts, true, |a, b, x, y| {
                    if forward { m.forward_f64(a, b, x, y, false) } else { m.inverse_f64(a, b, x, y, false) }.unwrap()
                });
                redone.set(0);
                let mut got = Vec::with_capacity(2 * pts.len());
                for c in pts.chunks(PART) {
                    let (a, b): (Vec<f64>, Vec<f64>) = c.iter().copied().unzip();
                    let (mut x, mut y) = (vec![0.0; c.len()], vec![0.0; c.len()]);
                    // SAFETY: AVX-512F and DQ checked by can_run.
                    unsafe { kernel(&a, &b, &mut x, &mut y, &scalar) };
                    got.extend(x.iter().chain(&y).map(|t| t.to_bits()));
                }
                let first = got.iter().zip(&base).position(|(g, b)| g != b);
                assert!(first.is_none(), "{spec} forward={forward} {what}: the AVX-512 kernel differs from the baseline at output {first:?}");
                let share = redone.get() as f64 / pts.len() as f64;
                eprintln!("{spec} forward={forward}: {} {what} points, {:.3} % through the scalar fallback", pts.len(), 100.0 * share);
                assert!(what == "awkward" || share < 0.01, "{spec} forward={forward}: {:.2} % of uniform points through the scalar fallback", 100.0 * share);
            }
        }
    }
}
