# Two commands do all the set-up on a fresh machine: `make demo` and `make test`.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
SCENE ?= scenarios/classic_quarter.toml

.PHONY: demo test lint bench figures clean

$(BIN)/activate:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(VENV)/.installed: $(BIN)/activate pyproject.toml
	$(BIN)/python -m pip install --quiet -e .
	touch $@

$(VENV)/.installed-test: $(VENV)/.installed pyproject.toml
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $@

demo: $(VENV)/.installed
	$(BIN)/ctrt-sim run $(SCENE) --out outputs/demo

lint: $(VENV)/.installed-test
	$(BIN)/ruff check ctrt_sim tests
	$(BIN)/ruff format --check ctrt_sim tests

test: $(VENV)/.installed-test lint
	$(BIN)/python -m pytest -q

bench: $(VENV)/.installed
	$(BIN)/ctrt-sim bench --out outputs/bench

figures: $(VENV)/.installed
	$(BIN)/ctrt-sim figures --out outputs/figures

clean:
	rm -rf $(VENV) outputs/demo outputs/figures outputs/bench
