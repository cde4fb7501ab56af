//! Slice kernels: the spec is dispatched once per call, then one tight loop per chunk, in
//! parallel (rayon) above [`PARALLEL_THRESHOLD`] points so that small calls stay cheap.
//!
//! Units and types at the edge of the library:
//! - sphere points in radians or degrees (`degrees = true`); degrees are reduced exactly
//!   (`lon % 360`) before conversion, and the poles are exactly +-90 on output;
//! - `f32` in, `f32` out: computed in `f64` and rounded once, so f32 results are correctly rounded
//!   to about 1 ulp of the f64 result. The f32 domain is that of f32 values: |lat| <= pi/2 as f32;
//!   a disc output that rounding to f32 pushes out of the disc is stepped back in;
//! - unit vectors (x, y, z) for sphere points: z to the north pole, x to lon 0, y to lon 90 E.
//!   Any non-zero finite vector is accepted and normalised; the zero vector is out of the domain.
//!
//! Elementary functions: the kernels run the mappings' generic code on [`Fast`], whose sin, cos,
//! atan2, hypot... are inlined polynomials within 1 to 3 ulp of the libm ([`crate::fastmath`];
//! their branch-free forms, for the kernels only, are in [`branch_free`]); the scalar API
//! (`Mapping::forward::<f64>`) keeps the libm. The two agree to a few ulp, far inside every
//! documented tolerance.
//!
//! Specialised kernels (`run2_two_pass`): where a mapping has a branch-free form of its main
//! path, the loop computes every point with selects instead of branches (so it vectorises) and
//! flags the rare points that need more (next to a square corner, on the rim, a pole, huge or
//! non-finite input, a rounding that left the domain); a second pass runs the generic code on
//! those. They are `disc/METHOD` both ways for shirley, squircle, elliptical and the conformal
//! (special.rs), the plain sphere and hemisphere maps with the north pole at the centre
//! (sphere.rs), and the quincuncial and `hemisphere/P/M` layouts composed of the two
//! (quincuncial.rs, hemisphere_square.rs); a centre on a pole other than the default's
//! (`lat0=90` with a `lon0`, or `lat0=-90`) is a longitude shift (and mirror) of the point into
//! the north-centred map's kernels (`polar_forward`); f32 sphere maps run through the f64 kernels a chunk
//! at a time, unit vectors through a branch-free direction pass into them. The f64 (lon, lat)
//! slices of the north-centred spherical `cube/METHOD` maps run one generic two-pass loop per
//! catalogue row, the face chosen by blends and the method's own code on branch-free elementary
//! functions (cube.rs; the same bits as the per-point code). Each file's tests hold
//! its kernels to the generic code: the sphere maps to the bit, the methods within a few ulp
//! (they regroup divisions). The loops are compiled twice, for baseline x86-64 and for AVX2 +
//! FMA, chosen at run time ([`simd`]); the two give the same bits. `disc/elliptical` and the
//! conformal forward have hand-written AVX-512 kernels (avx512.rs), the same bits again.
//!
//! Threads: rayon's global pool, so `RAYON_NUM_THREADS` sets the number. One pool per process,
//! shared by all its callers: per dask worker process set it to the cores that worker should use
//! (its thread count), not 1 when it runs several tasks at once (see docs/BENCHMARKS.md).

pub mod branch_free;
#[cfg(target_arch = "x86_64")]
mod avx512;
mod cube;
mod special;

use core::f64::consts::FRAC_PI_2;

use rayon::prelude::*;

use crate::domain::{in_disc, in_square};
use crate::ellipsoid::Auxiliary;
use crate::real::Fast;
use crate::disc_square::Method;
use crate::layout::aspect::Aspect;
use crate::mapping::{Domain, Layout, Mapping, RIM_BAND_F32};

/// Calls with fewer points run on the calling thread.
pub const PARALLEL_THRESHOLD: usize = 1 << 15;
const CHUNK: usize = 1 << 13;

/// Slices of different lengths.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LengthMismatch;

impl core::fmt::Display for LengthMismatch {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("input and output slices must all have the same length")
    }
}
impl std::error::Error for LengthMismatch {}

/// A sphere point from the caller's units to radians; NaN when out of range.
#[inline(always)]
pub(crate) fn sphere_in(lon: f64, lat: f64, degrees: bool) -> (f64, f64) {
    sphere_in_with(lon, lat, degrees, crate::domain::LAT_DEG_SLACK)
}

/// [`sphere_in`] with the 4-ulp slack beyond 90 degrees given (crate::domain: f64 or f32 ulps).
#[inline(always)]
fn sphere_in_with(lon: f64, lat: f64, degrees: bool, deg_slack: f64) -> (f64, f64) {
    if degrees {
        if !(lat.abs() <= deg_slack) || !lon.is_finite() {
            return (f64::NAN, f64::NAN);
        }
        ((lon % 360.0).to_radians(), lat.to_radians().clamp(-FRAC_PI_2, FRAC_PI_2))
    } else {
        (lon, lat)
    }
}

/// A sphere point from radians to the caller's units, poles exact.
#[inline(always)]
fn sphere_out(lon: f64, lat: f64, degrees: bool) -> (f64, f64) {
    if !degrees {
        return (lon, lat);
    }
    let lat_d = if lat.abs() == FRAC_PI_2 { 90f64.copysign(lat) } else { lat.to_degrees().clamp(-90.0, 90.0) };
    let lon_d = lon.to_degrees();
    let lon_d = if lon_d <= -180.0 { lon_d + 360.0 } else if lon_d > 180.0 { lon_d - 360.0 } else { lon_d };
    (lon_d, lat_d)
}

/// The f32 rounding of a disc point, stepped back into the disc if rounding left it.
#[inline(always)]
fn disc_f32(u: f64, v: f64) -> (f32, f32) {
    let (mut a, mut b) = (u as f32, v as f32);
    while !in_disc(a as f64, b as f64) && (a.is_finite() && b.is_finite()) {
        if a.abs() >= b.abs() {
            a = f32::from_bits(a.to_bits() - 1);
        } else {
            b = f32::from_bits(b.to_bits() - 1);
        }
    }
    (a, b)
}

/// Run `f` over paired inputs into paired outputs.
#[inline]
fn run2<I, O, F>(a: &[I], b: &[I], oa: &mut [O], ob: &mut [O], f: F) -> Result<(), LengthMismatch>
where
    I: Copy + Sync,
    O: Send,
    F: Fn(I, I) -> (O, O) + Sync,
{
    run2_chunks(a, b, oa, ob, |a, b, oa, ob| {
        for (((&p, &q), x), y) in a.iter().zip(b).zip(oa.iter_mut()).zip(ob.iter_mut()) {
            (*x, *y) = f(p, q);
        }
    })
}

/// Run `body` over matching chunks of the paired inputs and outputs, in parallel for large
/// slices. Chunks zipped rather than indexed: no bounds checks in the loops.
#[inline]
fn run2_chunks<I, O, F>(a: &[I], b: &[I], oa: &mut [O], ob: &mut [O], f: F) -> Result<(), LengthMismatch>
where
    I: Copy + Sync,
    O: Send,
    F: Fn(&[I], &[I], &mut [O], &mut [O]) + Sync,
{
    let n = a.len();
    if b.len() != n || oa.len() != n || ob.len() != n {
        return Err(LengthMismatch);
    }
    let body = |(((a, b), oa), ob): (((&[I], &[I]), &mut [O]), &mut [O])| f(a, b, oa, ob);
    if n < PARALLEL_THRESHOLD {
        a.chunks(CHUNK).zip(b.chunks(CHUNK)).zip(oa.chunks_mut(CHUNK)).zip(ob.chunks_mut(CHUNK)).for_each(body);
    } else {
        a.par_chunks(CHUNK).zip(b.par_chunks(CHUNK)).zip(oa.par_chunks_mut(CHUNK)).zip(ob.par_chunks_mut(CHUNK)).for_each(body);
    }
    Ok(())
}

/// Run `f` over paired inputs into `W` outputs per point (`out` row-major, `W * a.len()` long),
/// for per-point work about `cost` times a mapping's: chunks of [`CHUNK`] / `cost` points, in
/// parallel from [`PARALLEL_THRESHOLD`] / `cost` points (the Tissot field: `cost` 8).
pub(crate) fn run_rows<const W: usize, F>(a: &[f64], b: &[f64], out: &mut [f64], cost: usize, f: F) -> Result<(), LengthMismatch>
where
    F: Fn(f64, f64) -> [f64; W] + Sync,
{
    let n = a.len();
    if b.len() != n || out.len() != W * n {
        return Err(LengthMismatch);
    }
    let chunk = (CHUNK / cost.max(1)).max(1);
    let body = |((a, b), out): ((&[f64], &[f64]), &mut [f64])| {
        for ((&p, &q), row) in a.iter().zip(b).zip(out.chunks_exact_mut(W)) {
            row.copy_from_slice(&f(p, q));
        }
    };
    if n < PARALLEL_THRESHOLD / cost.max(1) {
        a.chunks(chunk).zip(b.chunks(chunk)).zip(out.chunks_mut(W * chunk)).for_each(body);
    } else {
        a.par_chunks(chunk).zip(b.par_chunks(chunk)).zip(out.par_chunks_mut(W * chunk)).for_each(body);
    }
    Ok(())
}

