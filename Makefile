# The two README commands: `make demo` (the main job) and `make test` (every test).
# `make setup` builds the Rust core in release mode and installs the package into .venv/;
# it is idempotent and quick when nothing changed.

SHELL := /bin/bash
VENV := .venv
PY := $(VENV)/bin/python
DEPS_STAMP := $(VENV)/.deps-installed
BUILD_STAMP := $(VENV)/.sds-built
RUST_SOURCES := $(shell find crates -name '*.rs' -o -name 'Cargo.toml' -o -name '*.txt' -o -name '*.wgsl' -o -name '*.tsv') Cargo.toml Cargo.lock pyproject.toml
export PATH := $(HOME)/.cargo/bin:$(PATH)

.PHONY: setup test test-rust test-python demo clean

setup: $(BUILD_STAMP)

$(DEPS_STAMP): requirements-dev.txt
	@command -v cargo >/dev/null || { echo "make setup: cargo (Rust) is needed: https://rustup.rs"; exit 2; }
	@test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements-dev.txt
	@touch $@

$(BUILD_STAMP): $(DEPS_STAMP) $(RUST_SOURCES)
	VIRTUAL_ENV=$(abspath $(VENV)) flock $(VENV)/.build-lock $(VENV)/bin/maturin develop --release --quiet
	@touch $@

test: setup test-rust test-python test-docs

test-rust:
	cargo test --quiet -p sphere-disc-square -p sphere-disc-square-raster -p sphere-disc-square-image -p sphere-disc-square-c -p sphere-disc-square-shader

test-python: setup
	$(PY) -m pytest -q

demo: setup
	$(VENV)/bin/sds paper --out out/paper

clean:
	rm -rf $(VENV) target out python/sds/*.so

# Further targets (bench, fuzz, ...) live in mk/, one file each.
-include mk/*.mk
