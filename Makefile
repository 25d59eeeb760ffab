# CAGD Workbench. The README's two commands: `make demo` and `make test`.
PY ?= /usr/bin/python3
DEMO_OUT ?= demo

.PHONY: setup demo test test-core test-freecad1 lint fuzz screenshots verify bench install uninstall

# ruff, pinned; `make lint` installs it once into $(TOOLS) (see .ci/install-deps).
RUFF_VERSION = 0.17.7
TOOLS ?= $(HOME)/.cache/cagd-wb/tools
RUFF = $(TOOLS)/ruff-$(RUFF_VERSION)/bin/ruff

setup:
	bash .ci/install-deps

demo: setup
	$(PY) -m cagd_wb demo --out $(DEMO_OUT)

test: setup lint
	$(PY) -m pytest tests
	$(MAKE) test-freecad1

# ruff (pycodestyle, pyflakes, import order; ruff.toml) on the whole checkout.
lint:
	RUFF_VERSION=$(RUFF_VERSION) TOOLS=$(TOOLS) bash .ci/install-deps lint
	$(RUFF) check .

# The unit, OCC and GUI suites on this machine's FreeCAD only.
test-core: setup
	$(PY) -m pytest tests

# The unit, OCC and GUI suites again on FreeCAD 1.0 (Debian 13 root, built once and cached), plus document
# restore checks 0.20 <-> 1.0.
test-freecad1:
	bash tests/freecad1/run.sh

# The GUI tests again, writing their screenshots into docs/images (a plain test run writes them to a
# temporary folder and leaves the checkout clean).
screenshots: setup
	CAGD_SCREENSHOTS=$(CURDIR)/docs/images $(PY) -m pytest tests/gui -q -p no:cacheprovider

# Random exploration: the property tests with fresh seeds and FUZZ_EXAMPLES examples each (GUI tests left out).
# Hypothesis prints each failing example with a @reproduce_failure blob; each one becomes a fixed regression test.
FUZZ_EXAMPLES ?= 2000
fuzz: setup
	CAGD_HYPOTHESIS_PROFILE=fuzz CAGD_FUZZ_EXAMPLES=$(FUZZ_EXAMPLES) $(PY) -m pytest tests/unit tests/occ -q \
		-p no:cacheprovider --hypothesis-show-statistics

verify: setup
	$(PY) -m cagd_wb verify

bench: setup
	bash .ci/install-deps bench
	$(PY) -m cagd_wb bench --json docs/benchmarks.json --md docs/benchmarks.md --plot docs/images/benchmarks.png

# Link this checkout into FreeCAD's user Mod folder (FreeCAD itself says where that is).
install:
	@mod="$$($(PY) -c 'from cagd_wb.occ.freecad import import_freecad; FreeCAD, _ = import_freecad(); print(FreeCAD.getUserAppDataDir())')Mod"; \
	mkdir -p "$$mod"; ln -sfn "$(CURDIR)" "$$mod/CAGD"; echo "linked $$mod/CAGD -> $(CURDIR)"

uninstall:
	@mod="$$($(PY) -c 'from cagd_wb.occ.freecad import import_freecad; FreeCAD, _ = import_freecad(); print(FreeCAD.getUserAppDataDir())')Mod"; \
	rm -f "$$mod/CAGD" && echo "removed $$mod/CAGD"