/// Run a branch-free kernel over paired inputs into paired outputs, in two passes per chunk:
/// `fast` for every point (straight-line code, which the compiler vectorises), returning with its
/// value whether the point needs `exact` (the generic code, for the rare points the fast formula
/// leaves to it: next to a corner, a rounding that left the domain...); then `exact` for the
/// flagged points only. Each chunk runs the AVX2 + FMA copy of the loops where the CPU has them
/// ([`simd`]); the results are the same to the bit either way.
pub(super) fn run2_two_pass<I, O, F, E>(a: &[I], b: &[I], oa: &mut [O], ob: &mut [O], fast: F, exact: E) -> Result<(), LengthMismatch>
where
    I: Copy + Sync,
    O: Send,
    F: Fn(I, I) -> (O, O, bool) + Sync,
    E: Fn(I, I) -> (O, O) + Sync,
{
    run2_chunks(a, b, oa, ob, |a, b, oa, ob| {
        #[cfg(target_arch = "x86_64")]
        if simd::avx2() {
            // SAFETY: the CPU has AVX2 and FMA, checked at run time.
            return unsafe { simd::two_pass_avx2(a, b, oa, ob, &fast, &exact) };
        }
        two_pass(a, b, oa, ob, &fast, &exact)
    })
}

/// [`run2_two_pass`] with the fast pass in two steps ([`two_step`]).
pub(super) fn run2_two_step<I, O, F1, F2, E>(a: &[I], b: &[I], oa: &mut [O], ob: &mut [O], first: F1, second: F2, exact: E) -> Result<(), LengthMismatch>
where
    I: Copy + Sync,
    O: Send,
    F1: Fn(I, I) -> (f64, f64, f64) + Sync,
    F2: Fn(I, I, f64, f64, f64) -> (O, O, bool) + Sync,
    E: Fn(I, I) -> (O, O) + Sync,
{
    run2_chunks(a, b, oa, ob, |a, b, oa, ob| {
        #[cfg(target_arch = "x86_64")]
        if simd::avx2() {
            // SAFETY: the CPU has AVX2 and FMA, checked at run time.
            return unsafe { simd::two_step_avx2(a, b, oa, ob, &first, &second, &exact) };
        }
        two_step(a, b, oa, ob, &first, &second, &exact)
    })
}

/// Run a branch-free kernel that needs no second pass over paired inputs into paired outputs,
/// on the AVX2 + FMA copy of its loop where the CPU has it ([`simd`]).
pub(super) fn run2_simd<I, O, F>(a: &[I], b: &[I], oa: &mut [O], ob: &mut [O], f: F) -> Result<(), LengthMismatch>
where
    I: Copy + Sync,
    O: Send,
    F: Fn(I, I) -> (O, O) + Sync,
{
    run2_chunks(a, b, oa, ob, |a, b, oa, ob| {
        #[cfg(target_arch = "x86_64")]
        if simd::avx2() {
            // SAFETY: the CPU has AVX2 and FMA, checked at run time.
            return unsafe { simd::one_pass_avx2(a, b, oa, ob, &f) };
        }
        one_pass(a, b, oa, ob, &f)
    })
}

/// The loop of [`run2_simd`] over one chunk.
#[inline(always)]
fn one_pass<I: Copy, O, F: Fn(I, I) -> (O, O)>(a: &[I], b: &[I], oa: &mut [O], ob: &mut [O], f: &F) {
    for (((&p, &q), x), y) in a.iter().zip(b).zip(oa.iter_mut()).zip(ob.iter_mut()) {
        (*x, *y) = f(p, q);
    }
}

/// An AVX-512 kernel of avx512.rs over one chunk, its rare points through the given function.
#[cfg(target_arch = "x86_64")]
type Avx512Kernel = unsafe fn(&[f64], &[f64], &mut [f64], &mut [f64], &dyn Fn(f64, f64) -> (f64, f64));

/// `kernel` over every chunk where the CPU has AVX-512 (F and DQ): the kernel's rare points
/// through `main`, the baseline's main pass, or where that flags them too, the generic `exact`;
/// `None` without AVX-512 (or with the SIMD copies turned off).
#[cfg(target_arch = "x86_64")]
fn run2_avx512<M, E>(a: &[f64], b: &[f64], oa: &mut [f64], ob: &mut [f64], kernel: Avx512Kernel, main: M, exact: E) -> Option<Result<(), LengthMismatch>>
where
    M: Fn(f64, f64) -> (f64, f64, bool) + Sync,
    E: Fn(f64, f64) -> (f64, f64) + Sync,
{
    if !simd::avx512() {
        return None;
    }
    let scalar = |p: f64, q: f64| match main(p, q) {
        (x, y, false) => (x, y),
        _ => exact(p, q),
    };
    // SAFETY: the CPU has AVX-512F and DQ, checked by simd::avx512.
    Some(run2_chunks(a, b, oa, ob, |a, b, oa, ob| unsafe { kernel(a, b, oa, ob, &scalar) }))
}

/// The two passes of [`run2_two_pass`] over one chunk (at most [`CHUNK`] points).
#[inline(always)]
fn two_pass<I, O, F, E>(a: &[I], b: &[I], oa: &mut [O], ob: &mut [O], fast: &F, exact: &E)
where
    I: Copy,
    F: Fn(I, I) -> (O, O, bool),
    E: Fn(I, I) -> (O, O),
{
    let mut flags = [0u8; CHUNK];
    let flags = &mut flags[..a.len()];
    for ((((&p, &q), x), y), f) in a.iter().zip(b).zip(oa.iter_mut()).zip(ob.iter_mut()).zip(flags.iter_mut()) {
        let (px, py, flag) = fast(p, q);
        (*x, *y, *f) = (px, py, flag as u8);
    }
    redo_flagged(flags, a, b, oa, ob, exact);
}

/// The points of one block of [`two_step`]: its intermediate arrays stay in the first-level cache.
const STEP_BLOCK: usize = 256;

/// [`two_pass`] with the fast pass in two steps, each its own loop over blocks of
/// [`STEP_BLOCK`] points: `first` for every point of the block (three values), then `second` on
/// the point and those. One loop of both can hold more operations than the CPU's reorder window,
/// so its long dependency chains (divisions, square roots, polynomials) run one point after
/// another; two shorter loops overlap several points' chains. The same operations, so the same
/// bits as one loop of `second(p, q, first(p, q))`.
#[inline(always)]
fn two_step<I, O, F1, F2, E>(a: &[I], b: &[I], oa: &mut [O], ob: &mut [O], first: &F1, second: &F2, exact: &E)
where
    I: Copy,
    F1: Fn(I, I) -> (f64, f64, f64),
    F2: Fn(I, I, f64, f64, f64) -> (O, O, bool),
    E: Fn(I, I) -> (O, O),
{
    let n = a.len().min(b.len()).min(oa.len()).min(ob.len());
    let mut flags = [0u8; CHUNK];
    let flags = &mut flags[..n];
    let (mut m0, mut m1, mut m2) = ([0.0; STEP_BLOCK], [0.0; STEP_BLOCK], [0.0; STEP_BLOCK]);
    for start in (0..n).step_by(STEP_BLOCK) {
        let k = STEP_BLOCK.min(n - start);
        let (a, b) = (&a[start..start + k], &b[start..start + k]);
        let (m0, m1, m2) = (&mut m0[..k], &mut m1[..k], &mut m2[..k]);
        for i in 0..k {
            (m0[i], m1[i], m2[i]) = first(a[i], b[i]);
        }
        let (oa, ob, flags) = (&mut oa[start..start + k], &mut ob[start..start + k], &mut flags[start..start + k]);
        for i in 0..k {
            let (x, y, f) = second(a[i], b[i], m0[i], m1[i], m2[i]);
            (oa[i], ob[i], flags[i]) = (x, y, f as u8);
        }
    }
    redo_flagged(flags, a, b, oa, ob, exact);
}

/// The second pass of [`two_pass`] and [`two_step`]: `exact` for the flagged points.
#[inline(always)]
fn redo_flagged<I: Copy, O, E: Fn(I, I) -> (O, O)>(flags: &[u8], a: &[I], b: &[I], oa: &mut [O], ob: &mut [O], exact: &E) {
    // Eight flags at a time: a whole word of zeros is the common case.
    for (k, w) in flags.chunks(8).enumerate() {
        let any = match <[u8; 8]>::try_from(w) {
            Ok(word) => u64::from_ne_bytes(word) != 0,
            Err(_) => w.iter().any(|&f| f != 0),
        };
        if any {
            for (j, &f) in w.iter().enumerate() {
                if f != 0 {
                    let i = 8 * k + j;
                    (oa[i], ob[i]) = exact(a[i], b[i]);
                }
            }
        }
    }
}

