//! Tells the tests whether the hand-written AVX-512 kernels (src/batch/avx512.rs) can run.
//!
//! Rust has no run-time skip, so the decision is made here, on the build machine's CPU: without
//! AVX-512F and DQ (or with `SDS_NO_AVX512=1`, which also turns the kernels' dispatch off at run
//! time, to try the other path on a CPU that has them) this sets the cfg `sds_no_avx512`, and the
//! AVX-512 tests carry `#[cfg_attr(sds_no_avx512, ignore = "...")]`: `cargo test` lists them as
//! "ignored" with the reason and counts them in its summary. `SDS_REQUIRE_AVX512=1` never sets
//! it: the tests then run and fail where the kernels cannot run (for a CI machine that must test
//! them). A test binary run on another CPU than it was built on checks again at run time and
//! prints "skipped" (or fails, with `SDS_REQUIRE_AVX512=1`).
//!
//! The cfg only decides which tests run: the library's code and its run-time dispatch are the
//! same either way.

fn main() {
    println!("cargo::rustc-check-cfg=cfg(sds_no_avx512)");
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-env-changed=SDS_NO_AVX512");
    println!("cargo::rerun-if-env-changed=SDS_REQUIRE_AVX512");
    let require = std::env::var("SDS_REQUIRE_AVX512").is_ok_and(|v| v == "1");
    if !require && !avx512_here() {
        println!("cargo::rustc-cfg=sds_no_avx512");
    }
}

/// Whether the machine building (and, for a native build, testing) the crate has AVX-512F and DQ,
/// and `SDS_NO_AVX512` does not turn them off.
fn avx512_here() -> bool {
    if std::env::var("SDS_NO_AVX512").is_ok_and(|v| v == "1") {
        return false;
    }
    let native = std::env::var("HOST").ok() == std::env::var("TARGET").ok();
    let x86_64 = std::env::var("CARGO_CFG_TARGET_ARCH").is_ok_and(|a| a == "x86_64");
    native && x86_64 && host_has_avx512()
}

#[cfg(target_arch = "x86_64")]
fn host_has_avx512() -> bool {
    std::arch::is_x86_feature_detected!("avx512f") && std::arch::is_x86_feature_detected!("avx512dq")
}

#[cfg(not(target_arch = "x86_64"))]
fn host_has_avx512() -> bool {
    false
}
