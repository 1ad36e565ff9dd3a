# The README's two commands: `make demo` and `make test`. Each sets up .venv when needed.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
# the plain package: all `make demo` needs (STAMP adds the test toolchain on top)
DEMO_STAMP := $(VENV)/.demo-installed
OUT    ?= out

FUZZ_SECONDS ?= 600

.PHONY: demo test lint typecheck native ffi pytest bench firmware docs fuzz mutate mutate-known clean

# installing the package compiles the firmware's C core into diffdrive.embedded._ddc (setup.py),
# then `diffdrive compile` compiles the simulator's kernels for the packaged scenarios and the
# report into the numba cache (under a minute on two cores), so the first run starts in a second
$(DEMO_STAMP): pyproject.toml setup.py
	sh tools/install-build-deps.sh $(PYTHON)
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e .
	$(BIN)/diffdrive compile --quiet
	@touch $(DEMO_STAMP)

# the test toolchain (pytest, ruff, mypy, ...) on top of the package
$(STAMP): $(DEMO_STAMP)
	$(BIN)/python -m pip install --quiet -e ".[test]"
	@touch $(STAMP)

demo: ffi
	$(BIN)/diffdrive reproduce --out $(OUT)

# the documentation site (Sphinx, furo, numpydoc, myst-nb) into docs/_build/html; warnings are
# errors and every tutorial is executed. The firmware tutorial needs the C core (SIL); its HIL
# part runs where simavr and gcc-avr are installed (sh hil/install-deps.sh).
DOCS_STAMP := $(VENV)/.docs-installed
$(DOCS_STAMP): pyproject.toml $(STAMP)
	$(BIN)/python -m pip install --quiet -e ".[test,docs]"
	@touch $(DOCS_STAMP)

docs: $(DOCS_STAMP) ffi
	@if command -v simavr >/dev/null 2>&1 && command -v avr-gcc >/dev/null 2>&1; then \
		$(MAKE) -C firmware avr && $(MAKE) -C hil all; \
	else echo "docs: no simavr/gcc-avr here: the HIL part of the firmware tutorial says so"; fi
	$(BIN)/sphinx-build -W --keep-going -q -b html docs docs/_build/html
	$(BIN)/python tools/check_site_links.py docs/_build/html

test: lint typecheck pytest firmware docs-check

# the site checked as code, part of `make test`: a fresh build (-E: every tutorial executed,
# none taken from a cache) with warnings as errors and tracebacks shown, into build/docs-check
# (not the site `make docs` keeps), then every internal link and anchor of the built pages.
# Serial on purpose (a parallel build gains nothing on two cores). The doctests of the
# docstrings' examples run in `pytest` (--doctest-modules over src/diffdrive).
DOCS_CHECK := build/docs-check
.PHONY: docs-check
docs-check: $(DOCS_STAMP) native
	rm -rf $(DOCS_CHECK)
	$(BIN)/sphinx-build -E -W --keep-going -T -q -b html -d $(DOCS_CHECK)/doctrees \
		docs $(DOCS_CHECK)/html
	$(BIN)/python tools/check_site_links.py $(DOCS_CHECK)/html

lint: $(STAMP)
	$(BIN)/ruff check src tests bench tools
	$(BIN)/ruff format --check src tests bench tools

typecheck: $(STAMP)
	$(BIN)/mypy

# the firmware extension again, if firmware/src changed since the install compiled it
ffi: $(DEMO_STAMP)
	$(BIN)/python src/diffdrive/embedded/_build_ffi.py --if-stale

# what the tests need besides Python: the system packages (installed with apt-get as root,
# otherwise each script says what to install and fails), the firmware extension (software in
# the loop), the firmware's AVR programs and the simavr harness (hardware in the loop)
native: $(STAMP) ffi
	sh firmware/install-deps.sh
	sh hil/install-deps.sh
	sh tools/install-report-deps.sh
	$(MAKE) -C firmware avr
	$(MAKE) -C hil all selftest

pytest: native
	$(BIN)/python -m pytest

# the C controllers: host tests (plain and sanitised), AVR builds and their size budget
firmware: $(STAMP)
	sh firmware/install-deps.sh
	$(MAKE) -C firmware check PYTHON=$(abspath $(BIN)/python)

# coverage-guided fuzzing of the scenario loader (atheris/libFuzzer; not part of `make test`):
# seeds in tests/fuzz/corpus, the working corpus and any finding under build/fuzz/
fuzz: $(STAMP)
	$(BIN)/python -m pip install --quiet -e ".[fuzz]"
	mkdir -p build/fuzz/corpus
	cd build/fuzz && $(abspath $(BIN)/python) $(abspath tests/fuzz/fuzz_loader.py) corpus \
		$(abspath tests/fuzz/corpus) -dict=$(abspath tests/fuzz/yaml.dict) \
		-max_total_time=$(FUZZ_SECONDS) -rss_limit_mb=2048 -timeout=10 -artifact_prefix=./

bench: $(STAMP)
	$(BIN)/python bench/run.py

# mutation testing (not part of `make test`; slow): the hand-found mutants, then cosmic-ray
# over MUTATE_GROUPS (kinematics odometry motors sim controllers behaviours sensors binding;
# default all), MUTATE_SAMPLE mutants per group if set; report in build/mutate/report.md
MUTATE_GROUPS ?=
MUTATE_SAMPLE ?=
mutate: mutate-known
	$(BIN)/python tools/mutate.py run $(MUTATE_GROUPS) $(if $(MUTATE_SAMPLE),--sample $(MUTATE_SAMPLE))

mutate-known: $(STAMP)
	@$(BIN)/python -c "import cosmic_ray" 2>/dev/null || $(BIN)/python -m pip install --quiet -e ".[test,mutate]"
	sh firmware/install-deps.sh
	$(BIN)/python tools/mutate.py known

clean:
	rm -rf $(VENV) $(OUT) build firmware/build bench/build hil/build docs/_build docs/_generated \
		src/diffdrive/embedded/_ddc.*
