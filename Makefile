# The README's two commands: `make demo` and `make test`. Each sets up .venv when needed.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
OUT    ?= out

FUZZ_SECONDS ?= 600

.PHONY: demo test lint typecheck native pytest bench firmware fuzz clean

$(STAMP): pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test]"
	@touch $(STAMP)

demo: $(STAMP)
	$(BIN)/diffdrive reproduce --out $(OUT)

test: lint typecheck pytest firmware

lint: $(STAMP)
	$(BIN)/ruff check src tests bench tools
	$(BIN)/ruff format --check src tests bench tools

typecheck: $(STAMP)
	$(BIN)/mypy

# what the tests need besides Python: the system packages (installed with apt-get as root,
# otherwise each script says what to install and fails), the firmware's host library
# (software in the loop), its AVR programs and the simavr harness (hardware in the loop)
native: $(STAMP)
	sh firmware/install-deps.sh
	sh hil/install-deps.sh
	sh tools/install-report-deps.sh
	$(MAKE) -C firmware shared avr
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

clean:
	rm -rf $(VENV) $(OUT) build firmware/build bench/build hil/build
