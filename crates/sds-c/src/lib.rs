//! The C ABI of the sds core (libsds.so, libsds.a, header include/sds.h; docs/c.md is the
//! manual). No mapping logic lives here: each function checks its pointers, then calls the core
//! ([`sds::Mapping`]'s scalar `forward` / `inverse` for one point, its slice kernels for arrays,
//! its Tissot code), so results are the core's to the bit.
//!
//! Arrays: every array argument is a pointer and an element stride (in elements, not bytes; any
//! sign; 1 for a plain array, 2 for one coordinate of an interleaved (x, y) buffer). Plain arrays
//! that do not overlap an output go to the core's kernels as they are; other layouts are gathered
//! into this thread's scratch buffers a block at a time, the kernel runs on the block, and the
//! results are scattered back (so an output may also be the input itself: in place).
//!
//! Threads: a handle is immutable (`sds::Mapping` is plain data), so one may be used from any
//! number of threads at once. Batch calls run on rayon's global pool above
//! [`sds::batch::PARALLEL_THRESHOLD`] points unless the flags hold SDS_SERIAL; then the work
//! goes to the core in pieces below that threshold, which the core runs on the calling thread.
//!
//! Panics: the core has none on any input (tests/properties.rs, fuzz/); should one happen it is
//! caught here and the call returns SDS_ERR_INTERNAL instead of unwinding into C.

#![allow(non_camel_case_types)]
#![allow(clippy::missing_safety_doc)]

use std::cell::RefCell;
use std::ffi::{c_char, c_int, c_uint, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::OnceLock;

use rayon::prelude::*;

/// What a call returns (as an int). Points outside a mapping's domain are not errors: they
/// give NaN.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum sds_status {
    /// The call succeeded.
    SDS_OK = 0,
    /// A required pointer was NULL.
    SDS_ERR_NULL = -1,
    /// The call does not apply to this mapping: unit vectors for a mapping of the disc (and,
    /// once cube specs exist, a two-output call on a three-output mapping; docs/c.md).
    SDS_ERR_DOMAIN = -2,
    /// An internal error (a bug in sds: please report it); the outputs are unspecified.
    SDS_ERR_INTERNAL = -3,
}
const SDS_OK: c_int = sds_status::SDS_OK as c_int;
const SDS_ERR_NULL: c_int = sds_status::SDS_ERR_NULL as c_int;
const SDS_ERR_DOMAIN: c_int = sds_status::SDS_ERR_DOMAIN as c_int;
const SDS_ERR_INTERNAL: c_int = sds_status::SDS_ERR_INTERNAL as c_int;

/// Flag: sphere points in degrees instead of radians (batch calls).
pub const SDS_DEGREES: c_uint = 1;
/// Flag: run on the calling thread only, never on sds's thread pool (batch calls).
pub const SDS_SERIAL: c_uint = 2;

/// The number of values of a Tissot row (sds_tissot_name names them).
pub const SDS_TISSOT_COUNT: usize = 9;

/// The four spaces: the domain of a mapping's forward direction (sds_domain) or of its
/// inverse (sds_codomain). New spaces (the cube) will take the next values.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum sds_space {
    SDS_DISC = 0,
    SDS_SQUARE = 1,
    SDS_HEMISPHERE = 2,
    SDS_SPHERE = 3,
    /// The six faces of a cube (`cube/METHOD`): a point is (face, x, y).
    SDS_CUBE = 4,
}

/// A parsed mapping: opaque, immutable, safe to share between threads. Made by sds_parse,
/// released by sds_free.
pub struct sds_mapping {
    inner: sds::Mapping,
}

fn domain_of(d: sds::Domain) -> sds_space {
    match d {
        sds::Domain::Disc => sds_space::SDS_DISC,
        sds::Domain::Square => sds_space::SDS_SQUARE,
        sds::Domain::Hemisphere => sds_space::SDS_HEMISPHERE,
        sds::Domain::Sphere => sds_space::SDS_SPHERE,
        sds::Domain::Cube => sds_space::SDS_CUBE,
    }
}

/// Copy `s` into `buf` (at most `len - 1` bytes, cut at a character boundary, then a NUL), as
/// snprintf does; returns the length of the whole of `s`.
unsafe fn write_str(s: &str, buf: *mut c_char, len: usize) -> usize {
    if !buf.is_null() && len > 0 {
        let mut n = s.len().min(len - 1);
        while !s.is_char_boundary(n) {
            n -= 1;
        }
        std::ptr::copy_nonoverlapping(s.as_ptr(), buf as *mut u8, n);
        *buf.add(n) = 0;
    }
    s.len()
}

/// Run `f`; a panic becomes SDS_ERR_INTERNAL.
#[inline(always)]
fn guarded(f: impl FnOnce() -> c_int) -> c_int {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or(SDS_ERR_INTERNAL)
}

/// The version of the library, e.g. "0.1.0" (static storage).
#[no_mangle]
pub extern "C" fn sds_version() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr() as *const c_char
}

