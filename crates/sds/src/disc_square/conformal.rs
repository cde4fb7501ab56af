//! Schwarz-Christoffel conformal map between the disc and the square (Lambers 2016, section 2.5,
//! after Lee 1976 and Peirce 1879), with modulus k = 1/sqrt 2.
//!
//! **The paper's formulas.** Square -> disc: `x' = x/2 - y/2`, `y' = x/2 + y/2`,
//! `w = cn(K(1 - x') - i K y')`, `u = (Re w + Im w)/sqrt2`, `v = (Im w - Re w)/sqrt2`. Disc ->
//! square: the same rotation, then `F` of two `acos` expressions (see the paper). Orientation:
//! the centre goes to the centre, the square's corners (+-1, +-1) to the disc points
//! (+-1/sqrt2, +-1/sqrt2) (same signs), and the edge midpoints (+-1, 0), (0, +-1) to the disc
//! points (+-1, 0), (0, +-1): the map keeps the axes and the diagonals, like every other
//! disc <-> square method here. It is conformal except at the four corners.
//!
//! **What is computed instead, and why.** With zeta = x + iy and omega = u + iv, the paper's
//! square -> disc map is omega = slh(K zeta / 2), where `slh(t) = e^(-i pi/4) sl(e^(i pi/4) t)`
//! is the hyperbolic lemniscate sine, `slh(t) = sn t dn t / cn t` on the real line
//! (m = 1/2), so that `slh' = sqrt(1 + slh^4)`. (Derivation: cn(K - s) = k' sd(s), A&S 16.8;
//! sd(i s) = i sd(s) for k = k', A&S 16.20; sd(z) = sqrt2 sl(z/sqrt2) for m = 1/2.) The addition
//! theorem of the lemniscate sine, `sl(a + b) = (sl a sl' b + sl b sl' a)/(1 + sl^2 a sl^2 b)`
//! (Euler's; it is A&S 16.17.1 for m = 1/2), with slh(i t) = i slh(t), splits the complex
//! argument, p = K x / 2, q = K y / 2:
//!
//! ```text
//! square -> disc:  u = slh(p) slh'(q) / (1 + slh(p)^2 slh(q)^2),
//!                  v = slh(q) slh'(p) / (1 + slh(p)^2 slh(q)^2),
//!                  slh = sn dn / cn,  slh' = 1 + (sn^2 / cn)^2 / 2       (sn, cn, dn of p or q)
//! ```
//!
//! Here |p|, |q| <= K/2, where cn >= 0.64 and the denominator lies in [1, 2]: nothing cancels,
//! each of u and v keeps its relative precision, an axis stays exactly an axis (slh(0) = 0) and
//! the diagonal exactly the diagonal. The inverse is the Schwarz-Christoffel integral itself,
//! `zeta = (2/K) int_0^omega dt / sqrt(1 + t^4)`, in Carlson's form (DLMF 19.16.1 with
//! (1 - i t^2)(1 + i t^2) = 1 + t^4):
//!
//! ```text
//! disc -> square:  x + iy = (2/K) omega R_F(1 - i omega^2, 1, 1 + i omega^2),
//!                  1 + i omega^2 = (1 - 2uv) + i (u^2 - v^2),  1 - i omega^2 = 2 - (1 + i omega^2)
//! ```
//!
//! (Check: omega = 1 gives (2/K) R_F(1 - i, 1, 1 + i) = 1; omega = e^(i pi/4) gives
//! (2/K) e^(i pi/4) R_F(2, 1, 0) = 1 + i.) The R_F arguments stay in the disc |t - 1| <= 1, so
//! no branch cut is near and five duplication steps suffice. 1 - 2uv, the argument that vanishes
//! at a corner, is formed with the exact rounding error of u v, and u^2 - v^2 as
//! (u - v)(u + v): both keep their relative precision up to the corner, where R_F's own
//! square-root singularity is then harmless.
//!
//! **Why not the paper's disc -> square formula.** Its `acos((2A - T)/U)` and `acos(U/(2A + T))`
//! take acos of arguments next to 1, where acos has an infinite derivative, and `B = u'^2 - v'^2`
//! and `T` are differences of nearly equal terms next to the diagonals: digits go, half of them
//! next to a corner (docs/mappings.md: the published code is off by about 0.4 m on a disc of Earth's
//! radius). Measured on our golden points, in f64 with our own accurate F
//! (`the_papers_acos_formula_loses_digits`): 2.5e-13 at 1e-3 or more from a corner and 3.4e-5
//! (200 m on Earth) nearer, against 4.4e-16 for the form used here.
//!
//! **Symmetries and signed zeros.** Disc -> square works on (|u|, |v|) and puts the signs back
//! (by sign bit, so -0 in gives -0 out); square -> disc needs no reduction, slh being odd and
//! slh' even bit for bit (sncndn is). Both formulas are symmetric under exchanging the
//! coordinates, bit for bit (the complex arithmetic commutes with conjugation exactly). So the
//! map commutes exactly with the 8 symmetries of the square (tested).
//!
//! **Singular points.** The four corners (+-1, +-1) <-> (+-1/sqrt2, +-1/sqrt2), where the
//! square -> disc map has a zero derivative and the disc -> square map an infinite one (a
//! square-root branch point). Both directions return the exact corner there. Their dual-number
//! derivatives are NaN or infinite at disc corners, as they should be.
//!
//! **Accuracy** (f64, against mpmath at 100 digits through the paper's square -> disc formula
//! and its inverse; golden data in `src/testdata/elliptic_golden.txt`; the unit tests assert
//! each figure with a small margin):
//! - square -> disc: at most 4.4e-16 absolute and 7.4e-16 relative in each coordinate, over 659
//!   points (random, axes, diagonals, edges, corners, and 70 points 1e-3 to 1e-16 from corners);
//! - disc -> square: at most 4.4e-16 absolute over 649 points, the same 4.4e-16 within 1e-3 of a
//!   corner, down to the doubles next to (1/sqrt2, 1/sqrt2): the corner's square-root
//!   singularity costs nothing, because the vanishing argument 1 - 2uv + i(u^2 - v^2) is formed
//!   with its full relative precision;
//! - Jacobians from [`crate::real::Dual2`]: within 8.4e-16 (square -> disc) and 1.4e-15
//!   (disc -> square, relative) of mpmath's complex derivative; they satisfy the Cauchy-Riemann
//!   equations to 6e-15 relative, 9e-14 at (+-0.999, +-0.999) where |J| is 2.4e-3;
//! - round trips: disc -> square -> disc within 8.9e-16; square -> disc -> square within 7.7e-14
//!   at 1e-3 or more from a corner, and within 6.3e-16 / (distance to the corner) nearer (1.5e-8
//!   at 1e-8 from it): the one rounding of the disc point, amplified by the inverse's
//!   conditioning, not an error of either direction.
//!
//! Speed (release build, one core of the development machine): square -> disc about 45 ns,
//! disc -> square about 170 ns a point (the latter is five R_F duplication steps: fifteen complex
//! square roots).

