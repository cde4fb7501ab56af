//! Azimuthal projections between the sphere (or one hemisphere) and the unit disc (the paper's
//! section 3).
//!
//! Every projection maps the north pole to the disc centre, sets the disc polar angle to
//! `phi = lon - pi/2` and computes the radius `r(theta)` from the colatitude `theta = pi/2 - lat`.
//! In Cartesian form: `u = r sin(lon)`, `v = -r cos(lon)`, and back `lon = atan2(u, -v)`.
//! Each file holds one projection's `radius` and `colatitude` for the whole sphere (or, for the
//! hemisphere-only projections, the hemisphere); [`Projection`] adds the hemisphere scale and the
//! Cartesian step.

pub mod equidistant;
pub mod harmonic_mean;
pub mod lambert;
pub mod mixture;
pub mod stereographic;

use core::f64::consts::{FRAC_PI_2, PI, SQRT_2};

use crate::real::Real;

/// The default beta of the mixture projection (the paper's choice, its Figure 7).
pub const DEFAULT_BETA: f64 = 0.4;

/// A sphere <-> disc projection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// Lambert azimuthal equal-area (section 3.1).
    Lambert,
    /// Stereographic, conformal; hemisphere only (section 3.2).
    Stereographic,
    /// Breusing harmonic mean of Lambert and stereographic (section 3.3).
    HarmonicMean,
    /// Fong's mixture of Lambert and stereographic, 0 <= beta <= 1; hemisphere only (section 3.4).
    Mixture { beta: f64 },
    /// Azimuthal equidistant (section 3.5).
    Equidistant,
}

impl Projection {
    /// The five projections, mixture with its default beta.
    pub const ALL: [Projection; 5] = [
        Projection::Lambert,
        Projection::Stereographic,
        Projection::HarmonicMean,
        Projection::Mixture { beta: DEFAULT_BETA },
        Projection::Equidistant,
    ];

    /// The spec name.
    pub fn name(self) -> &'static str {
        match self {
            Projection::Lambert => "lambert",
            Projection::Stereographic => "stereographic",
            Projection::HarmonicMean => "harmonic-mean",
            Projection::Mixture { .. } => "mixture",
            Projection::Equidistant => "equidistant",
        }
    }

    /// The projection of a spec name (mixture with the default beta).
    pub fn from_name(s: &str) -> Option<Projection> {
        Projection::ALL.into_iter().find(|p| p.name() == s)
    }

    /// A one-line description for `sds list`.
    pub fn describe(self) -> &'static str {
        match self {
            Projection::Lambert => "Lambert azimuthal equal-area (sec. 3.1)",
            Projection::Stereographic => "stereographic, conformal (sec. 3.2)",
            Projection::HarmonicMean => "Breusing harmonic mean (sec. 3.3)",
            Projection::Mixture { .. } => "Fong's mixture, beta (sec. 3.4)",
            Projection::Equidistant => "azimuthal equidistant (sec. 3.5)",
        }
    }

    /// Can it map the whole sphere into the disc? (Stereographic and mixture cannot.)
    pub fn takes_whole_sphere(self) -> bool {
        !matches!(self, Projection::Stereographic | Projection::Mixture { .. })
    }

    /// The radius factor that makes one hemisphere fill the disc (the paper's section 3).
    pub fn hemisphere_scale(self) -> f64 {
        match self {
            Projection::Lambert => SQRT_2,
            Projection::HarmonicMean => 1.0 + SQRT_2, // = 1/(sqrt2 - 1)
            Projection::Equidistant => 2.0,
            Projection::Stereographic | Projection::Mixture { .. } => 1.0,
        }
    }

    /// r(theta) of one hemisphere (scaled to fill the disc), 0 <= theta <= pi/2.
    #[inline]
    pub fn hemisphere_radius<T: Real>(self, theta: T) -> T {
        match self {
            Projection::Lambert => lambert::radius(theta).scale(SQRT_2),
            Projection::Stereographic => stereographic::radius(theta),
            Projection::HarmonicMean => harmonic_mean::radius(theta).scale(1.0 + SQRT_2),
            Projection::Mixture { beta } => mixture::radius(theta, beta),
            Projection::Equidistant => theta.scale(2.0 / PI),
        }
    }

    /// theta(r) of one hemisphere, 0 <= r <= 1; the result is in [0, pi/2].
    #[inline]
    pub fn hemisphere_colatitude<T: Real>(self, r: T) -> T {
        let theta = match self {
            Projection::Lambert => lambert::colatitude(r.scale(1.0 / SQRT_2)),
            Projection::Stereographic => stereographic::colatitude(r),
            Projection::HarmonicMean => harmonic_mean::colatitude(r.scale(SQRT_2 - 1.0)),
            Projection::Mixture { beta } => mixture::colatitude(r, beta),
            Projection::Equidistant => r.scale(FRAC_PI_2),
        };
        if theta.value() > FRAC_PI_2 {
            T::cst(FRAC_PI_2)
        } else {
            theta
        }
    }

    /// r(theta) of the whole sphere, 0 <= theta <= pi. Only for [`Self::takes_whole_sphere`].
    #[inline]
    pub fn sphere_radius<T: Real>(self, theta: T) -> T {
        match self {
            Projection::Lambert => lambert::radius(theta),
            Projection::HarmonicMean => harmonic_mean::radius(theta),
            Projection::Equidistant => equidistant::radius(theta),
            Projection::Stereographic | Projection::Mixture { .. } => T::nan(),
        }
    }

    /// theta(r) of the whole sphere, 0 <= r <= 1; the result is in [0, pi].
    #[inline]
    pub fn sphere_colatitude<T: Real>(self, r: T) -> T {
        let theta = match self {
            Projection::Lambert => lambert::colatitude(r),
            Projection::HarmonicMean => harmonic_mean::colatitude(r),
            Projection::Equidistant => equidistant::colatitude(r),
            Projection::Stereographic | Projection::Mixture { .. } => T::nan(),
        };
        if theta.value() > PI {
            T::cst(PI)
        } else {
            theta
        }
    }
}

