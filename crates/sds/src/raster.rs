//! Image reprojection: every output pixel is inverse-mapped to the sphere (or the disc), mapped
//! forward into the source image, and the source is sampled there with a filter.
//!
//! Pure Rust over slices: an image is `height` rows of `width` pixels of `channels` samples
//! (row-major, interleaved, row 0 at the top), of any [`Sample`] type (u8, u16, f32, f64). File
//! formats live in crates/sds-image; this module only maps and filters.
//!
//! # How pixels stand for points ([`Space`])
//! - [`Space::Equirect`]: longitude -180..180 from left to right, latitude 90 at the top row's
//!   upper edge and -90 at the bottom row's lower edge (pixel centres at lon = -180 + (i + 1/2)
//!   360 / W, lat = 90 - (j + 1/2) 180 / H). Any width and height; 2:1 gives square pixels.
//! - [`Space::Map`]: a map of a spec, filling the image: map x = -1 + (2i + 1)/W from the left,
//!   y = 1 - (2j + 1)/H from the top (row 0 is y = +1). A disc-shaped map (`sphere/lambert`) is
//!   the disc inscribed in the image; pixels whose centre lies outside it are outside the domain.
//! - [`Space::Disc`]: a plain picture of the unit disc, inscribed in the image (for the
//!   `disc/METHOD` maps, whose points are disc points rather than sphere points).
//!
//! Equirect and the sphere and hemisphere maps are *spherical*: their pixels stand for (lon, lat).
//! `Disc` and the `disc/METHOD` maps are *planar*: their pixels stand for (u, v). Reprojection goes
//! between two spaces of one kind.
//!
//! # Edges: lookups that run off the image
//! A filter tap outside the source image is continued to the pixel that stands for that point:
//! equirect wraps in longitude (no seam at +-180) and continues over a pole to the meridian half a
//! turn away; the quincuncial layout tiles the plane ([`tile_quincuncial`], the paper's Figure 5);
//! other square maps clamp to the edge; disc-shaped images clamp to the disc (a tap whose centre is
//! outside the disc takes the nearest pixel inside it on the same row), so the colour of the
//! undefined outside never bleeds into the rim.
//!
//! # Filters ([`Filter`])
//! Nearest, bilinear, bicubic (Catmull-Rom, Keys a = -1/2; integer samples are clamped to their
//! range, floats are not), and antialiased: an elliptical weighted average (Heckbert 1989, as in
//! pbrt's `MIPMap::EWA`, without the pyramid) whose footprint is the output pixel mapped into the
//! source through the exact Jacobian of the whole chain: output pixel -> map -> sphere -> source
//! map -> source pixel, differentiated with [`Dual2`] through `Mapping::inverse` and
//! `Mapping::forward`. The Gaussian's covariance is `(J J^T + I)/4`: the output pixel's Gaussian
//! (sigma 1/2 output pixel) carried into the source, convolved with a reconstruction Gaussian of
//! sigma 1/2 source pixel, truncated at 2.5 sigma. Where the map shrinks the source (near the poles
//! of a polar map from an equirect image) the footprint stretches along the Jacobian, so the
//! meridians stay lines instead of breaking into dashes. A footprint wider than [`EWA_MAX_SPAN`]
//! taps along an axis is sampled with a stride (bounded work at singular points).
//!
//! Alpha: when the source's last channel is alpha, colour is averaged premultiplied (weights times
//! alpha), so transparent pixels do not darken their neighbours.
//!
//! # Threads
//! Output rows are spread over rayon's global pool; each thread keeps its scratch rows, so there is
//! no allocation per pixel. The inverse and forward maps run per row through the batch kernels.

use core::f64::consts::{FRAC_PI_2, PI};
use std::borrow::Cow;
use std::fmt;
use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use crate::mapping::{Domain, Layout, Mapping};
use crate::real::{Dual2, Real};

/// How the pixels of an image stand for points (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Space {
    /// Equirectangular (plate carree): lon -180..180 left to right, lat 90..-90 top to bottom.
    Equirect,
    /// The unit disc inscribed in the image (the planar source/target of `disc/METHOD`).
    Disc,
    /// A map of a spec: the square, or the disc inscribed in the image.
    Map(Mapping),
}

/// What a space's points are.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// (lon, lat) on the sphere.
    Spherical,
    /// (u, v) on the unit disc.
    Planar,
}

impl Space {
    /// `equirect` (or `equirectangular`), `disc`, or any mapping spec.
    pub fn parse(s: &str) -> Result<Space, RasterError> {
        match s.trim().to_ascii_lowercase().as_str() {
            "equirect" | "equirectangular" => Ok(Space::Equirect),
            "disc" => Ok(Space::Disc),
            _ => crate::spec::parse(s).map(Space::Map).map_err(|e| {
                let msg = e.0.trim_end_matches('.');
                RasterError(format!("{msg}; for images, 'equirect' (and 'disc' for a plain disc picture) can be given too"))
            }),
        }
    }

    /// The canonical name: `equirect`, `disc` or the mapping's spec.
    pub fn name(&self) -> String {
        match self {
            Space::Equirect => "equirect".into(),
            Space::Disc => "disc".into(),
            Space::Map(m) => m.spec(),
        }
    }

    pub fn kind(&self) -> Kind {
        match self {
            Space::Equirect => Kind::Spherical,
            Space::Disc => Kind::Planar,
            Space::Map(m) if m.domain().is_spherical() => Kind::Spherical,
            Space::Map(_) => Kind::Planar,
        }
    }

    /// Is the image's domain the inscribed disc (pixels outside it are outside the domain)?
    pub fn is_disc_shaped(&self) -> bool {
        match self {
            Space::Equirect => false,
            Space::Disc => true,
            Space::Map(m) => m.codomain() == Domain::Disc,
        }
    }

    /// Does the space cover only part of its kind's points (a hemisphere map)?
    pub fn is_partial(&self) -> bool {
        matches!(self, Space::Map(m) if m.domain() == Domain::Hemisphere)
    }

    /// Is it Peirce's quincuncial layout (which tiles the plane)?
    pub fn is_quincuncial(&self) -> bool {
        matches!(self, Space::Map(m) if matches!(m.layout, Layout::Quincuncial(..)))
    }

    /// A map point (equirect: lon, lat in radians) -> the point it stands for; NaN outside.
    #[inline(always)]
    fn point_of<T: Real>(&self, a: T, b: T) -> (T, T) {
        match self {
            Space::Equirect => (a, b),
            Space::Disc => {
                if crate::domain::in_disc(a.value(), b.value()) {
                    (a, b)
                } else {
                    (T::nan(), T::nan())
                }
            }
            Space::Map(m) => m.inverse(a, b),
        }
    }

    /// A point -> its map point (equirect: lon, lat in radians); NaN where not covered.
    #[inline(always)]
    fn map_of<T: Real>(&self, p: T, q: T) -> (T, T) {
        match self {
            Space::Equirect | Space::Disc => (p, q),
            Space::Map(m) => m.forward(p, q),
        }
    }

    /// The affine frame between pixel indices and map coordinates for a `w` x `h` image showing
    /// `tiles` x `tiles` copies of the map (1 for an ordinary image).
    fn frame(&self, w: usize, h: usize, tiles: u32) -> Frame {
        match self {
            Space::Equirect => Frame { ox: -PI, sx: 2.0 * PI / w as f64, oy: FRAC_PI_2, sy: -PI / h as f64 },
            _ => {
                let n = tiles as f64;
                Frame { ox: -1.0, sx: 2.0 * n / w as f64, oy: 1.0, sy: -2.0 * n / h as f64 }
            }
        }
    }

    /// The map x coordinates where the row at map y crosses a line on which the chain's
    /// derivatives jump (a kink), as the catalogue has them ([`Mapping::kinks_on_row`]: the
    /// quincuncial equator, a piecewise method's diagonals). Interpolation never spans them.
    /// Returns how many of `out`.
    fn kinks_on_row(&self, y: f64, out: &mut [f64; 3]) -> usize {
        match self {
            Space::Map(m) => m.kinks_on_row(y, out),
            _ => 0,
        }
    }

    fn edge(&self) -> Edge {
        match self {
            Space::Equirect => Edge::Equirect,
            s if s.is_quincuncial() => Edge::Quincuncial,
            s if s.is_disc_shaped() => Edge::Disc,
            _ => Edge::Clamp,
        }
    }
}

/// Map coordinate of pixel index i (centre at i): `a = ox + sx (i + 1/2)`.
#[derive(Clone, Copy, Debug)]
struct Frame {
    ox: f64,
    sx: f64,
    oy: f64,
    sy: f64,
}

impl Frame {
    #[inline(always)]
    fn map_x(&self, i: f64) -> f64 {
        self.ox + self.sx * (i + 0.5)
    }
    #[inline(always)]
    fn map_y(&self, j: f64) -> f64 {
        self.oy + self.sy * (j + 0.5)
    }
    /// Continuous pixel coordinates (centres at integers) of a map point.
    #[inline(always)]
    fn pixel<T: Real>(&self, a: T, b: T) -> (T, T) {
        ((a - T::cst(self.ox)).scale(1.0 / self.sx) - T::cst(0.5), (b - T::cst(self.oy)).scale(1.0 / self.sy) - T::cst(0.5))
    }
}

/// Continue a point of the plane outside the quincuncial square [-1, 1]^2 to the point of the
/// map that it stands for (the paper's Figure 5): the layout tiles the plane with copies of the
/// square, the copy centred at (2i, 2j) being the map itself when i + j is even and the map
/// rotated by 180 degrees when i + j is odd. So the upper-left and lower-right quarters of the
/// 2 x 2 tiling [-1, 3] x [-3, 1] are the original map, the other two rotated by 180 degrees.
///
/// Derivation from the fold (docs/conventions.md, section 4): the square's edge x = 1 holds, for y >= 0, the southern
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
    crate::domain::clamp_square(a, b)
}

/// How taps outside the source image are continued.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Edge {
    Clamp,
    Equirect,
    Quincuncial,
    Disc,
}

/// A sample type of an image.
pub trait Sample: Copy + Send + Sync + 'static {
    /// The value of an opaque alpha (and of white): 255, 65535, or 1.0 for floats.
    const MAX: f64;
    /// Is the type an integer (results are rounded and clamped to 0..=MAX)?
    const INTEGER: bool;
    fn to_f64(self) -> f64;
    fn from_f64(v: f64) -> Self;
}

/// Integers: rounded to nearest and clamped to 0..=MAX (NaN -> 0); floats: as they are.
macro_rules! impl_sample {
    (int $t:ty, $max:expr) => {
        impl Sample for $t {
            const MAX: f64 = $max;
            const INTEGER: bool = true;
            #[inline(always)]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline(always)]
            fn from_f64(v: f64) -> Self {
                (v + 0.5).clamp(0.0, $max) as $t
            }
        }
    };
    (float $t:ty) => {
        impl Sample for $t {
            const MAX: f64 = 1.0;
            const INTEGER: bool = false;
            #[inline(always)]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline(always)]
            fn from_f64(v: f64) -> Self {
                v as $t
            }
        }
    };
}
impl_sample!(int u8, 255.0);
impl_sample!(int u16, 65535.0);
impl_sample!(float f32);
impl_sample!(float f64);

/// The reconstruction filter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Filter {
    Nearest,
    Bilinear,
    /// Catmull-Rom (Keys a = -1/2), 4 x 4 taps.
    Bicubic,
    /// Elliptical weighted average over the Jacobian footprint (see the module doc).
    Antialiased,
}

impl Filter {
    pub const NAMES: [&'static str; 4] = ["nearest", "bilinear", "bicubic", "antialiased"];

    pub fn parse(s: &str) -> Result<Filter, RasterError> {
        match s.trim().to_ascii_lowercase().as_str() {
            "nearest" => Ok(Filter::Nearest),
            "bilinear" => Ok(Filter::Bilinear),
            "bicubic" => Ok(Filter::Bicubic),
            "antialiased" | "ewa" => Ok(Filter::Antialiased),
            other => Err(RasterError(format!(
                "'{other}' is not a filter; choose one of nearest, bilinear, bicubic, antialiased"
            ))),
        }
    }
}

/// A problem with the arguments of [`reproject`] (a sentence for people).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RasterError(pub String);

impl fmt::Display for RasterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}
impl std::error::Error for RasterError {}

/// An image borrowed as a slice: `height` rows of `width` pixels of `channels` samples.
#[derive(Clone, Copy, Debug)]
pub struct Image<'a, T> {
    pub data: &'a [T],
    pub width: usize,
    pub height: usize,
    pub channels: usize,
}

