# The README's two commands: `make demo` and `make test`. Each sets up .venv when needed.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
OUT    ?= out

.PHONY: demo test lint typecheck native ffi pytest bench firmware clean

# installing the package compiles the firmware's C core into diffdrive.embedded._ddc (setup.py)
$(STAMP): pyproject.toml setup.py
	sh tools/install-build-deps.sh $(PYTHON)
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test]"
	@touch $(STAMP)

demo: ffi
	$(BIN)/diffdrive reproduce --out $(OUT)

test: lint typecheck pytest firmware

lint: $(STAMP)
	$(BIN)/ruff check src tests bench tools
	$(BIN)/ruff format --check src tests bench tools

typecheck: $(STAMP)
	$(BIN)/mypy

# the firmware extension again, if firmware/src changed since the install compiled it
ffi: $(STAMP)
	$(BIN)/python src/diffdrive/embedded/_build_ffi.py --if-stale

# what the tests need besides Python: the system packages (installed with apt-get as root,
# otherwise each script says what to install and fails), the firmware extension (software in
# the loop), the firmware's AVR programs and the simavr harness (hardware in the loop)
native: ffi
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

bench: $(STAMP)
	$(BIN)/python bench/run.py

clean:
	rm -rf $(VENV) $(OUT) build firmware/build bench/build hil/build src/diffdrive/embedded/_ddc.*
