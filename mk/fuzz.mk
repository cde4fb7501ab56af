# `make fuzz`: run each cargo-fuzz (libFuzzer) target of fuzz/ for FUZZ_SECONDS (default 60),
# one after another, at low priority. New inputs go to fuzz/scratch/TARGET/ (ignored); the kept
# seed corpus fuzz/corpus/TARGET/ is only read, and so are the crash inputs of past findings in
# fuzz/regressions/TARGET/ (kept by name; make fuzz-cmin never touches them). A crash stops the
# run with exit status 1 and the input under fuzz/artifacts/TARGET/. `make fuzz-cmin` folds a scratch corpus back into a
# small seed corpus. `make properties-long` is the long property run (docs/errors.md).
#
# Toolchain: cargo-fuzz needs nightly rustc flags. With a nightly toolchain installed
# (`rustup toolchain list`) it is used; otherwise the stable compiler is told to accept them
# (RUSTC_BOOTSTRAP=1). The sanitizer is off by default (FUZZ_SANITIZER=none): the core has no
# unsafe code, and without ASan the targets run about twice as fast; FUZZ_SANITIZER=address
# needs nightly.
#
# The Python side (atheris, libFuzzer for Python; `.venv/bin/pip install atheris`) has two
# targets in fuzz/python/: cli_lines (the CLI's point-stream parser, which is Python) and
# api_arrays (Mapping.forward/inverse/*_xyz, sds.tissot, sds.reproject with hostile arrays).
# `make fuzz` runs them after the cargo-fuzz targets; `make fuzz-python` runs only them.
# image_decode (the image crate's decoders with sds's Limits) runs with libFuzzer's
# -malloc_limit_mb=512: any single allocation beyond the 256 MiB header limit is a finding.

FUZZ_SECONDS ?= 60
FUZZ_TARGETS ?= spec_parser mapping_f64 mapping_f32 image_decode
FUZZ_SANITIZER ?= none
FUZZ_NIGHTLY := $(shell rustup toolchain list 2>/dev/null | grep -q '^nightly' && echo yes)
FUZZ_CARGO := $(if $(FUZZ_NIGHTLY),cargo +nightly,RUSTC_BOOTSTRAP=1 cargo)
FUZZ_PY_TARGETS ?= cli_lines api_arrays
FUZZ_PY := $(abspath .venv/bin/python)
# A committed corpus is kept under this size: the smallest inputs of the merge, the largest dropped.
FUZZ_CORPUS_BYTES ?= 950000
PROPTEST_LONG_CASES ?= 200000
SWEEP_LONG_POINTS ?= 1000000

.PHONY: fuzz fuzz-build fuzz-rust fuzz-python fuzz-cmin fuzz-python-cmin properties-long

fuzz-build:
	@command -v cargo-fuzz >/dev/null || { echo "make fuzz: cargo-fuzz is needed: cargo install cargo-fuzz"; exit 2; }
	cd fuzz && $(FUZZ_CARGO) fuzz build -s $(FUZZ_SANITIZER)

fuzz: fuzz-rust fuzz-python

fuzz-rust: fuzz-build
	@cd fuzz && for t in $(FUZZ_TARGETS); do \
	  mkdir -p scratch/$$t corpus/$$t; \
	  dict=""; if [ -f dicts/$$t.dict ]; then dict="-dict=dicts/$$t.dict"; fi; \
	  extra=""; case $$t in image_decode) extra="-malloc_limit_mb=512 -rss_limit_mb=2048";; esac; \
	  echo "make fuzz: $$t for $(FUZZ_SECONDS) s (log: fuzz/scratch/$$t.log)"; \
	  regress=""; if [ -d regressions/$$t ]; then regress=regressions/$$t; fi; \
	  nice -n 19 $(FUZZ_CARGO) fuzz run -s $(FUZZ_SANITIZER) $$t scratch/$$t corpus/$$t $$regress -- \
	    -max_total_time=$(FUZZ_SECONDS) -print_final_stats=1 $$dict $$extra > scratch/$$t.log 2>&1; \
	  status=$$?; \
	  grep -E '^(#[0-9]+[[:space:]]+DONE|Done [0-9]+ runs|stat::number_of_executed_units)' scratch/$$t.log; \
	  if [ $$status -ne 0 ]; then \
	    grep -E 'panicked|SUMMARY|Test unit written' scratch/$$t.log; \
	    echo "make fuzz: $$t failed (status $$status): see fuzz/scratch/$$t.log and fuzz/artifacts/$$t/"; exit 1; \
	  fi; \
	done