/// A mutable image (the output).
#[derive(Debug)]
pub struct ImageMut<'a, T> {
    pub data: &'a mut [T],
    pub width: usize,
    pub height: usize,
    pub channels: usize,
}

/// The options of [`reproject`].
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    pub filter: Filter,
    /// The source's last channel is alpha (averaged premultiplied, carried to the output).
    pub alpha: bool,
    /// The output has one channel more than the source: an alpha channel, opaque (`MAX`) where
    /// the output pixel has a value and `background`'s last entry elsewhere.
    pub add_alpha: bool,
    /// The value of every output channel where there is nothing to show (outside the target
    /// map's domain or not covered by the source), in the sample type's units; empty: all 0
    /// (transparent when there is alpha).
    pub background: Vec<f64>,
    /// Show `tiles` x `tiles` copies of a quincuncial target map (the paper's Figure 5 for 2);
    /// 1 otherwise.
    pub tiles: u32,
    /// Largest error, in source pixels, allowed when the source coordinates along a row are
    /// interpolated instead of mapped at every pixel. Each row is cut into spans of 16 pixels,
    /// mapped exactly at their ends and quarter points; a span is interpolated by the parabola
    /// through its ends and midpoint where its quarter points lie within `max_error / 2.2` of
    /// it, else by the straight line between its ends where its three inner points lie within
    /// `max_error / 1.1` of that (in both coordinates). A span that fails both is split into
    /// halves, each checked the same way at its own quarter points (two more exact points each)
    /// and interpolated if it passes, else mapped at every pixel; so are spans that hold the
    /// domain's edge (a point with no value). A jump (the longitude wrap, a seam, a pole) fails
    /// the checks, and no span or half is interpolated across the target's known kinks
    /// (`Space::kinks_on_row`: the quincuncial equator and axes, a square's diagonals). The
    /// checks bound every cubic (the worst cubic exceeds its largest quarter-point deviation from
    /// the chord by 9.4 %, from the parabola by 3 %), so where the coordinates are smooth at the
    /// scale of a span the error is at most `max_error`. Measured on the coordinates (the tests
    /// below and tests/test_raster.py): within `max_error` for every spherical target at odd
    /// and even sizes (worst 0.53 in the tests below); from a square map back to equirect, where the source map's
    /// kinks cross the rows unseen, up to 1.3 `max_error`. A feature narrower than the check
    /// spacing (2 pixels at the second level) could slip between the checks.
    /// 0 maps every pixel exactly; the nearest and antialiased filters always do.
    pub max_error: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options { filter: Filter::Bilinear, alpha: false, add_alpha: false, background: Vec::new(), tiles: 1, max_error: DEFAULT_MAX_ERROR }
    }
}

/// Default [`Options::max_error`]: 1/32 source pixel (gdalwarp's default is 1/8).
pub const DEFAULT_MAX_ERROR: f64 = 1.0 / 32.0;

/// Taps of the EWA filter along one axis at most; wider footprints are sampled with a stride.
pub const EWA_MAX_SPAN: f64 = 64.0;
/// Squared Mahalanobis radius at which the EWA Gaussian is cut off (2.5 sigma).
const EWA_CUTOFF2: f64 = 6.25;
const EWA_LUT_SIZE: usize = 256;

/// The source image with its edge rule, ready for lookups: the whole image, or a window of it
/// (a rectangle of whole pixels that holds every tap the lookups touch, see [`Banded`]). Edge
/// rules work on the whole image's pixel indices; a window only moves where they are stored.
struct Source<'a, T> {
    data: &'a [T],
    w: i64,
    h: i64,
    ch: usize,
    edge: Edge,
    /// For disc-shaped images: per row, the first and last column whose centre is in the disc.
    lo: Cow<'a, [i64]>,
    hi: Cow<'a, [i64]>,
    /// The window held in `data`: its first column and row in the image, and its width.
    wc: i64,
    wr: i64,
    ww: i64,
}

/// Per row of a disc-shaped image, the first and last column whose centre is in the disc.
fn disc_columns(w: i64, h: i64) -> (Vec<i64>, Vec<i64>) {
    let (mut lo, mut hi) = (Vec::new(), Vec::new());
    for r in 0..h {
        let y = 1.0 - (2.0 * r as f64 + 1.0) / h as f64;
        let half = (1.0 - y * y).max(0.0).sqrt();
        // columns whose centre x = -1 + (2c + 1)/w has |x| <= half (a hair of slack)
        let c_lo = (((1.0 - half) * w as f64 - 1.0) * 0.5 - 1e-9).ceil() as i64;
        let c_hi = (((1.0 + half) * w as f64 - 1.0) * 0.5 + 1e-9).floor() as i64;
        let (a, b) = if c_lo <= c_hi { (c_lo.max(0), c_hi.min(w - 1)) } else { (w / 2, w / 2) };
        lo.push(a);
        hi.push(b.max(a));
    }
    (lo, hi)
}

impl<'a, T: Sample> Source<'a, T> {
    fn new(img: &Image<'a, T>, edge: Edge) -> Self {
        let (w, h) = (img.width as i64, img.height as i64);
        let (lo, hi) = if edge == Edge::Disc { disc_columns(w, h) } else { (Vec::new(), Vec::new()) };
        Source { data: img.data, w, h, ch: img.channels, edge, lo: Cow::Owned(lo), hi: Cow::Owned(hi), wc: 0, wr: 0, ww: w }
    }

    /// Is the block of size x size pixels with upper-left pixel (c, r) inside the image (and the
    /// disc)?
    #[inline(always)]
    fn block_inside(&self, c: i64, r: i64, size: i64) -> bool {
        if c < 0 || r < 0 || c + size > self.w || r + size > self.h {
            return false;
        }
        if self.edge == Edge::Disc {
            for k in 0..size {
                let rr = (r + k) as usize;
                if c < self.lo[rr] || c + size - 1 > self.hi[rr] {
                    return false;
                }
            }
        }
        true
    }

    /// The pixel of the image that pixel (c, r), continued past the image's edges by its edge
    /// rule, stands for.
    #[inline]
    fn resolve(&self, c: i64, r: i64) -> (i64, i64) {
        let (w, h) = (self.w, self.h);
        match self.edge {
            Edge::Clamp => (c.clamp(0, w - 1), r.clamp(0, h - 1)),
            Edge::Equirect => {
                // Beyond a pole: the same distance from the pole on the meridian half a turn away.
                let (c, r) = if r < 0 {
                    (c + w / 2, -1 - r)
                } else if r >= h {
                    (c + w / 2, 2 * h - 1 - r)
                } else {
                    (c, r)
                };
                (c.rem_euclid(w), r.clamp(0, h - 1))
            }
            Edge::Quincuncial => {
                let (ti, tj) = (c.div_euclid(w), r.div_euclid(h));
                let (c, r) = (c - ti * w, r - tj * h);
                if (ti + tj) & 1 == 1 {
                    (w - 1 - c, h - 1 - r)
                } else {
                    (c, r)
                }
            }
            Edge::Disc => {
                let r = r.clamp(0, h - 1);
                (c.clamp(self.lo[r as usize], self.hi[r as usize]), r)
            }
        }
    }

    /// The sample offset of pixel (c, r), continued past the image's edges by its edge rule.
    #[inline]
    fn offset(&self, c: i64, r: i64) -> usize {
        let (c, r) = self.resolve(c, r);
        self.direct(c, r)
    }

    /// The sample offset of pixel (c, r) of the image (inside it and the window).
    #[inline(always)]
    fn direct(&self, c: i64, r: i64) -> usize {
        debug_assert!(c >= self.wc && c < self.wc + self.ww && r >= self.wr, "({c}, {r}) outside the window");
        ((r - self.wr) * self.ww + (c - self.wc)) as usize * self.ch
    }

    /// Samples from one row of the image to the next.
    #[inline(always)]
    fn stride(&self) -> usize {
        self.ww as usize * self.ch
    }
}

/// Per-thread scratch: one row of map coordinates, points, source coordinates, and taps.
struct Scratch {
    /// The output row's width.
    w: usize,
    /// Source pixel coordinates of the row's pixels.
    p: Vec<f64>,
    q: Vec<f64>,
    /// Columns at which the chain is evaluated exactly, and their results.
    cols: Vec<f64>,
    ea: Vec<f64>,
    eb: Vec<f64>,
    ep: Vec<f64>,
    eq: Vec<f64>,
    exact_span: Vec<u8>,
    level2: Vec<usize>,
    taps: Vec<(usize, f64)>,
    acc: Vec<f64>,
}

impl Scratch {
    fn new(w: usize, ch: usize) -> Self {
        Scratch {
            w,
            p: vec![0.0; w],
            q: vec![0.0; w],
            cols: Vec::new(),
            ea: Vec::new(),
            eb: Vec::new(),
            ep: Vec::new(),
            eq: Vec::new(),
            exact_span: Vec::new(),
            level2: Vec::new(),
            taps: Vec::with_capacity(64),
            acc: vec![0.0; ch + 1],
        }
    }
}

/// Columns between exactly mapped nodes of a row; see [`Options::max_error`].
const SPAN: usize = 16;
/// The largest deviation from its chord of a cubic that vanishes at the chord's ends, over the
/// largest of its deviations at the quarter points, is 1.094 (worst case: e(t) = t (1 - t)
/// (a + b t) with a suitable a/b; computed numerically): the checks use `max_error / 1.1`.
const CUBIC_SLACK: f64 = 1.1;
/// The parabola's check is this much stricter than the chord's (see `fit_span`).
const PARABOLA_MARGIN: f64 = 0.5;

/// `x.floor() as i64` without a call into libm (x86-64's baseline has no rounding instruction).
#[inline(always)]
fn floor_i64(x: f64) -> i64 {
    let i = x as i64;
    i - ((i as f64) > x) as i64
}

/// Reproject `src` (in space `from`) into `dst` (in space `to`).
///
/// Every output pixel whose centre is in the target's domain and whose point the source covers
/// gets a filtered value; the others get `opts.background`. `dst.channels` must be
/// `src.channels + opts.add_alpha as usize`. `progress`, when given, is called with (rows done,
/// rows in all) from the worker threads as rows complete.
pub fn reproject<T: Sample>(
    src: &Image<'_, T>,
    from: &Space,
    dst: &mut ImageMut<'_, T>,
    to: &Space,
    opts: &Options,
    progress: Option<&(dyn Fn(usize, usize) + Sync)>,
) -> Result<(), RasterError> {
    check(src, from, dst, to, opts)?;
    let t = opts.tiles as usize;
    if t > 1 && dst.width % t == 0 && dst.height % t == 0 {
        return reproject_tiled(src, from, dst, to, opts, progress);
    }
    let source = Source::new(src, from.edge());
    let sframe = from.frame(src.width, src.height, 1);
    let dframe = to.frame(dst.width, dst.height, opts.tiles);
    let dch = dst.channels;
    let (dw, dh) = (dst.width, dst.height);
    let mut background = opts.background.clone();
    background.resize(dch, 0.0);
    let background: Vec<T> = background.iter().map(|&v| T::from_f64(v)).collect();
    let lut: Vec<f64> = (0..=EWA_LUT_SIZE)
        .map(|k| (-0.5 * EWA_CUTOFF2 * k as f64 / EWA_LUT_SIZE as f64).exp())
        .collect();
    let tiled = opts.tiles > 1;
    let done = AtomicUsize::new(0);
    let job = Job { source: &source, from, to, sframe, dframe, opts, background: &background, lut: &lut, tiled };

    dst.data.par_chunks_mut(dw * dch).enumerate().for_each_init(
        || Scratch::new(dw, source.ch),
        |s, (j, row)| {
            job.row(j, row, s);
            if let Some(f) = progress {
                f(done.fetch_add(1, Ordering::Relaxed) + 1, dh);
            }
        },
    );
    Ok(())
}

