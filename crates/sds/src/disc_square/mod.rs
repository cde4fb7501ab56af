//! Mappings between the closed unit disc D and the closed unit square R (the paper's section 2).
//!
//! Each method lives in its own file with both directions: `disc_to_square(u, v) -> (x, y)` and
//! `square_to_disc(x, y) -> (u, v)`. Those functions expect a point of the closed domain; [`Method`]
//! dispatches to them and puts rounding spill-over back on the target's boundary.

pub mod conformal;
pub mod elliptical;
pub mod shirley;
pub mod squircle;
pub mod stretch;

use crate::domain::{clamp_disc, clamp_square};
use crate::real::Real;

/// A disc <-> square method. Its facts are its row in [`METHODS`]; its formulas are in its file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    Stretch,
    Shirley,
    Squircle,
    Elliptical,
    Conformal,
}

/// One disc <-> square method's catalogue row: what everything outside its file asks about it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MethodRow {
    pub method: Method,
    /// The spec name (`disc/NAME`).
    pub name: &'static str,
    /// The method's title, for figures and tables.
    pub title: &'static str,
    /// A one-line description for `sds list`.
    pub description: &'static str,
    /// The section of Lambers 2016 that describes it.
    pub section: &'static str,
    /// D_A = 1 everywhere (area ratios kept, up to the constant R = 4/pi).
    pub equal_area: bool,
    /// D_I = 1 everywhere but at the singular corners.
    pub conformal: bool,
    /// The Jacobian is singular (a square-root singularity) at the square's corners, i.e. at the
    /// disc points (+-1/sqrt2, +-1/sqrt2): D_A and D_I are unbounded there; the corner values
    /// themselves are exact (a corner goes to its disc point and back).
    pub singular_corners: bool,
    /// The map is not smooth across the square's diagonals |x| = |y| (it is defined piecewise by
    /// the larger of |x| and |y|): reprojection must not interpolate across them.
    pub kinks_on_diagonals: bool,
}

/// The catalogue of disc <-> square methods, in the paper's order (also that of [`Method::ALL`]).
pub const METHODS: [MethodRow; 5] = [
    MethodRow {
        method: Method::Stretch,
        name: "stretch",
        title: "Radial stretching",
        description: "radial stretching (sec. 2.1, sign error corrected)",
        section: "2.1",
        equal_area: false,
        conformal: false,
        singular_corners: false,
        kinks_on_diagonals: true,
    },
    MethodRow {
        method: Method::Shirley,
        name: "shirley",
        title: "Shirley's equal-area",
        description: "Shirley-Chiu concentric, equal-area (sec. 2.2)",
        section: "2.2",
        equal_area: true,
        conformal: false,
        singular_corners: false,
        kinks_on_diagonals: true,
    },
    MethodRow {
        method: Method::Squircle,
        name: "squircle",
        title: "Fern\u{e1}ndez-Guasti's squircle",
        description: "Fernandez-Guasti squircle after Fong (sec. 2.3)",
        section: "2.3",
        equal_area: false,
        conformal: false,
        singular_corners: true,
        kinks_on_diagonals: false,
    },
    MethodRow {
        method: Method::Elliptical,
        name: "elliptical",
        title: "Elliptical arc",
        description: "elliptical arc after Nowell (sec. 2.4)",
        section: "2.4",
        equal_area: false,
        conformal: false,
        singular_corners: true,
        kinks_on_diagonals: false,
    },
    MethodRow {
        method: Method::Conformal,
        name: "conformal",
        title: "Conformal",
        description: "Schwarz-Christoffel conformal, k = 1/sqrt 2 (sec. 2.5)",
        section: "2.5",
        equal_area: false,
        conformal: true,
        singular_corners: true,
        kinks_on_diagonals: false,
    },
];

impl Method {
    /// Every method, in the catalogue's order.
    pub const ALL: [Method; METHODS.len()] = {
        let mut all = [Method::Stretch; METHODS.len()];
        let mut i = 0;
        while i < METHODS.len() {
            all[i] = METHODS[i].method;
            i += 1;
        }
        all
    };

    /// The method's catalogue row.
    pub fn row(self) -> &'static MethodRow {
        // Rows are in the enum's order (a test checks it).
        &METHODS[self as usize]
    }

    /// The spec name.
    pub fn name(self) -> &'static str {
        self.row().name
    }

    pub fn from_name(s: &str) -> Option<Method> {
        METHODS.iter().find(|r| r.name == s).map(|r| r.method)
    }

    /// A one-line description for `sds list`.
    pub fn describe(self) -> &'static str {
        self.row().description
    }

    /// Disc -> square for a point of the closed disc; the result is in the closed square.
    ///
    /// The dispatch to the method's file (one arm per row).
    #[inline(always)]
    pub fn disc_to_square<T: Real>(self, u: T, v: T) -> (T, T) {
        let (x, y) = match self {
            Method::Stretch => stretch::disc_to_square(u, v),
            Method::Shirley => shirley::disc_to_square(u, v),
            Method::Squircle => squircle::disc_to_square(u, v),
            Method::Elliptical => elliptical::disc_to_square(u, v),
            Method::Conformal => conformal::disc_to_square(u, v),
        };
        clamp_square(x, y)
    }

    /// Square -> disc for a point of the closed square; the result is in the closed disc.
    #[inline(always)]
    pub fn square_to_disc<T: Real>(self, x: T, y: T) -> (T, T) {
        let (u, v) = match self {
            Method::Stretch => stretch::square_to_disc(x, y),
            Method::Shirley => shirley::square_to_disc(x, y),
            Method::Squircle => squircle::square_to_disc(x, y),
            Method::Elliptical => elliptical::square_to_disc(x, y),
            Method::Conformal => conformal::square_to_disc(x, y),
        };
        clamp_disc(u, v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_in_the_order_of_the_enum_and_names_are_unique() {
        for (i, r) in METHODS.iter().enumerate() {
            assert_eq!(r.method as usize, i, "{}", r.name);
            assert_eq!(Method::from_name(r.name), Some(r.method));
        }
    }
}