# atheris targets: same layout (corpus/T read, scratch/T written, artifacts/T/ for crashes).
fuzz-python:
	@$(FUZZ_PY) -c 'import atheris, sds' 2>/dev/null || { echo "make fuzz-python: needs make setup and atheris: .venv/bin/pip install atheris"; exit 2; }
	@cd fuzz && for t in $(FUZZ_PY_TARGETS); do \
	  mkdir -p scratch/$$t corpus/$$t artifacts/$$t; \
	  dict=""; if [ -f dicts/$$t.dict ]; then dict="-dict=dicts/$$t.dict"; fi; \
	  echo "make fuzz: $$t (atheris) for $(FUZZ_SECONDS) s (log: fuzz/scratch/$$t.log)"; \
	  PATH=$(dir $(FUZZ_PY)):$$PATH nice -n 19 python/$$t.py scratch/$$t corpus/$$t -max_total_time=$(FUZZ_SECONDS) \
	    -print_final_stats=1 -artifact_prefix=artifacts/$$t/ $$dict > scratch/$$t.log 2>&1; \
	  status=$$?; \
	  grep -E '^(#[0-9]+[[:space:]]+DONE|Done [0-9]+ runs|stat::number_of_executed_units)' scratch/$$t.log; \
	  if [ $$status -ne 0 ]; then \
	    grep -E -A12 'Uncaught Python exception' scratch/$$t.log; \
	    echo "make fuzz: $$t failed (status $$status): see fuzz/scratch/$$t.log and fuzz/artifacts/$$t/"; exit 1; \
	  fi; \
	done

# libFuzzer's merge runs the target again as a child process (argv[0], the script, through its
# shebang): the venv's python comes first on PATH for it.
fuzz-python-cmin:
	cd fuzz && for t in $(FUZZ_PY_TARGETS); do \
	  mkdir -p scratch/$$t; rm -rf scratch/$$t.min; mkdir -p scratch/$$t.min; \
	  PATH=$(dir $(FUZZ_PY)):$$PATH python/$$t.py scratch/$$t.min corpus/$$t scratch/$$t -merge=1 > scratch/$$t.cmin.log 2>&1 || exit 1; \
	  if [ -z "$$(ls scratch/$$t.min)" ]; then echo "make fuzz-python-cmin: $$t: the merge kept nothing (see fuzz/scratch/$$t.cmin.log); corpus unchanged"; exit 1; fi; \
	  rm -rf corpus/$$t && mv scratch/$$t.min corpus/$$t; \
	  echo "$$t: $$(ls corpus/$$t | wc -l) inputs, $$(du -sh --apparent-size corpus/$$t | cut -f1)"; \
	done

# Minimise scratch + seed corpus into the seed corpus (keep it small: it is committed).
fuzz-cmin: fuzz-build
	cd fuzz && for t in $(FUZZ_TARGETS); do \
	  mkdir -p scratch/$$t; rm -rf scratch/$$t.min; mkdir -p scratch/$$t.min; \
	  $(FUZZ_CARGO) fuzz run -s $(FUZZ_SANITIZER) $$t scratch/$$t.min corpus/$$t scratch/$$t -- -merge=1 > scratch/$$t.cmin.log 2>&1 || exit 1; \
	  if [ -z "$$(ls scratch/$$t.min)" ]; then echo "make fuzz-cmin: $$t: the merge kept nothing (see fuzz/scratch/$$t.cmin.log); corpus unchanged"; exit 1; fi; \
	  ls -Sr scratch/$$t.min | (total=0; while read f; do \
	    total=$$((total + $$(stat -c %s scratch/$$t.min/$$f))); \
	    if [ $$total -gt $(FUZZ_CORPUS_BYTES) ]; then rm scratch/$$t.min/$$f; fi; done); \
	  rm -rf corpus/$$t && mv scratch/$$t.min corpus/$$t; \
	  echo "$$t: $$(ls corpus/$$t | wc -l) inputs, $$(du -sh --apparent-size corpus/$$t | cut -f1)"; \
	done

# The long property run: millions of points per mapping, direction and precision (minutes).
properties-long:
	PROPTEST_CASES=$(PROPTEST_LONG_CASES) SDS_SWEEP_POINTS=$(SWEEP_LONG_POINTS) \
	  nice -n 19 cargo test -p sphere-disc-square --test properties --release -- --nocapture --test-threads=1