/// `tiles` x `tiles` copies of a map whose size divides evenly: render one copy, then lay it
/// out as the plane's tiling ([`tile_quincuncial`]): the copy in tile column ti and row tj is the
/// map itself when ti + tj is even, turned by 180 degrees when odd. Every copy is then
/// pixel-identical (a continuous evaluation would differ by rounding at the map's exact ties).
fn reproject_tiled<T: Sample>(
    src: &Image<'_, T>,
    from: &Space,
    dst: &mut ImageMut<'_, T>,
    to: &Space,
    opts: &Options,
    progress: Option<&(dyn Fn(usize, usize) + Sync)>,
) -> Result<(), RasterError> {
    let t = opts.tiles as usize;
    let (tw, th, ch) = (dst.width / t, dst.height / t, dst.channels);
    let mut one = Vec::new();
    one.try_reserve_exact(tw * th * ch)
        .map_err(|_| RasterError(format!("not enough memory for one {tw} x {th} copy of the map")))?;
    one.resize(tw * th * ch, T::from_f64(0.0));
    let mut tile = ImageMut { data: &mut one, width: tw, height: th, channels: ch };
    reproject(src, from, &mut tile, to, &Options { tiles: 1, ..opts.clone() }, progress)?;
    let one = &one;
    dst.data.par_chunks_mut(dst.width * ch).enumerate().for_each(|(jj, row)| {
        let (tj, l) = (jj / th, jj % th);
        for ti in 0..t {
            let out = &mut row[ti * tw * ch..(ti + 1) * tw * ch];
            if (ti + tj) % 2 == 0 {
                out.copy_from_slice(&one[l * tw * ch..(l + 1) * tw * ch]);
            } else {
                let r = th - 1 - l;
                for k in 0..tw {
                    let o = (r * tw + tw - 1 - k) * ch;
                    out[k * ch..(k + 1) * ch].copy_from_slice(&one[o..o + ch]);
                }
            }
        }
    });
    Ok(())
}

fn check<T>(src: &Image<'_, T>, from: &Space, dst: &ImageMut<'_, T>, to: &Space, opts: &Options) -> Result<(), RasterError> {
    let e = |s: String| Err(RasterError(s));
    if src.width == 0 || src.height == 0 || src.channels == 0 {
        return e(format!("the source image is empty ({} x {} pixels, {} channels)", src.width, src.height, src.channels));
    }
    if dst.width == 0 || dst.height == 0 {
        return e(format!("the output size {} x {} has no pixels", dst.width, dst.height));
    }
    let n = src.width.checked_mul(src.height).and_then(|n| n.checked_mul(src.channels));
    if n != Some(src.data.len()) {
        return e(format!("the source buffer holds {} samples, not {} x {} x {}", src.data.len(), src.height, src.width, src.channels));
    }
    let want = src.channels + opts.add_alpha as usize;
    if dst.channels != want {
        return e(format!("the output must have {want} channels, not {}", dst.channels));
    }
    let n = dst.width.checked_mul(dst.height).and_then(|n| n.checked_mul(dst.channels));
    if n != Some(dst.data.len()) {
        return e(format!("the output buffer holds {} samples, not {} x {} x {}", dst.data.len(), dst.height, dst.width, dst.channels));
    }
    check_options(src.channels, dst.channels, from, to, opts)
}

/// The checks of [`check`] that need no buffers.
fn check_options(src_channels: usize, dst_channels: usize, from: &Space, to: &Space, opts: &Options) -> Result<(), RasterError> {
    let e = |s: String| Err(RasterError(s));
    let (src, dst) = (Dims { channels: src_channels }, Dims { channels: dst_channels });
    if opts.alpha && src.channels < 2 {
        return e("an alpha channel needs at least two channels (one of colour and the alpha)".into());
    }
    if opts.alpha && opts.add_alpha {
        return e("the source has an alpha channel already; do not add another".into());
    }
    if !opts.background.is_empty() && opts.background.len() != dst.channels {
        return e(format!("the background has {} values but the output has {} channels", opts.background.len(), dst.channels));
    }
    if !(opts.max_error >= 0.0) {
        return e(format!("max_error must be 0 or more source pixels, not {}", opts.max_error));
    }
    if opts.tiles == 0 || opts.tiles > 64 {
        return e(format!("tiles must be between 1 and 64, not {}", opts.tiles));
    }
    if opts.tiles > 1 && !to.is_quincuncial() {
        return e(format!("only the quincuncial layout tiles the plane; {} does not", to.name()));
    }
    if from.kind() != to.kind() {
        let what = |s: &Space| match s.kind() {
            Kind::Spherical => format!("{} shows the sphere", s.name()),
            Kind::Planar => format!("{} shows the disc", s.name()),
        };
        return e(format!(
            "cannot reproject between {} and {}: {} and {}; a disc/METHOD map goes to and from 'disc' or another disc/METHOD",
            from.name(),
            to.name(),
            what(from),
            what(to)
        ));
    }
    Ok(())
}

/// Channel counts, for the messages of [`check_options`].
struct Dims {
    channels: usize,
}

struct Job<'a, T> {
    source: &'a Source<'a, T>,
    from: &'a Space,
    to: &'a Space,
    sframe: Frame,
    dframe: Frame,
    opts: &'a Options,
    background: &'a [T],
    lut: &'a [f64],
    tiled: bool,
}

