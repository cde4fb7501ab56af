//! Pixel spaces and tiling: how the pixels of an image stand for points ([`Space`], the affine
//! [`Frame`] between pixel indices and map coordinates), and how a lookup that runs off the
//! source image is continued ([`Edge`], [`Source`]): the longitude wrap and the poles of an
//! equirect image, the quincuncial layout's tiling of the plane in pixels (the pixel form of
//! [`sds::layout::quincuncial::tile_quincuncial`]), the clamp to a square or to a disc.

use core::f64::consts::{FRAC_PI_2, PI};
use std::borrow::Cow;

use sds::mapping::{Domain, Mapping};
use sds::real::Real;

use crate::{Image, RasterError, Sample};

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
            _ => sds::spec::parse(s).map(Space::Map).map_err(|e| {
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

    /// Is it a map that tiles the plane (Peirce's quincuncial layout: the catalogue's
    /// [`sds::catalogue::FamilyRow::tiles_plane`]), so that a source read past its edges continues
    /// into the next copy?
    pub fn is_quincuncial(&self) -> bool {
        matches!(self, Space::Map(m) if m.tiles_plane())
    }

    /// A map point (equirect: lon, lat in radians) -> the point it stands for; NaN outside.
    #[inline(always)]
    pub(crate) fn point_of<T: Real>(&self, a: T, b: T) -> (T, T) {
        match self {
            Space::Equirect => (a, b),
            Space::Disc => {
                if sds::domain::in_disc(a.value(), b.value()) {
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
    pub(crate) fn map_of<T: Real>(&self, p: T, q: T) -> (T, T) {
        match self {
            Space::Equirect | Space::Disc => (p, q),
            Space::Map(m) => m.forward(p, q),
        }
    }

    /// The affine frame between pixel indices and map coordinates for a `w` x `h` image showing
    /// `tiles` x `tiles` copies of the map (1 for an ordinary image).
    pub(crate) fn frame(&self, w: usize, h: usize, tiles: u32) -> Frame {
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
    pub(crate) fn kinks_on_row(&self, y: f64, out: &mut [f64; 3]) -> usize {
        match self {
            Space::Map(m) => m.kinks_on_row(y, out),
            _ => 0,
        }
    }

    pub(crate) fn edge(&self) -> Edge {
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
pub(crate) struct Frame {
    pub(crate) ox: f64,
    pub(crate) sx: f64,
    pub(crate) oy: f64,
    pub(crate) sy: f64,
}

impl Frame {
    #[inline(always)]
    pub(crate) fn map_x(&self, i: f64) -> f64 {
        self.ox + self.sx * (i + 0.5)
    }
    #[inline(always)]
    pub(crate) fn map_y(&self, j: f64) -> f64 {
        self.oy + self.sy * (j + 0.5)
    }
    /// Continuous pixel coordinates (centres at integers) of a map point.
    #[inline(always)]
    pub(crate) fn pixel<T: Real>(&self, a: T, b: T) -> (T, T) {
        ((a - T::cst(self.ox)).scale(1.0 / self.sx) - T::cst(0.5), (b - T::cst(self.oy)).scale(1.0 / self.sy) - T::cst(0.5))
    }
}

/// How taps outside the source image are continued.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Edge {
    Clamp,
    Equirect,
    Quincuncial,
    Disc,
}

/// The source image with its edge rule, ready for lookups: the whole image, or a window of it
/// (a rectangle of whole pixels that holds every tap the lookups touch, see [`Banded`]). Edge
/// rules work on the whole image's pixel indices; a window only moves where they are stored.
pub(crate) struct Source<'a, T> {
    pub(crate) data: &'a [T],
    pub(crate) w: i64,
    pub(crate) h: i64,
    pub(crate) ch: usize,
    pub(crate) edge: Edge,
    /// For disc-shaped images: per row, the first and last column whose centre is in the disc.
    pub(crate) lo: Cow<'a, [i64]>,
    pub(crate) hi: Cow<'a, [i64]>,
    /// The window held in `data`: its first column and row in the image, and its width.
    pub(crate) wc: i64,
    pub(crate) wr: i64,
    pub(crate) ww: i64,
}

/// Per row of a disc-shaped image, the first and last column whose centre is in the disc.
pub(crate) fn disc_columns(w: i64, h: i64) -> (Vec<i64>, Vec<i64>) {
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
    pub(crate) fn new(img: &Image<'a, T>, edge: Edge) -> Self {
        let (w, h) = (img.width as i64, img.height as i64);
        let (lo, hi) = if edge == Edge::Disc { disc_columns(w, h) } else { (Vec::new(), Vec::new()) };
        Source { data: img.data, w, h, ch: img.channels, edge, lo: Cow::Owned(lo), hi: Cow::Owned(hi), wc: 0, wr: 0, ww: w }
    }

    /// Is the block of size x size pixels with upper-left pixel (c, r) inside the image (and the
    /// disc)?
    #[inline(always)]
    pub(crate) fn block_inside(&self, c: i64, r: i64, size: i64) -> bool {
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
    pub(crate) fn resolve(&self, c: i64, r: i64) -> (i64, i64) {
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
    pub(crate) fn offset(&self, c: i64, r: i64) -> usize {
        let (c, r) = self.resolve(c, r);
        self.direct(c, r)
    }

    /// The sample offset of pixel (c, r) of the image (inside it and the window).
    #[inline(always)]
    pub(crate) fn direct(&self, c: i64, r: i64) -> usize {
        debug_assert!(c >= self.wc && c < self.wc + self.ww && r >= self.wr, "({c}, {r}) outside the window");
        ((r - self.wr) * self.ww + (c - self.wc)) as usize * self.ch
    }

    /// Samples from one row of the image to the next.
    #[inline(always)]
    pub(crate) fn stride(&self) -> usize {
        self.ww as usize * self.ch
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{equirect_image, run};
    use crate::{Filter, Options};
    use sds::layout::quincuncial::tile_quincuncial;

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
    fn equirect_continues_over_the_poles_and_the_antimeridian() {
        let (w, h) = (8usize, 4usize);
        let img = vec![0u8; w * h];
        let src = Source::new(&Image { data: &img, width: w, height: h, channels: 1 }, Edge::Equirect);
        assert_eq!(src.offset(-1, 0), w - 1);
        assert_eq!(src.offset(w as i64, 2), 2 * w);
        assert_eq!(src.offset(1, -1), 5); // over the north pole: row 0, column 1 + 4
        assert_eq!(src.offset(6, h as i64), (h - 1) * w + 2);
    }
}
