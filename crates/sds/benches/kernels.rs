//! Throughput of the slice kernels (`Mapping::{forward,inverse}_{f64,f32}`), one JSON object a
//! line on stdout, for bench/bench.py to tabulate (`make bench`). A plain timing harness
//! (`harness = false`): criterion's dependency tree costs minutes to build on 2 cores, and all
//! we need is the median of several repeats.
//!
//! ```text
//! cargo bench -p sphere-disc-square --bench kernels -- [--n N] [--block B] [--samples S] [--min-ms T] [--threads-sweep] [--cube] SPEC...
//! ```
//!
//! `--cube` adds every cube method of the catalogue (`cube/NAME` for each row of
//! `sds::cube::CUBE_METHODS`): their `forward_cube_*` and `inverse_cube_*` slices, points
//! (face, x, y), in f64 and f32 from and to (lon, lat), and (dtype `xyz`) from and to unit
//! vectors (`forward_cube_xyz_f64` / `inverse_cube_xyz_f64`).
//!
//! - one thread: the kernel inside a 1-thread rayon pool, over a `--block`-point array (default
//!   2^14, cache resident: this is the compute speed, comparable to a per-point loop in C++), and
//!   over `--n` points (default 2^21, as the Python benchmark: memory traffic included);
//! - all threads: the global pool (`RAYON_NUM_THREADS`, default all cores), over `--n` points;
//! - `--threads-sweep`: also 1-thread and all-thread timings at sizes 2^8 .. 2^21, to place the
//!   parallel threshold.
//!
//! Inputs are uniform over the domain (area-uniform on the disc, the square and the sphere; for
//! the inverse of a `cube/` spec, uniform over the six faces' squares), from a fixed seed. Each
//! sample repeats the call until it takes `--min-ms`; the median of
//! `--samples` samples is reported, with the min and max. The first line says which kernel paths
//! run (`{"dispatch": ...}`: the AVX2 + FMA copies, the AVX-512 kernels, `SDS_NO_AVX512=1`, and
//! what the CPU has); bench/paper/paper_bench.cpp prints the same lines for the paper's code.

use std::time::Instant;

use sds::{Domain, Mapping};

struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        // PCG-style 64-bit LCG, top 53 bits.
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn points(domain: Domain, n: usize, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut r = Lcg(seed);
    let mut a = Vec::with_capacity(n);
    let mut b = Vec::with_capacity(n);
    for _ in 0..n {
        let (p, q) = match domain {
            Domain::Disc => {
                let rad = r.next().sqrt();
                let t = 2.0 * std::f64::consts::PI * r.next();
                (rad * t.cos(), rad * t.sin())
            }
            Domain::Square => (2.0 * r.next() - 1.0, 2.0 * r.next() - 1.0),
            Domain::Hemisphere => {
                let lon = std::f64::consts::PI * (2.0 * r.next() - 1.0);
                (lon, r.next().asin())
            }
            Domain::Sphere => {
                let lon = std::f64::consts::PI * (2.0 * r.next() - 1.0);
                (lon, (2.0 * r.next() - 1.0).asin())
            }
            // a face's square (the faces themselves: `cube_faces`)
            Domain::Cube => (2.0 * r.next() - 1.0, 2.0 * r.next() - 1.0),
        };
        a.push(p);
        b.push(q);
    }
    (a, b)
}

/// The face numbers of the cube inverse's inputs: uniform over the six faces.
fn cube_faces(n: usize, seed: u64) -> Vec<u8> {
    let mut r = Lcg(seed);
    (0..n).map(|_| (6.0 * r.next()) as u8).collect()
}

/// Median, min, max seconds per call.
fn time_call(samples: usize, min_s: f64, mut f: impl FnMut()) -> (f64, f64, f64) {
    f(); // warm up (page faults, pool start)
    let t0 = Instant::now();
    f();
    let once = t0.elapsed().as_secs_f64().max(1e-9);
    let reps = ((min_s / once).ceil() as usize).max(1);
    let mut v: Vec<f64> = (0..samples)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..reps {
                f();
            }
            t.elapsed().as_secs_f64() / reps as f64
        })
        .collect();
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    (v[v.len() / 2], v[0], v[v.len() - 1])
}

