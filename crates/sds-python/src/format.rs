//! The CLI's number output: C's `%.17g` (17 significant digits, always enough to read back the
//! same double), written without allocation and without the C library, for the rows
//! that `sds forward` and `sds inverse` print (Python's own formatting was their bottleneck).
//!
//! Tested against the C library's `snprintf(buf, n, "%.17g", x)` (glibc on Linux) on the special
//! values (NaN, infinities, signed zeros, subnormals, the extremes, powers of ten at the edges of
//! the fixed and the exponent form) and on random bit patterns and random values of every scale,
//! below and in tests/test_format.py.

/// Append `x` as C's `%.17g` would print it (17 significant digits, trailing zeros removed,
/// exponent form below 1e-4 and from 1e17 on, at least two exponent digits), except that every
/// NaN is `nan`: glibc prints a NaN with its sign bit set as `-nan`, and the sign of a NaN means
/// nothing (x86's invalid operations make NaNs with the sign bit set). No allocation.
pub(crate) fn push_g17(x: f64, out: &mut Vec<u8>) {
    use std::io::Write;
    if x.is_nan() {
        out.extend_from_slice(b"nan");
        return;
    }
    if x.is_infinite() {
        out.extend_from_slice(if x > 0.0 { b"inf" } else { b"-inf" });
        return;
    }
    // Rust's precision formatting is correctly rounded, as glibc's printf: "d.dddddddddddddddde-X".
    let mut buf = [0u8; 40];
    let len = {
        let mut cur = std::io::Cursor::new(&mut buf[..]);
        write!(cur, "{:.16e}", x.abs()).expect("40 bytes hold any f64");
        cur.position() as usize
    };
    let text = &buf[..len];
    let e_at = text.iter().position(|&c| c == b'e').expect("exponent form");
    let mut digits = [0u8; 17];
    digits[0] = text[0];
    digits[1..].copy_from_slice(&text[2..e_at]);
    let (neg_exp, exp_digits) = match text[e_at + 1] {
        b'-' => (true, &text[e_at + 2..len]),
        _ => (false, &text[e_at + 1..len]),
    };
    let mut exp: i32 = 0;
    for &c in exp_digits {
        exp = exp * 10 + (c - b'0') as i32;
    }
    if neg_exp {
        exp = -exp;
    }
    if x.is_sign_negative() {
        out.push(b'-');
    }
    // Significant digits without trailing zeros (at least one).
    let mut n = 17;
    while n > 1 && digits[n - 1] == b'0' {
        n -= 1;
    }
    if (-4..17).contains(&exp) {
        if exp >= 0 {
            let int_len = exp as usize + 1;
            if n <= int_len {
                out.extend_from_slice(&digits[..int_len]);
            } else {
                out.extend_from_slice(&digits[..int_len]);
                out.push(b'.');
                out.extend_from_slice(&digits[int_len..n]);
            }
        } else {
            out.extend_from_slice(b"0.");
            for _ in 0..(-exp - 1) {
                out.push(b'0');
            }
            out.extend_from_slice(&digits[..n]);
        }
    } else {
        out.push(digits[0]);
        if n > 1 {
            out.push(b'.');
            out.extend_from_slice(&digits[1..n]);
        }
        out.push(b'e');
        out.push(if exp < 0 { b'-' } else { b'+' });
        let a = exp.unsigned_abs();
        if a >= 100 {
            out.push(b'0' + (a / 100) as u8);
        }
        out.push(b'0' + ((a / 10) % 10) as u8);
        out.push(b'0' + (a % 10) as u8);
    }
}

