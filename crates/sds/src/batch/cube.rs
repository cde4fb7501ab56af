//! The slice kernels of the `cube/` mappings: (lon, lat) or unit vectors <-> (face, x, y), f64
//! and f32 (computed in f64, rounded once), in parallel for large slices as the others. Each
//! point runs the generic code on [`Fast`] (the inlined elementary functions), the same code as
//! [`Mapping::forward_cube`] and [`Mapping::inverse_cube`].
//!
//! The slices of a north-centred spherical cube map (the default aspect, no ellipsoid) run
//! kernels instead, the same bits: the (lon, lat) slices in f64, the f32 ones through them (a
//! chunk widened, mapped, rounded once), and the unit-vector slices. The method is dispatched
//! once per call to loops monomorphised for it (generic loops, instantiated per catalogue row by
//! its index), the face is selected with blends instead of branches ([`face_select`],
//! [`direction_select`]), and the method files' generic code runs on [`Lane`], which is [`Fast`]
//! with the branch-free elementary functions of [`super::branch_free`] (the same operations, so
//! the same bits, wherever those are valid). Each step (sine and cosine, direction, face, face
//! map; back: face map, direction, latitude, longitude) is a loop of its own over blocks of
//! [`BLOCK`] points. A point that needs more (a longitude beyond 8 pi, a latitude beyond +-pi/2,
//! NaN or infinite input, a vector that is zero, huge or tiny; a face above 5 or a map point
//! outside the square) is flagged and redone by the generic code in a last pass. The loops run
//! their AVX2 + FMA copies where the CPU has them ([`super::simd`]), the same bits again (the
//! tests `fast_slices_are_the_scalar_api_to_the_bit` and
//! `f32_and_vector_slices_are_the_per_point_code_to_the_bit`).

use rayon::prelude::*;

use super::{lon_f32, sphere_in, sphere_in_f32, sphere_out, LengthMismatch, PARALLEL_THRESHOLD};
use core::f64::consts::{FRAC_PI_2, PI};
use core::ops::{Add, Div, Mul, Neg, Sub};

use super::branch_free::{atan2_nofallback, hypot_select, mask, pick, sin_cos_nofallback};
use super::{simd, CHUNK};
use crate::cube::{CubeMethod, CUBE_METHODS, NO_FACE};
use crate::domain::{clamp_square, near_square};
use crate::layout::aspect::{clamp_lat, wrap_lon, Aspect};
use crate::layout::octahedral::{sin_cos_lon, vector_of};
use crate::mapping::{Layout, Mapping};
use crate::real::{Fast, Real};

/// Run `body` over matching chunks of three inputs and three outputs (the point's parts), in
/// parallel for large slices.
fn run3<A, B, C, D, E, F, K>(a: &[A], b: &[B], c: &[C], oa: &mut [D], ob: &mut [E], oc: &mut [F], body: K) -> Result<(), LengthMismatch>
where
    A: Sync,
    B: Sync,
    C: Sync,
    D: Send,
    E: Send,
    F: Send,
    K: Fn(&[A], &[B], &[C], &mut [D], &mut [E], &mut [F]) + Sync,
{
    let n = a.len();
    if b.len() != n || c.len() != n || oa.len() != n || ob.len() != n || oc.len() != n {
        return Err(LengthMismatch);
    }
    let each = |(((((a, b), c), oa), ob), oc): (((((&[A], &[B]), &[C]), &mut [D]), &mut [E]), &mut [F])| body(a, b, c, oa, ob, oc);
    if n < PARALLEL_THRESHOLD {
        a.chunks(CHUNK)
            .zip(b.chunks(CHUNK))
            .zip(c.chunks(CHUNK))
            .zip(oa.chunks_mut(CHUNK))
            .zip(ob.chunks_mut(CHUNK))
            .zip(oc.chunks_mut(CHUNK))
            .for_each(each);
    } else {
        a.par_chunks(CHUNK)
            .zip(b.par_chunks(CHUNK))
            .zip(c.par_chunks(CHUNK))
            .zip(oa.par_chunks_mut(CHUNK))
            .zip(ob.par_chunks_mut(CHUNK))
            .zip(oc.par_chunks_mut(CHUNK))
            .for_each(each);
    }
    Ok(())
}

/// Two inputs, three outputs: [`run3`] with an empty third input.
fn run23<A: Sync, D: Send, E: Send, F: Send, K>(a: &[A], b: &[A], oa: &mut [D], ob: &mut [E], oc: &mut [F], body: K) -> Result<(), LengthMismatch>
where
    K: Fn(&[A], &[A], &mut [D], &mut [E], &mut [F]) + Sync,
{
    run3(a, b, b, oa, ob, oc, |a, b, _, oa, ob, oc| body(a, b, oa, ob, oc))
}

/// Three inputs, two outputs.
fn run32<A: Sync, B: Sync, D: Send, K>(a: &[A], b: &[B], c: &[B], oa: &mut [D], ob: &mut [D], body: K) -> Result<(), LengthMismatch>
where
    K: Fn(&[A], &[B], &[B], &mut [D], &mut [D]) + Sync,
{
    let n = a.len();
    if b.len() != n || c.len() != n || oa.len() != n || ob.len() != n {
        return Err(LengthMismatch);
    }
    let mut none: Vec<()> = vec![(); n];
    run3(a, b, c, oa, ob, &mut none, |a, b, c, oa, ob, _| body(a, b, c, oa, ob))
}

#[inline(always)]
fn forward_point(m: &Mapping, lon: f64, lat: f64) -> (u8, f64, f64) {
    let (f, Fast(x), Fast(y)) = m.forward_cube(Fast(lon), Fast(lat));
    (f, x, y)
}

#[inline(always)]
fn inverse_point(m: &Mapping, face: u8, x: f64, y: f64) -> (f64, f64) {
    let (Fast(lon), Fast(lat)) = m.inverse_cube(face, Fast(x), Fast(y));
    (lon, lat)
}

/// [`Fast`] with the branch-free elementary functions of [`super::branch_free`] for the fast
/// pass: sin, cos and tan for |x| < `REDUCE_LIMIT` (1e5), atan and atan2 for finite arguments, and
/// asin, acos and hypot everywhere give [`Fast`]'s bits; beyond, garbage, and the kernels flag
/// every input that could lead there (the methods' arguments are bounded on valid points). tanh
/// and atanh stay [`Fast`]'s (the libm's tanh, `atanh_odd`'s ln_1p): a call per value.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
#[repr(transparent)]
pub(crate) struct Lane(pub f64);

