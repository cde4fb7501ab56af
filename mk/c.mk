# The C library (crates/sds-c, docs/c.md).
# `make install-c PREFIX=/usr/local` (DESTDIR= for staging): the header include/sds.h, the shared
# library lib/libsds.so.VERSION (soname libsds.so.MAJOR, and the libsds.so link), the static
# lib/libsds.a, lib/pkgconfig/sds.pc (`pkg-config --cflags --libs sds`, `--static` for the .a)
# and lib/cmake/sds/ (`find_package(sds)`: targets sds::sds and sds::sds_static).
# `make test-c`: tests/test_c.py (C and C++ programs built against an install in target/).
# `make bench-c`: the C API against the Rust calls it wraps, side by side: docs/BENCHMARKS-c.md.

PREFIX ?= /usr/local
C_VERSION := $(shell sed -n 's/^version = "\(.*\)"/\1/p' Cargo.toml | head -n1)
C_MAJOR := $(word 1,$(subst ., ,$(C_VERSION)))
C_MINOR := $(word 2,$(subst ., ,$(C_VERSION)))
# What a program linked with libsds.a needs besides (rustc --print native-static-libs).
C_STATIC_LIBS := -lgcc_s -lutil -lrt -lpthread -lm -ldl -lc
C_LIBDIR := $(DESTDIR)$(PREFIX)/lib
C_SUBST := sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@VERSION@|$(C_VERSION)|g' -e 's|@MAJOR@|$(C_MAJOR)|g' \
  -e 's|@MINOR@|$(C_MINOR)|g' -e 's|@STATIC_LIBS@|$(C_STATIC_LIBS)|g' \
  -e 's|@STATIC_LIBS_CMAKE@|$(subst $(eval) ,;,$(patsubst -l%,%,$(C_STATIC_LIBS)))|g'

.PHONY: build-c install-c test-c bench-c

build-c:
	@command -v cargo >/dev/null || { echo "make build-c: cargo (Rust) is needed: https://rustup.rs"; exit 2; }
	cargo build --release --quiet -p sphere-disc-square-c

install-c: build-c
	install -d $(DESTDIR)$(PREFIX)/include $(C_LIBDIR)/pkgconfig $(C_LIBDIR)/cmake/sds
	install -m 644 crates/sds-c/include/sds.h $(DESTDIR)$(PREFIX)/include/sds.h
	install -m 755 target/release/libsds_c.so $(C_LIBDIR)/libsds.so.$(C_VERSION)
	ln -sfn libsds.so.$(C_VERSION) $(C_LIBDIR)/libsds.so.$(C_MAJOR)
	ln -sfn libsds.so.$(C_MAJOR) $(C_LIBDIR)/libsds.so
	install -m 644 target/release/libsds_c.a $(C_LIBDIR)/libsds.a
	$(C_SUBST) crates/sds-c/pkg/sds.pc.in > $(C_LIBDIR)/pkgconfig/sds.pc
	$(C_SUBST) crates/sds-c/pkg/sdsConfig.cmake.in > $(C_LIBDIR)/cmake/sds/sdsConfig.cmake
	$(C_SUBST) crates/sds-c/pkg/sdsConfigVersion.cmake.in > $(C_LIBDIR)/cmake/sds/sdsConfigVersion.cmake
	@echo "installed sds $(C_VERSION) (C library) under $(DESTDIR)$(PREFIX)"

test-c: setup
	$(PY) -m pytest -q tests/test_c.py

bench-c: setup
	$(PY) bench/c/bench_c.py --out docs/BENCHMARKS-c.md

# `make bench` runs the C benchmark too (its table is docs/BENCHMARKS-c.md).
bench: bench-c
