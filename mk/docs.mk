# `make docs`: the HTML reference into out/docs/ (open out/docs/index.html): the Python API from
# the docstrings (Sphinx autodoc, docs/api.md) and the pages of docs/*.md (MyST), with the Rust
# API (cargo doc of the published crates) under out/docs/rust/, linked from the index page.
# Warnings are errors, in Sphinx (-W) and in rustdoc (-D warnings).
# `make test-docs` (run by `make test`): the same build, then every local link of the index
# page must resolve. The docstrings' examples run in pytest (tests/test_docstrings.py).

DOCS_STAMP := $(VENV)/.docs-deps-installed
DOCS_OUT := out/docs
RUST_DOC_CRATES := -p sphere-disc-square -p sphere-disc-square-image

.PHONY: docs docs-rust test-docs

$(DOCS_STAMP): docs/requirements.txt $(DEPS_STAMP)
	$(PY) -m pip install --quiet --disable-pip-version-check -r docs/requirements.txt
	@touch $@

docs-rust:
	RUSTDOCFLAGS="-D warnings" cargo doc --quiet --no-deps $(RUST_DOC_CRATES)

docs: setup $(DOCS_STAMP) docs-rust
	rm -rf $(DOCS_OUT)
	$(PY) -m sphinx -W --keep-going -q -b html docs $(DOCS_OUT)
	cp -r target/doc $(DOCS_OUT)/rust
	@echo "make docs: open $(DOCS_OUT)/index.html"

test-docs: docs
	$(PY) -c 'import pathlib, re, sys; \
	  d = pathlib.Path("$(DOCS_OUT)"); html = (d / "index.html").read_text(); \
	  links = sorted({h.split("?")[0] for h in re.findall(r"href=\"([^\"#:]+)\"", html)}); \
	  bad = [h for h in links if not (d / h).exists()]; \
	  need = ["rust/sds/index.html", "rust/sds_image/index.html", "api.html"]; \
	  miss = [n for n in need if n not in links]; \
	  print(f"test-docs: {len(links)} links of index.html resolve" if not bad and not miss else f"test-docs: broken {bad}, missing {miss}"); \
	  sys.exit(1 if bad or miss else 0)'