/// Parse a spec (e.g. "quincuncial/lambert/shirley,lat0=90,lon0=-90"). Returns a new handle, or
/// NULL for a bad spec: then the message (that of the core and the CLI) is written to `err`
/// (at most `err_len` bytes with the NUL; `err` may be NULL).
#[no_mangle]
pub unsafe extern "C" fn sds_parse(spec: *const c_char, err: *mut c_char, err_len: usize) -> *mut sds_mapping {
    let fail = |msg: &str| {
        write_str(msg, err, err_len);
        std::ptr::null_mut()
    };
    if spec.is_null() {
        return fail("spec is NULL");
    }
    let Ok(text) = CStr::from_ptr(spec).to_str() else { return fail("spec is not valid UTF-8") };
    match catch_unwind(|| sds::parse(text)) {
        Ok(Ok(inner)) => Box::into_raw(Box::new(sds_mapping { inner })),
        Ok(Err(e)) => fail(&e.0),
        Err(_) => fail("internal error in sds_parse (a bug in sds)"),
    }
}

/// Release a handle (NULL is ignored). No call may use it afterwards.
#[no_mangle]
pub unsafe extern "C" fn sds_free(m: *mut sds_mapping) {
    if !m.is_null() {
        drop(Box::from_raw(m));
    }
}

/// The canonical spec into `buf` (snprintf rules: at most `len` bytes with the NUL); returns its
/// full length without the NUL (call with NULL, 0 to size the buffer), 0 for a NULL handle.
#[no_mangle]
pub unsafe extern "C" fn sds_spec(m: *const sds_mapping, buf: *mut c_char, len: usize) -> usize {
    match m.as_ref() {
        Some(m) => write_str(&m.inner.spec(), buf, len),
        None => write_str("", buf, len),
    }
}

/// A one-line description into `buf`, as sds_spec.
#[no_mangle]
pub unsafe extern "C" fn sds_describe(m: *const sds_mapping, buf: *mut c_char, len: usize) -> usize {
    match m.as_ref() {
        Some(m) => write_str(&m.inner.describe(), buf, len),
        None => write_str("", buf, len),
    }
}

/// The domain of the forward direction (a NULL handle gives SDS_DISC).
#[no_mangle]
pub unsafe extern "C" fn sds_domain(m: *const sds_mapping) -> sds_space {
    m.as_ref().map_or(sds_space::SDS_DISC, |m| domain_of(m.inner.domain()))
}

/// The domain of the inverse direction (the map).
#[no_mangle]
pub unsafe extern "C" fn sds_codomain(m: *const sds_mapping) -> sds_space {
    m.as_ref().map_or(sds_space::SDS_DISC, |m| domain_of(m.inner.codomain()))
}

/// The name of a space ("disc", "square", "hemisphere", "sphere", "cube"; static storage), NULL
/// for a value that is none.
#[no_mangle]
pub extern "C" fn sds_space_name(d: c_int) -> *const c_char {
    let s: &CStr = match d {
        0 => c"disc",
        1 => c"square",
        2 => c"hemisphere",
        3 => c"sphere",
        4 => c"cube",
        _ => return std::ptr::null(),
    };
    s.as_ptr()
}

/// Values per point of the forward direction's input: 2 (lon, lat or u, v) for every mapping.
/// The inverse's output has as many; 0 for NULL.
#[no_mangle]
pub unsafe extern "C" fn sds_input_dims(m: *const sds_mapping) -> c_uint {
    if m.is_null() { 0 } else { 2 }
}

/// Values per point of the forward direction's output (the map): 3 for a cube mapping (face,
/// x, y: the sds_*_cube functions), 2 for the others; 0 for NULL.
#[no_mangle]
pub unsafe extern "C" fn sds_output_dims(m: *const sds_mapping) -> c_uint {
    match m.as_ref() {
        None => 0,
        Some(m) if m.inner.codomain() == sds::Domain::Cube => 3,
        Some(_) => 2,
    }
}

/// The ratio of the map's area to the domain's (for Tissot's D_A); NaN for NULL.
#[no_mangle]
pub unsafe extern "C" fn sds_area_ratio(m: *const sds_mapping) -> f64 {
    m.as_ref().map_or(f64::NAN, |m| m.inner.area_ratio())
}

// ---------------------------------------------------------------------------------------------
// One point
// ---------------------------------------------------------------------------------------------

/// Forward for one point: (lon, lat) in radians, or (u, v) for disc/..., to the map point
/// (`*x`, `*y`); NaN for a point outside the domain. The core's scalar code (the libm), which
/// agrees with the batch kernels to a few ulp.
#[no_mangle]
pub unsafe extern "C" fn sds_forward(m: *const sds_mapping, a: f64, b: f64, x: *mut f64, y: *mut f64) -> c_int {
    let (Some(m), false, false) = (m.as_ref(), x.is_null(), y.is_null()) else { return SDS_ERR_NULL };
    (*x, *y) = m.inner.forward(a, b);
    SDS_OK
}

/// Inverse for one point: the map point (x, y) to (lon, lat) in radians, or (u, v).
#[no_mangle]
pub unsafe extern "C" fn sds_inverse(m: *const sds_mapping, x: f64, y: f64, a: *mut f64, b: *mut f64) -> c_int {
    let (Some(m), false, false) = (m.as_ref(), a.is_null(), b.is_null()) else { return SDS_ERR_NULL };
    (*a, *b) = m.inner.inverse(x, y);
    SDS_OK
}

