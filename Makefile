# The README's two commands: `make demo` and `make test`. Each sets up .venv when needed.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
OUT    ?= out

.PHONY: demo test lint typecheck pytest bench firmware clean

$(STAMP): pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test]"
	@touch $(STAMP)

demo: $(STAMP)
	$(MAKE) -C firmware shared
	$(BIN)/diffdrive reproduce --out $(OUT)

test: lint typecheck pytest firmware

lint: $(STAMP)
	$(BIN)/ruff check src tests bench tools
	$(BIN)/ruff format --check src tests bench tools

typecheck: $(STAMP)
	$(BIN)/mypy

# pytest needs the firmware's host library (software in the loop) and Chromium (report test)
pytest: $(STAMP)
	$(MAKE) -C firmware shared
	sh tools/install-browser.sh
	$(BIN)/python -m pytest

# the C controllers: host tests (plain and sanitised), AVR builds and their size budget
firmware: $(STAMP)
	sh firmware/install-deps.sh
	$(MAKE) -C firmware check PYTHON=$(abspath $(BIN)/python)

bench: $(STAMP)
	$(BIN)/python bench/run.py

clean:
	rm -rf $(VENV) $(OUT) build firmware/build bench/build
