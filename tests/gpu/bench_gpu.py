"""`make bench-gpu`: mapping throughput of the generated shaders on whatever adapter wgpu finds,
side by side with the CPU path (the core's f32 slices) in the same run; writes
docs/BENCHMARKS-gpu.md with the adapter's name.

On lavapipe (Vulkan on the CPU) this measures correctness and overhead only, not a GPU: the
shader runs on the same cores as the CPU path. Times include the upload and the read-back of
the points (what a caller of wgpu from Python pays), not the shader compilation (a warm-up run).
"""

from __future__ import annotations

import os
import platform
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import check_shaders as cs  # noqa: E402

import sds  # noqa: E402

# every method on the disc, and the paper's Table 3 pairs in the quincuncial layout (the catalogue's rows)
_CAT = sds.catalogue()
SPECS = [f"disc/{m.name}" for m in _CAT.methods] + [f"quincuncial/{p}/{m}" for p, m in _CAT.table3()]
N = 1 << 22


def best(f, reps=3):
    t = []
    for _ in range(reps):
        t0 = time.perf_counter()
        f()
        t.append(time.perf_counter() - t0)
    return min(t)


def main() -> int:
    dev, desc = cs.device()
    rng = np.random.default_rng(1)
    rows = []
    for spec in SPECS:
        m = sds.Mapping(spec)
        code = sds.shader(spec, "wgsl")
        for forward in (True, False):
            dom = m.domain if forward else m.codomain
            if dom in ("sphere", "hemisphere"):
                a = rng.uniform(-np.pi, np.pi, N).astype(np.float32)
                b = rng.uniform(0 if dom == "hemisphere" else -np.pi / 2, np.pi / 2, N).astype(np.float32)
            else:
                a = rng.uniform(-1, 1, N).astype(np.float32)
                b = rng.uniform(-1, 1, N).astype(np.float32)
                if dom == "disc":
                    a, b = a * 0.7, b * 0.7
            pts = np.stack([a, b], 1)
            cs.run(dev, code, pts[:1024], 0 if forward else 1)  # compile once
            g = best(lambda: cs.run(dev, code, pts, 0 if forward else 1))
            f = m.forward if forward else m.inverse
            c = best(lambda: f(a, b))
            rows.append((spec, "forward" if forward else "inverse", N / g / 1e6, N / c / 1e6))
            print(f"{rows[-1][0]} {rows[-1][1]}: GPU path {rows[-1][2]:.1f} M points/s, CPU {rows[-1][3]:.1f} M points/s", flush=True)
    load = os.getloadavg()
    lines = [
        "# GPU benchmarks (`make bench-gpu`)",
        "",
        "Written by tests/gpu/bench_gpu.py. Mapping throughput of the generated WGSL shaders "
        "(compute kernel `sds_main`, 2^22 points, upload and read-back included, compilation not) "
        "beside the CPU path (`sds.Mapping.forward/inverse` on float32 arrays, all threads) in the "
        "same run.",
        "",
        f"Adapter: {desc}. CPU: {platform.processor() or platform.machine()}, {os.cpu_count()} threads, "
        f"load average {load[0]:.1f} during the run.",
        "",
    ]
    if "llvmpipe" in desc or "CPU" in desc:
        lines += ["**This adapter is lavapipe (Vulkan on the CPU): the figures measure correctness "
                  "and overhead only, not a GPU.** The shader shares the cores with the CPU path. "
                  "Run `make bench-gpu` on a machine with a real GPU to record its figures here.", ""]
    lines += ["| spec | direction | GPU path (M points/s) | CPU path (M points/s) |", "|---|---|---|---|"]
    lines += [f"| `{s}` | {d} | {g:.1f} | {c:.1f} |" for s, d, g, c in rows]
    lines += ["", "Image reprojection on the GPU (`sds reproject --device gpu`) is not implemented yet; "
              "the 8192x4096 -> 4096^2 figure is therefore not measured."]
    path = os.path.join(cs.ROOT, "docs", "BENCHMARKS-gpu.md")
    with open(path, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    print("wrote", path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
