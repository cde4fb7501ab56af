//! The CLI's number output: C's `%.17g` (17 significant digits, always enough to read back the
//! same double), written without allocation and without the C library, for the rows
//! that `sds forward` and `sds inverse` print (Python's own formatting was their bottleneck).
//!
//! Tested through `_core.format_rows` by tests/test_format.py, against the C library's
//! `snprintf(buf, n, "%.17g", x)` (glibc on Linux, through ctypes) and Python's `'%.17g' % x` (C's
//! printf again), on the special values (NaN, infinities, signed zeros, subnormals, the extremes,
//! every power of two, powers of ten and their neighbours at the edges of the fixed and the
//! exponent form) and on random bit patterns and random values of every scale. (Not by `cargo
//! test`: this crate's test binary cannot link, as an extension module leaves Python's symbols
//! to the interpreter that loads it.)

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