struct Opts {
    n: usize,
    block: usize,
    samples: usize,
    min_s: f64,
    sweep: bool,
}

#[derive(Clone, Copy)]
enum Dir {
    Forward,
    Inverse,
}

#[derive(Clone, Copy)]
enum Ty {
    F64,
    F32,
    /// a cube mapping's unit-vector slices (`forward_cube_xyz_f64` / `inverse_cube_xyz_f64`)
    Xyz,
}

fn run(m: &Mapping, dir: Dir, ty: Ty, a: &[f64], b: &[f64]) -> impl FnMut() {
    let n = a.len();
    let (a32, b32): (Vec<f32>, Vec<f32>) = (a.iter().map(|&x| x as f32).collect(), b.iter().map(|&x| x as f32).collect());
    let (a, b) = (a.to_vec(), b.to_vec());
    let (mut o1, mut o2) = (vec![0f64; n], vec![0f64; n]);
    let (mut p1, mut p2) = (vec![0f32; n], vec![0f32; n]);
    let m = *m;
    // a cube mapping's points are (face, x, y): its own slices
    let cube = m.codomain() == Domain::Cube;
    let mut faces = if cube { cube_faces(n, 0xcbe) } else { Vec::new() };
    // the forward's unit vectors: the sphere points' directions
    let (vx, vy, vz): (Vec<f64>, Vec<f64>, Vec<f64>) = match (cube, ty, dir) {
        (true, Ty::Xyz, Dir::Forward) => {
            let v: Vec<(f64, f64, f64)> = a.iter().zip(&b).map(|(&p, &q)| sds::batch::lonlat_to_xyz(p, q)).collect();
            (v.iter().map(|t| t.0).collect(), v.iter().map(|t| t.1).collect(), v.iter().map(|t| t.2).collect())
        }
        _ => (Vec::new(), Vec::new(), Vec::new()),
    };
    let mut o3 = vec![0f64; if cube { n } else { 0 }];
    move || {
        let r = match (dir, ty, cube) {
            (Dir::Forward, Ty::F64, false) => m.forward_f64(&a, &b, &mut o1, &mut o2, false),
            (Dir::Inverse, Ty::F64, false) => m.inverse_f64(&a, &b, &mut o1, &mut o2, false),
            (Dir::Forward, Ty::F32, false) => m.forward_f32(&a32, &b32, &mut p1, &mut p2, false),
            (Dir::Inverse, Ty::F32, false) => m.inverse_f32(&a32, &b32, &mut p1, &mut p2, false),
            (Dir::Forward, Ty::F64, true) => m.forward_cube_f64(&a, &b, &mut faces, &mut o1, &mut o2, false),
            (Dir::Inverse, Ty::F64, true) => m.inverse_cube_f64(&faces, &a, &b, &mut o1, &mut o2, false),
            (Dir::Forward, Ty::F32, true) => m.forward_cube_f32(&a32, &b32, &mut faces, &mut p1, &mut p2, false),
            (Dir::Inverse, Ty::F32, true) => m.inverse_cube_f32(&faces, &a32, &b32, &mut p1, &mut p2, false),
            (Dir::Forward, Ty::Xyz, true) => m.forward_cube_xyz_f64(&vx, &vy, &vz, &mut faces, &mut o1, &mut o2),
            (Dir::Inverse, Ty::Xyz, true) => m.inverse_cube_xyz_f64(&faces, &a, &b, &mut o1, &mut o2, &mut o3),
            (_, Ty::Xyz, false) => unreachable!("unit-vector rows are cube rows only"),
        };
        r.unwrap();
        std::hint::black_box((&o1, &o2, &o3, &p1, &p2, &faces));
    }
}