impl<T: Sample> Job<'_, T> {
    fn row(&self, j: usize, row: &mut [T], s: &mut Scratch) {
        let dch = self.background.len();
        let w = s.w;
        if self.opts.filter == Filter::Antialiased {
            for i in 0..w {
                let px = &mut row[i * dch..(i + 1) * dch];
                let chain = self.aa_chain(i, j);
                self.aa_sample(&chain, px, &mut s.taps, &mut s.acc);
            }
            return;
        }
        self.row_coordinates(j, s);
        self.sample(&s.p, &s.q, row, &mut s.taps, &mut s.acc);
    }

    /// The pixels at source coordinates (p[i], q[i]) into row (a run of output pixels).
    fn sample(&self, p: &[f64], q: &[f64], row: &mut [T], taps: &mut Vec<(usize, f64)>, acc: &mut [f64]) {
        match (self.source.ch, self.opts.alpha) {
            (1, false) => self.sample_row::<1, false>(p, q, row),
            (2, false) => self.sample_row::<2, false>(p, q, row),
            (2, true) => self.sample_row::<2, true>(p, q, row),
            (3, false) => self.sample_row::<3, false>(p, q, row),
            (4, false) => self.sample_row::<4, false>(p, q, row),
            (4, true) => self.sample_row::<4, true>(p, q, row),
            _ => self.sample_row_any(p, q, row, taps, acc),
        }
    }

    /// Any channel count (and 3 + alpha): taps, then a weighted average.
    fn sample_row_any(&self, p: &[f64], q: &[f64], row: &mut [T], taps: &mut Vec<(usize, f64)>, acc: &mut [f64]) {
        let dch = self.background.len();
        for i in 0..p.len() {
            let (fx, fy) = (p[i], q[i]);
            let px = &mut row[i * dch..(i + 1) * dch];
            if !(fx.is_finite() && fy.is_finite()) {
                px.copy_from_slice(self.background);
                continue;
            }
            taps.clear();
            match self.opts.filter {
                Filter::Nearest => {
                    let (c, r) = (floor_i64(fx + 0.5), floor_i64(fy + 0.5));
                    taps.push((self.source.offset(c, r), 1.0));
                }
                Filter::Bilinear => self.bilinear_taps(fx, fy, taps),
                Filter::Bicubic => self.bicubic_taps(fx, fy, taps),
                Filter::Antialiased => unreachable!(),
            }
            self.blend(taps, px, acc);
        }
    }

    /// C channels (the last one alpha when A), fixed at compile time: no taps list.
    fn sample_row<const C: usize, const A: bool>(&self, p: &[f64], q: &[f64], row: &mut [T]) {
        let dch = self.background.len();
        let src = self.source;
        let data = src.data;
        let add_alpha = self.opts.add_alpha;
        for (i, px) in row.chunks_exact_mut(dch).enumerate() {
            let (fx, fy) = (p[i], q[i]);
            if !(fx.is_finite() && fy.is_finite()) {
                px.copy_from_slice(self.background);
                continue;
            }
            let mut acc = [0.0f64; C];
            match self.opts.filter {
                Filter::Nearest => {
                    let o = src.offset(floor_i64(fx + 0.5), floor_i64(fy + 0.5));
                    px[..C].copy_from_slice(&data[o..o + C]);
                    if add_alpha {
                        px[C] = T::from_f64(T::MAX);
                    }
                    continue;
                }
                Filter::Bilinear => {
                    let (c, r) = (floor_i64(fx), floor_i64(fy));
                    let (tx, ty) = (fx - c as f64, fy - r as f64);
                    let offs = if src.block_inside(c, r, 2) {
                        let o = src.direct(c, r);
                        let stride = src.stride();
                        [o, o + C, o + stride, o + stride + C]
                    } else {
                        [src.offset(c, r), src.offset(c + 1, r), src.offset(c, r + 1), src.offset(c + 1, r + 1)]
                    };
                    let w = [(1.0 - tx) * (1.0 - ty), tx * (1.0 - ty), (1.0 - tx) * ty, tx * ty];
                    accumulate::<T, C, A, 4>(data, &offs, &w, &mut acc);
                }
                Filter::Bicubic => {
                    let (c, r) = (floor_i64(fx), floor_i64(fy));
                    let wx = catmull_rom(fx - c as f64);
                    let wy = catmull_rom(fy - r as f64);
                    let (c, r) = (c - 1, r - 1);
                    let mut offs = [0usize; 16];
                    let mut w = [0.0f64; 16];
                    let inside = src.block_inside(c, r, 4);
                    for dr in 0..4 {
                        for dc in 0..4 {
                            let (cc, rr) = (c + dc as i64, r + dr as i64);
                            offs[dr * 4 + dc] = if inside { src.direct(cc, rr) } else { src.offset(cc, rr) };
                            w[dr * 4 + dc] = wy[dr] * wx[dc];
                        }
                    }
                    accumulate::<T, C, A, 16>(data, &offs, &w, &mut acc);
                }
                Filter::Antialiased => unreachable!(),
            }
            for k in 0..C {
                px[k] = T::from_f64(acc[k]);
            }
            if add_alpha {
                px[C] = T::from_f64(T::MAX);
            }
        }
    }

    /// Source pixel coordinates of every pixel of output row j, into s.p and s.q (NaN where
    /// there is nothing to show): exact at nodes every [`SPAN`] pixels, interpolated in between
    /// where checks show the error is within `max_error` (see [`Options::max_error`]).
    fn row_coordinates(&self, j: usize, s: &mut Scratch) {
        let w = s.w;
        let tol = self.opts.max_error;
        // A tiling whose copies are not whole images (see reproject_tiled) has kinks on every
        // copy's lines: map it exactly.
        if tol == 0.0 || self.opts.filter == Filter::Nearest || w < 2 * SPAN || self.tiled {
            s.cols.clear();
            s.cols.extend((0..w).map(|i| i as f64));
            self.eval_exact(j, s);
            s.p.copy_from_slice(&s.ep);
            s.q.copy_from_slice(&s.eq);
            return;
        }
        // Nodes 0, SPAN, 2 SPAN, ..., w - 1, then for each span its quarter, mid and
        // three-quarter points as checks.
        let spans = (w - 1).div_ceil(SPAN);
        let node = |k: usize| (k * SPAN).min(w - 1);
        s.cols.clear();
        for k in 0..=spans {
            s.cols.push(node(k) as f64);
        }
        for k in 0..spans {
            let (i0, i1) = (node(k), node(k + 1));
            for q in 1..4 {
                s.cols.push((i0 + (i1 - i0) * q / 4) as f64);
            }
        }
        self.eval_exact(j, s);
        // Output columns of the row's kinks: a span or half that holds one strictly inside is
        // not interpolated.
        let mut kx = [0.0; 3];
        let nk = self.to.kinks_on_row(self.dframe.map_y(j as f64), &mut kx);
        let kink_cols = kx.map(|x| (x - self.dframe.ox) / self.dframe.sx - 0.5);
        let smooth = |a: usize, b: usize| kink_cols[..nk].iter().all(|&c| !(c > a as f64 && c < b as f64));
        // The checks use a tolerance below max_error: a cubic deviation from the chord that is
        // `tol` at the quarter points can reach `CUBIC_SLACK * tol` between them.
        let tol = tol / CUBIC_SLACK;
        // Level 1: a span is interpolated between its nodes if its quarter points agree.
        // Level 2 (full spans that fail): each half is checked the same way at its own quarter
        // points (the span's quarter point is the half's midpoint; two more are mapped) and
        // interpolated if they agree; otherwise the rest of its pixels are mapped exactly.
        s.exact_span.clear();
        s.level2.clear();
        for k in 0..spans {
            let (i0, i1) = (node(k), node(k + 1));
            // The five exact points of the span: its nodes and its quarter points.
            let idx = [k, spans + 1 + 3 * k, spans + 2 + 3 * k, spans + 3 + 3 * k, k + 1];
            let cols: [usize; 5] = idx.map(|c| s.cols[c] as usize);
            let ps = idx.map(|c| s.ep[c]);
            let qs = idx.map(|c| s.eq[c]);
            for m in 0..5 {
                s.p[cols[m]] = ps[m];
                s.q[cols[m]] = qs[m];
            }
            let finite = ps.iter().chain(qs.iter()).all(|v| v.is_finite());
            let ts = [0.0, (cols[1] - i0) as f64 / (i1 - i0) as f64, (cols[2] - i0) as f64 / (i1 - i0) as f64, (cols[3] - i0) as f64 / (i1 - i0) as f64, 1.0];
            if finite && smooth(i0, i1) && fit_span(&mut s.p, &mut s.q, i0, i1, &ps, &qs, &ts, tol) {
                for m in 1..4 {
                    s.p[cols[m]] = ps[m];
                    s.q[cols[m]] = qs[m];
                }
                s.exact_span.push(0);
            } else if finite && i1 - i0 == SPAN {
                s.exact_span.push(1);
                s.level2.push(k);
            } else {
                s.exact_span.push(2);
            }
        }
        // Level 2: the quarter points of the halves of the failed spans (offsets 2, 6, 10, 14).
        if !s.level2.is_empty() {
            s.cols.clear();
            for &k in &s.level2 {
                for m in 0..4 {
                    s.cols.push((node(k) + 4 * m + 2) as f64);
                }
            }
            self.eval_exact(j, s);
            const HALF: usize = SPAN / 2;
            const TS: [f64; 5] = [0.0, 0.25, 0.5, 0.75, 1.0];
            for (n, &k) in s.level2.iter().enumerate() {
                let mut mask = 0u8;
                for h in 0..2 {
                    let b = node(k) + HALF * h;
                    let (e1, e3) = (2 * h, 2 * h + 1);
                    let ps = [s.p[b], s.ep[4 * n + e1], s.p[b + 4], s.ep[4 * n + e3], s.p[b + 8]];
                    let qs = [s.q[b], s.eq[4 * n + e1], s.q[b + 4], s.eq[4 * n + e3], s.q[b + 8]];
                    let finite = ps.iter().chain(qs.iter()).all(|v| v.is_finite());
                    if finite && smooth(b, b + HALF) && fit_span(&mut s.p, &mut s.q, b, b + HALF, &ps, &qs, &TS, tol) {
                        s.p[b + 4] = ps[2];
                        s.q[b + 4] = qs[2];
                    } else {
                        mask |= 1 << h;
                    }
                    s.p[b + 2] = ps[1];
                    s.q[b + 2] = qs[1];
                    s.p[b + 6] = ps[3];
                    s.q[b + 6] = qs[3];
                }
                s.exact_span[k] = 16 | mask;
            }
        }
        // The rest exactly: whole spans (2), or the odd pixels of level-2 halves that failed.
        s.cols.clear();
        for k in 0..spans {
            let (i0, i1) = (node(k), node(k + 1));
            match s.exact_span[k] {
                0 => {}
                2 => s.cols.extend((i0 + 1..i1).map(|i| i as f64)),
                mask => {
                    for h in 0..2 {
                        if mask & (1 << h) != 0 {
                            let b = i0 + SPAN / 2 * h;
                            s.cols.extend([b + 1, b + 3, b + 5, b + 7].map(|i| i as f64));
                        }
                    }
                }
            }
        }
        if !s.cols.is_empty() {
            self.eval_exact(j, s);
            for (n, &c) in s.cols.iter().enumerate() {
                s.p[c as usize] = s.ep[n];
                s.q[c as usize] = s.eq[n];
            }
        }
    }

    /// The exact chain at the (possibly fractional) columns s.cols of output row j: source pixel
    /// coordinates into s.ep, s.eq, through the batch kernels.
    fn eval_exact(&self, j: usize, s: &mut Scratch) {
        let n = s.cols.len();
        for v in [&mut s.ea, &mut s.eb, &mut s.ep, &mut s.eq] {
            v.resize(n, 0.0);
        }
        let y = self.dframe.map_y(j as f64);
        for k in 0..n {
            let (mut a, mut b) = (self.dframe.map_x(s.cols[k]), y);
            if self.tiled {
                (a, b) = tile_quincuncial(a, b);
            }
            s.ea[k] = a;
            s.eb[k] = b;
        }
        // output map -> points
        match self.to {
            Space::Map(m) => {
                let _ = m.inverse_f64(&s.ea, &s.eb, &mut s.ep, &mut s.eq, false);
            }
            _ => {
                for k in 0..n {
                    (s.ep[k], s.eq[k]) = self.to.point_of(s.ea[k], s.eb[k]);
                }
            }
        }
        // points -> source map -> source pixels
        match self.from {
            Space::Map(m) => {
                let _ = m.forward_f64(&s.ep, &s.eq, &mut s.ea, &mut s.eb, false);
            }
            _ => {
                s.ea.copy_from_slice(&s.ep);
                s.eb.copy_from_slice(&s.eq);
            }
        }
        for k in 0..n {
            (s.ep[k], s.eq[k]) = self.sframe.pixel(s.ea[k], s.eb[k]);
        }
    }

    #[inline(always)]
    fn bilinear_taps(&self, fx: f64, fy: f64, taps: &mut Vec<(usize, f64)>) {
        let (c, r) = (floor_i64(fx), floor_i64(fy));
        let (tx, ty) = (fx - c as f64, fy - r as f64);
        let src = self.source;
        let offs = if src.block_inside(c, r, 2) {
            let o = src.direct(c, r);
            let row = src.stride();
            [o, o + src.ch, o + row, o + row + src.ch]
        } else {
            [src.offset(c, r), src.offset(c + 1, r), src.offset(c, r + 1), src.offset(c + 1, r + 1)]
        };
        taps.extend_from_slice(&[
            (offs[0], (1.0 - tx) * (1.0 - ty)),
            (offs[1], tx * (1.0 - ty)),
            (offs[2], (1.0 - tx) * ty),
            (offs[3], tx * ty),
        ]);
    }

    #[inline(always)]
    fn bicubic_taps(&self, fx: f64, fy: f64, taps: &mut Vec<(usize, f64)>) {
        let (c0, r0) = (floor_i64(fx), floor_i64(fy));
        let wx = catmull_rom(fx - c0 as f64);
        let wy = catmull_rom(fy - r0 as f64);
        let (c, r) = (c0 - 1, r0 - 1);
        let src = self.source;
        let inside = src.block_inside(c, r, 4);
        for (dr, &wr) in wy.iter().enumerate() {
            for (dc, &wc) in wx.iter().enumerate() {
                let (cc, rr) = (c + dc as i64, r + dr as i64);
                let o = if inside { src.direct(cc, rr) } else { src.offset(cc, rr) };
                taps.push((o, wr * wc));
            }
        }
    }

    /// The chain with dual numbers at output pixel (i, j) for the antialiased filter: the source
    /// pixel coordinates and their Jacobian per output pixel, [fx, fy, dfx/di, dfx/dj, dfy/di,
    /// dfy/dj].
    #[inline]
    fn aa_chain(&self, i: usize, j: usize) -> [f64; 6] {
        let f = self.dframe;
        // Seed with the derivatives of the map coordinates per output pixel step.
        let mut a = Dual2::new(f.map_x(i as f64), f.sx, 0.0);
        let mut b = Dual2::new(f.map_y(j as f64), 0.0, f.sy);
        if self.tiled {
            (a, b) = tile_quincuncial(a, b);
        }
        let (p, q) = self.to.point_of(a, b);
        let (ma, mb) = self.from.map_of(p, q);
        let (fx, fy) = self.sframe.pixel(ma, mb);
        [fx.v, fy.v, fx.d[0], fx.d[1], fy.d[0], fy.d[1]]
    }

    /// The antialiased filter at the output pixel whose chain is `chain` ([`Self::aa_chain`]).
    fn aa_sample(&self, chain: &[f64; 6], px: &mut [T], taps: &mut Vec<(usize, f64)>, acc: &mut [f64]) {
        let (fx, fy) = (chain[0], chain[1]);
        if !(fx.is_finite() && fy.is_finite()) {
            px.copy_from_slice(self.background);
            return;
        }
        taps.clear();
        let jac = [chain[2], chain[3], chain[4], chain[5]];
        if jac.iter().all(|d| d.is_finite()) {
            self.ewa_taps(fx, fy, jac, taps);
        }
        if taps.is_empty() {
            // A singular point of the chain (infinite derivative): fall back to bilinear.
            self.bilinear_taps(fx, fy, taps);
        }
        self.blend(taps, px, acc);
    }

    /// Taps of the elliptical weighted average at (fx, fy) with Jacobian [[j0, j1], [j2, j3]]
    /// (source pixels per output pixel; columns: along output x, along output y).
    fn ewa_taps(&self, fx: f64, fy: f64, jac: [f64; 4], taps: &mut Vec<(usize, f64)>) {
        let [j0, j1, j2, j3] = jac;
        // Sigma = (J J^T + I) / 4
        let sxx = 0.25 * (j0 * j0 + j1 * j1 + 1.0);
        let sxy = 0.25 * (j0 * j2 + j1 * j3);
        let syy = 0.25 * (j2 * j2 + j3 * j3 + 1.0);
        let det = sxx * syy - sxy * sxy;
        if !(det > 0.0) || !det.is_finite() {
            return;
        }
        // Q = Sigma^-1: d^2 = qa dx^2 + 2 qb dx dy + qc dy^2
        let (qa, qb, qc) = (syy / det, -sxy / det, sxx / det);
        let rx = (EWA_CUTOFF2 * sxx).sqrt();
        let ry = (EWA_CUTOFF2 * syy).sqrt();
        let stride_x = (2.0 * rx / EWA_MAX_SPAN).ceil().max(1.0) as i64;
        let stride_y = (2.0 * ry / EWA_MAX_SPAN).ceil().max(1.0) as i64;
        let lut_scale = EWA_LUT_SIZE as f64 / EWA_CUTOFF2;
        let src = self.source;
        let r0 = -floor_i64(ry - fy);
        let r1 = floor_i64(fy + ry);
        let mut r = r0;
        while r <= r1 {
            let dy = r as f64 - fy;
            let disc = qb * qb * dy * dy - qa * (qc * dy * dy - EWA_CUTOFF2);
            if disc >= 0.0 {
                let sq = disc.sqrt();
                let c0 = -floor_i64(-(fx + (-qb * dy - sq) / qa));
                let c1 = floor_i64(fx + (-qb * dy + sq) / qa);
                let mut c = c0;
                while c <= c1 {
                    let dx = c as f64 - fx;
                    let d2 = qa * dx * dx + 2.0 * qb * dx * dy + qc * dy * dy;
                    if d2 < EWA_CUTOFF2 {
                        let w = self.lut[(d2 * lut_scale) as usize];
                        taps.push((src.offset(c, r), w));
                    }
                    c += stride_x;
                }
            }
            r += stride_y;
        }
    }

    /// Weighted average of the taps into one output pixel (premultiplied when there is alpha).
    #[inline(always)]
    fn blend(&self, taps: &[(usize, f64)], px: &mut [T], acc: &mut [f64]) {
        let data = self.source.data;
        let ch = self.source.ch;
        let acc = &mut acc[..ch];
        acc.iter_mut().for_each(|a| *a = 0.0);
        let mut wsum = 0.0;
        if self.opts.alpha {
            let ia = ch - 1;
            let mut asum = 0.0;
            for &(o, w) in taps {
                let s = &data[o..o + ch];
                let wa = w * s[ia].to_f64();
                for k in 0..ia {
                    acc[k] += wa * s[k].to_f64();
                }
                asum += wa;
                wsum += w;
            }
            let alpha = if wsum != 0.0 { asum / wsum } else { 0.0 };
            for k in 0..ia {
                px[k] = T::from_f64(if asum != 0.0 { acc[k] / asum } else { 0.0 });
            }
            px[ia] = T::from_f64(alpha);
            return;
        }
        for &(o, w) in taps {
            let s = &data[o..o + ch];
            for k in 0..ch {
                acc[k] += w * s[k].to_f64();
            }
            wsum += w;
        }
        let inv = if wsum != 0.0 { 1.0 / wsum } else { 0.0 };
        for k in 0..ch {
            px[k] = T::from_f64(acc[k] * inv);
        }
        if self.opts.add_alpha {
            px[ch] = T::from_f64(T::MAX);
        }
    }
}