use core::f64::consts::FRAC_1_SQRT_2;

use crate::elliptic::{carlson_rf_with_roots, sncndn, two_prod_err, Complex, K};
use crate::real::Real;

/// 2/K, correctly rounded.
pub(crate) const TWO_OVER_K: f64 = 1.0787052023767587;

/// `t` with its value replaced by `v` and its derivatives kept (for snapping a value that is
/// known exactly, such as a corner, to that exact value).
#[inline(always)]
fn with_value<T: Real>(t: T, v: f64) -> T {
    t + T::cst(v - t.value())
}

/// Flip t's sign if `neg`.
#[inline(always)]
fn signed<T: Real>(t: T, neg: bool) -> T {
    if neg {
        -t
    } else {
        t
    }
}

/// slh(t) = sn dn / cn and its derivative slh'(t) = sqrt(1 + slh^4) = 1 + (sn^2/cn)^2/2, m = 1/2,
/// for |t| <= K/2.
#[inline(always)]
fn slh<T: Real>(t: T) -> (T, T) {
    let (s, c, d) = sncndn(t);
    let g = s * s / c;
    (s * d / c, T::cst(1.0) + (g * g).scale(0.5))
}

/// Disc -> square. Expects a point of the closed unit disc (the caller checks and clamps).
///
/// `x + iy = (2/K) omega R_F(1 - i omega^2, 1, 1 + i omega^2)`, omega = u + iv, computed for
/// (|u|, |v|) and given the signs of (u, v); see the module documentation for the derivation
/// and for why the paper's acos formulation is not used. Exact at the centre, on the axes
/// (y = 0 exactly), on the diagonals (x = y exactly) and at the corners
/// (+-1/sqrt2, +-1/sqrt2) -> (+-1, +-1); inputs past a corner by a rounding are treated as the
/// corner. Accuracy: see the unit tests.
/// How far (8 ulp of 1) a rim point's image may be moved onto the border (see disc_to_square).
const RIM_SNAP: f64 = 4.0 * f64::EPSILON;

