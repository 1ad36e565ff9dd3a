# The README's two commands: `make demo` and `make test`. Each sets up .venv when needed.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
OUT    ?= out

.PHONY: demo test lint typecheck native pytest bench firmware mutate mutate-known clean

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
	rm -rf $(VENV) $(OUT) build firmware/build bench/build hil/build