/// Forward for one direction (x, y, z) (z to the north pole, x to lon 0, y to lon 90 E; any
/// non-zero finite vector, normalised; the zero vector gives NaN). SDS_ERR_DOMAIN for a mapping
/// of the disc.
#[no_mangle]
pub unsafe extern "C" fn sds_forward_xyz(m: *const sds_mapping, vx: f64, vy: f64, vz: f64, x: *mut f64, y: *mut f64) -> c_int {
    let (Some(m), false, false) = (m.as_ref(), x.is_null(), y.is_null()) else { return SDS_ERR_NULL };
    if !m.inner.domain().is_spherical() {
        return SDS_ERR_DOMAIN;
    }
    let (lon, lat) = sds::batch::xyz_to_lonlat(vx, vy, vz);
    (*x, *y) = m.inner.forward(lon, lat);
    SDS_OK
}

/// Inverse for one map point to the unit vector (`*vx`, `*vy`, `*vz`); NaN outside the map.
#[no_mangle]
pub unsafe extern "C" fn sds_inverse_xyz(m: *const sds_mapping, x: f64, y: f64, vx: *mut f64, vy: *mut f64, vz: *mut f64) -> c_int {
    let (Some(m), false, false, false) = (m.as_ref(), vx.is_null(), vy.is_null(), vz.is_null()) else { return SDS_ERR_NULL };
    if !m.inner.domain().is_spherical() {
        return SDS_ERR_DOMAIN;
    }
    let (lon, lat) = m.inner.inverse(x, y);
    (*vx, *vy, *vz) = sds::batch::lonlat_to_xyz(lon, lat);
    SDS_OK
}

/// Forward of a cube mapping (`cube/METHOD`) for one point: (lon, lat) in radians to the face
/// (0..5 = +X, -X, +Y, -Y, +Z, -Z) and the point (x, y) of its square; outside the domain
/// `*face` = -1 and x, y NaN. SDS_ERR_DOMAIN for a mapping that is not a cube mapping.
#[no_mangle]
pub unsafe extern "C" fn sds_forward_cube(m: *const sds_mapping, lon: f64, lat: f64, face: *mut c_int, x: *mut f64, y: *mut f64) -> c_int {
    let (Some(m), false, false, false) = (m.as_ref(), face.is_null(), x.is_null(), y.is_null()) else { return SDS_ERR_NULL };
    if m.inner.codomain() != sds::Domain::Cube {
        return SDS_ERR_DOMAIN;
    }
    let (f, a, b) = m.inner.forward_cube(lon, lat);
    (*face, *x, *y) = (if f > 5 { -1 } else { f as c_int }, a, b);
    SDS_OK
}

/// Inverse of a cube mapping for one point: (face, x, y) to (lon, lat) in radians; NaN for a
/// face outside 0..5 or a point outside the square. SDS_ERR_DOMAIN for another mapping.
#[no_mangle]
pub unsafe extern "C" fn sds_inverse_cube(m: *const sds_mapping, face: c_int, x: f64, y: f64, lon: *mut f64, lat: *mut f64) -> c_int {
    let (Some(m), false, false) = (m.as_ref(), lon.is_null(), lat.is_null()) else { return SDS_ERR_NULL };
    if m.inner.codomain() != sds::Domain::Cube {
        return SDS_ERR_DOMAIN;
    }
    let f = if (0..=5).contains(&face) { face as u8 } else { sds::cube::NO_FACE };
    (*lon, *lat) = m.inner.inverse_cube(f, x, y);
    SDS_OK
}

/// Tissot's indicatrix at one forward-domain point (radians), into `out[0..9]` in the order of
/// sds_tissot_name; NaN outside the domain.
#[no_mangle]
pub unsafe extern "C" fn sds_tissot(m: *const sds_mapping, a: f64, b: f64, out: *mut f64) -> c_int {
    let (Some(m), false) = (m.as_ref(), out.is_null()) else { return SDS_ERR_NULL };
    guarded(|| {
        let t = m.inner.tissot(a, b).to_array();
        std::ptr::copy_nonoverlapping(t.as_ptr(), out, SDS_TISSOT_COUNT);
        SDS_OK
    })
}

/// The name of Tissot value `i` ("a", "b", "D_A", "D_I", "h", "k", "theta_prime", "s",
/// "omega"; static storage), NULL from SDS_TISSOT_COUNT on.
#[no_mangle]
pub extern "C" fn sds_tissot_name(i: usize) -> *const c_char {
    static NAMES: OnceLock<Vec<Box<CStr>>> = OnceLock::new();
    let names = NAMES.get_or_init(|| sds::Tissot::NAMES.iter().map(|s| c_string(s)).collect());
    names.get(i).map_or(std::ptr::null(), |s| s.as_ptr())
}

fn c_string(s: &str) -> Box<CStr> {
    std::ffi::CString::new(s).expect("no NUL in names").into_boxed_c_str()
}

// ---------------------------------------------------------------------------------------------
// The catalogue
// ---------------------------------------------------------------------------------------------

fn catalogue() -> &'static [Box<CStr>] {
    static SPECS: OnceLock<Vec<Box<CStr>>> = OnceLock::new();
    SPECS.get_or_init(|| sds::list_mappings().iter().map(|s| c_string(s)).collect())
}

/// The number of canonical specs (every layout, projection and method with default options).
#[no_mangle]
pub extern "C" fn sds_mapping_count() -> usize {
    catalogue().len()
}

/// Canonical spec `i` (static storage, in a stable order), NULL from sds_mapping_count on.
#[no_mangle]
pub extern "C" fn sds_mapping_name(i: usize) -> *const c_char {
    catalogue().get(i).map_or(std::ptr::null(), |s| s.as_ptr())
}

// ---------------------------------------------------------------------------------------------
// Arrays
// ---------------------------------------------------------------------------------------------