/// Linear interpolation of the source coordinates over output columns i0..=i1.
#[inline(always)]
fn fill_lerp(p: &mut [f64], q: &mut [f64], i0: usize, i1: usize, a: (f64, f64), b: (f64, f64)) {
    let inv = 1.0 / (i1 - i0) as f64;
    for i in i0..=i1 {
        let t = (i - i0) as f64 * inv;
        p[i] = a.0 + t * (b.0 - a.0);
        q[i] = a.1 + t * (b.1 - a.1);
    }
}

/// Fill columns i0..=i1 of (p, q) from the five exact points (ps, qs) at fractions ts of the
/// span (0, about 1/4, 1/2, 3/4, 1), if an interpolant checks out: the parabola through points
/// 0, 2 and 4 where points 1 and 3 lie within `tol` of it, else the chord where points 1, 2, 3
/// lie within `tol` of it; false (nothing written) if neither does.
///
/// The parabola's error vanishes at 0, 1/2 and 1; where the map is smooth at the scale of the
/// span it is a cubic c t (t - 1/2)(t - 1) to leading order, whose largest value on [0, 1] is
/// 1.03 times its value at the quarter points; the parabola is checked against
/// `PARABOLA_MARGIN * tol` (tol = `max_error / CUBIC_SLACK`), since the next order's terms have
/// only two checks to show them (measured: the worst interpolated point then stays within
/// max_error, tests below and tests/test_raster.py). The parabola follows the curvature of a map (the conformal square's,
/// the quincuncial layout's), where the chord would need the span mapped exactly: with it the
/// 4096 x 2048 -> 2048 x 2048 quincuncial reprojection took 0.25 s instead of 0.38 s (two
/// threads, measured before the vectorised kernels made the exact points cheap too).
#[inline]
#[allow(clippy::too_many_arguments)]
fn fit_span(p: &mut [f64], q: &mut [f64], i0: usize, i1: usize, ps: &[f64; 5], qs: &[f64; 5], ts: &[f64; 5], tol: f64) -> bool {
    // Lagrange weights of the parabola through t = 0, tm, 1 at t.
    let tm = ts[2];
    let weights = |t: f64| [(t - tm) * (t - 1.0) / tm, t * (t - 1.0) / (tm * (tm - 1.0)), t * (t - tm) / (1.0 - tm)];
    let parabola = |w: [f64; 3], v: &[f64; 5]| w[0] * v[0] + w[1] * v[2] + w[2] * v[4];
    let tol_p = tol * PARABOLA_MARGIN;
    let on_parabola = [1, 3].iter().all(|&m| {
        let w = weights(ts[m]);
        (parabola(w, ps) - ps[m]).abs() <= tol_p && (parabola(w, qs) - qs[m]).abs() <= tol_p
    });
    if on_parabola {
        let inv = 1.0 / (i1 - i0) as f64;
        for i in i0..=i1 {
            let w = weights((i - i0) as f64 * inv);
            p[i] = parabola(w, ps);
            q[i] = parabola(w, qs);
        }
        return true;
    }
    if on_chord(ps, qs, ts, tol) {
        fill_lerp(p, q, i0, i1, (ps[0], qs[0]), (ps[4], qs[4]));
        return true;
    }
    false
}

/// Do the inner points (p, q)[1..4] at fractions ts[1..4] lie within `tol` of the chord from
/// point 0 to point 4, in both coordinates?
#[inline(always)]
fn on_chord(ps: &[f64; 5], qs: &[f64; 5], ts: &[f64; 5], tol: f64) -> bool {
    (1..4).all(|m| {
        let t = ts[m];
        (ps[0] + t * (ps[4] - ps[0]) - ps[m]).abs() <= tol && (qs[0] + t * (qs[4] - qs[0]) - qs[m]).abs() <= tol
    })
}

/// Weighted sum of N taps of C channels into `acc`; with alpha (A, the last channel), colour is
/// averaged premultiplied: acc = (sum w a c / sum w a, ..., sum w a) (the weights sum to 1).
#[inline(always)]
fn accumulate<T: Sample, const C: usize, const A: bool, const N: usize>(data: &[T], offs: &[usize; N], w: &[f64; N], acc: &mut [f64; C]) {
    if A {
        for t in 0..N {
            let p = &data[offs[t]..offs[t] + C];
            let wa = w[t] * p[C - 1].to_f64();
            for k in 0..C - 1 {
                acc[k] += wa * p[k].to_f64();
            }
            acc[C - 1] += wa;
        }
        let asum = acc[C - 1];
        for k in 0..C - 1 {
            acc[k] = if asum > 0.0 { acc[k] / asum } else { 0.0 };
        }
        acc[C - 1] = asum.max(0.0);
    } else {
        for t in 0..N {
            let p = &data[offs[t]..offs[t] + C];
            for k in 0..C {
                acc[k] += w[t] * p[k].to_f64();
            }
        }
    }
}

/// Catmull-Rom weights of the four taps at offsets -1, 0, 1, 2 for a fraction t in [0, 1).
#[inline(always)]
fn catmull_rom(t: f64) -> [f64; 4] {
    let t2 = t * t;
    let t3 = t2 * t;
    [
        0.5 * (-t3 + 2.0 * t2 - t),
        0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
        0.5 * (-3.0 * t3 + 4.0 * t2 + t),
        0.5 * (t3 - t2),
    ]
}

/// The continuous source pixel coordinates (centres at integers) of the output pixel (i, j),
/// NaN when it shows nothing: the chain [`reproject`] samples at, for tests and tools.
pub fn source_pixel(from: &Space, src_size: (usize, usize), to: &Space, dst_size: (usize, usize), i: f64, j: f64) -> (f64, f64) {
    let sf = from.frame(src_size.0, src_size.1, 1);
    let df = to.frame(dst_size.0, dst_size.1, 1);
    let (p, q) = to.point_of(df.map_x(i), df.map_y(j));
    let (a, b) = from.map_of(p, q);
    sf.pixel(a, b)
}

// ---------------------------------------------------------------------------------------------
// Out of core: the output in bands of rows, each band in tiles, each tile reading only the
// window of the source that its taps touch.
// ---------------------------------------------------------------------------------------------

/// A rectangle of whole source pixels: columns `col..col + width`, rows `row..row + height`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Window {
    pub col: usize,
    pub row: usize,
    pub width: usize,
    pub height: usize,
}

impl Window {
    /// Pixels in the window.
    pub fn pixels(&self) -> usize {
        self.width * self.height
    }
}

/// The unwrapped tap box of a pixel or a tile: columns c0..=c1, rows r0..=r1, in source pixel
/// indices before the edge rule (they may lie off the image). Empty when c0 > c1.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct TapBox {
    c0: i64,
    c1: i64,
    r0: i64,
    r1: i64,
}

impl TapBox {
    const EMPTY: TapBox = TapBox { c0: i64::MAX, c1: i64::MIN, r0: i64::MAX, r1: i64::MIN };

    fn is_empty(&self) -> bool {
        self.c0 > self.c1
    }

    fn union(self, o: TapBox) -> TapBox {
        TapBox { c0: self.c0.min(o.c0), c1: self.c1.max(o.c1), r0: self.r0.min(o.r0), r1: self.r1.max(o.r1) }
    }

    /// Around the real point (x, y), `lo` pixels before floor and `hi` after it.
    #[inline(always)]
    fn around(x: f64, y: f64, lo: i64, hi: i64) -> TapBox {
        let (c, r) = (floor_i64(x.clamp(-1e15, 1e15)), floor_i64(y.clamp(-1e15, 1e15)));
        TapBox { c0: c - lo, c1: c + hi, r0: r - lo, r1: r + hi }
    }
}

/// Out-of-core reprojection: [`reproject`] rendered `rows` output rows at a time
/// ([`Banded::render`]), each band in tiles of whole columns; each tile asks for the one
/// window of the source that holds every tap its pixels touch (through the edge rules: the
/// longitude wrap, the continuation over a pole, the quincuncial tiling, the disc's clamp), so
/// the source need never be in memory whole. The result is bit for bit that of [`reproject`]:
/// the source coordinates of a band are computed by whole rows exactly as there (row
/// interpolation included), then each tile's windows are taken from them, so the window is
/// exact (the box of the taps actually used, made a rectangle; a box that wraps around the
/// antimeridian or crosses the quincuncial square's edge becomes the rectangle around all
/// its pieces, which may be whole rows).
pub struct Banded {
    from: Space,
    to: Space,
    src: (usize, usize, usize),
    dst: (usize, usize, usize),
    opts: Options,
    lo: Vec<i64>,
    hi: Vec<i64>,
    tile: usize,
    lut: Vec<f64>,
}

impl Banded {
    /// A `src` = (width, height, channels) image in `from` into a `dst` = (width, height)
    /// image in `to`; the output has `channels + opts.add_alpha` channels. `tiles` > 1 is not
    /// supported here (an error).
    pub fn new(src: (usize, usize, usize), from: &Space, dst: (usize, usize), to: &Space, opts: &Options) -> Result<Banded, RasterError> {
        let (sw, sh, sc) = src;
        if sw == 0 || sh == 0 || sc == 0 {
            return Err(RasterError(format!("the source image is empty ({sw} x {sh} pixels, {sc} channels)")));
        }
        if dst.0 == 0 || dst.1 == 0 {
            return Err(RasterError(format!("the output size {} x {} has no pixels", dst.0, dst.1)));
        }
        let dc = sc + opts.add_alpha as usize;
        check_options(sc, dc, from, to, opts)?;
        if opts.tiles > 1 {
            return Err(RasterError("tiled copies (tiles > 1) are rendered in memory only; reproject one copy and lay it out".into()));
        }
        let (lo, hi) = if from.edge() == Edge::Disc { disc_columns(sw as i64, sh as i64) } else { (Vec::new(), Vec::new()) };
        let lut = (0..=EWA_LUT_SIZE).map(|k| (-0.5 * EWA_CUTOFF2 * k as f64 / EWA_LUT_SIZE as f64).exp()).collect();
        Ok(Banded { from: *from, to: *to, src, dst: (dst.0, dst.1, dc), opts: opts.clone(), lo, hi, tile: 256, lut })
    }

    /// Output columns per tile (default 256; at least 1).
    pub fn set_tile_width(&mut self, cols: usize) {
        self.tile = cols.max(1);
    }

    /// Channels of the output.
    pub fn channels(&self) -> usize {
        self.dst.2
    }

    /// Bytes of working memory per output row, besides the output row itself: the source
    /// coordinates kept for the band (16 bytes a pixel, 48 with the antialiased filter).
    pub fn coordinate_bytes_per_row(&self) -> usize {
        self.dst.0 * if self.opts.filter == Filter::Antialiased { 48 } else { 16 }
    }

    /// The windows of the source that output rows `j0..j1` need, tile by tile: (first column,
    /// end column, window; None where no pixel of the tile shows the source).
    pub fn windows(&self, j0: usize, j1: usize) -> Vec<(usize, usize, Option<Window>)> {
        let coords = self.coordinates(j0, j1);
        self.tiles().map(|(i0, i1)| (i0, i1, self.tile_window(&coords, Tile { i0, i1, k0: 0, k1: j1 - j0 }))).collect()
    }

    fn tiles(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        let (dw, t) = (self.dst.0, self.tile);
        (0..dw.div_ceil(t)).map(move |k| (k * t, ((k + 1) * t).min(dw)))
    }

    fn job<'a, T: Sample>(&'a self, source: &'a Source<'a, T>, background: &'a [T]) -> Job<'a, T> {
        Job {
            source,
            from: &self.from,
            to: &self.to,
            sframe: self.from.frame(self.src.0, self.src.1, 1),
            dframe: self.to.frame(self.dst.0, self.dst.1, 1),
            opts: &self.opts,
            background,
            lut: &self.lut,
            tiled: false,
        }
    }

    /// The source coordinates of rows j0..j1 (computed as [`reproject`] does).
    fn coordinates(&self, j0: usize, j1: usize) -> Coords {
        let dw = self.dst.0;
        let n = (j1 - j0) * dw;
        let empty = Source::<u8> { data: &[], w: self.src.0 as i64, h: self.src.1 as i64, ch: self.src.2, edge: self.from.edge(), lo: Cow::Borrowed(&self.lo), hi: Cow::Borrowed(&self.hi), wc: 0, wr: 0, ww: 0 };
        let bg = vec![0u8; self.dst.2];
        let job = self.job(&empty, &bg);
        if self.opts.filter == Filter::Antialiased {
            let mut chains = vec![[0.0; 6]; n];
            chains.par_chunks_mut(dw).enumerate().for_each(|(k, row)| {
                for (i, c) in row.iter_mut().enumerate() {
                    *c = job.aa_chain(i, j0 + k);
                }
            });
            Coords::Chains(chains)
        } else {
            let (mut p, mut q) = (vec![0.0; n], vec![0.0; n]);
            p.par_chunks_mut(dw).zip(q.par_chunks_mut(dw)).enumerate().for_each_init(
                || Scratch::new(dw, self.src.2),
                |s, (k, (pr, qr))| {
                    job.row_coordinates(j0 + k, s);
                    pr.copy_from_slice(&s.p);
                    qr.copy_from_slice(&s.q);
                },
            );
            Coords::Points(p, q)
        }
    }

