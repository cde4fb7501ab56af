# `make wheel`: the release wheel and sdist into dist/, as published: an abi3 wheel (CPython 3.10+)
# tagged manylinux2014 (glibc 2.17: RHEL 7+, Ubuntu 14.04+, Debian 8+), linked through zig
# (requirements-wheel.txt) so that it needs no newer glibc symbol than that, and stripped
# (pyproject.toml: strip = true). maturin passes the target triple to cargo, so the wheel's
# objects go to target/x86_64-unknown-linux-gnu/ and do not replace what `make setup` built in
# target/release/ (host build scripts and proc macros can be reused from there).
# `make test-wheel`: tools/test_wheel.py on dist/: tags, contents and metadata, then a fresh venv
# with only the wheel running the README's tour and `sds paper` outside the tree, and the same
# with Python 3.10 and numpy 1.24 (skipped with a message where no Python 3.10 is found).
# .ci/run runs it after `make test`.

WHEEL_STAMP := $(VENV)/.wheel-deps-installed
WHEEL_TARGET := target

.PHONY: wheel test-wheel crate

$(WHEEL_STAMP): requirements-wheel.txt $(DEPS_STAMP)
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements-wheel.txt
	@touch $@

wheel: $(WHEEL_STAMP)
	rm -rf dist
	PATH=$(abspath $(VENV))/bin:$$PATH CARGO_TARGET_DIR=$(WHEEL_TARGET) \
	  $(VENV)/bin/maturin build --release --locked --zig --compatibility manylinux2014 --out dist --quiet
	$(VENV)/bin/maturin sdist --out dist
	@ls -l dist

test-wheel: wheel
	$(PY) tools/test_wheel.py dist

# `make crate`: the core crate as crates.io gets it (target/package/sphere-disc-square-*.crate),
# built once from the packaged sources to check that it stands alone (cargo package's verify).
crate:
	cargo package --locked -p sphere-disc-square
