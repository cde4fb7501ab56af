"""`make bench-c` (and part of `make bench`): the C API against the Rust calls it wraps, in one run.

Installs the C library into target/bench-c/prefix (make install-c), builds bench/c/bench_c.c
against the installed header and shared library as a C program links it (pkg-config, -O2), and
runs it and crates/sds-c/examples/bench_rust.rs over the same workloads (bench/c/workloads.txt:
the same points, the same timing rule, best of several runs), single-threaded
(RAYON_NUM_THREADS=1), in alternating rounds (Rust, C, Rust, C, ...); each round gives each side
the best of its runs, and the table shows the median over the rounds (a noisy, shared machine
moves single rounds, not the median of several). Writes one table, the two columns side by side, with issue 14's targets: one point under
15 ns over the Rust scalar call; batch calls within 5 % of the Rust kernels, strided input too.

    python bench/c/bench_c.py [--out docs/BENCHMARKS-c.md] [--rounds 3] [--budget 0.3]
"""
import argparse
import os
import shutil
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
WORK = os.path.join(ROOT, "target", "bench-c")
WORKLOADS = os.path.join(ROOT, "bench", "c", "workloads.txt")

WHAT = {
    "one": "one point per call, N calls",
    "plain": "one batch call, plain arrays",
    "serial": "one batch call, plain arrays, SDS_SERIAL",
    "strided": "one batch call, interleaved (x, y) in and out (C); plain arrays (Rust: the kernel)",
    "plain32": "float arrays, plain",
    "strided32": "float arrays, interleaved (C); plain (Rust)",
}

NOTE = ("Strided rows go through per-thread blocks of 4096 points (crates/sds-c/src/lib.rs, `run`): an "
        "interleaved (x, y) buffer is split into the block's two plain arrays, the kernel runs on them, and its "
        "two plain outputs are joined into pairs again; with pairs in and out (and no overlap), the join of one "
        "block and the split of the next are one pass over both buffers, so that the reads of one and the writes "
        "of the other go to memory together (against the library with two passes, alternating: 4-9 % less "
        "time on 2^20 points, the same on 8192). Other strides are gathered and "
        "scattered element by element. The coordinates of one interleaved output buffer do not overlap each "
        "other, so such calls use the thread pool as plain ones do. The f64 strided rows miss the 5 % because of "
        "those passes: per point they store 48 bytes (the split, the kernel's output, the join) where the plain "
        "kernel stores 16, and they run between kernel calls, not under the kernel's arithmetic. With every "
        "array in L2 (the N = 8192 rows) that is about 0.5-1.1 ns per point, 6-11 % of these kernels' time; on "
        "2^20 points the passes also wait for "
        "memory, which the plain kernel's loads and stores stream under its arithmetic. Measured and not kept "
        "(December 2026, alternating with the kernel, CPU time, one thread, this Zen 3 at load 2-2.6): blocks of "
        "64-1024 points, whose scratch stays in L1 (disc/shirley gains, 1.33x to 1.20x the kernel at 128 points, "
        "but the hemisphere and quincuncial kernels cost about 300 cycles per call, and lose more), software "
        "prefetch of the next block before the kernel, streaming (non-temporal) stores for the output, the "
        "kernel writing straight into the block's stretch of the output buffer (then paired in place), and an "
        "AVX2 build of the passes: none gained on every row. Kernels in the core that read and write "
        "interleaved pairs themselves would close the gap.")


def sh(cmd, env=None, **kw):
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, env=env, **kw)
    if p.returncode != 0:
        sys.exit("%s failed:\n%s\n%s" % (" ".join(cmd), p.stdout[-3000:], p.stderr[-3000:]))
    return p.stdout


def cpu():
    out = subprocess.run(["lscpu"], capture_output=True, text=True).stdout if shutil.which("lscpu") else ""
    info = {}
    for line in out.splitlines():
        k, _, v = line.partition(":")
        info[k.strip()] = v.strip()
    flags = info.get("Flags", "").split()
    simd = " ".join(f for f in ("avx2", "fma", "avx512f", "avx512dq") if f in flags)
    fam = info.get("CPU family", "?")
    return "%s (family %s, model %s; %s; %s CPUs)" % (info.get("Model name", "unknown CPU"), fam, info.get("Model", "?"),
                                                     simd or "no AVX", info.get("CPU(s)", "?"))