/// Points per gathered block: a multiple of every kernel's lane count, so that each point takes
/// the path (SIMD lanes or the scalar tail) it takes in one plain call; a block's scratch stays
/// in L2.
const BLOCK: usize = 4096;
/// Values between two arrays of the scratch (so that they do not all start at one offset of a
/// 4 KiB page, where loads wait on stores to other arrays: 4 KiB aliasing).
const PAD: usize = 24;
/// The largest call the core runs on the calling thread: its slice kernels below
/// PARALLEL_THRESHOLD points, its Tissot below an eighth of that.
const KERNEL_SERIAL: usize = sds::batch::PARALLEL_THRESHOLD - 1;
const TISSOT_SERIAL: usize = sds::batch::PARALLEL_THRESHOLD / 8 - 1;

/// A strided array: `width` values per point, `stride` elements from one point to the next.
#[derive(Clone, Copy)]
struct Arr<T> {
    ptr: *mut T,
    stride: isize,
    width: usize,
}

// SAFETY: the caller of the extern function guarantees the memory for the call's duration;
// disjoint points are written by disjoint blocks (overlapping layouts run in order, on one thread).
unsafe impl<T> Send for Arr<T> {}
unsafe impl<T> Sync for Arr<T> {}

impl<T> Arr<T> {
    fn new(ptr: *const T, stride: isize, width: usize) -> Self {
        Arr { ptr: ptr as *mut T, stride, width }
    }

    /// Is it one plain run of n * width values?
    fn plain(&self) -> bool {
        self.stride == self.width as isize
    }

    /// The bytes it spans over n points, [lo, hi).
    fn span(&self, n: usize) -> (usize, usize) {
        let size = std::mem::size_of::<T>() as isize;
        let last = (n as isize - 1) * self.stride * size;
        let base = self.ptr as isize;
        let lo = base + last.min(0);
        let hi = base + last.max(0) + self.width as isize * size;
        (lo as usize, hi as usize)
    }

    /// Do the values of `self` and `other` over n points share an element? Spans that meet can
    /// still be disjoint: the coordinates of one interleaved buffer (same stride, their offsets
    /// apart by less than the stride, each point's values between the other's).
    fn meets(&self, other: &Arr<T>, n: usize) -> bool {
        let ((lo, hi), (l, h)) = (self.span(n), other.span(n));
        if !(l < hi && lo < h) {
            return false;
        }
        let size = std::mem::size_of::<T>() as isize;
        let bytes = other.ptr as isize - self.ptr as isize;
        let s = self.stride.abs();
        if self.stride != other.stride || bytes % size != 0 || s < self.width.max(other.width) as isize {
            return true;
        }
        // other's point j starts d elements (mod s) after self's point j: disjoint when every one of
        // its values lies after self's `width` and before self's next point
        let d = (bytes / size).rem_euclid(s);
        !(d >= self.width as isize && d + other.width as isize <= s)
    }

    /// Are `arrs` the coordinates of one interleaved buffer, in order (width 1, stride their
    /// count, each one element after the one before)?
    fn interleaved(arrs: &[Arr<T>]) -> bool {
        arrs.iter().enumerate().all(|(j, a)| a.width == 1 && a.stride == arrs.len() as isize && a.ptr == arrs[0].ptr.wrapping_add(j))
    }

    #[inline(always)]
    unsafe fn at(&self, i: usize) -> *mut T {
        self.ptr.offset(i as isize * self.stride)
    }
}

/// Per-thread scratch for gathered blocks.
trait Scratch: Copy + Default + Send + Sync + 'static {
    fn with_scratch<R>(len: usize, f: impl FnOnce(&mut [Self]) -> R) -> R;
}

macro_rules! scratch {
    ($t:ty) => {
        impl Scratch for $t {
            fn with_scratch<R>(len: usize, f: impl FnOnce(&mut [Self]) -> R) -> R {
                thread_local!(static BUF: RefCell<Vec<$t>> = const { RefCell::new(Vec::new()) });
                BUF.with(|cell| match cell.try_borrow_mut() {
                    Ok(mut buf) => {
                        if buf.len() < len {
                            buf.resize(len, <$t>::default());
                        }
                        f(&mut buf[..len])
                    }
                    // in use further up this thread's stack: a fresh one
                    Err(_) => f(&mut vec![<$t>::default(); len]),
                })
            }
        }
    };
}
scratch!(f64);
scratch!(f32);