macro_rules! lane_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for Lane {
            type Output = Lane;
            #[inline(always)]
            fn $f(self, o: Lane) -> Lane {
                Lane(self.0 $op o.0)
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl Neg for Lane {
    type Output = Lane;
    #[inline(always)]
    fn neg(self) -> Lane {
        Lane(-self.0)
    }
}

impl Real for Lane {
    #[inline(always)]
    fn cst(c: f64) -> Self {
        Lane(c)
    }
    #[inline(always)]
    fn value(self) -> f64 {
        self.0
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Lane(self.0.sqrt())
    }
    #[inline(always)]
    fn sin(self) -> Self {
        Lane(sin_cos_nofallback(self.0).0)
    }
    #[inline(always)]
    fn cos(self) -> Self {
        Lane(sin_cos_nofallback(self.0).1)
    }
    /// fastmath's tan: sin / cos.
    #[inline(always)]
    fn tan(self) -> Self {
        let (s, c) = sin_cos_nofallback(self.0);
        Lane(s / c)
    }
    /// fastmath's asin: atan2(x, sqrt((1 - x)(1 + x))), NaN beyond |x| = 1, as a select.
    #[inline(always)]
    fn asin(self) -> Self {
        let x = self.0;
        let c = ((1.0 - x) * (1.0 + x)).sqrt();
        Lane(pick(mask(x.abs() > 1.0), f64::NAN, atan2_nofallback(x, c)))
    }
    /// fastmath's acos: atan2(sqrt((1 - x)(1 + x)), x), NaN beyond |x| = 1, as a select.
    #[inline(always)]
    fn acos(self) -> Self {
        let x = self.0;
        let s = ((1.0 - x) * (1.0 + x)).sqrt();
        Lane(pick(mask(x.abs() > 1.0), f64::NAN, atan2_nofallback(s, x)))
    }
    /// fastmath's atan: atan2(x, 1).
    #[inline(always)]
    fn atan(self) -> Self {
        Lane(atan2_nofallback(self.0, 1.0))
    }
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        Lane(atan2_nofallback(self.0, x.0))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Lane(self.0.abs())
    }
    #[inline(always)]
    fn hypot(self, o: Self) -> Self {
        Lane(hypot_select(self.0, o.0))
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = sin_cos_nofallback(self.0);
        (Lane(s), Lane(c))
    }
    #[inline(always)]
    fn tanh(self) -> Self {
        Lane(Fast(self.0).tanh().0)
    }
    #[inline(always)]
    fn atanh(self) -> Self {
        Lane(Fast(self.0).atanh().0)
    }
}

/// `-v` where `m` is all ones, `v` where zero (a sign flip: `-v`'s bits).
#[inline(always)]
fn negate_if(m: u64, v: f64) -> f64 {
    f64::from_bits(v.to_bits() ^ (m & (1u64 << 63)))
}

/// [`crate::cube::face_of`] for a finite non-zero direction, with blends instead of branches:
/// the same face (the same ties), the same (sc, tc, ma) (sign flips and a permutation of the
/// components, ma = the largest magnitude) and the same (sc / ma + 0, tc / ma + 0), clamped.
#[inline(always)]
fn face_select(x: Lane, y: Lane, z: Lane) -> (u8, Lane, Lane) {
    let (x, y, z) = (x.0, y.0, z.0);
    let (ax, ay, az) = (x.abs(), y.abs(), z.abs());
    let xm = ax >= ay && ax >= az;
    let ym = !xm && ay >= az;
    let zm = !xm && !ym;
    let (mx, my) = (mask(xm), mask(ym));
    let major = pick(mx, x, pick(my, y, z));
    let pos = major >= 0.0;
    let ma = pick(mx, ax, pick(my, ay, az));
    // the table of crate::cube: +X (-z, -y), -X (z, -y), +Y (x, z), -Y (x, -z), +Z (x, -y), -Z (-x, -y)
    let sc = negate_if(mask((xm && pos) || (zm && !pos)), pick(mx, z, x));
    let tc = negate_if(mask(!(ym && pos)), pick(my, z, y));
    let face = 2 * (ym as u8 + 2 * zm as u8) + !pos as u8;
    let (s, t) = clamp_square(Lane(sc / ma + 0.0), Lane(tc / ma + 0.0));
    (face, s, t)
}

/// [`crate::cube::direction_of`] for faces 0..5, with blends instead of the match (the same
/// values: +-1, the coordinates, and 0 - v for the negated ones).
#[inline(always)]
fn direction_select(face: u8, s: Lane, t: Lane) -> (Lane, Lane, Lane) {
    let (s, t) = (s.0, t.0);
    let (ns, nt) = (0.0 - s, 0.0 - t);
    let is = |k: u8| mask(face == k);
    let x = pick(is(0), 1.0, pick(is(1), -1.0, pick(is(5), ns, s)));
    let y = pick(is(2), 1.0, pick(is(3), -1.0, nt));
    let z = pick(is(0), ns, pick(is(1), s, pick(is(2), t, pick(is(3), nt, pick(is(4), 1.0, -1.0)))));
    (Lane(x), Lane(y), Lane(z))
}

/// The fast pass forward, its first step (the same for every method): (lon, lat) in radians ->
/// the longitude's sine and cosine (the first half of [`crate::layout::octahedral::lonlat_to_vector`]
/// on [`Lane`]) and the latitude, and whether the point needs the generic code instead (then the
/// values are garbage): non-finite input, |lat| beyond pi/2 (snapped or refused by
/// `forward_centre`), a longitude reduced through the libm (beyond 8 pi).
#[inline(always)]
fn longitude_lane(lon: f64, lat: f64) -> (f64, f64, f64, bool) {
    let odd = !(lon.abs() <= 8.0 * PI) || !(lat.abs() <= FRAC_PI_2);
    let (sl, cl) = sin_cos_lon(Lane(lon));
    (sl.0, cl.0, lat, odd)
}

/// The second step: the direction (the rest of `lonlat_to_vector`).
#[inline(always)]
fn vector_lane(sl: f64, cl: f64, lat: f64) -> (f64, f64, f64) {
    let (x, y, z) = vector_of(Lane(sl), Lane(cl), Lane(lat));
    (x.0, y.0, z.0)
}

/// The fast pass forward of method `I` (its index in [`CUBE_METHODS`]), its second step:
/// [`Mapping::forward_cube`]'s operations on [`Lane`] from the direction up to the face's
/// gnomonic point (for a method with faces of its own, all of them). [`face_lane`] does the
/// rest, in a loop of its own.
#[inline(always)]
fn forward_lane<const I: usize>(c: f64, x: f64, y: f64, z: f64) -> (u8, f64, f64) {
    let method: CubeMethod = const { CUBE_METHODS[I].method };
    let (x, y, z) = (Lane(x), Lane(y), Lane(z));
    let (face, a, b) = if const { CUBE_METHODS[I].own_faces } {
        method.forward(x, y, z, c)
    } else {
        face_select(x, y, z)
    };
    (face, a.0, b.0)
}

/// The forward's second step for method `I`: the face's gnomonic point -> its map point
/// ([`CubeMethod::face_forward`] on [`Lane`]; nothing for a method with faces of its own). A loop
/// of its own: a method whose face map does not vectorise (libm calls: tanh, atanh) leaves the
/// first step's loop vectorised.
#[inline(always)]
fn face_lane<const I: usize>(c: f64, s: f64, t: f64) -> (f64, f64) {
    let method: CubeMethod = const { CUBE_METHODS[I].method };
    if const { CUBE_METHODS[I].own_faces } {
        return (s, t);
    }
    let (a, b) = method.face_forward(Lane(s), Lane(t), c);
    (a.0, b.0)
}

/// The fast pass inverse of method `I`, its first step: [`Mapping::inverse_cube`]'s operations on
/// [`Lane`] up to the face's gnomonic point (for a method with faces of its own, the map point
/// snapped onto the square), and whether the point needs the generic code (a face above 5, a
/// map point outside the square by the 4-ulp rule, NaN). [`direction_lane`] and the steps after
/// it do the rest, each in a loop of its own.
#[inline(always)]
fn inverse_lane<const I: usize>(c: f64, face: u8, a: f64, b: f64) -> (f64, f64, bool) {
    let method: CubeMethod = const { CUBE_METHODS[I].method };
    let odd = face > 5 || !near_square(a, b);
    let (a, b) = clamp_square(Lane(a), Lane(b));
    let (s, t) = if const { CUBE_METHODS[I].own_faces } { (a, b) } else { method.face_inverse(a, b, c) };
    (s.0, t.0, odd)
}

/// The inverse's second step for method `I`: the face's point -> its direction (for a method
/// with faces of its own, the map point -> the direction), a zero component made +0 (as
/// `Mapping::inverse_cube_vector`).
#[inline(always)]
fn direction_lane<const I: usize>(c: f64, face: u8, s: f64, t: f64) -> (f64, f64, f64) {
    let method: CubeMethod = const { CUBE_METHODS[I].method };
    let (s, t) = (Lane(s), Lane(t));
    let (x, y, z) = if const { CUBE_METHODS[I].own_faces } {
        method.inverse(face, s, t, c)
    } else {
        direction_select(face, s, t)
    };
    (x.0 + 0.0, y.0 + 0.0, z.0 + 0.0)
}

/// The third step (the same for every method): the latitude of a direction in radians, clamped
/// (north-centred, no ellipsoid: `from_centre`), and the direction's distance from the axis.
#[inline(always)]
fn latitude_lane(x: f64, y: f64, z: f64) -> (f64, f64) {
    let h = Lane(x).hypot(Lane(y));
    (clamp_lat(Lane(z).atan2(h)).0, h.0)
}

/// The fourth step: the longitude, 0 on the axis and at the poles, wrapped into (-pi, pi].
#[inline(always)]
fn longitude_of(x: f64, y: f64, h: f64, lat: f64) -> f64 {
    let lon = Lane(pick(mask(h == 0.0), 0.0, atan2_nofallback(y, x)));
    pick(mask(lat.abs() == FRAC_PI_2), 0.0, wrap_lon(lon).0)
}

/// The points of one block of the fast passes: small enough that its intermediate arrays stay in
/// the first-level cache, large enough that each step's loop runs long.
const BLOCK: usize = 256;

/// The passes of the forward over one chunk (at most [`CHUNK`] points), block by block: `vector`
/// for every point of the block (into the block's arrays), [`vector_lane`] on its result, `fast`
/// on that, `then` on that (in place), then `exact` for the flagged points. Each step is a loop of
/// its own: one loop of all of them holds more operations than the CPU's reorder window, so its
/// long dependency chains (sine and cosine, face, division) run one point after another; short
/// loops overlap several points' chains.
#[inline(always)]
fn forward_chunk<V, F, G, E>(lon: &[f64], lat: &[f64], face: &mut [u8], x: &mut [f64], y: &mut [f64], vector: &V, fast: &F, then: &G, exact: &E)
where
    V: Fn(f64, f64) -> (f64, f64, f64, bool),
    F: Fn(f64, f64, f64) -> (u8, f64, f64),
    G: Fn(f64, f64) -> (f64, f64),
    E: Fn(f64, f64) -> (u8, f64, f64),
{
    let n = lon.len().min(lat.len()).min(face.len()).min(x.len()).min(y.len());
    let mut flags = [false; CHUNK];
    let flags = &mut flags[..n];
    let (mut vx, mut vy, mut vz) = ([0.0; BLOCK], [0.0; BLOCK], [0.0; BLOCK]);
    for start in (0..n).step_by(BLOCK) {
        let k = BLOCK.min(n - start);
        let (lon, lat, flags) = (&lon[start..start + k], &lat[start..start + k], &mut flags[start..start + k]);
        let (vx, vy, vz) = (&mut vx[..k], &mut vy[..k], &mut vz[..k]);
        for i in 0..k {
            (vx[i], vy[i], vz[i], flags[i]) = vector(lon[i], lat[i]);
        }
        for i in 0..k {
            (vx[i], vy[i], vz[i]) = vector_lane(vx[i], vy[i], vz[i]);
        }
        let (face, x, y) = (&mut face[start..start + k], &mut x[start..start + k], &mut y[start..start + k]);
        for i in 0..k {
            (face[i], x[i], y[i]) = fast(vx[i], vy[i], vz[i]);
        }
    }
    for i in 0..n {
        (x[i], y[i]) = then(x[i], y[i]);
    }
    for i in 0..n {
        if flags[i] {
            (face[i], x[i], y[i]) = exact(lon[i], lat[i]);
        }
    }
}

/// The passes of the inverse over one chunk, block by block as [`forward_chunk`]: `fast` for
/// every point of the block, `direction` on its result, [`latitude_lane`] and [`longitude_of`]
/// on that, `out` on the (lon, lat) (the degrees), then `exact` for the flagged points.
#[inline(always)]
fn inverse_chunk<F, D, O, E>(face: &[u8], x: &[f64], y: &[f64], lon: &mut [f64], lat: &mut [f64], fast: &F, direction: &D, out: &O, exact: &E)
where
    F: Fn(u8, f64, f64) -> (f64, f64, bool),
    D: Fn(u8, f64, f64) -> (f64, f64, f64),
    O: Fn(f64, f64) -> (f64, f64),
    E: Fn(u8, f64, f64) -> (f64, f64),
{
    let n = face.len().min(x.len()).min(y.len()).min(lon.len()).min(lat.len());
    let mut flags = [false; CHUNK];
    let flags = &mut flags[..n];
    let (mut vx, mut vy, mut vz) = ([0.0; BLOCK], [0.0; BLOCK], [0.0; BLOCK]);
    for start in (0..n).step_by(BLOCK) {
        let k = BLOCK.min(n - start);
        let (face, x, y, flags) = (&face[start..start + k], &x[start..start + k], &y[start..start + k], &mut flags[start..start + k]);
        let (vx, vy, vz) = (&mut vx[..k], &mut vy[..k], &mut vz[..k]);
        for i in 0..k {
            (vx[i], vy[i], flags[i]) = fast(face[i], x[i], y[i]);
        }
        for i in 0..k {
            (vx[i], vy[i], vz[i]) = direction(face[i], vx[i], vy[i]);
        }
        let (lon, lat) = (&mut lon[start..start + k], &mut lat[start..start + k]);
        for i in 0..k {
            (lat[i], lon[i]) = latitude_lane(vx[i], vy[i], vz[i]);
        }
        for i in 0..k {
            lon[i] = longitude_of(vx[i], vy[i], lon[i], lat[i]);
        }
        for i in 0..k {
            (lon[i], lat[i]) = out(lon[i], lat[i]);
        }
    }
    for i in 0..n {
        if flags[i] {
            (lon[i], lat[i]) = exact(face[i], x[i], y[i]);
        }
    }
}

/// [`forward_chunk`] compiled for AVX2 + FMA.
///
/// # Safety
/// The CPU must have AVX2 and FMA ([`simd::avx2`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn forward_chunk_avx2<V, F, G, E>(lon: &[f64], lat: &[f64], face: &mut [u8], x: &mut [f64], y: &mut [f64], vector: &V, fast: &F, then: &G, exact: &E)
where
    V: Fn(f64, f64) -> (f64, f64, f64, bool),
    F: Fn(f64, f64, f64) -> (u8, f64, f64),
    G: Fn(f64, f64) -> (f64, f64),
    E: Fn(f64, f64) -> (u8, f64, f64),
{
    forward_chunk(lon, lat, face, x, y, vector, fast, then, exact)
}

/// [`inverse_chunk`] compiled for AVX2 + FMA.
///
/// # Safety
/// The CPU must have AVX2 and FMA ([`simd::avx2`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn inverse_chunk_avx2<F, D, O, E>(face: &[u8], x: &[f64], y: &[f64], lon: &mut [f64], lat: &mut [f64], fast: &F, direction: &D, out: &O, exact: &E)
where
    F: Fn(u8, f64, f64) -> (f64, f64, bool),
    D: Fn(u8, f64, f64) -> (f64, f64, f64),
    O: Fn(f64, f64) -> (f64, f64),
    E: Fn(u8, f64, f64) -> (f64, f64),
{
    inverse_chunk(face, x, y, lon, lat, fast, direction, out, exact)
}

/// `$base(args)` from its AVX2 + FMA copy `$avx2` where the CPU has it ([`simd::avx2`]), else the
/// baseline copy (in a chunk's closure: the AVX2 call returns from it).
macro_rules! avx2_or_baseline {
    ($base:ident, $avx2:ident, ($($arg:expr),*)) => {{
        #[cfg(target_arch = "x86_64")]
        if simd::avx2() {
            // SAFETY: the CPU has AVX2 and FMA, checked at run time.
            unsafe { $avx2($($arg),*) };
            return;
        }
        $base($($arg),*)
    }};
}

/// The closure itself, in an argument position where it can carry `#[inline(always)]` (as
/// `super::hemi::inlined`): the fast pass must inline into the loop for it to vectorise.
#[inline(always)]
fn vec_inlined<F: Fn(f64, f64) -> (f64, f64, f64, bool)>(f: F) -> F {
    f
}

/// [`vec_inlined`] for the forward's face step.
#[inline(always)]
fn fwd_inlined<F: Fn(f64, f64, f64) -> (u8, f64, f64)>(f: F) -> F {
    f
}

/// [`fwd_inlined`] for the forward's second step.
#[inline(always)]
fn two_inlined<F: Fn(f64, f64) -> (f64, f64)>(f: F) -> F {
    f
}

/// [`fwd_inlined`] for the inverse's second step.
#[inline(always)]
fn dir_inlined<F: Fn(u8, f64, f64) -> (f64, f64, f64)>(f: F) -> F {
    f
}

/// [`fwd_inlined`] for the inverse's fast pass.
#[inline(always)]
fn inv_inlined<F: Fn(u8, f64, f64) -> (f64, f64, bool)>(f: F) -> F {
    f
}

/// The forward slice kernel of method `I` (see the module doc); `m` is a north-centred
/// spherical `cube/` mapping of that method, `c` its parameter.
fn forward_kernel<const I: usize>(m: &Mapping, c: f64, lon: &[f64], lat: &[f64], face: &mut [u8], x: &mut [f64], y: &mut [f64], degrees: bool) -> Result<(), LengthMismatch> {
    let exact = |p: f64, q: f64| forward_point(m, p, q);
    let radians = vec_inlined(#[inline(always)] |p: f64, q: f64| longitude_lane(p, q));
    let deg = vec_inlined(#[inline(always)] |p: f64, q: f64| {
        let (p, q) = sphere_in(p, q, true);
        longitude_lane(p, q)
    });
    let fast = fwd_inlined(#[inline(always)] |x: f64, y: f64, z: f64| forward_lane::<I>(c, x, y, z));
    let deg_exact = |p: f64, q: f64| {
        let (p, q) = sphere_in(p, q, true);
        forward_point(m, p, q)
    };
    let then = two_inlined(#[inline(always)] |s: f64, t: f64| face_lane::<I>(c, s, t));
    run23(lon, lat, face, x, y, |lon, lat, face, x, y| {
        if degrees {
            avx2_or_baseline!(forward_chunk, forward_chunk_avx2, (lon, lat, face, x, y, &deg, &fast, &then, &deg_exact))
        } else {
            avx2_or_baseline!(forward_chunk, forward_chunk_avx2, (lon, lat, face, x, y, &radians, &fast, &then, &exact))
        }
    })
}

/// The inverse slice kernel of method `I`.
fn inverse_kernel<const I: usize>(m: &Mapping, c: f64, face: &[u8], x: &[f64], y: &[f64], lon: &mut [f64], lat: &mut [f64], degrees: bool) -> Result<(), LengthMismatch> {
    let exact = |f: u8, a: f64, b: f64| inverse_point(m, f, a, b);
    let fast = inv_inlined(#[inline(always)] |f: u8, a: f64, b: f64| inverse_lane::<I>(c, f, a, b));
    let direction = dir_inlined(#[inline(always)] |f: u8, s: f64, t: f64| direction_lane::<I>(c, f, s, t));
    let radians = two_inlined(#[inline(always)] |p: f64, q: f64| (p, q));
    let deg = two_inlined(#[inline(always)] |p: f64, q: f64| sphere_out(p, q, true));
    let deg_exact = |f: u8, a: f64, b: f64| {
        let (p, q) = inverse_point(m, f, a, b);
        sphere_out(p, q, true)
    };
    run32(face, x, y, lon, lat, |face, x, y, lon, lat| {
        if degrees {
            avx2_or_baseline!(inverse_chunk, inverse_chunk_avx2, (face, x, y, lon, lat, &fast, &direction, &deg, &deg_exact))
        } else {
            avx2_or_baseline!(inverse_chunk, inverse_chunk_avx2, (face, x, y, lon, lat, &fast, &direction, &radians, &exact))
        }
    })
}

/// The fast pass forward of a direction (x, y, z): does it need the generic code? Non-finite
/// components, the zero vector, and a largest component beyond 2^+-500 (where the methods'
/// squares and the branch-free functions' ranges could fail) do.
#[inline(always)]
fn odd_direction(x: f64, y: f64, z: f64) -> bool {
    let (ax, ay, az) = (x.abs(), y.abs(), z.abs());
    // each component on its own: f64::max would pass a NaN over
    !(ax <= HUGE_RANGE.1 && ay <= HUGE_RANGE.1 && az <= HUGE_RANGE.1) || ax.max(ay).max(az) < HUGE_RANGE.0
}

/// The range of the largest component that [`odd_direction`] leaves to the fast pass.
const HUGE_RANGE: (f64, f64) = (3.054936363499605e-151, 3.273390607896142e150); // 2^-500, 2^500

/// The passes of the forward of directions over one chunk, block by block: `fast` for every point (with
/// [`odd_direction`]'s flag), `then` on its result (in place), then `exact` for the flagged ones.
#[inline(always)]
fn forward_xyz_chunk<F, G, E>(x: &[f64], y: &[f64], z: &[f64], face: &mut [u8], a: &mut [f64], b: &mut [f64], fast: &F, then: &G, exact: &E)
where
    F: Fn(f64, f64, f64) -> (u8, f64, f64),
    G: Fn(f64, f64) -> (f64, f64),
    E: Fn(f64, f64, f64) -> (u8, f64, f64),
{
    let n = x.len().min(y.len()).min(z.len()).min(face.len()).min(a.len()).min(b.len());
    let mut flags = [false; CHUNK];
    let flags = &mut flags[..n];
    for start in (0..n).step_by(BLOCK) {
        let k = BLOCK.min(n - start);
        let (x, y, z, flags) = (&x[start..start + k], &y[start..start + k], &z[start..start + k], &mut flags[start..start + k]);
        let (face, a, b) = (&mut face[start..start + k], &mut a[start..start + k], &mut b[start..start + k]);
        for i in 0..k {
            (face[i], a[i], b[i]) = fast(x[i], y[i], z[i]);
            flags[i] = odd_direction(x[i], y[i], z[i]);
        }
        for i in 0..k {
            (a[i], b[i]) = then(a[i], b[i]);
        }
    }
    for i in 0..n {
        if flags[i] {
            (face[i], a[i], b[i]) = exact(x[i], y[i], z[i]);
        }
    }
}

/// The inverse to unit vectors over one chunk, block by block: `fast` for every point, `unit`
/// on its result, then `exact` for the flagged points.
#[inline(always)]
fn inverse_xyz_chunk<F, U, E>(face: &[u8], a: &[f64], b: &[f64], ox: &mut [f64], oy: &mut [f64], oz: &mut [f64], fast: &F, unit: &U, exact: &E)
where
    F: Fn(u8, f64, f64) -> (f64, f64, bool),
    U: Fn(u8, f64, f64) -> (f64, f64, f64),
    E: Fn(u8, f64, f64) -> (f64, f64, f64),
{
    let n = face.len().min(a.len()).min(b.len()).min(ox.len()).min(oy.len()).min(oz.len());
    let mut flags = [false; CHUNK];
    let flags = &mut flags[..n];
    for start in (0..n).step_by(BLOCK) {
        let k = BLOCK.min(n - start);
        let (face, a, b, flags) = (&face[start..start + k], &a[start..start + k], &b[start..start + k], &mut flags[start..start + k]);
        let (ox, oy, oz) = (&mut ox[start..start + k], &mut oy[start..start + k], &mut oz[start..start + k]);
        for i in 0..k {
            (ox[i], oy[i], flags[i]) = fast(face[i], a[i], b[i]);
        }
        for i in 0..k {
            (ox[i], oy[i], oz[i]) = unit(face[i], ox[i], oy[i]);
        }
    }
    for i in 0..n {
        if flags[i] {
            (ox[i], oy[i], oz[i]) = exact(face[i], a[i], b[i]);
        }
    }
}

/// [`forward_xyz_chunk`] compiled for AVX2 + FMA.
///
/// # Safety
/// The CPU must have AVX2 and FMA ([`simd::avx2`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn forward_xyz_chunk_avx2<F, G, E>(x: &[f64], y: &[f64], z: &[f64], face: &mut [u8], a: &mut [f64], b: &mut [f64], fast: &F, then: &G, exact: &E)
where
    F: Fn(f64, f64, f64) -> (u8, f64, f64),
    G: Fn(f64, f64) -> (f64, f64),
    E: Fn(f64, f64, f64) -> (u8, f64, f64),
{
    forward_xyz_chunk(x, y, z, face, a, b, fast, then, exact)
}

/// [`inverse_xyz_chunk`] compiled for AVX2 + FMA.
///
/// # Safety
/// The CPU must have AVX2 and FMA ([`simd::avx2`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn inverse_xyz_chunk_avx2<F, U, E>(face: &[u8], a: &[f64], b: &[f64], ox: &mut [f64], oy: &mut [f64], oz: &mut [f64], fast: &F, unit: &U, exact: &E)
where
    F: Fn(u8, f64, f64) -> (f64, f64, bool),
    U: Fn(u8, f64, f64) -> (f64, f64, f64),
    E: Fn(u8, f64, f64) -> (f64, f64, f64),
{
    inverse_xyz_chunk(face, a, b, ox, oy, oz, fast, unit, exact)
}

/// The face's point -> the unit vector (the direction of [`direction_lane`] without its +0,
/// divided by its length), as `inverse_cube_xyz_f64`'s generic loop.
#[inline(always)]
fn unit_lane<const I: usize>(c: f64, face: u8, s: f64, t: f64) -> (f64, f64, f64) {
    let method: CubeMethod = const { CUBE_METHODS[I].method };
    let (s, t) = (Lane(s), Lane(t));
    let (x, y, z) = if const { CUBE_METHODS[I].own_faces } {
        method.inverse(face, s, t, c)
    } else {
        direction_select(face, s, t)
    };
    let n = x.hypot(y).hypot(z);
    ((x / n).0, (y / n).0, (z / n).0)
}

/// The forward slice kernel of method `I` for directions (north-centred, no ellipsoid).
fn forward_xyz_kernel<const I: usize>(c: f64, x: &[f64], y: &[f64], z: &[f64], face: &mut [u8], a: &mut [f64], b: &mut [f64]) -> Result<(), LengthMismatch> {
    let method: CubeMethod = const { CUBE_METHODS[I].method };
    let exact = |p: f64, q: f64, r: f64| {
        let (f, Fast(u), Fast(v)) = method.forward(Fast(p), Fast(q), Fast(r), c);
        (f, u, v)
    };
    let fast = fwd_inlined(#[inline(always)] |p: f64, q: f64, r: f64| forward_lane::<I>(c, p, q, r));
    let then = two_inlined(#[inline(always)] |s: f64, t: f64| face_lane::<I>(c, s, t));
    run3(x, y, z, face, a, b, |x, y, z, face, a, b| {
        avx2_or_baseline!(forward_xyz_chunk, forward_xyz_chunk_avx2, (x, y, z, face, a, b, &fast, &then, &exact))
    })
}

/// The inverse slice kernel of method `I` to unit vectors.
fn inverse_xyz_kernel<const I: usize>(c: f64, face: &[u8], a: &[f64], b: &[f64], ox: &mut [f64], oy: &mut [f64], oz: &mut [f64]) -> Result<(), LengthMismatch> {
    let method: CubeMethod = const { CUBE_METHODS[I].method };
    let exact = |f: u8, p: f64, q: f64| match crate::domain::snap_square(p, q) {
        Some((p, q)) if f <= 5 => {
            let (x, y, z) = method.inverse(f, Fast(p), Fast(q), c);
            let n = x.hypot(y).hypot(z);
            ((x / n).0, (y / n).0, (z / n).0)
        }
        _ => (f64::NAN, f64::NAN, f64::NAN),
    };
    let fast = inv_inlined(#[inline(always)] |f: u8, p: f64, q: f64| inverse_lane::<I>(c, f, p, q));
    let unit = dir_inlined(#[inline(always)] |f: u8, s: f64, t: f64| unit_lane::<I>(c, f, s, t));
    run3(face, a, b, ox, oy, oz, |face, a, b, ox, oy, oz| {
        avx2_or_baseline!(inverse_xyz_chunk, inverse_xyz_chunk_avx2, (face, a, b, ox, oy, oz, &fast, &unit, &exact))
    })
}

/// Four f64 arrays of `n` points for `body` (the f32 slices' inputs and outputs in f64).
fn with_f64_buffers(n: usize, body: impl FnOnce(&mut [f64], &mut [f64], &mut [f64], &mut [f64])) {
    let mut buf = vec![0.0; 4 * n];
    let (a, rest) = buf.split_at_mut(n);
    let (b, rest) = rest.split_at_mut(n);
    let (c, d) = rest.split_at_mut(n);
    body(a, b, c, d)
}

/// One catalogue row's slice kernels.
struct Kernels {
    forward: fn(&Mapping, f64, &[f64], &[f64], &mut [u8], &mut [f64], &mut [f64], bool) -> Result<(), LengthMismatch>,
    inverse: fn(&Mapping, f64, &[u8], &[f64], &[f64], &mut [f64], &mut [f64], bool) -> Result<(), LengthMismatch>,
    forward_xyz: fn(f64, &[f64], &[f64], &[f64], &mut [u8], &mut [f64], &mut [f64]) -> Result<(), LengthMismatch>,
    inverse_xyz: fn(f64, &[u8], &[f64], &[f64], &mut [f64], &mut [f64], &mut [f64]) -> Result<(), LengthMismatch>,
}

/// The kernels of every catalogue row, by its index (the rows themselves are not named here).
macro_rules! kernels_by_index {
    ($($i:literal)*) => {
        [$(Kernels {
            forward: forward_kernel::<$i>,
            inverse: inverse_kernel::<$i>,
            forward_xyz: forward_xyz_kernel::<$i>,
            inverse_xyz: inverse_xyz_kernel::<$i>,
        }),*]
    };
}
static KERNELS: [Kernels; CUBE_METHODS.len()] = kernels_by_index!(0 1 2 3 4 5 6 7 8 9 10 11 12 13 14);

/// The fast kernels of a mapping and its parameter: a north-centred spherical `cube/` mapping.
fn fast_kernels(m: &Mapping) -> Option<(&'static Kernels, f64)> {
    match m.layout {
        Layout::Cube(method, c) if m.aspect == Aspect::North && m.ellipsoid.is_none() => {
            let i = CUBE_METHODS.iter().position(|r| r.method == method)?;
            Some((&KERNELS[i], c))
        }
        _ => None,
    }
}

impl Mapping {
    fn is_cube(&self) -> bool {
        matches!(self.layout, Layout::Cube(..))
    }

    /// `cube/` forward on f64 slices: (lon, lat) -> (face, x, y); sphere inputs in radians, or
    /// degrees if `degrees`. Out of the domain (and for a mapping of another family): face
    /// [`NO_FACE`], x and y NaN.
    pub fn forward_cube_f64(&self, lon: &[f64], lat: &[f64], face: &mut [u8], x: &mut [f64], y: &mut [f64], degrees: bool) -> Result<(), LengthMismatch> {
        if let Some((k, c)) = fast_kernels(self) {
            return (k.forward)(self, c, lon, lat, face, x, y, degrees);
        }
        let cube = self.is_cube();
        run23(lon, lat, face, x, y, |lon, lat, face, x, y| {
            for i in 0..lon.len().min(lat.len()).min(face.len()).min(x.len()).min(y.len()) {
                let (p, q) = sphere_in(lon[i], lat[i], degrees);
                (face[i], x[i], y[i]) = if cube { forward_point(self, p, q) } else { (NO_FACE, f64::NAN, f64::NAN) };
            }
        })
    }

    /// `cube/` inverse on f64 slices: (face, x, y) -> (lon, lat), in radians or degrees. NaN for a
    /// face above 5 and a point outside the closed square.
    pub fn inverse_cube_f64(&self, face: &[u8], x: &[f64], y: &[f64], lon: &mut [f64], lat: &mut [f64], degrees: bool) -> Result<(), LengthMismatch> {
        if let Some((k, c)) = fast_kernels(self) {
            return (k.inverse)(self, c, face, x, y, lon, lat, degrees);
        }
        run32(face, x, y, lon, lat, |face, x, y, lon, lat| {
            for i in 0..face.len().min(x.len()).min(y.len()).min(lon.len()).min(lat.len()) {
                let (p, q) = inverse_point(self, face[i], x[i], y[i]);
                (lon[i], lat[i]) = sphere_out(p, q, degrees);
            }
        })
    }

    /// `cube/` forward on f32 slices (computed in f64 from the f32 values, rounded once).
    pub fn forward_cube_f32(&self, lon: &[f32], lat: &[f32], face: &mut [u8], x: &mut [f32], y: &mut [f32], degrees: bool) -> Result<(), LengthMismatch> {
        if let Some((k, c)) = fast_kernels(self) {
            // the f64 kernel on the chunk's points as the loop below takes them (the same bits)
            return run23(lon, lat, face, x, y, |lon, lat, face, x, y| {
                let n = lon.len().min(lat.len()).min(face.len()).min(x.len()).min(y.len());
                with_f64_buffers(n, |p, q, a, b| {
                    for i in 0..n {
                        (p[i], q[i]) = sphere_in_f32(lon[i], lat[i], degrees);
                    }
                    let _ = (k.forward)(self, c, p, q, &mut face[..n], a, b, false);
                    for i in 0..n {
                        (x[i], y[i]) = (a[i] as f32, b[i] as f32);
                    }
                })
            });
        }
        let cube = self.is_cube();
        run23(lon, lat, face, x, y, |lon, lat, face, x, y| {
            for i in 0..lon.len().min(lat.len()).min(face.len()).min(x.len()).min(y.len()) {
                let (p, q) = sphere_in_f32(lon[i], lat[i], degrees);
                let (f, a, b) = if cube { forward_point(self, p, q) } else { (NO_FACE, f64::NAN, f64::NAN) };
                (face[i], x[i], y[i]) = (f, a as f32, b as f32);
            }
        })
    }

    /// `cube/` inverse on f32 slices (the f32 map point within 4 f32 ulp of the square is on it).
    pub fn inverse_cube_f32(&self, face: &[u8], x: &[f32], y: &[f32], lon: &mut [f32], lat: &mut [f32], degrees: bool) -> Result<(), LengthMismatch> {
        let slack = crate::domain::square_slack(f32::EPSILON as f64);
        let snap = |a: f32, b: f32| {
            let (a, b) = (a as f64, b as f64);
            if a.abs() <= slack && b.abs() <= slack {
                (a.clamp(-1.0, 1.0), b.clamp(-1.0, 1.0))
            } else {
                (f64::NAN, f64::NAN)
            }
        };
        if let Some((k, c)) = fast_kernels(self) {
            // the f64 kernel on the chunk's points as the loop below takes them (the same bits)
            return run32(face, x, y, lon, lat, |face, x, y, lon, lat| {
                let n = face.len().min(x.len()).min(y.len()).min(lon.len()).min(lat.len());
                with_f64_buffers(n, |a, b, p, q| {
                    for i in 0..n {
                        (a[i], b[i]) = snap(x[i], y[i]);
                    }
                    let _ = (k.inverse)(self, c, &face[..n], a, b, p, q, degrees);
                    for i in 0..n {
                        (lon[i], lat[i]) = (lon_f32(p[i], degrees), q[i] as f32);
                    }
                })
            });
        }
        run32(face, x, y, lon, lat, |face, x, y, lon, lat| {
            for i in 0..face.len().min(x.len()).min(y.len()).min(lon.len()).min(lat.len()) {
                let (a, b) = snap(x[i], y[i]);
                let (p, q) = inverse_point(self, face[i], a, b);
                let (p, q) = sphere_out(p, q, degrees);
                (lon[i], lat[i]) = (lon_f32(p, degrees), q as f32);
            }
        })
    }

    /// `cube/` forward of unit vectors (any finite non-zero vector; f64): (x, y, z) -> (face, a, b).
    /// The zero vector and non-finite components give [`NO_FACE`] and NaN. A north-centred
    /// spherical map takes the direction itself (no detour through (lon, lat)).
    pub fn forward_cube_xyz_f64(&self, x: &[f64], y: &[f64], z: &[f64], face: &mut [u8], a: &mut [f64], b: &mut [f64]) -> Result<(), LengthMismatch> {
        if let Some((k, c)) = fast_kernels(self) {
            return (k.forward_xyz)(c, x, y, z, face, a, b);
        }
        // other aspects and the ellipsoid: through (lon, lat)
        let cube = self.is_cube();
        run3(x, y, z, face, a, b, |x, y, z, face, a, b| {
            for i in 0..x.len().min(y.len()).min(z.len()).min(face.len()).min(a.len()).min(b.len()) {
                (face[i], a[i], b[i]) = if cube {
                    let (lon, lat) = super::xyz_to_lonlat(x[i], y[i], z[i]);
                    forward_point(self, lon, lat)
                } else {
                    (NO_FACE, f64::NAN, f64::NAN)
                };
            }
        })
    }

    /// `cube/` inverse to unit vectors (f64): (face, a, b) -> (x, y, z), normalised (a north-centred
    /// spherical map: the face's direction divided by its length, [`crate::fastmath::hypot`]).
    pub fn inverse_cube_xyz_f64(&self, face: &[u8], a: &[f64], b: &[f64], ox: &mut [f64], oy: &mut [f64], oz: &mut [f64]) -> Result<(), LengthMismatch> {
        if let Some((k, c)) = fast_kernels(self) {
            return (k.inverse_xyz)(c, face, a, b, ox, oy, oz);
        }
        run3(face, a, b, ox, oy, oz, |face, a, b, ox, oy, oz| {
            for i in 0..face.len().min(a.len()).min(b.len()).min(ox.len()).min(oy.len()).min(oz.len()) {
                let (lon, lat) = inverse_point(self, face[i], a[i], b[i]);
                (ox[i], oy[i], oz[i]) = if lon.is_nan() { (f64::NAN, f64::NAN, f64::NAN) } else { super::lonlat_to_xyz(lon, lat) };
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

    use crate::cube::{direction_of, test_lcg, CUBE_METHODS, NO_FACE};
    use crate::mapping::Mapping;
    use crate::real::{Fast, Real};

    /// Bits equal, or both NaN.
    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    /// Sphere points: uniform ones, the poles, the equator and the seam meridians (with +-0),
    /// the directions of the cube's face centres, edges and corners and of points of the face
    /// edges, a longitude beyond 8 pi, latitudes just past the poles (the 4-ulp slack and
    /// beyond), NaN and infinities.
    fn sphere_points() -> (Vec<f64>, Vec<f64>) {
        let (mut lon, mut lat) = (vec![], vec![]);
        let mut st = 99;
        for _ in 0..20_000 {
            lon.push(test_lcg(&mut st) * PI);
            lat.push(test_lcg(&mut st).asin());
        }
        for l in [0.0, -0.0, FRAC_PI_4, FRAC_PI_2, -FRAC_PI_2, PI, -PI, 3.0 * FRAC_PI_4, 1.0, 7.9 * PI, -25.0] {
            for p in [0.0, -0.0, FRAC_PI_2, -FRAC_PI_2, 0.6154797086703873, -0.6154797086703873, 1e-300, 0.3] {
                lon.push(l);
                lat.push(p);
            }
        }
        for f in 0..6u8 {
            for k in 0..=16 {
                let u = -1.0 + k as f64 / 8.0;
                for (s, t) in [(1.0, u), (-1.0, u), (u, 1.0), (u, -1.0), (u, 0.0), (0.0, u), (u, u), (u, -u)] {
                    let (x, y, z) = direction_of(f, s, t);
                    lon.push(if x == 0.0 && y == 0.0 { 0.0 } else { y.atan2(x) });
                    lat.push(z.atan2(x.hypot(y)));
                }
            }
        }
        let up = f64::from_bits(FRAC_PI_2.to_bits() + 2);
        let far = f64::from_bits(FRAC_PI_2.to_bits() + 9);
        for (l, p) in [(1e6, 0.3), (-1e20, 0.1), (30.0, 0.2), (0.5, up), (0.5, -up), (0.5, far), (f64::NAN, 0.0), (0.0, f64::NAN), (f64::INFINITY, 0.0), (0.0, f64::NEG_INFINITY)] {
            lon.push(l);
            lat.push(p);
        }
        (lon, lat)
    }

    /// Map points: uniform ones on every face, the edges, corners, centre and diagonals with
    /// +-0, points a few ulp outside (within the 4-ulp slack and beyond), NaN, and face numbers
    /// above 5.
    fn cube_points() -> (Vec<u8>, Vec<f64>, Vec<f64>) {
        let (mut f, mut x, mut y) = (vec![], vec![], vec![]);
        let mut st = 7;
        for i in 0..20_000 {
            f.push((i % 6) as u8);
            x.push(test_lcg(&mut st));
            y.push(test_lcg(&mut st));
        }
        let out = f64::from_bits(1f64.to_bits() + 3);
        let far = f64::from_bits(1f64.to_bits() + 8);
        let special = [0.0, -0.0, 1.0, -1.0, 0.5, -0.5, 1e-300, -1e-17, 1.0 - f64::EPSILON, out, -out, far, f64::NAN, f64::INFINITY];
        for face in [0u8, 1, 2, 3, 4, 5, 6, NO_FACE] {
            for &a in &special {
                for &b in &special {
                    f.push(face);
                    x.push(a);
                    y.push(b);
                }
            }
        }
        (f, x, y)
    }

    /// The f64 slices, both ways, in radians and degrees, on the AVX2 copies and on the
    /// baseline loops, against the scalar API on `Fast` (the per-point code the slices ran
    /// before): the same bits; and against the scalar API on f64 (the libm) within 8 ulp of
    /// pi where both are finite (the golden tests' budgets are looser).
    #[test]
    fn fast_slices_are_the_scalar_api_to_the_bit() {
        let (lon, lat) = sphere_points();
        let (face, x, y) = cube_points();
        let deg = |v: &[f64]| v.iter().map(|a| a.to_degrees()).collect::<Vec<f64>>();
        let (lon_d, lat_d) = (deg(&lon), deg(&lat));
        for baseline in [false, true] {
            super::simd::BASELINE.with(|b| b.set(baseline));
            for r in CUBE_METHODS.iter() {
                let specs = match r.parameter {
                    Some(p) => vec![format!("cube/{}", r.name), format!("cube/{},c={}", r.name, p.range.0), format!("cube/{},c={}", r.name, p.range.1)],
                    None => vec![format!("cube/{}", r.name)],
                };
                for spec in specs {
                    let m: Mapping = crate::spec::parse(&spec).unwrap();
                    assert!(super::fast_kernels(&m).is_some(), "{spec}: no fast kernel");
                    // forward
                    let n = lon.len();
                    let (mut of, mut ox, mut oy) = (vec![0u8; n], vec![0f64; n], vec![0f64; n]);
                    m.forward_cube_f64(&lon, &lat, &mut of, &mut ox, &mut oy, false).unwrap();
                    for i in 0..n {
                        let (g, Fast(a), Fast(b)) = m.forward_cube(Fast(lon[i]), Fast(lat[i]));
                        assert!(of[i] == g && same(ox[i], a) && same(oy[i], b), "{spec} {baseline}: forward {} {} -> {} {} {}, scalar {g} {a} {b}", lon[i], lat[i], of[i], ox[i], oy[i]);
                        let (g, a, b) = m.forward_cube(lon[i], lat[i]);
                        if g == of[i] && a.is_finite() {
                            assert!((a - ox[i]).abs() <= 8.0 * f64::EPSILON && (b - oy[i]).abs() <= 8.0 * f64::EPSILON, "{spec}: libm {a} {b}, slice {} {}", ox[i], oy[i]);
                        }
                    }
                    let (mut df, mut dx, mut dy) = (vec![0u8; n], vec![0f64; n], vec![0f64; n]);
                    m.forward_cube_f64(&lon_d, &lat_d, &mut df, &mut dx, &mut dy, true).unwrap();
                    for i in 0..n {
                        let (p, q) = super::sphere_in(lon_d[i], lat_d[i], true);
                        let (g, Fast(a), Fast(b)) = m.forward_cube(Fast(p), Fast(q));
                        assert!(df[i] == g && same(dx[i], a) && same(dy[i], b), "{spec} {baseline}: forward degrees {} {}", lon_d[i], lat_d[i]);
                    }
                    // inverse
                    let n = face.len();
                    let (mut olon, mut olat) = (vec![0f64; n], vec![0f64; n]);
                    let (mut dlon, mut dlat) = (vec![0f64; n], vec![0f64; n]);
                    m.inverse_cube_f64(&face, &x, &y, &mut olon, &mut olat, false).unwrap();
                    m.inverse_cube_f64(&face, &x, &y, &mut dlon, &mut dlat, true).unwrap();
                    for i in 0..n {
                        let (Fast(p), Fast(q)) = m.inverse_cube(face[i], Fast(x[i]), Fast(y[i]));
                        assert!(same(olon[i], p) && same(olat[i], q), "{spec} {baseline}: inverse {} {} {} -> {} {}, scalar {p} {q}", face[i], x[i], y[i], olon[i], olat[i]);
                        let (pd, qd) = super::sphere_out(p, q, true);
                        assert!(same(dlon[i], pd) && same(dlat[i], qd), "{spec} {baseline}: inverse degrees {} {} {}", face[i], x[i], y[i]);
                        let (p, q) = m.inverse_cube(face[i], x[i], y[i]);
                        if p.is_finite() {
                            let dl = (p - olon[i]).abs();
                            let dl = dl.min((dl - 2.0 * PI).abs());
                            // the longitude is free at the poles (0 either way) and close to them
                            // carries the latitude's rounding over cos(lat)
                            let tol = 8.0 * PI * f64::EPSILON / q.cos().max(1e-3);
                            assert!((q - olat[i]).abs() <= 8.0 * PI * f64::EPSILON && (dl <= tol || q.abs() > 1.57), "{spec}: libm {p} {q}, slice {} {}", olon[i], olat[i]);
                        }
                    }
                }
            }
        }
        super::simd::BASELINE.with(|b| b.set(false));
    }

    /// The f32 slices and the unit-vector slices, both ways, on the AVX2 copies and on the
    /// baseline loops, against the per-point code they ran before (the scalar API on `Fast`;
    /// for vectors the method's own `forward` and `inverse`): the same bits. The vectors: the
    /// sphere points' directions, the cube's face centres, edges, corners and diagonals not
    /// normalised (ties between components), +-0 components, the zero vector, tiny, subnormal,
    /// huge and non-finite components.
    #[test]
    fn f32_and_vector_slices_are_the_per_point_code_to_the_bit() {
        let (lon, lat) = sphere_points();
        let (face, x, y) = cube_points();
        let (mut vx, mut vy, mut vz) = (vec![], vec![], vec![]);
        for i in 0..lon.len() {
            let (a, b, c) = super::super::lonlat_to_xyz(lon[i], lat[i]);
            (vx.push(a), vy.push(b), vz.push(c));
        }
        for f in 0..6u8 {
            for (s, t) in [(0.0, 0.0), (1.0, 1.0), (-1.0, 1.0), (1.0, -0.5), (0.25, -1.0), (-0.0, 0.5), (0.7, 0.7)] {
                let (a, b, c) = direction_of(f, s, t);
                for k in [1.0, 3.5, 1e-200, 1e200] {
                    (vx.push(a * k), vy.push(b * k), vz.push(c * k));
                }
            }
        }
        let (big, sub) = (f64::MAX, f64::from_bits(1));
        for v in [(0.0, 0.0, 0.0), (-0.0, 0.0, -0.0), (-0.0, -0.0, 1.0), (0.0, -2.0, -0.0), (sub, 0.0, 0.0), (sub, -sub, sub), (big, big, -big), (big, 1.0, 0.0), (1e-310, 1e-310, 2e-310), (f64::NAN, 0.0, 1.0), (f64::INFINITY, 0.0, 0.0), (1.0, f64::NEG_INFINITY, 2.0)] {
            (vx.push(v.0), vy.push(v.1), vz.push(v.2));
        }
        let f32s = |v: &[f64]| v.iter().map(|&a| a as f32).collect::<Vec<f32>>();
        let (lon32, mut lat32) = (f32s(&lon), f32s(&lat));
        lat32.extend([FRAC_PI_2 as f32, -(FRAC_PI_2 as f32), f32::from_bits((FRAC_PI_2 as f32).to_bits() + 3), f32::from_bits((FRAC_PI_2 as f32).to_bits() + 9)]);
        let mut lon32 = lon32;
        lon32.extend([0.5f32, 1.0, -2.0, 3.0]);
        let (x32, y32) = (f32s(&x), f32s(&y));
        let same32 = |a: f32, b: f32| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
        for baseline in [false, true] {
            super::simd::BASELINE.with(|b| b.set(baseline));
            for r in CUBE_METHODS.iter() {
                let specs = match r.parameter {
                    Some(p) => vec![format!("cube/{}", r.name), format!("cube/{},c={}", r.name, p.range.1)],
                    None => vec![format!("cube/{}", r.name)],
                };
                for spec in specs {
                    let m: Mapping = crate::spec::parse(&spec).unwrap();
                    let crate::mapping::Layout::Cube(method, c) = m.layout else { unreachable!() };
                    // vectors forward
                    let n = vx.len();
                    let (mut of, mut oa, mut ob) = (vec![0u8; n], vec![0f64; n], vec![0f64; n]);
                    m.forward_cube_xyz_f64(&vx, &vy, &vz, &mut of, &mut oa, &mut ob).unwrap();
                    for i in 0..n {
                        let (g, Fast(a), Fast(b)) = method.forward(Fast(vx[i]), Fast(vy[i]), Fast(vz[i]), c);
                        assert!(of[i] == g && same(oa[i], a) && same(ob[i], b), "{spec} {baseline}: forward ({}, {}, {}) -> {} {} {}, per point {g} {a} {b}", vx[i], vy[i], vz[i], of[i], oa[i], ob[i]);
                    }
                    // vectors inverse
                    let n = face.len();
                    let (mut ox, mut oy, mut oz) = (vec![0f64; n], vec![0f64; n], vec![0f64; n]);
                    m.inverse_cube_xyz_f64(&face, &x, &y, &mut ox, &mut oy, &mut oz).unwrap();
                    for i in 0..n {
                        let want = match crate::domain::snap_square(x[i], y[i]) {
                            Some((p, q)) if face[i] <= 5 => {
                                let (a, b, c) = method.inverse(face[i], Fast(p), Fast(q), c);
                                let h = a.hypot(b).hypot(c);
                                ((a / h).0, (b / h).0, (c / h).0)
                            }
                            _ => (f64::NAN, f64::NAN, f64::NAN),
                        };
                        assert!(same(ox[i], want.0) && same(oy[i], want.1) && same(oz[i], want.2), "{spec} {baseline}: inverse {} {} {} -> {} {} {}, per point {want:?}", face[i], x[i], y[i], ox[i], oy[i], oz[i]);
                    }
                    // f32 forward and inverse, radians and degrees
                    for degrees in [false, true] {
                        let (lo, la): (Vec<f32>, Vec<f32>) = if degrees {
                            (lon32.iter().map(|a| a.to_degrees()).collect(), lat32.iter().map(|a| a.to_degrees()).collect())
                        } else {
                            (lon32.clone(), lat32.clone())
                        };
                        let n = lo.len();
                        let (mut of, mut oa, mut ob) = (vec![0u8; n], vec![0f32; n], vec![0f32; n]);
                        m.forward_cube_f32(&lo, &la, &mut of, &mut oa, &mut ob, degrees).unwrap();
                        for i in 0..n {
                            let (p, q) = super::super::sphere_in_f32(lo[i], la[i], degrees);
                            let (g, Fast(a), Fast(b)) = m.forward_cube(Fast(p), Fast(q));
                            assert!(of[i] == g && same32(oa[i], a as f32) && same32(ob[i], b as f32), "{spec} {baseline}: f32 forward {} {} {degrees}", lo[i], la[i]);
                        }
                        let n = face.len();
                        let (mut p32, mut q32) = (vec![0f32; n], vec![0f32; n]);
                        m.inverse_cube_f32(&face, &x32, &y32, &mut p32, &mut q32, degrees).unwrap();
                        let slack = crate::domain::square_slack(f32::EPSILON as f64);
                        for i in 0..n {
                            let (a, b) = (x32[i] as f64, y32[i] as f64);
                            let (a, b) = if a.abs() <= slack && b.abs() <= slack { (a.clamp(-1.0, 1.0), b.clamp(-1.0, 1.0)) } else { (f64::NAN, f64::NAN) };
                            let (Fast(p), Fast(q)) = m.inverse_cube(face[i], Fast(a), Fast(b));
                            let (p, q) = super::sphere_out(p, q, degrees);
                            assert!(same32(p32[i], super::lon_f32(p, degrees)) && same32(q32[i], q as f32), "{spec} {baseline}: f32 inverse {} {} {} {degrees}", face[i], x32[i], y32[i]);
                        }
                    }
                }
            }
        }
        super::simd::BASELINE.with(|b| b.set(false));
    }
}