#[inline]
pub fn disc_to_square<T: Real>(u: T, v: T) -> (T, T) {
    let (nu, nv) = (u.value().is_sign_negative(), v.value().is_sign_negative());
    let (a, b) = (signed(u, nu), signed(v, nv));
    // c = 1 - 2ab with ab's rounding error put back (1 - 2 fl(ab) is exact where c is small)
    let p = a * b;
    let e = two_prod_err(a.value(), b.value(), p.value());
    let mut c = (T::cst(1.0) - p.scale(2.0)) - T::cst(2.0 * e);
    let d = (a - b) * (a + b);
    // Past the corner by a rounding: treat as on the rim there.
    if c.value() < 0.0 {
        c = with_value(c, 0.0);
    }
    let corner = c.value() == 0.0 && d.value() == 0.0;
    let one = Complex::cst(1.0, 0.0);
    let (x1, z1) = (Complex::new(T::cst(2.0) - c, -d), Complex::new(c, d));
    let r = carlson_rf_with_roots([x1, one, z1], [x1.sqrt(), one, z1.sqrt()]);
    let mut x = (a * r.re - b * r.im).scale(TWO_OVER_K);
    let mut y = (a * r.im + b * r.re).scale(TWO_OVER_K);
    if corner {
        x = with_value(x, 1.0);
        y = with_value(y, 1.0);
    } else if crate::eft::one_minus_norm2(a.value(), b.value()).abs() <= super::squircle::RIM_ULPS {
        // On the rim to rounding, and the result within RIM_SNAP of the border: exactly onto
        // it (x = 1 where a >= b; the map keeps the diagonal); else the few ulp by which x falls
        // short of 1 come back, next to whole-sphere Lambert's opposite pole, as sqrt(8 dr) =
        // 1e-7 rad (finding 6 of crates/sds/tests/properties.rs). Next to a corner the exact
        // image of a rim point to rounding can lie further inside (square-root conditioning):
        // left as computed, the snap never moves a value by more than RIM_SNAP.
        let (big, small) = if a.value() >= b.value() { (&mut x, &mut y) } else { (&mut y, &mut x) };
        if 1.0 - big.value() <= RIM_SNAP && small.value() <= 1.0 {
            *big = with_value(*big, 1.0);
        }
    }
    (signed(x, nu), signed(y, nv))
}