/// Run `kernel` (a core slice kernel: plain input slices of `k` points, plain output slices of
/// `k * width` values) over `n` points of strided arrays. `serial_max`: the most points the core
/// runs on the calling thread in one call.
unsafe fn run<T: Scratch, const NI: usize, const NO: usize>(
    n: usize,
    ins: [Arr<T>; NI],
    outs: [Arr<T>; NO],
    flags: c_uint,
    serial_max: usize,
    kernel: impl Fn(&[&[T]; NI], &mut [&mut [T]; NO]) + Sync,
) -> c_int {
    if n == 0 {
        return SDS_OK;
    }
    if ins.iter().any(|a| a.ptr.is_null()) || outs.iter().any(|a| a.ptr.is_null()) {
        return SDS_ERR_NULL;
    }
    let serial = flags & SDS_SERIAL != 0;
    // Does an output overlap an input, another output or itself (points closer than its width)?
    let overlap = outs.iter().enumerate().any(|(k, o)| {
        if o.stride.unsigned_abs() < o.width {
            return true;
        }
        let meets = |a: &Arr<T>| o.meets(a, n);
        ins.iter().any(meets) || outs.iter().enumerate().any(|(j, a)| j != k && meets(a))
    });
    guarded(|| {
        if !overlap && ins.iter().chain(outs.iter()).all(Arr::plain) {
            // The caller's arrays are the kernel's slices.
            // SDS_SERIAL: pieces the core runs on this thread (whole kernel chunks where they fit)
            let piece = match serial {
                false => n,
                true if serial_max >= 8192 => serial_max / 8192 * 8192,
                true => serial_max,
            };
            for start in (0..n).step_by(piece) {
                let k = piece.min(n - start);
                let i: [&[T]; NI] = core::array::from_fn(|j| std::slice::from_raw_parts(ins[j].at(start), k * ins[j].width));
                let mut o: [&mut [T]; NO] = core::array::from_fn(|j| std::slice::from_raw_parts_mut(outs[j].at(start), k * outs[j].width));
                kernel(&i, &mut o);
            }
            return SDS_OK;
        }
        let block = BLOCK.min(serial_max);
        // interleaved (x, y) buffers: one pass that splits (joins) the pairs, which vectorises
        let (in_pair, out_pair) = (NI == 2 && Arr::interleaved(&ins), NO == 2 && Arr::interleaved(&outs));
        // pairs in and out, no overlap: one pass writes a block's pairs out and reads the next's in
        let fuse = in_pair && out_pair && !overlap;
        // each array's place in the scratch: `block * width` values and a pad
        let room = |w: usize| block * w + PAD;
        let total = ins.iter().chain(outs.iter()).map(|a| room(a.width)).sum();
        let off_in: [usize; NI] = core::array::from_fn(|j| ins[..j].iter().map(|a| room(a.width)).sum());
        let in_room: usize = ins.iter().map(|a| room(a.width)).sum();
        let off_out: [usize; NO] = core::array::from_fn(|j| in_room + outs[..j].iter().map(|a| room(a.width)).sum::<usize>());
        // points `range` (whole blocks but the last), in order, with one borrow of the scratch
        let task = |range: std::ops::Range<usize>| {
            T::with_scratch(total, |buf| {
                let base = buf.as_mut_ptr();
                let (mut start, mut loaded) = (range.start, false);
                while start < range.end {
                    let k = block.min(range.end - start);
                    let mut i: [&mut [T]; NI] = core::array::from_fn(|j| std::slice::from_raw_parts_mut(base.add(off_in[j]), k * ins[j].width));
                    let mut o: [&mut [T]; NO] = core::array::from_fn(|j| std::slice::from_raw_parts_mut(base.add(off_out[j]), k * outs[j].width));
                    if in_pair {
                        if !loaded {
                            let [p, q] = &mut i[..] else { unreachable!() };
                            deinterleave(ins[0].at(start), p, q);
                        }
                    } else {
                        for (a, s) in ins.iter().zip(i.iter_mut()) {
                            gather(a, start, s);
                        }
                    }
                    let i: [&[T]; NI] = i.map(|s| &*s);
                    kernel(&i, &mut o);
                    let next = start + k;
                    if out_pair {
                        let [p, q] = &o[..] else { unreachable!() };
                        if fuse && next < range.end {
                            // the kernel is done with the input scratch: the next block's pairs go there
                            let k2 = block.min(range.end - next);
                            let (p2, q2) = (std::slice::from_raw_parts_mut(base.add(off_in[0]), k2), std::slice::from_raw_parts_mut(base.add(off_in[1]), k2));
                            swap_pairs(p, q, outs[0].at(start), ins[0].at(next), p2, q2);
                            loaded = true;
                        } else {
                            interleave(p, q, outs[0].at(start));
                        }
                    } else {
                        for (a, s) in outs.iter().zip(o.iter()) {
                            scatter(a, start, s);
                        }
                    }
                    start = next;
                }
            })
        };
        if serial || overlap || n <= KERNEL_SERIAL.min(serial_max) {
            task(0..n);
        } else {
            // a few runs of whole blocks per thread of the pool (each run fuses its blocks' passes)
            let blocks = n.div_ceil(block);
            let per = blocks.div_ceil(blocks.min(4 * rayon::current_num_threads())) * block;
            (0..n.div_ceil(per)).into_par_iter().for_each(|t| task(t * per..n.min((t + 1) * per)));
        }
        SDS_OK
    })
}

/// The pairs of an interleaved buffer from `src` into the plain `p` and `q` (p's length decides
/// how many).
#[inline]
unsafe fn deinterleave<T: Copy>(src: *const T, p: &mut [T], q: &mut [T]) {
    let src = std::slice::from_raw_parts(src as *const [T; 2], p.len());
    for ((pair, p), q) in src.iter().zip(p.iter_mut()).zip(q.iter_mut()) {
        (*p, *q) = (pair[0], pair[1]);
    }
}

/// The plain `p` and `q` into the pairs of an interleaved buffer from `dst`.
#[inline]
unsafe fn interleave<T: Copy>(p: &[T], q: &[T], dst: *mut T) {
    let dst = std::slice::from_raw_parts_mut(dst as *mut [T; 2], p.len());
    for ((pair, p), q) in dst.iter_mut().zip(p.iter()).zip(q.iter()) {
        *pair = [*p, *q];
    }
}

