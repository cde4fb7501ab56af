//! SDS_SERIAL keeps a batch call on the calling thread: with rayon's whole pool (one thread
//! here) held busy, large SDS_SERIAL calls still finish, while the same call without the flag
//! waits for the pool (which shows that this test can fail). One test: the pool is per process.

use std::sync::mpsc;
use std::time::Duration;

use sds_c::*;

const N: usize = 80_000;

/// Run `f` on a new thread; did it finish within `wait`?
fn finishes(wait: Duration, f: impl FnOnce() + Send + 'static) -> (bool, std::thread::JoinHandle<()>) {
    let (tx, rx) = mpsc::channel();
    let h = std::thread::spawn(move || {
        f();
        let _ = tx.send(());
    });
    (rx.recv_timeout(wait).is_ok(), h)
}

#[test]
fn serial_calls_never_wait_for_the_pool() {
    rayon::ThreadPoolBuilder::new().num_threads(1).build_global().expect("the first use of the pool");
    let (release, blocked) = mpsc::channel::<()>();
    let (started_tx, started) = mpsc::channel::<()>();
    rayon::spawn(move || {
        started_tx.send(()).unwrap();
        let _ = blocked.recv();
    });
    started.recv().unwrap();

    let spec = c"quincuncial/lambert/shirley";
    let m = unsafe { sds_parse(spec.as_ptr(), std::ptr::null_mut(), 0) } as usize;
    assert_ne!(m, 0);
    let calls = move |flags: u32| {
        let m = m as *const sds_mapping;
        let lon: Vec<f64> = (0..N).map(|i| (i as f64 * 0.001).sin() * 3.0).collect();
        let lat: Vec<f64> = (0..N).map(|i| (i as f64 * 0.37).cos() * 1.5).collect();
        let (mut x, mut y) = (vec![0.0; N], vec![0.0; N]);
        let mut xy = vec![0.0; 2 * N];
        let mut rows = vec![0.0; 9 * 5000];
        let mut v = vec![0.0; 3 * N];
        unsafe {
            assert_eq!(sds_forward_f64(m, N, lon.as_ptr(), 1, lat.as_ptr(), 1, x.as_mut_ptr(), 1, y.as_mut_ptr(), 1, flags), 0);
            let p = xy.as_mut_ptr();
            assert_eq!(sds_forward_f64(m, N, lon.as_ptr(), 1, lat.as_ptr(), 1, p, 2, p.add(1), 2, flags), 0);
            assert_eq!(sds_inverse_f64(m, N, x.as_ptr(), 1, y.as_ptr(), 1, x.as_mut_ptr(), 1, y.as_mut_ptr(), 1, flags), 0);
            let q = v.as_mut_ptr();
            assert_eq!(sds_inverse_xyz_f64(m, N, p, 2, p.add(1), 2, q, 3, q.add(1), 3, q.add(2), 3, flags), 0);
            assert_eq!(sds_forward_xyz_f64(m, N, q, 3, q.add(1), 3, q.add(2), 3, x.as_mut_ptr(), 1, y.as_mut_ptr(), 1, flags), 0);
            assert_eq!(sds_tissot_f64(m, 5000, lon.as_ptr(), 1, lat.as_ptr(), 1, rows.as_mut_ptr(), 9, flags), 0);
        }
    };
    let (done, h) = finishes(Duration::from_secs(60), move || calls(SDS_SERIAL));
    assert!(done, "SDS_SERIAL calls waited for the (busy) thread pool");
    h.join().unwrap();

    let (done, h) = finishes(Duration::from_millis(1500), move || calls(0));
    assert!(!done, "a large call without SDS_SERIAL finished while the pool was busy: this test shows nothing");
    release.send(()).unwrap();
    h.join().unwrap();
    unsafe { sds_free(m as *mut sds_mapping) };
}
