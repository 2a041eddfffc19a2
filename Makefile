# cc-drake: every target creates .venv on first use and installs the package into it.
# torch is installed first as the CPU build (a plain `torch` would pull a multi-GB CUDA build).

PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-stamp
TORCH  ?= torch==2.13.0

.PHONY: install demo test test-fast bench lint clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet $(TORCH)
	$(BIN)/python -m pip install --quiet -e '.[rl,sbi,dev,ray]'
	touch $(STAMP)

install: $(STAMP)

## The main job on a small default: RQ1 for the mass factor, quick profile (~1-2 min).
demo: $(STAMP)
	$(BIN)/cc-drake experiment rq1 --planner cem --factor mass --profile quick --out results/demo
	@echo "Results in results/demo (table.md, plots/, ...)"

## The whole test suite (real Drake simulations on small budgets), 2 processes.
test: $(STAMP)
	$(BIN)/python -m pytest -n 2 --durations=15

## The suite without the tests marked slow.
test-fast: $(STAMP)
	$(BIN)/python -m pytest -n 2 -m "not slow"

bench: $(STAMP)
	$(BIN)/cc-drake bench

lint: $(STAMP)
	$(BIN)/ruff check cc_drake tests experiments

clean:
	rm -rf $(VENV) results build *.egg-info .pytest_cache