/// [`interleave`] of `p`, `q` into `dst` and [`deinterleave`] of the pairs from `src` into `p2`,
/// `q2` (no longer than `p`) in one pass: the reads of one buffer and the writes of the other
/// go to memory together, not one after the other.
#[inline]
unsafe fn swap_pairs<T: Copy>(p: &[T], q: &[T], dst: *mut T, src: *const T, p2: &mut [T], q2: &mut [T]) {
    let k2 = p2.len();
    let (d, s) = (std::slice::from_raw_parts_mut(dst as *mut [T; 2], k2), std::slice::from_raw_parts(src as *const [T; 2], k2));
    for (((d, s), (p, q)), (p2, q2)) in d.iter_mut().zip(s).zip(p.iter().zip(q)).zip(p2.iter_mut().zip(q2.iter_mut())) {
        *d = [*p, *q];
        (*p2, *q2) = (s[0], s[1]);
    }
    interleave(&p[k2..], &q[k2..], dst.add(2 * k2));
}

/// Points `start ..` of `a` into the plain `out` (its length decides how many).
#[inline]
unsafe fn gather<T: Copy>(a: &Arr<T>, start: usize, out: &mut [T]) {
    if a.width == 1 {
        for (i, v) in out.iter_mut().enumerate() {
            *v = *a.at(start + i);
        }
    } else {
        for (i, row) in out.chunks_exact_mut(a.width).enumerate() {
            std::ptr::copy_nonoverlapping(a.at(start + i), row.as_mut_ptr(), a.width);
        }
    }
}

/// The plain `values` into points `start ..` of `a`.
#[inline]
unsafe fn scatter<T: Copy>(a: &Arr<T>, start: usize, values: &[T]) {
    if a.width == 1 {
        for (i, v) in values.iter().enumerate() {
            *a.at(start + i) = *v;
        }
    } else {
        for (i, row) in values.chunks_exact(a.width).enumerate() {
            std::ptr::copy_nonoverlapping(row.as_ptr(), a.at(start + i), a.width);
        }
    }
}

/// The four (a, b) -> (x, y) kernels of the core over strided arrays.
unsafe fn batch2<T: Scratch>(
    m: *const sds_mapping,
    n: usize,
    ins: [(*const T, isize); 2],
    outs: [(*mut T, isize); 2],
    flags: c_uint,
    kernel: fn(&sds::Mapping, &[T], &[T], &mut [T], &mut [T], bool) -> Result<(), sds::batch::LengthMismatch>,
) -> c_int {
    let Some(m) = m.as_ref() else { return SDS_ERR_NULL };
    let m = m.inner;
    let degrees = flags & SDS_DEGREES != 0;
    let ins = ins.map(|(p, s)| Arr::new(p, s, 1));
    let outs = outs.map(|(p, s)| Arr::new(p, s, 1));
    run(n, ins, outs, flags, KERNEL_SERIAL, |[a, b], [x, y]| {
        let _ = kernel(&m, a, b, x, y, degrees);
    })
}

/// Forward over `n` points of double arrays: input (a[i * a_stride], b[i * b_stride]) (lon, lat
/// in radians, or degrees with SDS_DEGREES; (u, v) for disc/...), output (x[i * x_stride],
/// y[i * y_stride]); NaN for each point outside the domain. Strides count elements and may have
/// any sign; an output may be the input itself (in place). Flags: SDS_DEGREES, SDS_SERIAL.
/// Returns SDS_OK, or SDS_ERR_NULL (a NULL handle, or a NULL array with n > 0).
#[no_mangle]
pub unsafe extern "C" fn sds_forward_f64(
    m: *const sds_mapping,
    n: usize,
    a: *const f64, a_stride: isize,
    b: *const f64, b_stride: isize,
    x: *mut f64, x_stride: isize,
    y: *mut f64, y_stride: isize,
    flags: c_uint,
) -> c_int {
    batch2(m, n, [(a, a_stride), (b, b_stride)], [(x, x_stride), (y, y_stride)], flags, sds::Mapping::forward_f64)
}

/// Inverse over `n` points of double arrays (lon, lat out in radians, or degrees with
/// SDS_DEGREES), as sds_forward_f64.
#[no_mangle]
pub unsafe extern "C" fn sds_inverse_f64(
    m: *const sds_mapping,
    n: usize,
    x: *const f64, x_stride: isize,
    y: *const f64, y_stride: isize,
    a: *mut f64, a_stride: isize,
    b: *mut f64, b_stride: isize,
    flags: c_uint,
) -> c_int {
    batch2(m, n, [(x, x_stride), (y, y_stride)], [(a, a_stride), (b, b_stride)], flags, sds::Mapping::inverse_f64)
}

/// Forward over `n` points of float arrays (computed in double, rounded once), as
/// sds_forward_f64.
#[no_mangle]
pub unsafe extern "C" fn sds_forward_f32(
    m: *const sds_mapping,
    n: usize,
    a: *const f32, a_stride: isize,
    b: *const f32, b_stride: isize,
    x: *mut f32, x_stride: isize,
    y: *mut f32, y_stride: isize,
    flags: c_uint,
) -> c_int {
    batch2(m, n, [(a, a_stride), (b, b_stride)], [(x, x_stride), (y, y_stride)], flags, sds::Mapping::forward_f32)
}