/// pi/2 = FRAC_PI_2 + FRAC_PI_2_LO to about 1e-33.
pub(crate) const FRAC_PI_2_LO: f64 = 6.123233995736766e-17;

/// The colatitude of a latitude in [-pi/2, pi/2], `pi/2 - lat`, exact for the f64 input: the
/// f64 value of pi/2 is 6.1e-17 short of the true pole, which would otherwise be a relative error
/// of 6e-17/theta next to the pole. The f64 pole itself (+-FRAC_PI_2) is the pole: theta = 0 or pi.
#[inline(always)]
pub fn colatitude_of<T: Real>(lat: T) -> T {
    let theta = T::cst(FRAC_PI_2) - lat; // exact (Sterbenz) near the poles, 0 or pi at them
    if lat.value().abs() == FRAC_PI_2 {
        theta
    } else {
        theta + T::cst(FRAC_PI_2_LO)
    }
}

/// The latitude of a colatitude in [0, pi], the inverse of [`colatitude_of`].
#[inline(always)]
pub fn latitude_of<T: Real>(theta: T) -> T {
    let lat = T::cst(FRAC_PI_2) - theta;
    if theta.value() == 0.0 || theta.value() == PI {
        lat
    } else {
        lat + T::cst(FRAC_PI_2_LO)
    }
}

/// The disc point of radius r in the direction of longitude lon: `(r sin lon, -r cos lon)`.
#[inline(always)]
pub fn polar_to_disc<T: Real>(r: T, lon: T) -> (T, T) {
    let (s, c) = lon.sin_cos();
    (r * s, -(r * c))
}

/// The radius and longitude of a disc point; the longitude is in (-pi, pi], and 0 at the centre.
#[inline(always)]
pub fn disc_to_polar<T: Real>(u: T, v: T) -> (T, T) {
    let r = u.hypot(v);
    if r.value() == 0.0 {
        return (r, T::cst(0.0));
    }
    let lon = u.atan2(-v);
    // atan2 gives -pi for (-0, -1)-like directions; the range is (-pi, pi].
    let lon = if lon.value() <= -PI { lon + T::cst(2.0 * PI) } else { lon };
    (r, lon)
}
