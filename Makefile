# Set-up and checks for a fresh clone: `make run` (demo) and `make test` (suite, lint, types).
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: run test install lint typecheck bench clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[dev]'
	touch $(STAMP)

install: $(STAMP)

run: $(STAMP)
	@echo "== polling: the robot is teleported after step 2 and still gets out =="
	$(BIN)/taskhier fourroom --start 0 5 --teleport 2 7 3 --every 2
	@echo "== hierarchical: the same teleport leaves the running children locked in =="
	$(BIN)/taskhier fourroom --start 0 5 --teleport 2 7 3 --mode hierarchical --max-steps 40 --every 20
	@echo "== a short simulated SPL 2010 match, simple team against simple team =="
	$(BIN)/taskhier soccer --half-seconds 30 --seed 1 --picture match.png

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks
	$(BIN)/ruff format --check src tests benchmarks

typecheck: $(STAMP)
	$(BIN)/mypy src

test: $(STAMP) lint typecheck
	$(BIN)/pytest

bench: $(STAMP)
	$(BIN)/python benchmarks/tick_overhead.py

clean:
	rm -rf $(VENV) build src/*.egg-info .pytest_cache .mypy_cache .ruff_cache