/// Inverse over `n` points of float arrays (computed in double, rounded once), as
/// sds_forward_f64.
#[no_mangle]
pub unsafe extern "C" fn sds_inverse_f32(
    m: *const sds_mapping,
    n: usize,
    x: *const f32, x_stride: isize,
    y: *const f32, y_stride: isize,
    a: *mut f32, a_stride: isize,
    b: *mut f32, b_stride: isize,
    flags: c_uint,
) -> c_int {
    batch2(m, n, [(x, x_stride), (y, y_stride)], [(a, a_stride), (b, b_stride)], flags, sds::Mapping::inverse_f32)
}

/// Forward over `n` directions (vx, vy, vz) (see sds_forward_xyz) into map points (x, y),
/// strided as sds_forward_f64 (an interleaved xyz buffer: stride 3). SDS_SERIAL is the one
/// flag that counts. SDS_ERR_DOMAIN for a mapping of the disc.
#[no_mangle]
pub unsafe extern "C" fn sds_forward_xyz_f64(
    m: *const sds_mapping,
    n: usize,
    vx: *const f64, vx_stride: isize,
    vy: *const f64, vy_stride: isize,
    vz: *const f64, vz_stride: isize,
    x: *mut f64, x_stride: isize,
    y: *mut f64, y_stride: isize,
    flags: c_uint,
) -> c_int {
    let Some(m) = m.as_ref() else { return SDS_ERR_NULL };
    let m = m.inner;
    if !m.domain().is_spherical() {
        return SDS_ERR_DOMAIN;
    }
    let ins = [Arr::new(vx, vx_stride, 1), Arr::new(vy, vy_stride, 1), Arr::new(vz, vz_stride, 1)];
    let outs = [Arr::new(x, x_stride, 1), Arr::new(y, y_stride, 1)];
    run(n, ins, outs, flags, KERNEL_SERIAL, |[vx, vy, vz], [x, y]| {
        let _ = m.forward_xyz_f64(vx, vy, vz, x, y);
    })
}

/// Inverse over `n` map points (x, y) into unit vectors (vx, vy, vz); NaN outside the map.
#[no_mangle]
pub unsafe extern "C" fn sds_inverse_xyz_f64(
    m: *const sds_mapping,
    n: usize,
    x: *const f64, x_stride: isize,
    y: *const f64, y_stride: isize,
    vx: *mut f64, vx_stride: isize,
    vy: *mut f64, vy_stride: isize,
    vz: *mut f64, vz_stride: isize,
    flags: c_uint,
) -> c_int {
    let Some(m) = m.as_ref() else { return SDS_ERR_NULL };
    let m = m.inner;
    if !m.domain().is_spherical() {
        return SDS_ERR_DOMAIN;
    }
    let ins = [Arr::new(x, x_stride, 1), Arr::new(y, y_stride, 1)];
    let outs = [Arr::new(vx, vx_stride, 1), Arr::new(vy, vy_stride, 1), Arr::new(vz, vz_stride, 1)];
    run(n, ins, outs, flags, KERNEL_SERIAL, |[x, y], [vx, vy, vz]| {
        let _ = m.inverse_xyz_f64(x, y, vx, vy, vz);
    })
}

/// A face number of the batch cube API (a double or a float: 0..5, NaN outside the domain)
/// to the core's (255 for anything else).
trait FaceValue: Copy {
    fn to_face(self) -> u8;
    fn from_face(f: u8) -> Self;
}
impl FaceValue for f64 {
    fn to_face(self) -> u8 {
        if (0.0..=5.0).contains(&self) && self.fract() == 0.0 { self as u8 } else { sds::cube::NO_FACE }
    }
    fn from_face(f: u8) -> Self {
        if f > 5 { f64::NAN } else { f as f64 }
    }
}
impl FaceValue for f32 {
    fn to_face(self) -> u8 {
        (self as f64).to_face()
    }
    fn from_face(f: u8) -> Self {
        f64::from_face(f) as f32
    }
}

type CubeForward<T> = fn(&sds::Mapping, &[T], &[T], &mut [u8], &mut [T], &mut [T], bool) -> Result<(), sds::batch::LengthMismatch>;
type CubeInverse<T> = fn(&sds::Mapping, &[u8], &[T], &[T], &mut [T], &mut [T], bool) -> Result<(), sds::batch::LengthMismatch>;

/// The cube forward kernels over strided arrays: (lon, lat) -> (face, x, y), the face as a
/// number of the array's type.
unsafe fn cube_forward<T: Scratch + FaceValue>(
    m: *const sds_mapping, n: usize, ins: [(*const T, isize); 2], outs: [(*mut T, isize); 3], flags: c_uint, kernel: CubeForward<T>,
) -> c_int {
    let Some(m) = m.as_ref() else { return SDS_ERR_NULL };
    let m = m.inner;
    if m.codomain() != sds::Domain::Cube {
        return SDS_ERR_DOMAIN;
    }
    let degrees = flags & SDS_DEGREES != 0;
    let ins = ins.map(|(p, s)| Arr::new(p, s, 1));
    let outs = outs.map(|(p, s)| Arr::new(p, s, 1));
    run(n, ins, outs, flags, KERNEL_SERIAL, |[a, b], [f, x, y]| {
        let mut faces = vec![0u8; a.len()];
        let _ = kernel(&m, a, b, &mut faces, x, y, degrees);
        for (o, &v) in f.iter_mut().zip(&faces) {
            *o = T::from_face(v);
        }
    })
}

