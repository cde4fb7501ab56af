# `make golden`: regenerate every golden file from the reference oracle, tests/golden/oracle.py
# (mpmath only; nothing here calls sds):
#   tests/golden/mappings_*.txt                   tests/golden/gen_golden.py   (60 digits)
#   tests/golden/tissot_*.txt                     tests/golden/gen_tissot.py   (50 digits, mpmath.diff)
#   crates/sds/src/testdata/elliptic_golden.txt   tests/golden/gen_elliptic.py (100 digits)
# The three are independent (`make -j3 golden` runs them side by side); gen_golden.py uses every
# core itself (GOLDEN_JOBS=N to choose). GOLDEN_PY=python3 runs them with another Python that has
# mpmath. Afterwards `git diff --stat` shows what changed: today's files regenerate byte for byte.

GOLDEN_PY ?= $(PY)
GOLDEN_DEPS := $(if $(filter $(PY),$(GOLDEN_PY)),$(DEPS_STAMP))
ELLIPTIC_GOLDEN := crates/sds/src/testdata/elliptic_golden.txt

.PHONY: golden golden-mappings golden-tissot golden-elliptic
golden: golden-mappings golden-tissot golden-elliptic
	@git diff --stat -- tests/golden $(ELLIPTIC_GOLDEN)

golden-mappings: $(GOLDEN_DEPS)
	$(GOLDEN_PY) tests/golden/gen_golden.py

golden-tissot: $(GOLDEN_DEPS)
	$(GOLDEN_PY) tests/golden/gen_tissot.py

golden-elliptic: $(GOLDEN_DEPS)
	$(GOLDEN_PY) tests/golden/gen_elliptic.py > $(ELLIPTIC_GOLDEN).tmp
	mv $(ELLIPTIC_GOLDEN).tmp $(ELLIPTIC_GOLDEN)