/// Run-time dispatch of the kernels' loops to a copy compiled for AVX2 + FMA (x86-64). The copy
/// does the same IEEE operations in wider registers (Rust never fuses `a * b + c` unasked, and
/// `mul_add` is fused either way), so its results are the same to the bit; only the speed
/// differs (1.6x to 2x on one thread for the vectorised kernels here, docs/BENCHMARKS.md).
pub mod simd {
    use core::sync::atomic::{AtomicBool, Ordering};

    static OFF: AtomicBool = AtomicBool::new(false);

    /// Turn the SIMD copies (AVX2, and the AVX-512 kernels) off (`false`) or back on: for tests
    /// and benchmarks that compare them with the baseline loops. Process-wide.
    pub fn set_enabled(on: bool) {
        OFF.store(!on, Ordering::Relaxed);
    }

    #[cfg(test)]
    thread_local! {
        /// This thread runs the baseline loops even where the CPU has AVX2: for the tests that
        /// compare the two copies on one thread (calls below the parallel threshold run on the
        /// caller's thread), without the process-wide switch that other tests share.
        pub(crate) static BASELINE: core::cell::Cell<bool> = const { core::cell::Cell::new(false) };
    }

    #[cfg(test)]
    fn baseline_here() -> bool {
        BASELINE.with(|b| b.get())
    }

    #[cfg(not(test))]
    #[inline(always)]
    fn baseline_here() -> bool {
        false
    }

    /// Do the kernels run their AVX2 + FMA copies (the CPU has both, and they are not turned off)?
    pub fn avx2() -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            !OFF.load(Ordering::Relaxed)
                && !baseline_here()
                && std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            false
        }
    }

    /// Does the CPU have AVX-512F and DQ (and the copies are not turned off, nor the AVX-512
    /// kernels by [`avx512_forced_off`])? For the hand-written AVX-512 kernels (batch/avx512.rs;
    /// DQ for the bitwise operations on doubles).
    pub fn avx512() -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            !OFF.load(Ordering::Relaxed)
                && !baseline_here()
                && !avx512_forced_off()
                && std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx512dq")
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            false
        }
    }

    /// `SDS_NO_AVX512=1` in the environment (read once): the AVX-512 kernels stay off although the
    /// CPU has them, and the kernels run the AVX2 or baseline loops they run on a CPU without
    /// AVX-512 (the same bits): to try that path, and its tests' skips, on a machine with AVX-512.
    pub fn avx512_forced_off() -> bool {
        static FORCED_OFF: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
        *FORCED_OFF.get_or_init(|| std::env::var("SDS_NO_AVX512").is_ok_and(|v| v == "1"))
    }

    /// [`super::directions`] compiled for AVX2 + FMA.
    ///
    /// # Safety
    /// The CPU must have AVX2 and FMA ([`avx2`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn directions_avx2(x: &[f64], y: &[f64], z: &[f64], lon: &mut [f64], lat: &mut [f64], odd: &mut [bool]) {
        super::directions(x, y, z, lon, lat, odd)
    }

    /// [`super::one_pass`] compiled for AVX2 + FMA.
    ///
    /// # Safety
    /// The CPU must have AVX2 and FMA ([`avx2`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn one_pass_avx2<I: Copy, O, F: Fn(I, I) -> (O, O)>(a: &[I], b: &[I], oa: &mut [O], ob: &mut [O], f: &F) {
        super::one_pass(a, b, oa, ob, f)
    }

    /// [`super::two_pass`] compiled for AVX2 + FMA.
    ///
    /// # Safety
    /// The CPU must have AVX2 and FMA ([`avx2`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn two_pass_avx2<I, O, F, E>(a: &[I], b: &[I], oa: &mut [O], ob: &mut [O], fast: &F, exact: &E)
    where
        I: Copy,
        F: Fn(I, I) -> (O, O, bool),
        E: Fn(I, I) -> (O, O),
    {
        super::two_pass(a, b, oa, ob, fast, exact)
    }

    /// [`super::two_step`] compiled for AVX2 + FMA.
    ///
    /// # Safety
    /// The CPU must have AVX2 and FMA ([`avx2`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn two_step_avx2<I, O, F1, F2, E>(a: &[I], b: &[I], oa: &mut [O], ob: &mut [O], first: &F1, second: &F2, exact: &E)
    where
        I: Copy,
        F1: Fn(I, I) -> (f64, f64, f64),
        F2: Fn(I, I, f64, f64, f64) -> (O, O, bool),
        E: Fn(I, I) -> (O, O),
    {
        super::two_step(a, b, oa, ob, first, second, exact)
    }
}

/// An f32 kernel through an f64 one, a chunk at a time: the points widened by `widen` into f64
/// buffers, `kernel` on them (one chunk: below the parallel threshold, so on this thread), the
/// results rounded by `narrow`. The chunks run in parallel above the threshold as every kernel.
fn via_f64<W, K, N>(a: &[f32], b: &[f32], oa: &mut [f32], ob: &mut [f32], widen: W, kernel: K, narrow: N) -> Result<(), LengthMismatch>
where
    W: Fn(f32, f32) -> (f64, f64) + Sync,
    K: Fn(&[f64], &[f64], &mut [f64], &mut [f64]) + Sync,
    N: Fn(f64, f64) -> (f32, f32) + Sync,
{
    run2_chunks(a, b, oa, ob, |a, b, oa, ob| {
        let n = a.len();
        let mut buf = vec![0.0f64; 4 * n];
        let (wa, rest) = buf.split_at_mut(n);
        let (wb, rest) = rest.split_at_mut(n);
        let (xa, xb) = rest.split_at_mut(n);
        for (((&p, &q), u), v) in a.iter().zip(b).zip(wa.iter_mut()).zip(wb.iter_mut()) {
            (*u, *v) = widen(p, q);
        }
        kernel(wa, wb, xa, xb);
        for (((&p, &q), x), y) in xa.iter().zip(xb.iter()).zip(oa.iter_mut()).zip(ob.iter_mut()) {
            (*x, *y) = narrow(p, q);
        }
    })
}