/// The cube inverse kernels over strided arrays: (face, x, y) -> (lon, lat).
unsafe fn cube_inverse<T: Scratch + FaceValue>(
    m: *const sds_mapping, n: usize, ins: [(*const T, isize); 3], outs: [(*mut T, isize); 2], flags: c_uint, kernel: CubeInverse<T>,
) -> c_int {
    let Some(m) = m.as_ref() else { return SDS_ERR_NULL };
    let m = m.inner;
    if m.codomain() != sds::Domain::Cube {
        return SDS_ERR_DOMAIN;
    }
    let degrees = flags & SDS_DEGREES != 0;
    let ins = ins.map(|(p, s)| Arr::new(p, s, 1));
    let outs = outs.map(|(p, s)| Arr::new(p, s, 1));
    run(n, ins, outs, flags, KERNEL_SERIAL, |[f, x, y], [a, b]| {
        let faces: Vec<u8> = f.iter().map(|v| v.to_face()).collect();
        let _ = kernel(&m, &faces, x, y, a, b, degrees);
    })
}

/// Forward of a cube mapping over `n` points of double arrays: (lon, lat) (radians, or degrees
/// with SDS_DEGREES) to (face, x, y), the face as a double 0..5 (NaN outside the domain, with x
/// and y). Strided as sds_forward_f64 (an interleaved (face, x, y) buffer: stride 3). Returns
/// SDS_OK, SDS_ERR_NULL, or SDS_ERR_DOMAIN for a mapping that is not a cube mapping.
#[no_mangle]
pub unsafe extern "C" fn sds_forward_cube_f64(
    m: *const sds_mapping,
    n: usize,
    lon: *const f64, lon_stride: isize,
    lat: *const f64, lat_stride: isize,
    face: *mut f64, face_stride: isize,
    x: *mut f64, x_stride: isize,
    y: *mut f64, y_stride: isize,
    flags: c_uint,
) -> c_int {
    cube_forward(m, n, [(lon, lon_stride), (lat, lat_stride)], [(face, face_stride), (x, x_stride), (y, y_stride)], flags, sds::Mapping::forward_cube_f64)
}

/// Inverse of a cube mapping over `n` points of double arrays: (face, x, y) to (lon, lat); a
/// face that is not an integer 0..5 gives NaN. As sds_forward_cube_f64.
#[no_mangle]
pub unsafe extern "C" fn sds_inverse_cube_f64(
    m: *const sds_mapping,
    n: usize,
    face: *const f64, face_stride: isize,
    x: *const f64, x_stride: isize,
    y: *const f64, y_stride: isize,
    lon: *mut f64, lon_stride: isize,
    lat: *mut f64, lat_stride: isize,
    flags: c_uint,
) -> c_int {
    cube_inverse(m, n, [(face, face_stride), (x, x_stride), (y, y_stride)], [(lon, lon_stride), (lat, lat_stride)], flags, sds::Mapping::inverse_cube_f64)
}

/// sds_forward_cube_f64 on float arrays (computed in double, rounded once).
#[no_mangle]
pub unsafe extern "C" fn sds_forward_cube_f32(
    m: *const sds_mapping,
    n: usize,
    lon: *const f32, lon_stride: isize,
    lat: *const f32, lat_stride: isize,
    face: *mut f32, face_stride: isize,
    x: *mut f32, x_stride: isize,
    y: *mut f32, y_stride: isize,
    flags: c_uint,
) -> c_int {
    cube_forward(m, n, [(lon, lon_stride), (lat, lat_stride)], [(face, face_stride), (x, x_stride), (y, y_stride)], flags, sds::Mapping::forward_cube_f32)
}

/// sds_inverse_cube_f64 on float arrays (computed in double, rounded once).
#[no_mangle]
pub unsafe extern "C" fn sds_inverse_cube_f32(
    m: *const sds_mapping,
    n: usize,
    face: *const f32, face_stride: isize,
    x: *const f32, x_stride: isize,
    y: *const f32, y_stride: isize,
    lon: *mut f32, lon_stride: isize,
    lat: *mut f32, lat_stride: isize,
    flags: c_uint,
) -> c_int {
    cube_inverse(m, n, [(face, face_stride), (x, x_stride), (y, y_stride)], [(lon, lon_stride), (lat, lat_stride)], flags, sds::Mapping::inverse_cube_f32)
}

/// Tissot's indicatrix over `n` forward-domain points (a, b) (radians, or degrees with
/// SDS_DEGREES): row i, the SDS_TISSOT_COUNT values of sds_tissot, starts at
/// out[i * out_stride] (out_stride >= SDS_TISSOT_COUNT for distinct rows; SDS_TISSOT_COUNT for
/// a plain n x 9 table). Flags: SDS_DEGREES, SDS_SERIAL.
#[no_mangle]
pub unsafe extern "C" fn sds_tissot_f64(
    m: *const sds_mapping,
    n: usize,
    a: *const f64, a_stride: isize,
    b: *const f64, b_stride: isize,
    out: *mut f64, out_stride: isize,
    flags: c_uint,
) -> c_int {
    let Some(m) = m.as_ref() else { return SDS_ERR_NULL };
    let m = m.inner;
    let degrees = flags & SDS_DEGREES != 0;
    let ins = [Arr::new(a, a_stride, 1), Arr::new(b, b_stride, 1)];
    let outs = [Arr::new(out, out_stride, SDS_TISSOT_COUNT)];
    run(n, ins, outs, flags, TISSOT_SERIAL, |[a, b], [out]| {
        let _ = m.tissot_f64(a, b, out, degrees);
    })
}