    /// The unwrapped box of the taps of one output pixel (empty where it shows nothing).
    #[inline]
    fn pixel_box(&self, coords: &Coords, k: usize) -> TapBox {
        match coords {
            Coords::Points(p, q) => {
                let (x, y) = (p[k], q[k]);
                if !(x.is_finite() && y.is_finite()) {
                    return TapBox::EMPTY;
                }
                match self.opts.filter {
                    Filter::Nearest => TapBox::around(x + 0.5, y + 0.5, 0, 0),
                    Filter::Bilinear => TapBox::around(x, y, 0, 1),
                    _ => TapBox::around(x, y, 1, 2),
                }
            }
            Coords::Chains(c) => {
                let [x, y, j0, j1, j2, j3] = c[k];
                if !(x.is_finite() && y.is_finite()) {
                    return TapBox::EMPTY;
                }
                // The bilinear fallback, and the EWA ellipse's bounding box (as in ewa_taps,
                // with a pixel of slack for rounding).
                let b = TapBox::around(x, y, 0, 1);
                if ![j0, j1, j2, j3].iter().all(|d| d.is_finite()) {
                    return b;
                }
                let rx = (EWA_CUTOFF2 * 0.25 * (j0 * j0 + j1 * j1 + 1.0)).sqrt().min(1e15);
                let ry = (EWA_CUTOFF2 * 0.25 * (j2 * j2 + j3 * j3 + 1.0)).sqrt().min(1e15);
                let e = TapBox {
                    c0: floor_i64((x - rx).max(-1e15)) - 1,
                    c1: floor_i64((x + rx).min(1e15)) + 1,
                    r0: floor_i64((y - ry).max(-1e15)) - 1,
                    r1: floor_i64((y + ry).min(1e15)) + 1,
                };
                b.union(e)
            }
        }
    }

    /// The window of the source that holds every tap of the tile's pixels (columns i0..i1 of
    /// rows k0..k1 of the band whose coordinates are `coords`); None when no pixel shows the
    /// source.
    fn tile_window(&self, coords: &Coords, t: Tile) -> Option<Window> {
        let dw = self.dst.0;
        let b = (t.k0..t.k1)
            .into_par_iter()
            .map(|k| (t.i0..t.i1).fold(TapBox::EMPTY, |b, i| b.union(self.pixel_box(coords, k * dw + i))))
            .reduce(|| TapBox::EMPTY, TapBox::union);
        if b.is_empty() {
            return None;
        }
        Some(self.resolve_box(b))
    }

    /// The rectangle of image pixels that the edge rule sends the unwrapped box `b` to.
    fn resolve_box(&self, b: TapBox) -> Window {
        let (w, h) = (self.src.0 as i64, self.src.1 as i64);
        let full = Window { col: 0, row: 0, width: w as usize, height: h as usize };
        let rect = |c0: i64, c1: i64, r0: i64, r1: i64| Window { col: c0 as usize, row: r0 as usize, width: (c1 - c0 + 1) as usize, height: (r1 - r0 + 1) as usize };
        match self.from.edge() {
            Edge::Clamp => rect(b.c0.clamp(0, w - 1), b.c1.clamp(0, w - 1), b.r0.clamp(0, h - 1), b.r1.clamp(0, h - 1)),
            Edge::Disc => {
                let (r0, r1) = (b.r0.clamp(0, h - 1), b.r1.clamp(0, h - 1));
                let (mut c0, mut c1) = (i64::MAX, i64::MIN);
                for r in r0..=r1 {
                    let (lo, hi) = (self.lo[r as usize], self.hi[r as usize]);
                    c0 = c0.min(b.c0.clamp(lo, hi));
                    c1 = c1.max(b.c1.clamp(lo, hi));
                }
                rect(c0, c1, r0, r1)
            }
            Edge::Equirect => {
                // Rows: those inside, and those reached over either pole (mirrored).
                let (r0, r1) = (b.r0.clamp(-h - 1, 2 * h), b.r1.clamp(-h - 1, 2 * h));
                let (mut lo, mut hi) = (i64::MAX, i64::MIN);
                let mut add = |a: i64, z: i64| {
                    lo = lo.min(a.min(z).clamp(0, h - 1));
                    hi = hi.max(a.max(z).clamp(0, h - 1));
                };
                if r0 < 0 {
                    add(-1 - r0, -1 - r1.min(-1));
                }
                if r1 >= 0 && r0 < h {
                    add(r0.max(0), r1.min(h - 1));
                }
                if r1 >= h {
                    add(2 * h - 1 - r0.max(h), 2 * h - 1 - r1);
                }
                let over_pole = r0 < 0 || r1 >= h;
                let inside = r1 >= 0 && r0 < h;
                // Columns: the box's, and (over a pole) the box's half a turn away; modulo w.
                if b.c1 - b.c0 + 1 >= w {
                    return Window { col: 0, row: lo as usize, width: w as usize, height: (hi - lo + 1) as usize };
                }
                let mut pieces = Vec::with_capacity(2);
                if inside {
                    pieces.push(b.c0);
                }
                if over_pole {
                    pieces.push(b.c0 + w / 2);
                }
                let (mut c0, mut c1) = (i64::MAX, i64::MIN);
                for start in pieces {
                    let (a, z) = (start.rem_euclid(w), (start + b.c1 - b.c0).rem_euclid(w));
                    if a > z {
                        // Around the antimeridian: whole rows.
                        return Window { col: 0, row: lo as usize, width: w as usize, height: (hi - lo + 1) as usize };
                    }
                    c0 = c0.min(a);
                    c1 = c1.max(z);
                }
                rect(c0, c1, lo, hi)
            }
            Edge::Quincuncial => {
                let (ti0, ti1) = (b.c0.div_euclid(w), b.c1.div_euclid(w));
                let (tj0, tj1) = (b.r0.div_euclid(h), b.r1.div_euclid(h));
                if (ti1 - ti0 + 1).saturating_mul(tj1 - tj0 + 1) > 16 {
                    return full;
                }
                let (mut c0, mut c1, mut r0, mut r1) = (i64::MAX, i64::MIN, i64::MAX, i64::MIN);
                for ti in ti0..=ti1 {
                    for tj in tj0..=tj1 {
                        // The part of the box in copy (ti, tj), in that copy's own pixels.
                        let (a0, a1) = (b.c0.max(ti * w) - ti * w, b.c1.min(ti * w + w - 1) - ti * w);
                        let (e0, e1) = (b.r0.max(tj * h) - tj * h, b.r1.min(tj * h + h - 1) - tj * h);
                        let (a0, a1, e0, e1) = if (ti + tj) & 1 == 1 { (w - 1 - a1, w - 1 - a0, h - 1 - e1, h - 1 - e0) } else { (a0, a1, e0, e1) };
                        c0 = c0.min(a0);
                        c1 = c1.max(a1);
                        r0 = r0.min(e0);
                        r1 = r1.max(e1);
                    }
                }
                rect(c0, c1, r0, r1)
            }
        }
    }

    /// Render output rows `j0..j1` into `out` (`(j1 - j0) * width * channels` samples). `read`
    /// fills a buffer of `window.pixels() * channels` samples with the source's pixels in the
    /// window (row-major); it is called once per tile that shows the source, in order from left
    /// to right. Its errors are passed on.
    pub fn render<T: Sample>(
        &self,
        j0: usize,
        j1: usize,
        out: &mut [T],
        read: &mut dyn FnMut(&Window, &mut [T]) -> Result<(), RasterError>,
    ) -> Result<(), RasterError> {
        self.render_within(j0, j1, out, usize::MAX, read)
    }

    /// [`Banded::render`] with windows of at most `max_window` pixels: a tile whose window is
    /// larger is split in halves (across its longer side) until each part's window fits; an
    /// error when a single output pixel's taps need more (the antialiased filter's footprint at
    /// a singular point can).
    pub fn render_within<T: Sample>(
        &self,
        j0: usize,
        j1: usize,
        out: &mut [T],
        max_window: usize,
        read: &mut dyn FnMut(&Window, &mut [T]) -> Result<(), RasterError>,
    ) -> Result<(), RasterError> {
        let (dw, dh, dch) = self.dst;
        if j0 >= j1 || j1 > dh {
            return Err(RasterError(format!("rows {j0}..{j1} are not a band of the {dh} output rows")));
        }
        if out.len() != (j1 - j0) * dw * dch {
            return Err(RasterError(format!("the band buffer holds {} samples, not {} x {dw} x {dch}", out.len(), j1 - j0)));
        }
        let rows = j1 - j0;
        let mut background = self.opts.background.clone();
        background.resize(dch, 0.0);
        let background: Vec<T> = background.iter().map(|&v| T::from_f64(v)).collect();
        let coords = self.coordinates(j0, j1);
        let mut buf: Vec<T> = Vec::new();
        let sch = self.src.2;
        let mut stack: Vec<Tile> = self.tiles().map(|(i0, i1)| Tile { i0, i1, k0: 0, k1: rows }).collect();
        stack.reverse();
        while let Some(t) = stack.pop() {
            let window = self.tile_window(&coords, t);
            let win = window.unwrap_or(Window { col: 0, row: 0, width: 0, height: 0 });
            if win.pixels() > max_window {
                let (wide, tall) = (t.i1 - t.i0, t.k1 - t.k0);
                if wide == 1 && tall == 1 {
                    return Err(RasterError(format!(
                        "output pixel ({}, {}) alone needs a {} x {} window of the source, more than the memory allows",
                        t.i0,
                        j0 + t.k0,
                        win.width,
                        win.height
                    )));
                }
                if wide >= tall {
                    let m = t.i0 + wide / 2;
                    stack.push(Tile { i0: m, ..t });
                    stack.push(Tile { i1: m, ..t });
                } else {
                    let m = t.k0 + tall / 2;
                    stack.push(Tile { k0: m, ..t });
                    stack.push(Tile { k1: m, ..t });
                }
                continue;
            }
            let n = win.pixels() * sch;
            buf.clear();
            buf.try_reserve_exact(n).map_err(|_| RasterError(format!("not enough memory for a {} x {} window of the source", win.width, win.height)))?;
            buf.resize(n, T::from_f64(0.0));
            if window.is_some() {
                read(&win, &mut buf)?;
            }
            let source = Source {
                data: &buf,
                w: self.src.0 as i64,
                h: self.src.1 as i64,
                ch: sch,
                edge: self.from.edge(),
                lo: Cow::Borrowed(&self.lo),
                hi: Cow::Borrowed(&self.hi),
                wc: win.col as i64,
                wr: win.row as i64,
                ww: win.width as i64,
            };
            let job = self.job(&source, &background);
            let band_rows = &mut out[t.k0 * dw * dch..t.k1 * dw * dch];
            band_rows.par_chunks_mut(dw * dch).enumerate().for_each_init(
                || (Vec::with_capacity(64), vec![0.0; sch + 1]),
                |(taps, acc), (k, row)| {
                    let px = &mut row[t.i0 * dch..t.i1 * dch];
                    let (a, z) = ((t.k0 + k) * dw + t.i0, (t.k0 + k) * dw + t.i1);
                    match &coords {
                        Coords::Points(p, q) => job.sample(&p[a..z], &q[a..z], px, taps, acc),
                        Coords::Chains(c) => {
                            for (m, chain) in c[a..z].iter().enumerate() {
                                job.aa_sample(chain, &mut px[m * dch..(m + 1) * dch], taps, acc);
                            }
                        }
                    }
                },
            );
        }
        Ok(())
    }
}

/// A tile of a band: output columns i0..i1 of the band's rows k0..k1.
#[derive(Clone, Copy, Debug)]
struct Tile {
    i0: usize,
    i1: usize,
    k0: usize,
    k1: usize,
}

