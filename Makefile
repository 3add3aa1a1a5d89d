# Two commands do all the set-up on a fresh machine: `make demo` and `make test`.
# `make showcase` regenerates the README's pictures (outputs/showcase/).
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
SCENE ?= scenarios/classic_quarter.toml

.PHONY: demo test lint docs bench figures showcase showcase-figures showcase-map showcase-gif \
	showcase-design \
	showcase-bench clean bytecode

$(BIN)/activate:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(VENV)/.installed: $(BIN)/activate pyproject.toml
	$(BIN)/python -m pip install --quiet -e .
	touch $@

$(VENV)/.installed-test: $(VENV)/.installed pyproject.toml
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $@

$(VENV)/.installed-docs: $(VENV)/.installed pyproject.toml
	$(BIN)/python -m pip install --quiet -e '.[docs]'
	touch $@

# The package's bytecode, compiled ahead (only what changed): an editable install has none,
# and where Python is told not to write it (PYTHONDONTWRITEBYTECODE, as on some CI
# machines) every process, and every worker of a pool, would compile the package again
# (measured: 0.1-0.2 s a process; `ctrt-sim figures` 8 % faster).
bytecode: $(VENV)/.installed
	$(BIN)/python -m compileall -q ctrt_sim

demo: $(VENV)/.installed bytecode
	$(BIN)/ctrt-sim run $(SCENE) --out outputs/demo

lint: $(VENV)/.installed-test
	$(BIN)/ruff check ctrt_sim tests
	$(BIN)/ruff format --check ctrt_sim tests

# on every core (pytest-xdist), a test module to a worker: its fixtures are made once
test: $(VENV)/.installed-test lint bytecode
	$(BIN)/python -m pytest -q -n auto --dist loadscope

# The documentation site into docs/_build/html: offline, warnings as errors, nitpicky
# references; the gallery runs every shipped scene, sweep and design (a few minutes).
docs: $(VENV)/.installed-docs
	rm -rf docs/_build docs/generated docs/auto_examples
	$(BIN)/python -m sphinx -b html -W --keep-going -n -q docs docs/_build/html
	@echo "docs: open docs/_build/html/index.html"

bench: $(VENV)/.installed bytecode
	$(BIN)/ctrt-sim bench --out outputs/bench

figures: $(VENV)/.installed bytecode
	$(BIN)/ctrt-sim figures --out outputs/figures

# The README's pictures in outputs/showcase/, regenerated from the current code. Each part
# writes into its own folder under outputs/.showcase-tmp/ and copies only the named files.
SHOWCASE := outputs/showcase
SHOWTMP := outputs/.showcase-tmp

showcase: showcase-figures showcase-map showcase-gif showcase-design showcase-bench
	rm -rf $(SHOWTMP)

showcase-figures: $(VENV)/.installed bytecode
	rm -rf $(SHOWTMP)/figures
	$(BIN)/ctrt-sim figures --out $(SHOWTMP)/figures
	mkdir -p $(SHOWCASE)
	cp $(SHOWTMP)/figures/fig17_Rh_vs_rc_stability.png $(SHOWCASE)/fig17_Rh_vs_rc_stability.png
	cp $(SHOWTMP)/figures/extra_timeline_classic_quarter.png \
		$(SHOWCASE)/extra_timeline_classic_quarter.png

showcase-map: $(VENV)/.installed bytecode
	rm -rf $(SHOWTMP)/map
	$(BIN)/ctrt-sim sweep scenarios/will_it_work_sweep.toml --out $(SHOWTMP)/map
	mkdir -p $(SHOWCASE)
	cp $(SHOWTMP)/map/map.png $(SHOWCASE)/will_it_work_map.png

showcase-design: $(VENV)/.installed bytecode
	rm -rf $(SHOWTMP)/design
	$(BIN)/ctrt-sim design scenarios/design_2euro_balloon.toml --out $(SHOWTMP)/design
	mkdir -p $(SHOWCASE)
	cp $(SHOWTMP)/design/design.png $(SHOWCASE)/design_2euro_balloon.png

showcase-gif: $(VENV)/.installed bytecode
	rm -rf $(SHOWTMP)/run
	$(BIN)/ctrt-sim run scenarios/classic_quarter.toml --out $(SHOWTMP)/run
	mkdir -p $(SHOWCASE)
	cp $(SHOWTMP)/run/release.gif $(SHOWCASE)/classic_release.gif

# The full bench (about 10 min, the machine otherwise idle): the docs' Speed numbers come from
# the same run, in outputs/bench/goals.md and the CSV tables.
showcase-bench: $(VENV)/.installed bytecode
	$(BIN)/ctrt-sim bench --out outputs/bench
	mkdir -p $(SHOWCASE)
	cp outputs/bench/equilibrium.png $(SHOWCASE)/bench_equilibrium.png
	cp outputs/bench/stepping.png $(SHOWCASE)/bench_stepping.png

clean:
	rm -rf $(VENV) outputs/demo outputs/figures outputs/bench $(SHOWTMP) docs/_build \
		docs/_generated docs/gallery docs/auto_examples docs/generated
