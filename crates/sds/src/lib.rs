//! sphere-disc-square: mappings between the unit sphere, the unit disc and the unit square,
//! forward and inverse, after M. Lambers, *Mappings between Sphere, Disc, and Square*, JCGT 5(2),
//! 2016 (<http://jcgt.org/published/0005/02/01/>).
//!
//! ```
//! let m = sds::parse("quincuncial/lambert/shirley").unwrap();
//! let (x, y) = m.forward(0.3f64, 0.5f64);       // lon, lat in radians
//! let (lon, lat) = m.inverse(x, y);
//! assert!((lon - 0.3).abs() < 1e-14 && (lat - 0.5).abs() < 1e-14);
//! ```
//!
//! Layers, each used only by the ones after it: [`real`] (the scalar, with dual numbers),
//! [`domain`], [`disc_square`] and [`sphere_disc`] (one mapping per file), [`layout`]
//! (quincuncial arrangement, aspect), [`mapping`] (composition), [`spec`] (names), [`batch`]
//! (slices, threads, f32, degrees, unit vectors).

pub mod analysis;
pub mod batch;
pub mod catalogue;
pub mod disc_square;
pub mod domain;
pub mod eft;
pub mod elliptic;
pub mod layout;
pub mod mapping;
pub mod raster;
pub mod real;
pub mod spec;
pub mod sphere_disc;

pub use analysis::Tissot;
pub use disc_square::Method;
pub use mapping::{Domain, Layout, Mapping};
pub use real::{Dual2, Real};
pub use spec::{list_mappings, parse, SpecError};
pub use sphere_disc::Projection;

// The crate README's examples (the same Rust example as the repository README's, checked by
// tests/test_packaging.py) run as doctests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