/// `$body` with `$f` bound to the branch-free main pass of `disc/METHOD` ([`run2_two_pass`]) in
/// the direction named, for the methods that have one (a function item or closure, so that it
/// inlines into the loop): the value, NaN outside the domain, and whether the point needs the
/// generic [`disc_forward`] / [`disc_inverse`]; `$other` for the methods without one (any
/// method not listed).
macro_rules! with_disc_fast {
    (forward $m:expr, $f:ident => $body:expr; else $other:expr) => {
        match $m {
            Method::Shirley => { let $f = $crate::batch::hemi::inlined2(#[inline(always)] |p: f64, q: f64| $crate::batch::special::shirley_disc_to_square_flagged(p, q)); $body }
            Method::Squircle => { let $f = $crate::batch::hemi::inlined2(#[inline(always)] |p: f64, q: f64| $crate::batch::special::squircle_disc_to_square(p, q)); $body }
            Method::Elliptical => { let $f = $crate::batch::hemi::inlined2(#[inline(always)] |p: f64, q: f64| $crate::batch::special::elliptical_disc_to_square(p, q)); $body }
            Method::Conformal => { let $f = $crate::batch::hemi::inlined2(#[inline(always)] |p: f64, q: f64| $crate::batch::special::conformal_disc_to_square(p, q)); $body }
            #[allow(unreachable_patterns)]
            _ => $other,
        }
    };
    (inverse $m:expr, $f:ident => $body:expr; else $other:expr) => {
        match $m {
            Method::Shirley => { let $f = $crate::batch::hemi::inlined2(#[inline(always)] |p: f64, q: f64| $crate::batch::special::shirley_square_to_disc_flagged(p, q)); $body }
            Method::Squircle => { let $f = $crate::batch::hemi::inlined2(#[inline(always)] |p: f64, q: f64| $crate::batch::special::squircle_square_to_disc(p, q)); $body }
            Method::Elliptical => { let $f = $crate::batch::hemi::inlined2(#[inline(always)] |p: f64, q: f64| $crate::batch::special::elliptical_square_to_disc(p, q)); $body }
            Method::Conformal => { let $f = $crate::batch::hemi::inlined2(#[inline(always)] |p: f64, q: f64| $crate::batch::special::conformal_square_to_disc(p, q)); $body }
            #[allow(unreachable_patterns)]
            _ => $other,
        }
    };
}

/// `$body` with `$r` bound to the branch-free hemisphere radius r(theta) of projection `$p` and
/// `$t` to its colatitude theta(r), clamped to [0, pi/2]: operation for operation
/// `Projection::hemisphere_radius` and `hemisphere_colatitude` on [`Fast`] (their `scale(c)` a
/// product by c; fastmath's atan x is atan2(x, 1), asin x is atan2(x, sqrt((1 - x)(1 + x))),
/// tan x is sin x / cos x), with the branch-free elementary functions of [`branch_free`]; `$other`
/// for a projection without them (any projection not listed).
macro_rules! with_hemisphere {
    ($p:expr, $r:ident, $t:ident => $body:expr; else $other:expr) => {{
        use core::f64::consts::{FRAC_PI_2, PI, SQRT_2};
        use $crate::batch::hemi::{atan, atan2, inlined, sin, tan, upto};
        match $p {
            Projection::Lambert => {
                let $r = inlined(#[inline(always)] |t: f64| sin(t * 0.5) * SQRT_2);
                // 2 asin(r / sqrt2); r <= 1, so the argument is below 1
                let $t = inlined(#[inline(always)] |r: f64| {
                    let x = r * (1.0 / SQRT_2);
                    upto(atan2(x, ((1.0 - x) * (1.0 + x)).sqrt()) * 2.0)
                });
                $body
            }
            Projection::Stereographic => {
                let $r = inlined(#[inline(always)] |t: f64| tan(t * 0.5));
                let $t = inlined(#[inline(always)] |r: f64| upto(atan(r) * 2.0));
                $body
            }
            Projection::HarmonicMean => {
                let $r = inlined(#[inline(always)] |t: f64| tan(t * 0.25) * (1.0 + SQRT_2));
                let $t = inlined(#[inline(always)] |r: f64| upto(atan(r * (SQRT_2 - 1.0)) * 4.0));
                $body
            }
            Projection::Mixture { beta } => {
                let k = (1.0 + beta).sqrt();
                let $r = inlined(#[inline(always)] move |t: f64| {
                    let t = tan(t * 0.5);
                    (t * k) / (1.0 + (t * t) * beta).sqrt()
                });
                let $t = inlined(#[inline(always)] move |r: f64| {
                    let one_minus_r2 = (1.0 - r) * (1.0 + r);
                    upto(atan(r / (1.0 + one_minus_r2 * beta).sqrt()) * 2.0)
                });
                $body
            }
            Projection::Equidistant => {
                let $r = inlined(#[inline(always)] |t: f64| t * (2.0 / PI));
                let $t = inlined(#[inline(always)] |r: f64| upto(r * FRAC_PI_2));
                $body
            }
            // a projection without a fast kernel runs the generic code
            #[allow(unreachable_patterns)]
            _ => $other,
        }
    }};
}

/// The pieces of [`with_hemisphere!`]: fastmath's functions without their libm fallback, as
/// functions (inlined for certain; closures in a `let` may be left as calls in the loop).
pub(crate) mod hemi {
    use super::branch_free::{atan2_nofallback, sin_cos_nofallback};

    /// The closure itself: an argument position, where the closure can carry `#[inline(always)]`
    /// (a function item or a closure bound by `let` may stay a call in a large loop body).
    #[inline(always)]
    pub(crate) fn inlined<F: Fn(f64) -> f64>(f: F) -> F {
        f
    }

    /// [`inlined`] for the two-argument main passes.
    #[inline(always)]
    pub(crate) fn inlined2<F: Fn(f64, f64) -> (f64, f64, bool)>(f: F) -> F {
        f
    }
    #[inline(always)]
    pub(crate) fn sin(x: f64) -> f64 {
        sin_cos_nofallback(x).0
    }
    /// sin / cos, as fastmath's tan.
    #[inline(always)]
    pub(crate) fn tan(x: f64) -> f64 {
        let (s, c) = sin_cos_nofallback(x);
        s / c
    }
    #[inline(always)]
    pub(crate) fn atan2(y: f64, x: f64) -> f64 {
        atan2_nofallback(y, x)
    }
    /// atan x = atan2(x, 1), as fastmath's atan.
    #[inline(always)]
    pub(crate) fn atan(x: f64) -> f64 {
        atan2_nofallback(x, 1.0)
    }
    /// A hemisphere colatitude kept within pi/2 (`hemisphere_colatitude`'s clamp).
    #[inline(always)]
    pub(crate) fn upto(theta: f64) -> f64 {
        if theta > core::f64::consts::FRAC_PI_2 {
            core::f64::consts::FRAC_PI_2
        } else {
            theta
        }
    }
}

mod hemisphere_square;
mod quincuncial;
mod sphere;

/// The points of one block of the ellipsoid's latitude step: its buffers (16 KiB each for lon
/// and lat) stay in the L1 cache between the step and the sphere's kernel.
const ELLIPSOID_BLOCK: usize = 1 << 10;

/// `f` over paired inputs into paired outputs on this thread, from the AVX2 + FMA copy of the
/// loop where the CPU has it ([`simd`]; the same bits either way): the latitude step.
#[inline(always)]
fn latitude_pass<F: Fn(f64, f64) -> (f64, f64)>(a: &[f64], b: &[f64], oa: &mut [f64], ob: &mut [f64], f: &F) {
    #[cfg(target_arch = "x86_64")]
    if simd::avx2() {
        // SAFETY: the CPU has AVX2 and FMA, checked at run time.
        return unsafe { simd::one_pass_avx2(a, b, oa, ob, f) };
    }
    one_pass(a, b, oa, ob, f)
}

/// Forward on an ellipsoid: per chunk (on the threads of [`run2_chunks`]), block by block, the
/// latitude step (degrees, geodetic -> auxiliary) into a small buffer, then the sphere's kernels
/// on the auxiliary sphere from it (a block is below the parallel threshold: on this thread), so
/// that the step costs no pass of its own over memory. A latitude beyond +-pi/2 is left as it
/// is: the sphere's 4-ulp rule then takes it to the pole (whose auxiliary latitude is the pole)
/// or refuses it.
fn ellipsoid_forward(m: &Mapping, e: &Auxiliary, a: &[f64], b: &[f64], oa: &mut [f64], ob: &mut [f64], degrees: bool) -> Result<(), LengthMismatch> {
    let sphere = m.on_sphere();
    // the kernels' form of the series (no sine or cosine: Auxiliary::from_geodetic_folded)
    let aux = |q: f64| {
        let aux = e.from_geodetic_folded(q);
        // beyond +-pi/2 (or NaN) as it is (see above)
        branch_free::pick(branch_free::mask(q.abs() <= FRAC_PI_2), aux, q)
    };
    // (radians: the step is straight-line code, which the compiler vectorises)
    let radians = |p: f64, q: f64| (p, aux(q));
    let degrees_in = |p: f64, q: f64| {
        let (p, q) = sphere_in(p, q, true);
        (p, aux(q))
    };
    run2_chunks(a, b, oa, ob, |a, b, oa, ob| {
        let (mut lon, mut lat) = ([0.0; ELLIPSOID_BLOCK], [0.0; ELLIPSOID_BLOCK]);
        for (((a, b), oa), ob) in a.chunks(ELLIPSOID_BLOCK).zip(b.chunks(ELLIPSOID_BLOCK)).zip(oa.chunks_mut(ELLIPSOID_BLOCK)).zip(ob.chunks_mut(ELLIPSOID_BLOCK)) {
            let (lon, lat) = (&mut lon[..a.len()], &mut lat[..a.len()]);
            if degrees {
                latitude_pass(a, b, lon, lat, &degrees_in);
            } else {
                latitude_pass(a, b, lon, lat, &radians);
            }
            // the lengths match: no error
            let _ = sphere.forward_f64(lon, lat, oa, ob, false);
        }
    })
}

/// Inverse on an ellipsoid: per chunk, block by block, the sphere's kernels into a small buffer,
/// then the latitude step back (auxiliary -> geodetic, degrees) from it into the outputs.
fn ellipsoid_inverse(m: &Mapping, e: &Auxiliary, a: &[f64], b: &[f64], oa: &mut [f64], ob: &mut [f64], degrees: bool) -> Result<(), LengthMismatch> {
    let sphere = m.on_sphere();
    // NaN stays NaN; the sphere's inverse gives |lat| <= pi/2
    let geodetic = |lat: f64| e.to_geodetic_folded(lat);
    let radians = |lon: f64, lat: f64| (lon, geodetic(lat));
    // sphere_out with selects
    let degrees_out = |lon: f64, lat: f64| sphere::degrees_out(lon, geodetic(lat));
    run2_chunks(a, b, oa, ob, |a, b, oa, ob| {
        let (mut lon, mut lat) = ([0.0; ELLIPSOID_BLOCK], [0.0; ELLIPSOID_BLOCK]);
        for (((a, b), oa), ob) in a.chunks(ELLIPSOID_BLOCK).zip(b.chunks(ELLIPSOID_BLOCK)).zip(oa.chunks_mut(ELLIPSOID_BLOCK)).zip(ob.chunks_mut(ELLIPSOID_BLOCK)) {
            let (lon, lat) = (&mut lon[..a.len()], &mut lat[..a.len()]);
            let _ = sphere.inverse_f64(a, b, lon, lat, false);
            if degrees {
                latitude_pass(lon, lat, oa, ob, &degrees_out);
            } else {
                latitude_pass(lon, lat, oa, ob, &radians);
            }
        }
    })
}

/// Forward with the centre on a pole (`lat0=+-90` with a `lon0`, [`Aspect::polar_rotation`]): a
/// chunk at a time, the points into the centre's frame (a longitude shift, and a mirror for
/// lat0 = -90: `Mapping::forward_centre`, the scalar code's own first step), then the
/// north-centred map's kernels on them. The same bits as the scalar code wherever the
/// north-centred kernels give its bits.
fn polar_forward(m: &Mapping, a: &[f64], b: &[f64], oa: &mut [f64], ob: &mut [f64], degrees: bool) -> Result<(), LengthMismatch> {
    let north = Mapping { aspect: Aspect::North, ..*m };
    run2_chunks(a, b, oa, ob, |a, b, oa, ob| {
        let n = a.len();
        let mut buf = vec![0.0f64; 2 * n];
        let (lon, lat) = buf.split_at_mut(n);
        for i in 0..n {
            let (p, q) = sphere_in(a[i], b[i], degrees);
            (lon[i], lat[i]) = match m.forward_centre(Fast(p), Fast(q), 0.0) {
                Some((Fast(p), Fast(q))) => (p, q),
                None => (f64::NAN, f64::NAN),
            };
        }
        // a chunk is below the parallel threshold: this runs on this thread
        let _ = north.forward_f64(lon, lat, oa, ob, false);
    })
}

/// Inverse with the centre on a pole: the north-centred map's kernels, then each point back
/// from the centre's frame (`Mapping::from_centre`) in place.
fn polar_inverse(m: &Mapping, a: &[f64], b: &[f64], oa: &mut [f64], ob: &mut [f64], degrees: bool) -> Result<(), LengthMismatch> {
    Mapping { aspect: Aspect::North, ..*m }.inverse_f64(a, b, oa, ob, false)?;
    let back = |(oa, ob): (&mut [f64], &mut [f64])| {
        for (lon, lat) in oa.iter_mut().zip(ob.iter_mut()) {
            let (Fast(p), Fast(q)) = m.from_centre(Fast(*lon), Fast(*lat));
            (*lon, *lat) = sphere_out(p, q, degrees);
        }
    };
    if oa.len() >= PARALLEL_THRESHOLD {
        oa.par_chunks_mut(CHUNK).zip(ob.par_chunks_mut(CHUNK)).for_each(back);
    } else {
        back((oa, ob));
    }
    Ok(())
}

/// `$body` with `$k` bound to the method `$m` as a constant, one copy per method: the loop inside
/// then has no dispatch left, and the small methods' loops become straight-line code. A method
/// not listed gets the one copy with the method as a variable.
macro_rules! per_method {
    ($m:expr, $k:ident => $body:expr) => {
        match $m {
            Method::Stretch => { const $k: Method = Method::Stretch; $body }
            Method::Shirley => { const $k: Method = Method::Shirley; $body }
            Method::Squircle => { const $k: Method = Method::Squircle; $body }
            Method::Elliptical => { const $k: Method = Method::Elliptical; $body }
            Method::Conformal => { const $k: Method = Method::Conformal; $body }
            // a method without its own copy: the dispatch stays in the loop
            #[allow(unreachable_patterns, non_snake_case)]
            $k => $body,
        }
    };
}

impl Mapping {
    /// Forward on f64 slices. Sphere inputs in radians, or degrees if `degrees`.
    pub fn forward_f64(&self, a: &[f64], b: &[f64], oa: &mut [f64], ob: &mut [f64], degrees: bool) -> Result<(), LengthMismatch> {
        if let Some(e) = self.ellipsoid {
            return ellipsoid_forward(self, &e, a, b, oa, ob, degrees);
        }
        if self.aspect.polar_rotation().is_some() {
            return polar_forward(self, a, b, oa, ob, degrees);
        }
        if let Layout::DiscSquare(Method::Shirley) = self.layout {
            return run2_simd(a, b, oa, ob, special::shirley_disc_to_square_or_nan);
        }
        // The disc methods bound by their square roots and divisions: AVX-512 kernels (avx512.rs)
        #[cfg(target_arch = "x86_64")]
        if let Some(done) = match self.layout {
            Layout::DiscSquare(Method::Elliptical) => run2_avx512(a, b, oa, ob, avx512::elliptical_disc_to_square, special::elliptical_disc_to_square, |u, v| disc_forward(Method::Elliptical, u, v)),
            Layout::DiscSquare(Method::Conformal) => run2_avx512(a, b, oa, ob, avx512::conformal_disc_to_square, special::conformal_disc_to_square, |u, v| disc_forward(Method::Conformal, u, v)),
            _ => None,
        } {
            return done;
        }
        if let Layout::DiscSquare(m) = self.layout {
            return with_disc_fast!(forward m, fast => run2_two_pass(a, b, oa, ob, fast, |u, v| disc_forward(m, u, v));
                else per_method!(m, K => run2(a, b, oa, ob, |u, v| disc_forward(K, u, v))));
        }
        if let Some(done) = quincuncial::forward_f64(self, a, b, oa, ob, degrees) {
            return done;
        }
        if let Some(done) = hemisphere_square::forward_f64(self, a, b, oa, ob, degrees) {
            return done;
        }
        if let Some(done) = sphere::forward_f64(self, a, b, oa, ob, degrees) {
            return done;
        }
        if self.domain().is_spherical() {
            run2(a, b, oa, ob, |lon, lat| {
                let (lon, lat) = sphere_in(lon, lat, degrees);
                fast_forward(self, lon, lat)
            })
        } else {
            run2(a, b, oa, ob, |u, v| fast_forward(self, u, v))
        }
    }

    /// Inverse on f64 slices. Sphere outputs in radians, or degrees if `degrees`.
    pub fn inverse_f64(&self, a: &[f64], b: &[f64], oa: &mut [f64], ob: &mut [f64], degrees: bool) -> Result<(), LengthMismatch> {
        if let Some(e) = self.ellipsoid {
            return ellipsoid_inverse(self, &e, a, b, oa, ob, degrees);
        }
        if self.aspect.polar_rotation().is_some() {
            return polar_inverse(self, a, b, oa, ob, degrees);
        }
        #[cfg(target_arch = "x86_64")]
        if self.layout == Layout::DiscSquare(Method::Elliptical) {
            // bound by its square roots: the AVX-512 kernel (avx512.rs)
            let exact = |x, y| disc_inverse(Method::Elliptical, x, y);
            if let Some(done) = run2_avx512(a, b, oa, ob, avx512::elliptical_square_to_disc, special::elliptical_square_to_disc, exact) {
                return done;
            }
        }
        if let Layout::DiscSquare(m) = self.layout {
            return with_disc_fast!(inverse m, fast => run2_two_pass(a, b, oa, ob, fast, |x, y| disc_inverse(m, x, y));
                else per_method!(m, K => run2(a, b, oa, ob, |x, y| disc_inverse(K, x, y))));
        }
        if let Some(done) = quincuncial::inverse_f64(self, a, b, oa, ob, degrees) {
            return done;
        }
        if let Some(done) = hemisphere_square::inverse_f64(self, a, b, oa, ob, degrees) {
            return done;
        }
        if let Some(done) = sphere::inverse_f64(self, a, b, oa, ob, degrees) {
            return done;
        }
        if self.domain().is_spherical() {
            run2(a, b, oa, ob, |x, y| {
                let (lon, lat) = fast_inverse(self, x, y);
                sphere_out(lon, lat, degrees)
            })
        } else {
            run2(a, b, oa, ob, |x, y| fast_inverse(self, x, y))
        }
    }

    /// Forward on f32 slices (computed in f64, rounded once).
    pub fn forward_f32(&self, a: &[f32], b: &[f32], oa: &mut [f32], ob: &mut [f32], degrees: bool) -> Result<(), LengthMismatch> {
        if let Layout::DiscSquare(m) = self.layout {
            // f32 points within the f32 4-ulp slack of the disc onto its rim (crate::domain)
            let widen = crate::domain::widen_disc_f32;
            let exact = |u: f32, v: f32| {
                let (u, v) = widen(u, v);
                let (x, y) = disc_forward(m, u, v);
                (x as f32, y as f32)
            };
            return with_disc_fast!(forward m, fast => {
                // branch-free: a point outside the f64 disc goes to the exact pass, which widens
                let fast = |u: f32, v: f32| {
                    let (u, v) = (u as f64, v as f64);
                    let (x, y, flag) = fast(u, v);
                    (x as f32, y as f32, flag | (u * u + v * v > 1.0))
                };
                run2_two_pass(a, b, oa, ob, fast, exact)
            }; else per_method!(m, K => run2(a, b, oa, ob, |u, v| {
                let (u, v) = widen(u, v);
                let (x, y) = disc_forward(K, u, v);
                (x as f32, y as f32)
            })));
        }
        let disc_out = self.codomain() == Domain::Disc;
        let spherical = self.domain().is_spherical();
        if spherical && !self.aspect.rounds() {
            // Without a rotation that rounds the f32 rim band changes nothing: the f64 kernels (the
            // specialised ones where there are) on the widened points, rounded once.
            return via_f64(a, b, oa, ob, |p, q| sphere_in_f32(p, q, degrees), |a, b, oa, ob| {
                let _ = self.forward_f64(a, b, oa, ob, false);
            }, |x, y| if disc_out { disc_f32(x, y) } else { (x as f32, y as f32) });
        }
        run2(a, b, oa, ob, |p, q| {
            let (p, q) = if spherical { sphere_in_f32(p, q, degrees) } else { (p as f64, q as f64) };
            let (Fast(x), Fast(y)) = self.forward_rim_band(Fast(p), Fast(q), RIM_BAND_F32);
            if disc_out {
                disc_f32(x, y)
            } else {
                (x as f32, y as f32)
            }
        })
    }

    /// Inverse on f32 slices (computed in f64, rounded once).
    pub fn inverse_f32(&self, a: &[f32], b: &[f32], oa: &mut [f32], ob: &mut [f32], degrees: bool) -> Result<(), LengthMismatch> {
        if let Layout::DiscSquare(m) = self.layout {
            // f32 points within the f32 4-ulp slack of the square onto its border (crate::domain)
            let widen = crate::domain::widen_square_f32;
            let exact = |x: f32, y: f32| {
                let (x, y) = widen(x, y);
                let (u, v) = disc_inverse(m, x, y);
                disc_f32(u, v)
            };
            return with_disc_fast!(inverse m, fast => {
                // The f32 rounding can leave the disc too: flagged, and stepped back by disc_f32.
                // branch-free: a point outside the square goes to the exact pass, which widens
                let fast = |x: f32, y: f32| {
                    let (x, y) = (x as f64, y as f64);
                    let (u, v, flag) = fast(x, y);
                    let (a, b) = (u as f32, v as f32);
                    (a, b, flag | (x.abs() > 1.0) | (y.abs() > 1.0) | (a as f64 * a as f64 + b as f64 * b as f64 > 1.0))
                };
                run2_two_pass(a, b, oa, ob, fast, exact)
            }; else per_method!(m, K => run2(a, b, oa, ob, |x, y| {
                let (x, y) = widen(x, y);
                let (u, v) = disc_inverse(K, x, y);
                disc_f32(u, v)
            })));
        }
        let disc_out = self.domain() == Domain::Disc;
        let spherical = self.domain().is_spherical();
        if spherical {
            // The f64 kernels (the specialised ones where there are) on the widened points,
            // rounded once.
            // map points within the f32 4-ulp slack onto the square's border or the disc's rim
            let square = self.codomain() == Domain::Square;
            let widen = |x: f32, y: f32| if square { crate::domain::widen_square_f32(x, y) } else { crate::domain::widen_disc_f32(x, y) };
            return via_f64(a, b, oa, ob, widen, |a, b, oa, ob| {
                let _ = self.inverse_f64(a, b, oa, ob, degrees);
            }, |p, q| (lon_f32(p, degrees), q as f32));
        }
        run2(a, b, oa, ob, |x, y| {
            let (p, q) = fast_inverse(self, x as f64, y as f64);
            if spherical {
                let (p, q) = sphere_out(p, q, degrees);
                (lon_f32(p, degrees), q as f32)
            } else if disc_out {
                disc_f32(p, q)
            } else {
                (p as f32, q as f32)
            }
        })
    }

    /// Forward from unit vectors (x, y, z); only for sphere and hemisphere mappings.
    pub fn forward_xyz_f64(&self, x: &[f64], y: &[f64], z: &[f64], oa: &mut [f64], ob: &mut [f64]) -> Result<(), LengthMismatch> {
        let n = x.len();
        if y.len() != n || z.len() != n || oa.len() != n || ob.len() != n {
            return Err(LengthMismatch);
        }
        // A chunk at a time: the directions to (lon, lat) by a branch-free pass (the rare vector
        // it leaves, through xyz_to_lonlat), then the f64 kernel (the specialised ones where there
        // are) on the chunk.
        let body = |(((x, y), z), (oa, ob)): (((&[f64], &[f64]), &[f64]), (&mut [f64], &mut [f64]))| {
            let n = x.len();
            let mut buf = vec![0.0f64; 2 * n];
            let (lon, lat) = buf.split_at_mut(n);
            let mut odd = vec![false; n];
            #[cfg(target_arch = "x86_64")]
            if simd::avx2() {
                // SAFETY: the CPU has AVX2 and FMA, checked at run time.
                unsafe { simd::directions_avx2(x, y, z, lon, lat, &mut odd) };
            } else {
                directions(x, y, z, lon, lat, &mut odd);
            }
            #[cfg(not(target_arch = "x86_64"))]
            directions(x, y, z, lon, lat, &mut odd);
            for i in 0..n {
                if odd[i] {
                    (lon[i], lat[i]) = xyz_to_lonlat(x[i], y[i], z[i]);
                }
            }
            let _ = self.forward_f64(lon, lat, oa, ob, false);
        };
        let chunks = x.chunks(CHUNK).zip(y.chunks(CHUNK)).zip(z.chunks(CHUNK));
        if n < PARALLEL_THRESHOLD {
            chunks.zip(oa.chunks_mut(CHUNK).zip(ob.chunks_mut(CHUNK))).for_each(body);
        } else {
            let chunks = x.par_chunks(CHUNK).zip(y.par_chunks(CHUNK)).zip(z.par_chunks(CHUNK));
            chunks.zip(oa.par_chunks_mut(CHUNK).zip(ob.par_chunks_mut(CHUNK))).for_each(body);
        }
        Ok(())
    }

    /// Inverse to unit vectors (x, y, z); only for sphere and hemisphere mappings.
    pub fn inverse_xyz_f64(&self, a: &[f64], b: &[f64], ox: &mut [f64], oy: &mut [f64], oz: &mut [f64]) -> Result<(), LengthMismatch> {
        let n = a.len();
        if b.len() != n || ox.len() != n || oy.len() != n || oz.len() != n {
            return Err(LengthMismatch);
        }
        // The inverse writes lon, lat into ox, oy; then each is turned into a vector in place.
        self.inverse_f64(a, b, ox, oy, false)?;
        for ((x, y), z) in ox.iter_mut().zip(oy.iter_mut()).zip(oz.iter_mut()) {
            (*x, *y, *z) = lonlat_to_xyz(*x, *y);
        }
        Ok(())
    }
}

/// The mapping's generic code on [`Fast`] (inlined elementary functions): the kernels' forward.
#[inline(always)]
fn fast_forward(m: &Mapping, a: f64, b: f64) -> (f64, f64) {
    let (Fast(x), Fast(y)) = m.forward(Fast(a), Fast(b));
    (x, y)
}

/// `disc/METHOD` forward on [`Fast`], as [`Mapping::forward`] does it, for a constant method.
#[inline(always)]
fn disc_forward(m: Method, u: f64, v: f64) -> (f64, f64) {
    if let Method::Shirley = m {
        // m is a constant in every caller (per_method!): this test is resolved at compile time.
        return special::shirley_disc_to_square_or_nan(u, v);
    }
    let (Fast(x), Fast(y)) = crate::mapping::disc_square_forward(m, Fast(u), Fast(v));
    (x, y)
}

/// `disc/METHOD` inverse on [`Fast`], as [`Mapping::inverse`] does it.
#[inline(always)]
fn disc_inverse(m: Method, x: f64, y: f64) -> (f64, f64) {
    if let Method::Shirley = m {
        let Some((x, y)) = crate::domain::snap_square(x, y) else { return (f64::NAN, f64::NAN) };
        // clamped as disc_square_inverse does: sin^2 + cos^2 can round above 1
        let (u, v) = special::shirley_square_to_disc(x, y);
        return crate::domain::clamp_disc(u, v);
    }
    let (Fast(u), Fast(v)) = crate::mapping::disc_square_inverse(m, Fast(x), Fast(y));
    (u, v)
}

/// The kernels' inverse, on [`Fast`].
#[inline(always)]
fn fast_inverse(m: &Mapping, a: f64, b: f64) -> (f64, f64) {
    let (Fast(x), Fast(y)) = m.inverse(Fast(a), Fast(b));
    (x, y)
}

/// A longitude rounded to f32, kept in (-180, 180] (or (-pi, pi] with pi as f32): a longitude
/// just above -180 would otherwise round to -180, the duplicate of 180.
#[inline(always)]
fn lon_f32(lon: f64, degrees: bool) -> f32 {
    let l = lon as f32;
    let end = if degrees { 180.0 } else { core::f32::consts::PI };
    if l <= -end {
        end
    } else {
        l
    }
}

#[inline(always)]
fn sphere_in_f32(lon: f32, lat: f32, degrees: bool) -> (f64, f64) {
    // the 4-ulp slack beyond the pole in f32 ulps (crate::domain)
    if degrees {
        sphere_in_with(lon as f64, lat as f64, true, crate::domain::LAT_DEG_SLACK_F32)
    } else if (lat as f64).abs() <= crate::domain::LAT_SLACK_F32 {
        (lon as f64, (lat as f64).clamp(-FRAC_PI_2, FRAC_PI_2))
    } else {
        (f64::NAN, f64::NAN)
    }
}

/// Below this length (about 2^-963) a vector is scaled up by 2^600 (exactly) before hypot,
/// which would lose the relative precision of subnormal components.
const TINY_VECTOR: f64 = 1e-290;
const TINY_SCALE: f64 = 4.149515568880993e180; // 2^600

/// A direction (any non-zero finite vector) to (lon, lat) in radians; NaN for the zero vector.
#[inline]
pub fn xyz_to_lonlat(x: f64, y: f64, z: f64) -> (f64, f64) {
    if !(x.is_finite() && y.is_finite() && z.is_finite()) {
        return (f64::NAN, f64::NAN);
    }
    let h = x.hypot(y);
    if !h.is_finite() {
        // hypot of two finite values above MAX / sqrt 2 overflows: halve all three (exact).
        return xyz_to_lonlat(0.5 * x, 0.5 * y, 0.5 * z);
    }
    if h == 0.0 && z == 0.0 {
        return (f64::NAN, f64::NAN);
    }
    if h.max(z.abs()) < TINY_VECTOR {
        return xyz_to_lonlat(x * TINY_SCALE, y * TINY_SCALE, z * TINY_SCALE);
    }
    let lat = z.atan2(h);
    let lon = if h == 0.0 { 0.0 } else { y.atan2(x) };
    let lon = if lon <= -core::f64::consts::PI { -lon } else { lon };
    (lon, lat)
}

/// [`xyz_to_lonlat_fast`] over slices (their common length).
#[inline(always)]
fn directions(x: &[f64], y: &[f64], z: &[f64], lon: &mut [f64], lat: &mut [f64], odd: &mut [bool]) {
    let n = x.len().min(y.len()).min(z.len()).min(lon.len()).min(lat.len()).min(odd.len());
    for i in 0..n {
        (lon[i], lat[i], odd[i]) = xyz_to_lonlat_fast(x[i], y[i], z[i]);
    }
}

/// [`xyz_to_lonlat`] without a branch, for the slice kernels: lat = atan2(z, h) and
/// lon = atan2(y, x) with h = sqrt(x^2 + y^2) and fastmath's atan2 (within 2 ulp of the libm's),
/// and whether the vector is one it leaves to [`xyz_to_lonlat`]: not finite, or with x^2 + y^2
/// or z^2 outside [1e-290, 1e290] where hypot's scaling matters (the zero vector, tiny and huge
/// ones; a pole's (0, 0, z) is fine).
#[inline(always)]
fn xyz_to_lonlat_fast(x: f64, y: f64, z: f64) -> (f64, f64, bool) {
    use branch_free::{atan2_nofallback, mask, pick};
    let h2 = x * x + y * y;
    let z2 = z * z;
    let h = h2.sqrt();
    let lat = atan2_nofallback(z, h);
    let lon = atan2_nofallback(y, x);
    let lon = pick(mask(h == 0.0), 0.0, pick(mask(lon <= -core::f64::consts::PI), -lon, lon));
    let h_fine = (h2 >= 1e-290 && h2 <= 1e290) || h2 == 0.0;
    let z_fine = (z2 >= 1e-290 && z2 <= 1e290) || (z2 == 0.0 && h2 != 0.0);
    (lon, lat, !(h_fine && z_fine && (h2 != 0.0 || z2 != 0.0)))
}

/// (lon, lat) in radians to the unit vector; exact at the poles.
#[inline]
pub fn lonlat_to_xyz(lon: f64, lat: f64) -> (f64, f64, f64) {
    if lat.abs() == FRAC_PI_2 {
        return (0.0, 0.0, 1f64.copysign(lat));
    }
    let (sl, cl) = lon.sin_cos();
    let (sp, cp) = lat.sin_cos();
    (cp * cl, cp * sl, sp)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::parse;

    #[test]
    fn parallel_and_serial_agree_and_f32_stays_in_the_disc() {
        let m = parse("hemisphere/lambert").unwrap();
        let n = PARALLEL_THRESHOLD * 2 + 7;
        let lon: Vec<f64> = (0..n).map(|i| (i as f64 * 0.001).sin() * 3.0).collect();
        let lat: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).cos().abs() * FRAC_PI_2).collect();
        let (mut u, mut v) = (vec![0.0; n], vec![0.0; n]);
        m.forward_f64(&lon, &lat, &mut u, &mut v, false).unwrap();
        for i in (0..n).step_by(997) {
            // The kernels' elementary functions (fastmath) and the libm agree to a few ulp.
            let (a, b) = m.forward(lon[i], lat[i]);
            assert!((a - u[i]).abs() <= 4e-16 && (b - v[i]).abs() <= 4e-16, "{i}");
            assert_eq!(fast_forward(&m, lon[i], lat[i]), (u[i], v[i]));
        }
        let lon32: Vec<f32> = lon.iter().map(|&x| x as f32).collect();
        let lat32: Vec<f32> = (0..n).map(|i| if i % 3 == 0 { 0.0 } else { lat[i] as f32 }).collect();
        let (mut u32_, mut v32) = (vec![0f32; n], vec![0f32; n]);
        m.forward_f32(&lon32, &lat32, &mut u32_, &mut v32, false).unwrap();
        assert!(u32_.iter().zip(&v32).all(|(&a, &b)| in_disc(a as f64, b as f64)));
        assert_eq!(m.forward_f64(&lon, &lat[1..], &mut u, &mut v, false), Err(LengthMismatch));
    }

    #[test]
    fn shirley_inverse_kernel_stays_in_the_disc_and_refuses_outside_the_square() {
        let m = parse("disc/shirley").unwrap();
        let x = [-0.9839679358717435, 0.0, -0.0, 1.0, 1.0 + 1e-16, f64::NAN, 2.0, 0.5, -1.0, f64::INFINITY];
        let y = [-1.0, -0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -0.25, 0.3, 0.0];
        let (mut u, mut v) = ([0.0; 10], [0.0; 10]);
        m.inverse_f64(&x, &y, &mut u, &mut v, false).unwrap();
        for i in 0..10 {
            let (a, b) = m.inverse(x[i], y[i]);
            if a.is_nan() {
                assert!(u[i].is_nan() && v[i].is_nan(), "{i}");
            } else {
                assert!(in_disc(u[i], v[i]) && (u[i] - a).abs() <= 4e-16 && (v[i] - b).abs() <= 4e-16, "{i}");
            }
        }
        assert_eq!((u[1].to_bits(), v[1].to_bits()), (0f64.to_bits(), (-0f64).to_bits()));
    }

    /// forward_xyz on slices (the branch-free direction pass, then the kernels) against the
    /// scalar chain xyz_to_lonlat + Mapping::forward: NaN at the same vectors, values within a
    /// few ulp; random directions of every size and the awkward ones.
    #[test]
    fn forward_xyz_slices_match_the_scalar_chain() {
        let mut s = 3u64;
        let mut unit = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut v: Vec<(f64, f64, f64)> = (0..200_000).map(|i| {
            let k = 10f64.powi((i % 7) as i32 * 50 - 150);
            (unit() * k, unit() * k, unit() * k)
        }).collect();
        v.extend([(0.0, 0.0, 1.0), (0.0, 0.0, -3.0), (-0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (-1.0, -0.0, 0.0), (-1.0, 0.0, 0.0), (0.0, 0.0, 0.0)]);
        v.extend([(1e-200, 0.0, 0.0), (0.0, 1e-310, 0.0), (1e300, 1e300, 1e300), (f64::MAX, f64::MAX, 0.0), (f64::NAN, 0.0, 1.0), (f64::INFINITY, 0.0, 0.0), (0.0, 0.0, 1e-200), (3.0, -4.0, 1e-170)]);
        for spec in ["quincuncial/lambert/shirley", "sphere/lambert", "hemisphere/stereographic", "quincuncial/stereographic/conformal", "hemisphere/lambert/shirley,lat0=30,lon0=10"] {
            let m = parse(spec).unwrap();
            let (x, y, z): (Vec<f64>, Vec<f64>, Vec<f64>) = (v.iter().map(|t| t.0).collect(), v.iter().map(|t| t.1).collect(), v.iter().map(|t| t.2).collect());
            let (mut a, mut b) = (vec![0.0; v.len()], vec![0.0; v.len()]);
            m.forward_xyz_f64(&x, &y, &z, &mut a, &mut b).unwrap();
            for i in 0..v.len() {
                let (lon, lat) = xyz_to_lonlat(x[i], y[i], z[i]);
                let (p, q) = m.forward(lon, lat);
                assert_eq!(p.is_nan(), a[i].is_nan(), "{spec} {:?}: ({}, {}) vs ({p}, {q})", v[i], a[i], b[i]);
                if !p.is_nan() {
                    let e = (a[i] - p).abs().max((b[i] - q).abs());
                    assert!(e <= 1e-13, "{spec} {:?}: ({}, {}) vs ({p}, {q})", v[i], a[i], b[i]);
                }
            }
        }
    }

    /// A centre on a pole (lat0 = +-90 with a lon0): the slices (the shift into the
    /// north-centred kernels) against the scalar code (which shifts too) and against the
    /// north-centred map at the shifted point written out here (lon - lon0, lat; or
    /// pi - (lon - lon0), -lat), both ways, radians and degrees, f32 too; NaN at the same
    /// points (the other hemisphere, beyond the poles, non-finite).
    #[test]
    fn polar_centres_run_the_north_kernels_on_the_shifted_points() {
        let mut s = 5u64;
        let mut unit = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut lon: Vec<f64> = (0..20_000).map(|_| unit() * 3.3).collect();
        let mut lat: Vec<f64> = (0..20_000).map(|_| unit() * 1.5708).collect();
        // poles, the equator, seam and diagonal meridians, beyond the poles, non-finite, huge lon
        for (p, q) in [(0.0, FRAC_PI_2), (1.0, -FRAC_PI_2), (0.5, 0.0), (-0.0, -0.0), (core::f64::consts::PI, -0.3), (-core::f64::consts::FRAC_PI_4, -1.0), (core::f64::consts::FRAC_PI_2, -0.7), (0.1, 1.6), (f64::NAN, 0.0), (f64::INFINITY, 0.1), (1e10, 0.2)] {
            lon.push(p);
            lat.push(q);
        }
        let n = lon.len();
        for spec in ["quincuncial/lambert/shirley,lat0=90,lon0=-90", "octahedral/equal-area", "quincuncial/stereographic/conformal,lat0=-90,lon0=-45", "sphere/lambert,lat0=-90,lon0=30", "sphere/equidistant/shirley,lat0=90,lon0=170", "hemisphere/lambert/shirley,lat0=90,lon0=100", "hemisphere/stereographic,lat0=-90"] {
            let m = parse(spec).unwrap();
            let rot = m.aspect.polar_rotation().expect(spec);
            let north = Mapping { aspect: Aspect::North, ..m };
            let (mut x, mut y) = (vec![0.0; n], vec![0.0; n]);
            m.forward_f64(&lon, &lat, &mut x, &mut y, false).unwrap();
            let (mut bl, mut bt) = (vec![0.0; n], vec![0.0; n]);
            m.inverse_f64(&x, &y, &mut bl, &mut bt, false).unwrap();
            let south = rot.lat0_deg < 0.0;
            let lon0 = rot.lon0_deg.to_radians();
            for i in 0..n {
                let (p, q) = (lon[i], lat[i]);
                let (sp, sq) = if south { (core::f64::consts::PI - (p - lon0), -q) } else { (p - lon0, q) };
                let (sp, sq) = (crate::layout::aspect::wrap_lon(sp), sq);
                for (what, (a, b)) in [("scalar", fast_forward(&m, p, q)), ("north", if p.abs() > 8.0 * core::f64::consts::PI { fast_forward(&m, p, q) } else { fast_forward(&north, sp, sq) })] {
                    assert_eq!(a.is_nan(), x[i].is_nan(), "{spec} {what} ({p}, {q}): ({}, {}) vs ({a}, {b})", x[i], y[i]);
                    if !a.is_nan() {
                        let e = (a - x[i]).abs().max((b - y[i]).abs());
                        assert!(e <= 4e-15, "{spec} {what} ({p}, {q}): ({}, {}) vs ({a}, {b})", x[i], y[i]);
                    }
                }
                if !x[i].is_nan() {
                    let (a, b) = fast_inverse(&m, x[i], y[i]);
                    let e = (a - bl[i]).abs().min(2.0 * core::f64::consts::PI - (a - bl[i]).abs()).max((b - bt[i]).abs());
                    assert!(e <= 4e-15 || q.abs() > 1.5707963, "{spec} inverse ({}, {}): ({}, {}) vs ({a}, {b})", x[i], y[i], bl[i], bt[i]);
                    // and back to the point (longitude free at the poles; the sphere maps' rim,
                    // the far pole, is ill-conditioned)
                    let dl = (p.rem_euclid(2.0 * core::f64::consts::PI) - bl[i].rem_euclid(2.0 * core::f64::consts::PI)).abs();
                    let dl = dl.min(2.0 * core::f64::consts::PI - dl);
                    assert!((bt[i] - q.clamp(-FRAC_PI_2, FRAC_PI_2)).abs() < 1e-12 && (dl < 1e-11 || q.abs() > 1.5707963 || p.abs() > 8.0 * core::f64::consts::PI) || sq < -1.5, "{spec} ({p}, {q}) -> ({}, {})", bl[i], bt[i]);
                }
            }
            // degrees and f32 through the same path
            let (ld, td): (Vec<f64>, Vec<f64>) = (lon.iter().map(|v| v.to_degrees()).collect(), lat.iter().map(|v| v.to_degrees()).collect());
            let (mut xd, mut yd) = (vec![0.0; n], vec![0.0; n]);
            m.forward_f64(&ld, &td, &mut xd, &mut yd, true).unwrap();
            let (l32, t32): (Vec<f32>, Vec<f32>) = (lon.iter().map(|&v| v as f32).collect(), lat.iter().map(|&v| v as f32).collect());
            let (mut x32, mut y32) = (vec![0f32; n], vec![0f32; n]);
            m.forward_f32(&l32, &t32, &mut x32, &mut y32, false).unwrap();
            for i in 0..n {
                let (p, q) = sphere_in(ld[i], td[i], true);
                let (a, b) = fast_forward(&m, p, q);
                assert!(a.is_nan() == xd[i].is_nan() && (a.is_nan() || (a - xd[i]).abs().max((b - yd[i]).abs()) <= 4e-15), "{spec} degrees ({}, {})", ld[i], td[i]);
                let (a, b) = m.forward(l32[i] as f64, t32[i] as f64);
                if !a.is_nan() && (t32[i] as f64).abs() < 1.5707 {
                    assert!((a as f32 - x32[i]).abs() <= 1e-6 && (b as f32 - y32[i]).abs() <= 1e-6, "{spec} f32 ({}, {}): ({}, {}) vs ({a}, {b})", l32[i], t32[i], x32[i], y32[i]);
                }
            }
            let (mut id, mut jd) = (vec![0.0; n], vec![0.0; n]);
            m.inverse_f64(&x, &y, &mut id, &mut jd, true).unwrap();
            for i in 0..n {
                let (a, b) = sphere_out(bl[i], bt[i], false);
                let (c, d) = sphere_out(a, b, true);
                assert!(id[i].is_nan() == c.is_nan() && (c.is_nan() || ((c - id[i]).abs() <= 1e-12 || (c - id[i]).abs() >= 359.9) && (d - jd[i]).abs() <= 1e-12), "{spec}: ({}, {}) vs ({c}, {d})", id[i], jd[i]);
            }
        }
    }

    #[test]
    fn degrees_and_vectors() {
        assert_eq!(sphere_out(core::f64::consts::PI, FRAC_PI_2, true), (180.0, 90.0));
        assert!(sphere_in(0.0, 90.0 + 1e-13, true).0.is_nan());
        assert_eq!(xyz_to_lonlat(0.0, 0.0, -2.0), (0.0, -FRAC_PI_2));
        assert!(xyz_to_lonlat(0.0, 0.0, 0.0).0.is_nan());
        assert_eq!(lonlat_to_xyz(1.0, -FRAC_PI_2), (0.0, 0.0, -1.0));
        let (lon, lat) = xyz_to_lonlat(-1.0, -0.0, 0.0);
        assert_eq!((lon, lat), (core::f64::consts::PI, 0.0));
    }
}
