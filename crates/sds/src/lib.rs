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
//! # Layers
//!
//! Each module uses only modules of the layers before its own in this list (none of its own
//! layer, none after it), so every arrow points down and there is no import cycle;
//! crates/sds/tests/layers.rs checks it from the sources:
//!
//! 1. [`fastmath`]: the elementary functions (inlined sin, cos, atan2, hypot...), the ground floor.
//! 2. [`real`], [`eft`]: the scalar types (`f64`, [`real::Fast`], [`Dual2`]); error-free sums
//!    and products.
//! 3. [`domain`], [`elliptic`]: the closed disc and square; the lemniscatic elliptic functions.
//! 4. [`disc_square`], [`sphere_disc`]: the mappings, one per file.
//! 5. [`layout`]: the quincuncial arrangement and its tiling of the plane, the aspect.
//! 6. [`mapping`]: composition into sphere, hemisphere, disc and quincuncial maps.
//! 7. [`spec`]: the names (parsing, listing, descriptions).
//! 8. [`batch`]: the slice kernels (threads, f32, degrees, unit vectors, SIMD).
//! 9. [`analysis`]: Tissot's indicatrix (its slices run on batch's chunks).
//!
//! Image reprojection is a crate of its own above this one (crates/sds-raster).

pub mod analysis;
pub mod batch;
pub mod disc_square;
pub mod domain;
pub mod eft;
pub mod elliptic;
pub mod fastmath;
pub mod layout;
pub mod mapping;
pub mod real;
pub mod spec;
pub mod sphere_disc;

pub use analysis::Tissot;
pub use disc_square::Method;
pub use mapping::{Domain, Layout, Mapping};
pub use real::{Dual2, Real};
pub use spec::{list_mappings, parse, SpecError};
pub use sphere_disc::Projection;