/// The source coordinates of a band's pixels: (p, q) per pixel, or the antialiased filter's
/// chains (coordinates and Jacobian).
enum Coords {
    Points(Vec<f64>, Vec<f64>),
    Chains(Vec<[f64; 6]>),
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::parse;

    fn space(s: &str) -> Space {
        Space::parse(s).unwrap()
    }

    /// A smooth test picture of the sphere: a function of the unit vector, so it is continuous
    /// everywhere on the sphere (no seam at +-180, single-valued at the poles).
    fn sphere_colour(lon: f64, lat: f64) -> [f64; 3] {
        let (x, y, z) = (lat.cos() * lon.cos(), lat.cos() * lon.sin(), lat.sin());
        [127.5 + 100.0 * x, 127.5 + 100.0 * y, 127.5 + 100.0 * z]
    }

    fn equirect_image(w: usize, h: usize) -> Vec<u8> {
        let mut v = Vec::with_capacity(w * h * 3);
        for r in 0..h {
            for c in 0..w {
                let lon = -PI + (c as f64 + 0.5) * 2.0 * PI / w as f64;
                let lat = FRAC_PI_2 - (r as f64 + 0.5) * PI / h as f64;
                v.extend(sphere_colour(lon, lat).iter().map(|&x| x.round() as u8));
            }
        }
        v
    }

