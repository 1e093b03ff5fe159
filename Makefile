# Two commands for a fresh machine with Python 3.11, 3.12 or 3.13: `make reproduce` and `make test`.
# PYTHON: the newest of python3.13, python3.12 and python3.11 that runs (a pyenv shim of a version that is not
# active does not), else python3 if it is 3.11 to 3.13; `make PYTHON=/path/to/python3.x` overrides.
# An existing .venv is kept whatever supported version it has (3.11 to 3.13): remove it to rebuild with another.
SUPPORTED := import sys; sys.exit(not (3, 11) <= sys.version_info[:2] <= (3, 13))
ifeq ($(origin PYTHON),undefined)
PYTHON := $(firstword $(foreach p,python3.13 python3.12 python3.11 python3,$(shell $(p) -c '$(SUPPORTED)' >/dev/null 2>&1 && echo $(p))))
endif
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
JOBS ?= 2

.PHONY: reproduce test smoke lint bench docs compare clean-results

$(STAMP): pyproject.toml requirements.lock
	@if test -x $(BIN)/python; then \
	  $(BIN)/python -c '$(SUPPORTED)' || { echo "error: $(VENV) is $$($(BIN)/python -V 2>&1), not 3.11 to 3.13; remove $(VENV)" >&2; exit 2; }; \
	else \
	  test -n "$(PYTHON)" || { echo "error: no Python 3.11 to 3.13 found (python3.13, python3.12, python3.11, python3); set PYTHON=/path/to/python3.x" >&2; exit 2; }; \
	  $(PYTHON) -c '$(SUPPORTED)' 2>/dev/null || { echo "error: PYTHON=$(PYTHON) is not a Python 3.11 to 3.13 that runs" >&2; exit 2; }; \
	  echo "$(PYTHON) -m venv $(VENV)"; $(PYTHON) -m venv $(VENV); \
	fi
	$(BIN)/python -m pip install --quiet "$$(grep "^pip==" requirements.lock)"
	$(BIN)/python -m pip install --quiet -r requirements.lock
	$(BIN)/python -m pip install --quiet --no-deps -e .
	touch $(STAMP)

reproduce: $(STAMP)
	$(BIN)/snakemake -j$(JOBS)

test: $(STAMP)
	$(BIN)/python -m pytest -q --durations=15

smoke: $(STAMP)
	$(BIN)/snakemake -j$(JOBS) --configfile config/smoke.yaml

lint: $(STAMP)
	$(BIN)/snakemake --lint

bench: $(STAMP)
	for b in $(filter-out benchmarks/bench_reproduction.py,$(wildcard benchmarks/bench_*.py)); do echo "== $$b"; $(BIN)/python $$b $(ARGS) || exit 1; done

.PHONY: bench-reproduction
bench-reproduction: $(STAMP)
	$(BIN)/python benchmarks/bench_reproduction.py $(ARGS)

docs: $(STAMP)
	$(BIN)/snakemake -j$(JOBS) docs
	$(BIN)/python workflow/scripts/splice_readme.py

compare: $(STAMP)
	@test -n "$(A)" -a -n "$(B)" || { echo "usage: make compare A=results-tree B=results-tree" >&2; exit 2; }
	$(BIN)/python -m elastocap.compare $(A) $(B)

clean-results:
	find results -mindepth 1 ! -name README.md -exec rm -rf {} +
