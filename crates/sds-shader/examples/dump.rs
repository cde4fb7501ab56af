//! `cargo run -p sphere-disc-square-shader --example dump -- SPEC [LANG]`: print one spec's shader (for working on
//! the WGSL without rebuilding the Python extension; `sds shader` is the user's command).
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let spec = args.get(1).map(String::as_str).unwrap_or("disc/shirley");
    let lang = sds_shader::Lang::from_name(args.get(2).map(String::as_str).unwrap_or("wgsl")).expect("language");
    match sds_shader::shader(spec, lang, sds_shader::Direction::Both, "sds") {
        Ok(code) => {
            use std::io::Write;
            std::io::stdout().write_all(&code.into_bytes()).unwrap();
        }
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    }
}
