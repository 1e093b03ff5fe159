# Two commands for a fresh machine with Python 3.11: `make reproduce` and `make test`.
PYTHON ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
JOBS ?= 2

.PHONY: reproduce test smoke lint bench docs compare clean-results

$(STAMP): pyproject.toml requirements.lock
	@command -v $(PYTHON) >/dev/null 2>&1 || { echo "error: $(PYTHON) not found; set PYTHON=/path/to/python3.11" >&2; exit 2; }
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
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
