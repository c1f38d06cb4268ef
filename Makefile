# Set-up and checks for a fresh clone: `make run` (demo) and `make test` (suite, lint, types).
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: run test install lint typecheck bench screenshots clean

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
	@echo "== a short SPL 2010 match (2 x 60 s): the rUNSWift hierarchy against the simple team =="
	$(BIN)/taskhier soccer --team-a runswift2010 --team-b simple --half-seconds 60 \
		--ready-seconds 10 --set-seconds 2 --seed 1 --picture match.png \
		--trace match-trees.jsonl --trace-every 50 --record match.jsonl --record-rate 10
	@echo "== the match as one HTML page: open match.html in a browser, click a robot =="
	$(BIN)/taskhier replay match.jsonl --trace match-trees.jsonl -o match.html
	@echo "== robot 2's execution tree 30 s into the match, game controller to leg motors =="
	$(BIN)/taskhier tree match-trees.jsonl --robot 2 --at 30

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks
	$(BIN)/ruff format --check src tests benchmarks

typecheck: $(STAMP)
	$(BIN)/mypy src

test: $(STAMP) lint typecheck
	$(BIN)/pytest

# The viewer's browser tests (Debian's chromium, headless) also write docs/images/*.png.
screenshots: $(STAMP)
	$(BIN)/pytest -q tests/viewer

bench: $(STAMP)
	$(BIN)/python benchmarks/tick_overhead.py

clean:
	rm -rf $(VENV) build src/*.egg-info .pytest_cache .mypy_cache .ruff_cache