/// Square -> disc. Expects a point of the closed unit square (the caller checks and clamps).
///
/// The paper's `e^(-i pi/4) cn(K(1 - x') - i K y')` in the split form
/// `u = slh(p) slh'(q) / (1 + slh(p)^2 slh(q)^2)`, `v = slh(q) slh'(p) / (...)`, p = Kx/2,
/// q = Ky/2 (module documentation). Exact at the centre, on the axes (v = 0 exactly), on the
/// diagonals (u = v exactly) and at the corners (+-1, +-1) -> (+-1/sqrt2, +-1/sqrt2) (the
/// correctly rounded 1/sqrt2). Accuracy: see the unit tests.
#[inline]
pub fn square_to_disc<T: Real>(x: T, y: T) -> (T, T) {
    let half_k = 0.5 * K;
    let (hp, dp) = slh(x.scale(half_k));
    let (hq, dq) = slh(y.scale(half_k));
    let den = T::cst(1.0) + (hp * hp) * (hq * hq);
    let mut u = hp * dq / den;
    let mut v = hq * dp / den;
    if x.value().abs() == 1.0 && y.value().abs() == 1.0 {
        u = with_value(u, FRAC_1_SQRT_2.copysign(x.value()));
        v = with_value(v, FRAC_1_SQRT_2.copysign(y.value()));
    }
    (u, v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::real::Dual2;

    const GOLDEN: &str = include_str!("../testdata/elliptic_golden.txt");

    fn records(kind: &str) -> Vec<(String, Vec<f64>)> {
        let mut out = Vec::new();
        for line in GOLDEN.lines() {
            let line = line.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let mut it = line.split_whitespace();
            if it.next() != Some(kind) {
                continue;
            }
            let label = it.next().expect("label").to_string();
            out.push((
                label,
                it.map(|s| s.parse::<f64>().expect("number")).collect(),
            ));
        }
        assert!(!out.is_empty(), "no golden records of kind {kind}");
        out
    }

    fn square_corner_distance(x: f64, y: f64) -> f64 {
        (1.0 - x.abs()).hypot(1.0 - y.abs())
    }

    fn disc_corner_distance(u: f64, v: f64) -> f64 {
        (FRAC_1_SQRT_2 - u.abs()).hypot(FRAC_1_SQRT_2 - v.abs())
    }

    /// Signed-zero-aware equality: the same double, -0 and +0 told apart.
    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    /// Square -> disc against the paper's formula in mpmath: every point, corners included.
    #[test]
    fn square_to_disc_against_mpmath() {
        let (mut worst_abs, mut worst_rel) = (0.0f64, 0.0f64);
        for (label, r) in records("s2d") {
            let (x, y) = (r[0], r[1]);
            let (u, v) = square_to_disc(x, y);
            let err = (u - r[2]).abs().max((v - r[3]).abs());
            // per coordinate, relative (each of u and v keeps its own precision)
            let rel = |got: f64, want: f64| {
                if got == want {
                    0.0
                } else {
                    (got - want).abs() / want.abs()
                }
            };
            let rel = rel(u, r[2]).max(rel(v, r[3]));
            assert!(
                err <= 1e-15 && rel <= 2e-15,
                "{label} ({x}, {y}) -> ({u}, {v}), want ({}, {}): {err:e}, rel {rel:e}",
                r[2],
                r[3]
            );
            worst_abs = worst_abs.max(err);
            worst_rel = worst_rel.max(rel);
        }
        eprintln!("square -> disc vs mpmath: max abs error {worst_abs:e}, max relative error per coordinate {worst_rel:e}");
    }

    /// Disc -> square against mpmath (the inverse of the paper's square -> disc formula, checked
    /// there against it and against the paper's acos formula): every point, also the doubles
    /// nearest to a corner.
    #[test]
    fn disc_to_square_against_mpmath() {
        let (mut worst_far, mut worst_near) = (0.0f64, 0.0f64);
        for (label, r) in records("d2s") {
            let (u, v) = (r[0], r[1]);
            let (x, y) = disc_to_square(u, v);
            let err = (x - r[2]).abs().max((y - r[3]).abs());
            assert!(
                err <= 1e-15,
                "{label} ({u}, {v}) -> ({x}, {y}), want ({}, {}): {err:e}",
                r[2],
                r[3]
            );
            if disc_corner_distance(u, v) < 1e-3 {
                worst_near = worst_near.max(err);
            } else {
                worst_far = worst_far.max(err);
            }
        }
        eprintln!("disc -> square vs mpmath: max abs error {worst_far:e} (1e-3 or more from a corner), {worst_near:e} (nearer)");
    }

    /// Why not the paper's acos formulation: the same golden points through it, in f64 with our
    /// own accurate F, lose about half of the digits.
    #[test]
    fn the_papers_acos_formula_loses_digits() {
        use crate::elliptic::ellip_f;
        let paper = |u: f64, v: f64| {
            let (up, vp) = ((u - v) * FRAC_1_SQRT_2, (u + v) * FRAC_1_SQRT_2);
            let (a, b) = (up * up + vp * vp, up * up - vp * vp);
            let t = ((1.0 + a * a) * (1.0 + a * a) - 4.0 * b * b).sqrt();
            let uu = 1.0 + 2.0 * b - a * a;
            let alpha = ((2.0 * a - t) / uu).clamp(-1.0, 1.0).acos();
            let beta = (uu / (2.0 * a + t)).clamp(-1.0, 1.0).acos();
            let sgn = |z: f64| {
                if z > 0.0 {
                    1.0
                } else if z < 0.0 {
                    -1.0
                } else {
                    0.0
                }
            };
            let xp = sgn(up) * (1.0 - ellip_f(alpha) / (2.0 * K));
            let yp = sgn(vp) * (ellip_f(beta) / (2.0 * K));
            (xp + yp, yp - xp)
        };
        let (mut theirs, mut ours) = ([0.0f64; 2], [0.0f64; 2]);
        for (_, r) in records("d2s") {
            let (u, v) = (r[0], r[1]);
            let band = usize::from(disc_corner_distance(u, v) < 1e-3);
            let (x, y) = paper(u, v);
            let e = (x - r[2]).abs().max((y - r[3]).abs());
            theirs[band] = theirs[band].max(e);
            let (x, y) = disc_to_square(u, v);
            ours[band] = ours[band].max((x - r[2]).abs().max((y - r[3]).abs()));
        }
        eprintln!("disc -> square, max abs error, 1e-3 or more from a corner / nearer: the paper's acos formula {:e} / {:e}, ours {:e} / {:e}", theirs[0], theirs[1], ours[0], ours[1]);
        assert!(ours[0] * 100.0 < theirs[0] && ours[1] * 1e6 < theirs[1]);
    }

    /// The Jacobians from dual numbers against mpmath's complex derivative, both directions.
    #[test]
    fn dual_jacobians_against_mpmath() {
        let mut worst = [0.0f64; 2];
        for (kind, i) in [("s2d", 0usize), ("d2s", 1)] {
            for (label, r) in records(kind) {
                let (a, b) = (Dual2::var0(r[0]), Dual2::var1(r[1]));
                let (p, q) = if i == 0 {
                    square_to_disc(a, b)
                } else {
                    disc_to_square(a, b)
                };
                let (dre, dim) = (r[4], r[5]);
                let scale = dre.hypot(dim);
                if !scale.is_finite() || scale == 0.0 || label == "corner" {
                    continue;
                }
                // analytic: (d/da, d/db) of (p, q) = ((re, im), (-im, re))
                // relative where the derivative is large, absolute where it goes to 0 (at a
                // square corner)
                let err = [
                    (p.d[0] - dre),
                    (q.d[0] - dim),
                    (p.d[1] + dim),
                    (q.d[1] - dre),
                ]
                .iter()
                .fold(0.0f64, |m, e| m.max(e.abs()))
                    / scale.max(1.0);
                assert!(
                    err <= 1e-13,
                    "{kind} {label} ({}, {}): {p:?} {q:?} vs ({dre}, {dim}): {err:e}",
                    r[0],
                    r[1]
                );
                worst[i] = worst[i].max(err);
            }
        }
        eprintln!(
            "Jacobian vs mpmath, relative: square -> disc {:e}, disc -> square {:e}",
            worst[0], worst[1]
        );
    }

    /// Dual-number Jacobians are conformal (scaled rotations) at interior points.
    #[test]
    fn jacobian_is_a_scaled_rotation() {
        let mut worst = 0.0f64;
        let n = 60;
        for i in 0..=n {
            for j in 0..=n {
                let (x, y) = (
                    -0.999 + 1.998 * i as f64 / n as f64,
                    -0.999 + 1.998 * j as f64 / n as f64,
                );
                let (u, v) = square_to_disc(Dual2::var0(x), Dual2::var1(y));
                let (a, b, c, d) = (u.d[0], u.d[1], v.d[0], v.d[1]);
                let e = ((a - d).abs().max((b + c).abs())) / a.hypot(c);
                worst = worst.max(e);
                assert!(e < 1e-13, "square ({x}, {y}): J = [{a} {b}; {c} {d}]");
                let (ud, vd) = (u.v * 0.999, v.v * 0.999);
                let (p, q) = disc_to_square(Dual2::var0(ud), Dual2::var1(vd));
                let (a, b, c, d) = (p.d[0], p.d[1], q.d[0], q.d[1]);
                let e = ((a - d).abs().max((b + c).abs())) / a.hypot(c);
                worst = worst.max(e);
                assert!(e < 1e-13, "disc ({ud}, {vd}): J = [{a} {b}; {c} {d}]");
            }
        }
        eprintln!("Cauchy-Riemann defect of the dual-number Jacobians, relative: {worst:e}");
    }

    /// Round trips both ways over a grid plus points crowding each corner.
    #[test]
    fn round_trips() {
        let mut pts = Vec::new();
        let n = 200;
        for i in 0..=n {
            for j in 0..=n {
                pts.push((
                    -1.0 + 2.0 * i as f64 / n as f64,
                    -1.0 + 2.0 * j as f64 / n as f64,
                ));
            }
        }
        for k in 1..=160 {
            let d = 10f64.powf(-(k as f64) / 10.0);
            for &(sx, sy) in &[(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
                pts.push((sx * (1.0 - d), sy * (1.0 - d)));
                pts.push((sx * (1.0 - d), sy * (1.0 - 0.3 * d)));
                pts.push((sx * 1.0, sy * (1.0 - d)));
            }
        }
        // square -> disc -> square: next to a corner the disc point's rounding (eps) comes back
        // as about eps / (distance to the corner): the map's own square-root conditioning
        let (mut far_sds, mut near_sds, mut scaled_sds, mut dsd) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for &(x, y) in &pts {
            let (u, v) = crate::disc_square::Method::Conformal.square_to_disc(x, y);
            let (x2, y2) = crate::disc_square::Method::Conformal.disc_to_square(u, v);
            let err = (x2 - x).abs().max((y2 - y).abs());
            let dist = square_corner_distance(x, y);
            if dist >= 1e-3 {
                far_sds = far_sds.max(err);
            } else {
                near_sds = near_sds.max(err);
            }
            scaled_sds = scaled_sds.max(err * dist);
            // measured: 7.7e-14 beyond 1e-3 from a corner, err * dist <= 6.3e-16 nearer; at a
            // corner itself the caller pulls (+-1/sqrt2, +-1/sqrt2) one ulp into the disc, whose
            // true image lies 7e-9 from the corner
            let ok = if dist >= 1e-3 {
                err <= 1e-13
            } else {
                err * dist <= 1e-15 && err <= 3e-8
            };
            assert!(ok, "({x}, {y}) -> ({u}, {v}) -> ({x2}, {y2}): {err:e}");
            // disc -> square -> disc, from the disc point
            let (x3, y3) = crate::disc_square::Method::Conformal.disc_to_square(u, v);
            let (u2, v2) = crate::disc_square::Method::Conformal.square_to_disc(x3, y3);
            let err = (u2 - u).abs().max((v2 - v).abs());
            assert!(
                err <= 1e-15,
                "({u}, {v}) -> ({x3}, {y3}) -> ({u2}, {v2}): {err:e}"
            );
            dsd = dsd.max(err);
        }
        eprintln!("round trip square->disc->square: max {far_sds:e} (1e-3 or more from a corner), {near_sds:e} nearer, max error * distance {scaled_sds:e}");
        eprintln!("round trip disc->square->disc: max {dsd:e}");
    }

    /// The map commutes with the 8 symmetries of the square, bit for bit, signed zeros included.
    #[test]
    fn commutes_with_the_symmetries() {
        type Sym = fn(f64, f64) -> (f64, f64);
        let syms: [Sym; 8] = [
            |a, b| (a, b),
            |a, b| (-a, b),
            |a, b| (a, -b),
            |a, b| (-a, -b),
            |a, b| (b, a),
            |a, b| (-b, a),
            |a, b| (b, -a),
            |a, b| (-b, -a),
        ];
        let mut pts = vec![
            (0.0, 0.0),
            (1.0, 0.0),
            (1.0, 1.0),
            (0.3, 0.3),
            (1.0, 0.5),
            (0.0, 0.7),
        ];
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        for _ in 0..2000 {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            let a = (seed >> 11) as f64 / (1u64 << 53) as f64;
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            let b = (seed >> 11) as f64 / (1u64 << 53) as f64;
            pts.push((a, b));
        }
        for &(a, b) in &pts {
            let (u0, v0) = square_to_disc(a, b);
            let disc = (a * 0.7, b * 0.7);
            let (x0, y0) = disc_to_square(disc.0, disc.1);
            for s in syms {
                let (sa, sb) = s(a, b);
                let (u, v) = square_to_disc(sa, sb);
                let (su, sv) = s(u0, v0);
                assert!(
                    same(u, su) && same(v, sv),
                    "square ({sa}, {sb}): ({u}, {v}) vs ({su}, {sv})"
                );
                let (da, db) = s(disc.0, disc.1);
                let (x, y) = disc_to_square(da, db);
                let (sx, sy) = s(x0, y0);
                assert!(
                    same(x, sx) && same(y, sy),
                    "disc ({da}, {db}): ({x}, {y}) vs ({sx}, {sy})"
                );
            }
        }
    }

    /// Centre, axes, diagonals, edge midpoints and corners: exact, with signed zeros.
    #[test]
    fn special_points_are_exact() {
        let s = FRAC_1_SQRT_2;
        for &(sx, sy) in &[(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
            // the corners, both ways, also from the doubles around the disc corner
            assert_eq!(square_to_disc(sx, sy), (sx * s, sy * s));
            assert_eq!(disc_to_square(sx * s, sy * s), (sx, sy));
            let (x, y) = crate::disc_square::Method::Conformal.disc_to_square(sx * s, sy * s);
            assert_eq!((x, y), (sx, sy));
            let (u, v) = crate::disc_square::Method::Conformal.square_to_disc(sx, sy);
            let (x, y) = disc_to_square(u, v);
            // the caller pulled (s, s) one ulp into the disc: 1e-8 from the corner, as it must be
            assert!(
                (x - sx).abs() < 3e-8 && (y - sy).abs() < 3e-8,
                "({u}, {v}) -> ({x}, {y})"
            );
        }
        for &(x, y) in &[(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)] {
            let (u, v) = square_to_disc(x, y);
            assert!(
                (u - x).abs() <= 2.3e-16 && (v - y).abs() <= 2.3e-16,
                "edge midpoint ({x}, {y}) -> ({u}, {v})"
            );
            let (p, q) = disc_to_square(x, y);
            assert!(
                (p - x).abs() <= 2.3e-16 && (q - y).abs() <= 2.3e-16,
                "rim point ({x}, {y}) -> ({p}, {q})"
            );
        }
        for &(a, b) in &[(0.0, 0.0), (-0.0, 0.0), (0.0, -0.0), (-0.0, -0.0)] {
            let (u, v) = square_to_disc(a, b);
            assert!(same(u, a) && same(v, b), "({a}, {b}) -> ({u}, {v})");
            let (x, y) = disc_to_square(a, b);
            assert!(same(x, a) && same(y, b), "({a}, {b}) -> ({x}, {y})");
        }
        for i in 1..=100 {
            let t = i as f64 / 100.0;
            for &(a, b) in &[(t, 0.0), (-t, 0.0), (0.0, t), (t, -0.0)] {
                let (u, v) = square_to_disc(a, b);
                assert!(
                    same(v.abs(), b.abs()) && same(u.abs() * 0.0, a.abs() * 0.0) && u.abs() > 0.0
                        || a == 0.0,
                    "axis ({a}, {b}) -> ({u}, {v})"
                );
                assert!(v == 0.0 || u == 0.0, "axis ({a}, {b}) -> ({u}, {v})");
                let (x, y) = disc_to_square(a * 0.999, b * 0.999);
                assert!(y == 0.0 || x == 0.0, "axis ({a}, {b}) -> ({x}, {y})");
            }
            let (u, v) = square_to_disc(t, t);
            assert_eq!(u, v);
            let (x, y) = disc_to_square(t * s, t * s);
            assert_eq!(x, y);
            let (x, y) = disc_to_square(-t * s, t * s);
            assert_eq!(-x, y);
        }
        assert!(square_to_disc(f64::NAN, 0.0).0.is_nan());
        assert!(disc_to_square(f64::NAN, 0.0).0.is_nan());
    }

    /// Defined and finite on the whole closed domain: the boundary densely, corners included.
    #[test]
    fn finite_on_the_closed_domain() {
        let n = 4000;
        for i in 0..=n {
            let t = -1.0 + 2.0 * i as f64 / n as f64;
            for &(x, y) in &[(t, 1.0), (t, -1.0), (1.0, t), (-1.0, t)] {
                let (u, v) = square_to_disc(x, y);
                assert!(
                    u.is_finite() && v.is_finite() && (u.hypot(v) - 1.0).abs() < 1e-15,
                    "({x}, {y}) -> ({u}, {v})"
                );
            }
            let a = core::f64::consts::PI * t;
            let (u, v) = crate::domain::clamp_disc(a.cos(), a.sin());
            let (x, y) = disc_to_square(u, v);
            assert!(
                x.is_finite() && y.is_finite() && x.abs().max(y.abs()) > 1.0 - 1e-7,
                "({u}, {v}) -> ({x}, {y})"
            );
        }
        // Dual numbers: finite at the square's corners (a zero derivative), NaN or infinite at the
        // disc's corners (an infinite one), finite everywhere else
        let (u, v) = square_to_disc(Dual2::var0(1.0), Dual2::var1(1.0));
        assert!(
            u.d.iter()
                .chain(v.d.iter())
                .all(|d| d.is_finite() && d.abs() < 1e-6),
            "{u:?} {v:?}"
        );
        let s = FRAC_1_SQRT_2;
        let (x, y) = disc_to_square(Dual2::var0(s), Dual2::var1(s));
        assert_eq!((x.v, y.v), (1.0, 1.0));
        assert!(
            x.d.iter().chain(y.d.iter()).any(|d| !d.is_finite()),
            "{x:?} {y:?}"
        );
    }
}
