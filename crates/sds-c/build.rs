// The shared library's soname: libsds.so.MAJOR, so that programs linked with -lsds keep working
// across compatible releases (the install in mk/c.mk names the file libsds.so.VERSION).
fn main() {
    let target = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    if target == "linux" {
        let major = std::env::var("CARGO_PKG_VERSION_MAJOR").unwrap_or_else(|_| "0".into());
        println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,libsds.so.{major}");
    }
    println!("cargo:rerun-if-changed=build.rs");
}