    fn run(src: &[u8], sw: usize, sh: usize, from: &str, to: &str, n: (usize, usize), opts: &Options) -> Vec<u8> {
        let ch = 3 + opts.add_alpha as usize;
        let mut out = vec![0u8; n.0 * n.1 * ch];
        let img = Image { data: src, width: sw, height: sh, channels: 3 };
        let mut dst = ImageMut { data: &mut out, width: n.0, height: n.1, channels: ch };
        reproject(&img, &space(from), &mut dst, &space(to), opts, None).unwrap();
        out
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
        let m = parse("quincuncial/lambert/shirley").unwrap();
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
                let p1 = crate::batch::lonlat_to_xyz(lon1, lat1);
                let p2 = crate::batch::lonlat_to_xyz(lon2, lat2);
                let dist = ((p1.0 - p2.0).powi(2) + (p1.1 - p2.1).powi(2) + (p1.2 - p2.2).powi(2)).sqrt();
                worst = worst.max(dist);
                assert!(dist < 1e-6, "({x} {y}): {a} {b} -> {lon1} {lat1} vs {c} {d} -> {lon2} {lat2}");
            }
        }
        assert!(worst > 0.0);
    }

    #[test]
    fn tiling_is_exact_in_pixels() {
        // The pixel rule of Edge::Quincuncial agrees with tile_quincuncial at pixel centres.
        let n = 8usize;
        let img = vec![0u8; n * n];
        let src = Source::new(&Image { data: &img, width: n, height: n, channels: 1 }, Edge::Quincuncial);
        for c in -20i64..28 {
            for r in -20i64..28 {
                let x = -1.0 + (2 * c + 1) as f64 / n as f64;
                let y = 1.0 - (2 * r + 1) as f64 / n as f64;
                let (a, b) = tile_quincuncial(x, y);
                let (ci, ri) = (((a + 1.0) * n as f64 - 1.0) / 2.0, ((1.0 - b) * n as f64 - 1.0) / 2.0);
                let o = src.offset(c, r);
                assert_eq!(o, (ri.round() as usize) * n + ci.round() as usize, "{c} {r}");
            }
        }
    }

    #[test]
    fn equirect_to_equirect_nearest_is_the_identity() {
        let (w, h) = (32, 16);
        let src = equirect_image(w, h);
        let opts = Options { filter: Filter::Nearest, ..Options::default() };
        assert_eq!(run(&src, w, h, "equirect", "equirect", (w, h), &opts), src);
        let opts = Options { filter: Filter::Bilinear, ..Options::default() };
        assert_eq!(run(&src, w, h, "equirect", "equirect", (w, h), &opts), src);
        let opts = Options { filter: Filter::Bicubic, ..Options::default() };
        assert_eq!(run(&src, w, h, "equirect", "equirect", (w, h), &opts), src);
    }

    #[test]
    fn every_filter_reproduces_a_smooth_sphere_picture() {
        let (w, h) = (256, 128);
        let src = equirect_image(w, h);
        for to in ["quincuncial/lambert/shirley", "sphere/lambert", "hemisphere/equidistant/squircle", "sphere/equidistant/elliptical"] {
            let sp = space(to);
            for filter in [Filter::Nearest, Filter::Bilinear, Filter::Bicubic, Filter::Antialiased] {
                let n = 48;
                let opts = Options { filter, add_alpha: true, ..Options::default() };
                let out = run(&src, w, h, "equirect", to, (n, n), &opts);
                let Space::Map(m) = sp else { unreachable!() };
                let mut worst: f64 = 0.0;
                let mut inside = 0;
                let mut compared = 0;
                for j in 0..n {
                    for i in 0..n {
                        let x = -1.0 + (2 * i + 1) as f64 / n as f64;
                        let y = 1.0 - (2 * j + 1) as f64 / n as f64;
                        let (lon, lat) = m.inverse(x, y);
                        let px = &out[(j * n + i) * 4..(j * n + i) * 4 + 4];
                        if lon.is_nan() {
                            assert_eq!(px, [0, 0, 0, 0], "{to} {filter:?} {i} {j}");
                            continue;
                        }
                        inside += 1;
                        assert_eq!(px[3], 255);
                        if filter == Filter::Antialiased {
                            // Where an output pixel covers many source pixels, the average over
                            // them differs from the value at the centre: compare elsewhere.
                            let (i, j) = (i as f64, j as f64);
                            let at = |a, b| source_pixel(&Space::Equirect, (w, h), &sp, (n, n), a, b);
                            let (p0, p1, p2) = (at(i, j), at(i + 0.5, j), at(i, j + 0.5));
                            let step = |p: (f64, f64)| ((p.0 - p0.0).rem_euclid(w as f64).min((p0.0 - p.0).rem_euclid(w as f64))).hypot(p.1 - p0.1);
                            if step(p1).max(step(p2)) > 2.5 || !(step(p1).is_finite() && step(p2).is_finite()) {
                                continue;
                            }
                            compared += 1;
                        }
                        let want = sphere_colour(lon, lat);
                        for k in 0..3 {
                            worst = worst.max((px[k] as f64 - want[k]).abs());
                        }
                    }
                }
                assert!(inside > n * n / 2);
                assert!(filter != Filter::Antialiased || compared > n * n / 4, "{to}: {compared}");
                // The picture changes by at most 100 * 2 pi / 256 ~ 2.5 per source pixel.
                let tol = if filter == Filter::Nearest { 4.0 } else { 3.0 };
                assert!(worst <= tol, "{to} {filter:?}: worst {worst}");
            }
        }
    }

    #[test]
    fn round_trip_through_a_quincuncial_map_crosses_its_edges() {
        // equirect -> quincuncial -> equirect: the way back samples across the square's edges
        // (the seams), which only the tiling continues correctly.
        let (w, h) = (128, 64);
        let src = equirect_image(w, h);
        let opts = Options { filter: Filter::Bilinear, ..Options::default() };
        let q = run(&src, w, h, "equirect", "quincuncial/stereographic/elliptical", (96, 96), &opts);
        let back = run(&q, 96, 96, "quincuncial/stereographic/elliptical", "equirect", (w, h), &opts);
        let worst = src.iter().zip(&back).map(|(&a, &b)| (a as i32 - b as i32).abs()).max().unwrap();
        assert!(worst <= 8, "worst {worst}");
    }

    #[test]
    fn disc_images_clamp_to_the_disc_and_alpha_is_premultiplied() {
        // A disc image whose outside is transparent red: no red may leak into the rim.
        let n = 32;
        let mut img = vec![0u8; n * n * 4];
        for r in 0..n {
            for c in 0..n {
                let x = -1.0 + (2 * c + 1) as f64 / n as f64;
                let y = 1.0 - (2 * r + 1) as f64 / n as f64;
                let px = &mut img[(r * n + c) * 4..(r * n + c) * 4 + 4];
                if x * x + y * y <= 1.0 {
                    px.copy_from_slice(&[0, 200, 0, 255]);
                } else {
                    px.copy_from_slice(&[255, 0, 0, 0]);
                }
            }
        }
        let src = Image { data: &img, width: n, height: n, channels: 4 };
        let mut out = vec![0u8; 40 * 40 * 4];
        let mut dst = ImageMut { data: &mut out, width: 40, height: 40, channels: 4 };
        let opts = Options { filter: Filter::Bicubic, alpha: true, ..Options::default() };
        reproject(&src, &space("disc"), &mut dst, &space("disc/elliptical"), &opts, None).unwrap();
        for px in out.chunks(4) {
            assert_eq!(px, [0, 200, 0, 255]);
        }
        // Premultiplied: transparent pixels do not tint their neighbours.
        let mut img2 = img.clone();
        img2[..4].copy_from_slice(&[255, 0, 0, 0]);
        let job_src = Source::new(&Image { data: &img2, width: n, height: n, channels: 4 }, Edge::Clamp);
        let o = Options { alpha: true, ..Options::default() };
        let job = Job {
            source: &job_src,
            from: &Space::Disc,
            to: &Space::Disc,
            sframe: Space::Disc.frame(n, n, 1),
            dframe: Space::Disc.frame(n, n, 1),
            opts: &o,
            background: &[0, 0, 0, 0],
            lut: &[1.0],
            tiled: false,
        };
        let mut px = [0u8; 4];
        job.blend(&[(0, 0.5), (4 * n * (n / 2) + 4 * (n / 2), 0.5)], &mut px, &mut [0.0; 5]);
        assert_eq!(px, [0, 200, 0, 128]);
    }

    #[test]
    fn equirect_continues_over_the_poles_and_the_antimeridian() {
        let (w, h) = (8usize, 4usize);
        let img = vec![0u8; w * h];
        let src = Source::new(&Image { data: &img, width: w, height: h, channels: 1 }, Edge::Equirect);
        assert_eq!(src.offset(-1, 0), w - 1);
        assert_eq!(src.offset(w as i64, 2), 2 * w);
        assert_eq!(src.offset(1, -1), 5); // over the north pole: row 0, column 1 + 4
        assert_eq!(src.offset(6, h as i64), (h - 1) * w + 2);
    }

    #[test]
    fn antialiasing_removes_the_dashes_near_the_pole() {
        // Meridians every 10 degrees, 1 degree wide, in a big equirect image; into a small
        // polar map. Near the pole a point filter hits or misses the lines (dashes); the EWA
        // filter averages them into the grey they should be.
        let (w, h) = (1440usize, 720usize);
        let mut img = vec![255u8; w * h];
        for r in 0..h {
            for c in (0..w).step_by(w / 36) {
                img[r * w + c..r * w + c + 4].fill(0);
            }
        }
        let n = 64;
        let run1 = |filter| {
            let mut out = vec![0u8; n * n];
            let mut dst = ImageMut { data: &mut out, width: n, height: n, channels: 1 };
            let opts = Options { filter, background: vec![255.0], ..Options::default() };
            let src = Image { data: &img, width: w, height: h, channels: 1 };
            reproject(&src, &Space::Equirect, &mut dst, &space("hemisphere/lambert"), &opts, None).unwrap();
            out
        };
        // Pixels in a ring around the pole where 36 lines a full turn are denser than the pixels.
        let spread = |out: &[u8]| {
            let mut vals = Vec::new();
            for j in 0..n {
                for i in 0..n {
                    let x = -1.0 + (2 * i + 1) as f64 / n as f64;
                    let y = 1.0 - (2 * j + 1) as f64 / n as f64;
                    let r = (x * x + y * y).sqrt();
                    if r > 0.05 && r < 0.12 {
                        vals.push(out[j * n + i] as f64);
                    }
                }
            }
            let mean = vals.iter().sum::<f64>() / vals.len() as f64;
            (mean, vals.iter().map(|v| (v - mean).abs()).fold(0.0, f64::max))
        };
        let (mean_b, dev_b) = spread(&run1(Filter::Bilinear));
        let (mean_a, dev_a) = spread(&run1(Filter::Antialiased));
        // Lines cover 4 / 40 of the circle: the true grey is 255 * 0.9 = 229.5.
        assert!(dev_b > 100.0, "bilinear should alias: {mean_b} +- {dev_b}");
        assert!(dev_a < 12.0 && (mean_a - 229.5).abs() < 4.0, "antialiased: {mean_a} +- {dev_a}");
    }

    #[test]
    fn bad_arguments_are_sentences() {
        let img = [0u8; 12];
        let src = Image { data: &img, width: 2, height: 2, channels: 3 };
        let mut out = [0u8; 12];
        let mut dst = ImageMut { data: &mut out, width: 2, height: 2, channels: 3 };
        let err = reproject(&src, &Space::Equirect, &mut dst, &space("disc/shirley"), &Options::default(), None).unwrap_err();
        assert!(err.0.contains("disc/shirley shows the disc"), "{err}");
        let err = reproject(&src, &Space::Equirect, &mut dst, &space("sphere/lambert"), &Options { tiles: 2, ..Options::default() }, None).unwrap_err();
        assert!(err.0.contains("quincuncial"), "{err}");
        assert!(Space::parse("nonsense").unwrap_err().0.contains("equirect"));
        assert!(Filter::parse("cubic").is_err());
    }

    /// The interpolated source coordinates of a row against the exact ones, over every
    /// spherical spec, even and odd sizes (an odd size puts the pole on a pixel centre, where the
    /// longitude is odd-symmetric about it: a single midpoint check cannot see that), and two
    /// tolerances. Returns the worst error over the tolerance.
    fn worst_interpolation_error(specs: &[String], sizes: &[usize], tols: &[f64]) -> (f64, String) {
        let (sw, sh) = (512usize, 256usize);
        let img = vec![0u8; sw * sh];
        let source = Source::new(&Image { data: &img, width: sw, height: sh, channels: 1 }, Edge::Equirect);
        let mut worst = (0.0f64, String::new());
        for spec in specs {
            let to = space(spec);
            for &n in sizes {
                for &tol in tols {
                    let opts = Options { max_error: tol, ..Options::default() };
                    let job = Job {
                        source: &source,
                        from: &Space::Equirect,
                        to: &to,
                        sframe: Space::Equirect.frame(sw, sh, 1),
                        dframe: to.frame(n, n, 1),
                        opts: &opts,
                        background: &[0],
                        lut: &[1.0],
                        tiled: false,
                    };
                    let mut s = Scratch::new(n, 1);
                    let mut exact = Scratch::new(n, 1);
                    for j in 0..n {
                        job.row_coordinates(j, &mut s);
                        exact.cols.clear();
                        exact.cols.extend((0..n).map(|i| i as f64));
                        job.eval_exact(j, &mut exact);
                        for i in 0..n {
                            let (a, b) = (exact.ep[i], exact.eq[i]);
                            assert_eq!(a.is_finite(), s.p[i].is_finite(), "{spec} {n}: ({i}, {j})");
                            if a.is_finite() {
                                let e = (a - s.p[i]).abs().max((b - s.q[i]).abs()) / tol;
                                if e > worst.0 {
                                    worst = (e, format!("{spec} size {n} tol {tol}: pixel ({i}, {j})"));
                                }
                            }
                        }
                    }
                }
            }
        }
        worst
    }

    #[test]
    fn interpolated_coordinates_stay_within_max_error() {
        // A map of each layout with kinks (quincuncial equator and axes, square diagonals) and
        // smooth ones; odd and even sizes. (tests/test_raster.py measures more in release.)
        let specs: Vec<String> = [
            "quincuncial/lambert/squircle",
            "quincuncial/equidistant/stretch",
            "sphere/lambert/shirley",
            "sphere/lambert",
            "hemisphere/stereographic,lat0=40,lon0=-100",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let (worst, at) = worst_interpolation_error(&specs, &[200, 517], &[1.0 / 32.0]);
        assert!(worst <= 1.0 && worst > 0.1, "{worst} at {at}");
    }

    #[test]
    fn tiles_render_figure_5() {
        let (w, h) = (64, 32);
        let src = equirect_image(w, h);
        let opts = Options { filter: Filter::Nearest, ..Options::default() };
        let one = run(&src, w, h, "equirect", "quincuncial/lambert/shirley", (16, 16), &opts);
        let opts2 = Options { filter: Filter::Nearest, tiles: 2, ..Options::default() };
        let four = run(&src, w, h, "equirect", "quincuncial/lambert/shirley", (32, 32), &opts2);
        for j in 0..16 {
            for i in 0..16 {
                let p = |img: &[u8], n: usize, i: usize, j: usize| img[(j * n + i) * 3..(j * n + i) * 3 + 3].to_vec();
                let orig = p(&one, 16, i, j);
                assert_eq!(p(&four, 32, i, j), orig);
                assert_eq!(p(&four, 32, i + 16, j + 16), orig);
                assert_eq!(p(&four, 32, 31 - i, 15 - j), orig);
                assert_eq!(p(&four, 32, 15 - i, 31 - j), orig);
            }
        }
    }

    /// Render through [`Banded`] in bands of `rows` rows and tiles of `cols` columns, reading
    /// windows from the whole image (and checking that each is inside it).
    fn run_banded<T: Sample + Default>(src: &Image<'_, T>, from: &Space, dst: (usize, usize), to: &Space, opts: &Options, rows: usize, cols: usize) -> (Vec<T>, usize) {
        let mut b = Banded::new((src.width, src.height, src.channels), from, dst, to, opts).unwrap();
        b.set_tile_width(cols);
        let dch = b.channels();
        let mut out = vec![T::default(); dst.0 * dst.1 * dch];
        let mut most = 0;
        for (k, band) in out.chunks_mut(rows * dst.0 * dch).enumerate() {
            let j0 = k * rows;
            let j1 = j0 + band.len() / (dst.0 * dch);
            let mut read = |w: &Window, buf: &mut [T]| {
                assert!(w.col + w.width <= src.width && w.row + w.height <= src.height, "{w:?}");
                most = most.max(w.pixels());
                for r in 0..w.height {
                    let o = ((w.row + r) * src.width + w.col) * src.channels;
                    buf[r * w.width * src.channels..(r + 1) * w.width * src.channels].copy_from_slice(&src.data[o..o + w.width * src.channels]);
                }
                Ok(())
            };
            // Small windows force tiles to split (down to single pixels).
            let limit = if rows == 1 && opts.filter != Filter::Antialiased && *from == Space::Equirect { 4 * src.width } else { usize::MAX };
            b.render_within(j0, j1, band, limit, &mut read).unwrap();
        }
        (out, most)
    }

    #[test]
    fn bands_and_tiles_render_bit_for_bit_what_reproject_renders() {
        let (w, h) = (96, 48);
        let eq = equirect_image(w, h);
        let eq_img = Image { data: &eq, width: w, height: h, channels: 3 };
        let filters = [Filter::Nearest, Filter::Bilinear, Filter::Bicubic, Filter::Antialiased];
        // From equirect into maps (the pole, the antimeridian, the edges), and back.
        for to in ["quincuncial/stereographic/conformal", "sphere/lambert", "hemisphere/equidistant/squircle,lat0=20,lon0=170", "equirect", "sphere/lambert/shirley"] {
            let to = space(to);
            for filter in filters {
                let opts = Options { filter, add_alpha: to.is_disc_shaped(), ..Options::default() };
                let n = if to == Space::Equirect { (70, 35) } else { (53, 53) };
                let mut whole = vec![0u8; n.0 * n.1 * (3 + opts.add_alpha as usize)];
                let mut dst = ImageMut { data: &mut whole, width: n.0, height: n.1, channels: 3 + opts.add_alpha as usize };
                reproject(&eq_img, &Space::Equirect, &mut dst, &to, &opts, None).unwrap();
                for (rows, cols) in [(1, 1), (7, 11), (16, 64), (53, 53)] {
                    let (banded, most) = run_banded(&eq_img, &Space::Equirect, n, &to, &opts, rows, cols);
                    assert!(banded == whole, "{} {filter:?} bands of {rows}, tiles of {cols}", to.name());
                    if rows == 1 && cols == 1 && filter != Filter::Antialiased {
                        assert!(most < w * h, "{} {filter:?}: a window of {most} pixels", to.name());
                    }
                }
            }
        }
        // From a quincuncial map (its tiling), a disc-shaped map (its clamp) and a disc picture,
        // with alpha.
        let q = run(&eq, w, h, "equirect", "quincuncial/lambert/shirley", (40, 40), &Options::default());
        let q_img = Image { data: &q, width: 40, height: 40, channels: 3 };
        let d = run(&eq, w, h, "equirect", "sphere/lambert", (41, 41), &Options { add_alpha: true, ..Options::default() });
        let d_img = Image { data: &d, width: 41, height: 41, channels: 4 };
        for (img, from, to, alpha) in [
            (q_img, "quincuncial/lambert/shirley", "equirect", false),
            (q_img, "quincuncial/lambert/shirley", "quincuncial/stereographic/elliptical", false),
            (d_img, "sphere/lambert", "equirect", true),
            (d_img, "sphere/lambert", "hemisphere/lambert", true),
        ] {
            let (from, to) = (space(from), space(to));
            for filter in filters {
                let opts = Options { filter, alpha, ..Options::default() };
                let n = if to == Space::Equirect { (64, 32) } else { (37, 37) };
                let mut whole = vec![0u8; n.0 * n.1 * img.channels];
                let mut dst = ImageMut { data: &mut whole, width: n.0, height: n.1, channels: img.channels };
                reproject(&img, &from, &mut dst, &to, &opts, None).unwrap();
                for (rows, cols) in [(1, 1), (5, 9), (32, 64)] {
                    let (banded, _) = run_banded(&img, &from, n, &to, &opts, rows, cols);
                    assert!(banded == whole, "{} -> {} {filter:?} bands of {rows}, tiles of {cols}", from.name(), to.name());
                }
            }
        }
        // Any channel count and float samples.
        let f: Vec<f32> = eq.iter().map(|&v| v as f32 / 255.0).collect();
        let f5: Vec<f32> = f.chunks(3).flat_map(|p| [p[0], p[1], p[2], p[0], 0.5]).collect();
        let img = Image { data: &f5, width: w, height: h, channels: 5 };
        let to = space("quincuncial/lambert/squircle");
        for filter in filters {
            let opts = Options { filter, ..Options::default() };
            let mut whole = vec![0f32; 30 * 30 * 5];
            reproject(&img, &Space::Equirect, &mut ImageMut { data: &mut whole, width: 30, height: 30, channels: 5 }, &to, &opts, None).unwrap();
            let (banded, _) = run_banded(&img, &Space::Equirect, (30, 30), &to, &opts, 4, 7);
            assert!(banded.iter().zip(&whole).all(|(a, b)| a.to_bits() == b.to_bits()), "{filter:?}");
        }
    }

    #[test]
    fn windows_are_small_away_from_the_poles_and_whole_rows_at_them() {
        // A 1024 x 512 equirect source into a 255 x 255 polar map, tiles of 16 x 16: the tile
        // around the centre (the north pole on pixel 127) needs every longitude but few
        // latitudes; a tile near the rim a small box of both.
        let (sw, sh) = (1024, 512);
        let to = space("hemisphere/lambert");
        let mut b = Banded::new((sw, sh, 3), &Space::Equirect, (255, 255), &to, &Options::default()).unwrap();
        b.set_tile_width(16);
        let centre = b.windows(120, 136);
        let (_, _, w) = centre.iter().find(|(i0, _, _)| *i0 == 112).unwrap();
        let w = w.unwrap();
        assert_eq!((w.col, w.width, w.row), (0, sw, 0), "{w:?}");
        assert!(w.height < sh / 8, "{w:?}");
        let rim = b.windows(120, 136);
        let (_, _, w) = rim.iter().find(|(i0, _, _)| *i0 == 16).unwrap();
        let w = w.unwrap();
        assert!(w.width < sw / 8 && w.height < sh / 8, "{w:?}");
        // The corners of the square show nothing: no window.
        assert!(b.windows(0, 16)[0].2.is_none());
        // Over the pole to the meridian half a turn away: a tile straddling lon 0 near the
        // north pole of an equirect target from an equirect source with a small shift.
        let e = Banded::new((sw, sh, 1), &Space::Equirect, (sw, sh), &Space::Equirect, &Options { filter: Filter::Bicubic, ..Options::default() }).unwrap();
        let top = e.windows(0, 1);
        let (_, _, w) = top[1];
        let w = w.unwrap();
        // Bicubic taps one row above row 0: row 0 again, 180 degrees away, so the window spans
        // both halves of the row.
        assert_eq!((w.row, w.height), (0, 3));
        assert!(w.width > sw / 2, "{w:?}");
        assert!(Banded::new((sw, sh, 3), &Space::Equirect, (64, 64), &space("quincuncial/lambert/shirley"), &Options { tiles: 2, ..Options::default() }).is_err());
    }
}