fn main() {
    let mut o = Opts { n: 1 << 21, block: 1 << 14, samples: 7, min_s: 0.05, sweep: false };
    let mut specs = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut num = |what: &str| -> f64 {
            args.next().and_then(|s| s.parse().ok()).unwrap_or_else(|| panic!("{what} needs a number"))
        };
        match arg.as_str() {
            "--n" => o.n = num("--n") as usize,
            "--block" => o.block = num("--block") as usize,
            "--samples" => o.samples = num("--samples") as usize,
            // the baseline loops only, without the AVX2 + FMA copies (sds::batch::simd)
            "--no-simd" => sds::batch::simd::set_enabled(false),
            "--min-ms" => o.min_s = num("--min-ms") / 1e3,
            "--threads-sweep" => o.sweep = true,
            // every cube method of the catalogue (sds::cube::CUBE_METHODS), with its defaults
            "--cube" => specs.extend(sds::cube::CUBE_METHODS.iter().map(|r| format!("cube/{}", r.name))),
            "--bench" => {} // passed by `cargo bench`
            s if s.starts_with("--") => panic!("unknown option {s}"),
            s => specs.push(s.to_string()),
        }
    }
    // Which kernel paths run (sds::batch::simd's run-time decisions), first, for bench.py's report.
    #[cfg(target_arch = "x86_64")]
    let cpu = [
        std::arch::is_x86_feature_detected!("avx2"),
        std::arch::is_x86_feature_detected!("fma"),
        std::arch::is_x86_feature_detected!("avx512f"),
        std::arch::is_x86_feature_detected!("avx512dq"),
    ];
    #[cfg(not(target_arch = "x86_64"))]
    let cpu = [false; 4];
    println!(
        "{{\"dispatch\": {{\"avx2_fma\": {}, \"avx512\": {}, \"sds_no_avx512\": {}, \"cpu_avx2\": {}, \"cpu_fma\": {}, \"cpu_avx512f\": {}, \"cpu_avx512dq\": {}}}}}",
        sds::batch::simd::avx2(),
        sds::batch::simd::avx512(),
        sds::batch::simd::avx512_forced_off(),
        cpu[0],
        cpu[1],
        cpu[2],
        cpu[3]
    );
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let all = rayon::current_num_threads();
    for spec in &specs {
        let m = sds::parse(spec).unwrap_or_else(|e| panic!("{spec}: {}", e.0));
        for dir in [Dir::Forward, Dir::Inverse] {
            let dom = match dir {
                Dir::Forward => m.domain(),
                Dir::Inverse => m.codomain(),
            };
            let (a, b) = points(dom, o.n.max(o.block), 0x5d5 + spec.len() as u64);
            let types: &[Ty] = if m.codomain() == Domain::Cube { &[Ty::F64, Ty::F32, Ty::Xyz] } else { &[Ty::F64, Ty::F32] };
            for &ty in types {
                let mut cases: Vec<(usize, usize)> = vec![(1, o.block), (1, o.n), (all, o.n)];
                cases.dedup();
                if o.sweep {
                    cases = (8..=21).step_by(1).flat_map(|e| [(1, 1usize << e), (all, 1usize << e)]).collect();
                }
                for (threads, n) in cases {
                    let mut f = run(&m, dir, ty, &a[..n], &b[..n]);
                    let (med, lo, hi) = if threads == 1 {
                        one.install(|| time_call(o.samples, o.min_s, &mut f))
                    } else {
                        time_call(o.samples, o.min_s, &mut f)
                    };
                    println!(
                        "{{\"spec\": \"{spec}\", \"dir\": \"{}\", \"dtype\": \"{}\", \"threads\": {threads}, \"n\": {n}, \
                         \"s_median\": {med:e}, \"s_min\": {lo:e}, \"s_max\": {hi:e}, \"mpts\": {:.3}}}",
                        match dir {
                            Dir::Forward => "forward",
                            Dir::Inverse => "inverse",
                        },
                        match ty {
                            Ty::F64 => "f64",
                            Ty::F32 => "f32",
                            Ty::Xyz => "xyz",
                        },
                        n as f64 / med / 1e6
                    );
                }
            }
        }
    }
}