def parse(text):
    rows = {}
    for line in text.splitlines():
        kind, spec, direction, n, ns = line.split()
        rows[(kind, spec, direction, int(n))] = float(ns)
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", help="write the table here (markdown)")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--budget", type=float, default=0.3, help="seconds per workload and round")
    args = ap.parse_args()

    prefix = os.path.join(WORK, "prefix")
    sh(["make", "-s", "install-c", "PREFIX=" + prefix])
    sh(["cargo", "build", "--release", "--quiet", "-p", "sphere-disc-square-c", "--example", "bench_rust"])
    env = dict(os.environ, PKG_CONFIG_PATH=os.path.join(prefix, "lib", "pkgconfig"), RAYON_NUM_THREADS="1")
    flags = sh(["pkg-config", "--cflags", "--libs", "sds"], env=env).split()
    exe_c = os.path.join(WORK, "bench_c")
    cc = os.environ.get("CC", "cc")
    sh([cc, "-std=c11", "-O2", "-D_GNU_SOURCE", "-o", exe_c, os.path.join(ROOT, "bench", "c", "bench_c.c")]
       + flags + ["-Wl,-rpath," + os.path.join(prefix, "lib"), "-lm"], env=env)
    exe_rust = os.path.join(ROOT, "target", "release", "examples", "bench_rust")

    load_start = " ".join("%.2f" % x for x in os.getloadavg())
    runs_c, runs_rust = {}, {}
    for r in range(args.rounds):
        for exe, runs in ((exe_rust, runs_rust), (exe_c, runs_c)):
            for key, ns in parse(sh([exe, WORKLOADS, str(args.budget)], env=env)).items():
                runs.setdefault(key, []).append(ns)
        print("round %d of %d done" % (r + 1, args.rounds), file=sys.stderr)
    load_end = " ".join("%.2f" % x for x in os.getloadavg())
    best_c = {k: statistics.median(v) for k, v in runs_c.items()}
    best_rust = {k: statistics.median(v) for k, v in runs_rust.items()}

    lines = [
        "# The C library against the Rust core",
        "",
        "Made by `make bench-c` (also part of `make bench`; `bench/c/bench_c.py`). Each row is one workload of",
        "`bench/c/workloads.txt`, timed in one run by `bench/c/bench_c.c` (the installed C library,",
        "linked through pkg-config, gcc -O2) and by `crates/sds-c/examples/bench_rust.rs` (the core's",
        "calls that the C functions wrap): the same points, single-threaded (RAYON_NUM_THREADS=1), the",
        "median over %d alternating rounds (Rust, C, Rust, C, ...) of each side's best run in the round (at least %.1f s or 5 runs), in the process's CPU time" % (args.rounds, args.budget),
        "(CLOCK_PROCESS_CPUTIME_ID, every thread's: preemption on a shared machine does not inflate it, as it",
        "does wall time; cache sharing with other processes still can). N points per run; ns per point. Issue 14's targets: one point through C under 15 ns over the Rust scalar call;",
        "batch calls within 5 % of the Rust kernels, strided input too (the Rust side of a strided row",
        "is the kernel on plain arrays: what the C call must keep up with).",
        "",
        "CPU: %s. Load average (1, 5, 15 min) at the start: %s, at the end: %s%s." % (
            cpu(), load_start, load_end, " (a shared machine: other work ran beside the benchmark, so figures are noisy)"
            if float(load_end.split()[0]) > 1.5 else ""),
        "",
        "| kind | spec | direction | N | C ns/pt | Rust ns/pt | C − Rust ns | C / Rust | target | met |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for key in best_c:
        kind, spec, direction, n = key
        c, rust = best_c[key], best_rust[key]
        if kind == "one":
            target, met = "< 15 ns over", c - rust < 15
        else:
            target, met = "<= 1.05", c / rust <= 1.05
        lines.append("| %s | `%s` | %s | %d | %.2f | %.2f | %+.2f | %.3f | %s | %s |"
                     % (kind, spec, direction, n, c, rust, c - rust, c / rust, target, "yes" if met else "no"))
    lines += ["", "Kinds: " + "; ".join("`%s` %s" % kv for kv in WHAT.items()) + ".", "", NOTE]
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        with open(os.path.join(ROOT, args.out) if not os.path.isabs(args.out) else args.out, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
