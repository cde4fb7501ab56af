//! include/sds.h is what cbindgen makes of src/lib.rs today: a change to the API that was not
//! carried into the checked-in header fails here. `SDS_BLESS_HEADER=1 cargo test -p sphere-disc-square-c --test
//! header` writes the fresh header instead.

use std::path::Path;

#[test]
fn checked_in_header_is_fresh() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("cbindgen.toml");
    let mut fresh = Vec::new();
    cbindgen::Builder::new()
        .with_crate(dir)
        .with_config(config)
        .generate()
        .expect("cbindgen could not read src/lib.rs")
        .write(&mut fresh);
    let path = dir.join("include/sds.h");
    if std::env::var_os("SDS_BLESS_HEADER").is_some() {
        std::fs::write(&path, &fresh).expect("write include/sds.h");
        return;
    }
    let checked_in = std::fs::read(&path).unwrap_or_default();
    if checked_in != fresh {
        let (old, new) = (String::from_utf8_lossy(&checked_in), String::from_utf8_lossy(&fresh));
        let first = old.lines().zip(new.lines()).position(|(a, b)| a != b).unwrap_or(old.lines().count().min(new.lines().count()));
        panic!(
            "crates/sds-c/include/sds.h differs from a fresh cbindgen run (first at line {}):\n  checked in: {:?}\n  fresh:      {:?}\n\
             regenerate it with: SDS_BLESS_HEADER=1 cargo test -p sphere-disc-square-c --test header",
            first + 1,
            old.lines().nth(first).unwrap_or("<end of file>"),
            new.lines().nth(first).unwrap_or("<end of file>"),
        );
    }
}