/// Rows of `%.17g` numbers: `values` is row-major with `n_cols` per row; columns are separated by
/// one space, rows end with a newline.
pub(crate) fn push_rows(values: &[f64], n_cols: usize, out: &mut Vec<u8>) {
    for row in values.chunks_exact(n_cols) {
        for (j, &x) in row.iter().enumerate() {
            if j > 0 {
                out.push(b' ');
            }
            push_g17(x, out);
        }
        out.push(b'\n');
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::{c_char, c_int, CStr};

    extern "C" {
        fn snprintf(buf: *mut c_char, n: usize, format: *const c_char, ...) -> c_int;
    }

    /// The C library's `%.17g` of `x`.
    fn c_g17(x: f64) -> String {
        let mut buf = [0 as c_char; 64];
        // SAFETY: a 64-byte buffer, its length, a NUL-terminated format with one double.
        let n = unsafe { snprintf(buf.as_mut_ptr(), buf.len(), c"%.17g".as_ptr(), x) };
        assert!(n > 0 && (n as usize) < buf.len());
        // SAFETY: snprintf NUL-terminated the buffer.
        unsafe { CStr::from_ptr(buf.as_ptr()) }.to_str().unwrap().to_owned()
    }

    fn ours(x: f64) -> String {
        let mut v = Vec::new();
        push_g17(x, &mut v);
        String::from_utf8(v).unwrap()
    }

    fn check(x: f64) {
        let want = if x.is_nan() { "nan".to_owned() } else { c_g17(x) };
        assert_eq!(ours(x), want, "bits {:#018x}", x.to_bits());
    }

    #[test]
    fn special_values_print_as_c_prints_them() {
        let mut xs = vec![
            0.0, -0.0, 1.0, -1.0, 0.1, 0.5, 1.5, 2.0, 10.0, 100.0, 1e16, 1e17, 1e-4, 1e-5, 9.9999999999999995e-5,
            0.0001, 1e-300, 1e300, -1e-300, f64::MAX, -f64::MAX, f64::MIN_POSITIVE, -f64::MIN_POSITIVE,
            f64::EPSILON, 5e-324, -5e-324, f64::from_bits(0x000f_ffff_ffff_ffff), 2.2250738585072009e-308,
            f64::INFINITY, f64::NEG_INFINITY, std::f64::consts::PI, 1.0 / 3.0, 2.0 / 3.0, 123456789012345678.0,
            12345678901234567.0, 99999999999999999.0, 9007199254740993.0, 0.30000000000000004, 1e22, 1e23, 1e-7,
            4.9406564584124654e-324, 1.7976931348623157e308, 0.000123, 1.0 - f64::EPSILON / 2.0, 1.0 + f64::EPSILON,
        ];
        for e in -330..=310 {
            let p = 10f64.powi(e);
            xs.extend([p, -p, p * (1.0 - f64::EPSILON), p * (1.0 + f64::EPSILON), 9.5 * p, 0.5 * p]);
        }
        for k in -1075..=1024 {
            xs.push(2f64.powi(k));
        }
        for x in xs {
            check(x);
        }
        // every NaN is "nan" (C: "nan" or "-nan" by the sign bit)
        for bits in [0x7ff8_0000_0000_0000u64, 0xfff8_0000_0000_0000, 0x7ff0_0000_0000_0001, 0xffff_ffff_ffff_ffff] {
            let x = f64::from_bits(bits);
            assert!(x.is_nan());
            assert_eq!(ours(x), "nan");
            assert_eq!(c_g17(x).trim_start_matches('-'), "nan");
        }
    }

    #[test]
    fn random_doubles_print_as_c_prints_them() {
        let mut s = 0x5eed_u64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            s
        };
        let n: usize = std::env::var("SDS_FORMAT_SAMPLES").ok().and_then(|v| v.parse().ok()).unwrap_or(300_000);
        for i in 0..n {
            let r = next();
            let x = match i % 3 {
                // every bit pattern (NaN among them)
                0 => f64::from_bits(r),
                // a mantissa at a scale near 1 (the map coordinates and angles the CLI prints)
                1 => (r >> 11) as f64 / (1u64 << 53) as f64 * 10f64.powi((r % 9) as i32 - 4),
                // a short decimal with a few digits (ties and trailing zeros)
                _ => (r % 100_000) as f64 / 10f64.powi((r >> 40) as i32 % 12),
            };
            check(x);
        }
    }

    #[test]
    fn rows_are_space_separated_lines() {
        let mut v = Vec::new();
        push_rows(&[1.0, -0.0, f64::NAN, 0.1], 2, &mut v);
        assert_eq!(String::from_utf8(v).unwrap(), "1 -0\nnan 0.10000000000000001\n");
    }
}
