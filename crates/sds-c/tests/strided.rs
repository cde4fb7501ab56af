//! Strided batch calls over many blocks (and, without SDS_SERIAL, on the pool) give the core's
//! plain-slice kernels' bits: interleaved (x, y) in and out (the de-interleaving pass), in place,
//! interleaved in with plain out and the reverse, stride 3 (the general gather), f64 and f32.
//! tests/c/test_c.c checks the same layouts from C on the golden points; this one on arrays
//! long enough for several blocks and the thread pool.

use sds_c::*;

const N: usize = 2 * sds::batch::PARALLEL_THRESHOLD + 1234;

fn points(n: usize, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut s = seed;
    let mut next = move || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    // lon, lat over the sphere (and a little outside: NaN points), or x, y over [-1.1, 1.1]^2
    (0..n).map(|_| (next() * 7.0 - 3.5, next() * 3.4 - 1.7)).unzip()
}

fn same(a: &[f64], b: impl Iterator<Item = f64>) -> usize {
    a.iter().zip(b).filter(|(p, q)| p.to_bits() != q.to_bits()).count()
}

fn handle(spec: &str) -> *mut sds_mapping {
    let c = std::ffi::CString::new(spec).unwrap();
    let m = unsafe { sds_parse(c.as_ptr(), std::ptr::null_mut(), 0) };
    assert!(!m.is_null(), "{spec}");
    m
}

#[test]
fn strided_f64_layouts_give_the_kernels_bits() {
    for spec in ["quincuncial/lambert/shirley", "disc/elliptical", "disc/shirley", "hemisphere/lambert", "sphere/lambert/conformal"] {
        let core = sds::parse(spec).unwrap();
        let m = handle(spec);
        for forward in [true, false] {
            let (a, b) = points(N, 7 + forward as u64);
            let (mut x, mut y) = (vec![0.0; N], vec![0.0; N]);
            if forward { core.forward_f64(&a, &b, &mut x, &mut y, false) } else { core.inverse_f64(&a, &b, &mut x, &mut y, false) }.unwrap();
            let call = if forward { sds_forward_f64 } else { sds_inverse_f64 };
            let ab: Vec<f64> = a.iter().zip(&b).flat_map(|(&p, &q)| [p, q]).collect();
            for flags in [0, SDS_SERIAL] {
                let tag = format!("{spec} forward={forward} flags={flags}");
                // interleaved in, interleaved out
                let mut xy = vec![0.0; 2 * N];
                let o = xy.as_mut_ptr();
                assert_eq!(unsafe { call(m, N, ab.as_ptr(), 2, ab.as_ptr().add(1), 2, o, 2, o.add(1), 2, flags) }, 0);
                assert_eq!(same(&x, xy.iter().step_by(2).copied()), 0, "{tag}: interleaved x");
                assert_eq!(same(&y, xy.iter().skip(1).step_by(2).copied()), 0, "{tag}: interleaved y");
                // in place
                let mut io = ab.clone();
                let p = io.as_mut_ptr();
                assert_eq!(unsafe { call(m, N, p, 2, p.add(1), 2, p, 2, p.add(1), 2, flags) }, 0);
                assert_eq!(same(&xy, io.iter().copied()), 0, "{tag}: in place");
                // interleaved in, plain out; plain in, interleaved out (swapped coordinates: y first)
                let (mut px, mut py) = (vec![0.0; N], vec![0.0; N]);
                assert_eq!(unsafe { call(m, N, ab.as_ptr(), 2, ab.as_ptr().add(1), 2, px.as_mut_ptr(), 1, py.as_mut_ptr(), 1, flags) }, 0);
                assert_eq!(same(&x, px.iter().copied()) + same(&y, py.iter().copied()), 0, "{tag}: interleaved in, plain out");
                let mut yx = vec![0.0; 2 * N];
                let o = yx.as_mut_ptr();
                assert_eq!(unsafe { call(m, N, a.as_ptr(), 1, b.as_ptr(), 1, o.add(1), 2, o, 2, flags) }, 0);
                assert_eq!(same(&x, yx.iter().skip(1).step_by(2).copied()), 0, "{tag}: plain in, swapped interleaved out");
                assert_eq!(same(&y, yx.iter().step_by(2).copied()), 0, "{tag}: plain in, swapped interleaved out");
                // stride 3 rows (x, y, untouched)
                let mut rows = vec![-7.0; 3 * N];
                let o = rows.as_mut_ptr();
                assert_eq!(unsafe { call(m, N, ab.as_ptr(), 2, ab.as_ptr().add(1), 2, o, 3, o.add(1), 3, flags) }, 0);
                assert_eq!(same(&x, rows.iter().step_by(3).copied()), 0, "{tag}: stride 3 x");
                assert_eq!(same(&y, rows.iter().skip(1).step_by(3).copied()), 0, "{tag}: stride 3 y");
                assert!(rows.iter().skip(2).step_by(3).all(|&v| v == -7.0), "{tag}: stride 3 wrote between the points");
            }
        }
        unsafe { sds_free(m) };
    }
}

#[test]
fn strided_f32_layouts_give_the_kernels_bits() {
    let spec = "quincuncial/lambert/shirley";
    let core = sds::parse(spec).unwrap();
    let m = handle(spec);
    let (a, b) = points(N, 11);
    let (a, b): (Vec<f32>, Vec<f32>) = (a.iter().map(|&v| v as f32).collect(), b.iter().map(|&v| v as f32).collect());
    let (mut x, mut y) = (vec![0f32; N], vec![0f32; N]);
    core.forward_f32(&a, &b, &mut x, &mut y, false).unwrap();
    let ab: Vec<f32> = a.iter().zip(&b).flat_map(|(&p, &q)| [p, q]).collect();
    for flags in [0, SDS_SERIAL] {
        let mut xy = vec![0f32; 2 * N];
        let o = xy.as_mut_ptr();
        assert_eq!(unsafe { sds_forward_f32(m, N, ab.as_ptr(), 2, ab.as_ptr().add(1), 2, o, 2, o.add(1), 2, flags) }, 0);
        let bad = (0..N).filter(|&i| xy[2 * i].to_bits() != x[i].to_bits() || xy[2 * i + 1].to_bits() != y[i].to_bits()).count();
        assert_eq!(bad, 0, "f32 interleaved, flags {flags}");
    }
    unsafe { sds_free(m) };
}
