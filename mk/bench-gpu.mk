# `make bench-gpu`: the generated shaders' throughput on whatever adapter wgpu finds (lavapipe
# here: correctness and overhead only), beside the CPU path; writes docs/BENCHMARKS-gpu.md.
.PHONY: bench-gpu
bench-gpu: setup
	$(PY) tests/gpu/bench_gpu.py
