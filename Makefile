# Two commands do all the set-up on a fresh machine (Python 3.11+):
#   make demo   - builds .venv and writes the lab-crane advisory
#   make test   - builds .venv and runs the checks and the test suite
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin

.PHONY: demo test lint bench clean

$(BIN)/crane-advisor: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test,mujoco,dask]'
	touch $@

demo: $(BIN)/crane-advisor
	$(BIN)/crane-advisor report crane_specs/lab-crane.yaml -o advisory-lab-crane.pdf
	@echo "crane-advisor is installed in $(VENV): run it as $(BIN)/crane-advisor, or 'source $(BIN)/activate' first"

lint: $(BIN)/crane-advisor
	$(BIN)/ruff check .
	$(BIN)/mypy

test: lint
	@{ command -v pdftoppm && command -v xvfb-run; } >/dev/null 2>&1 || { [ "$$(id -u)" = 0 ] \
		&& command -v apt-get >/dev/null 2>&1 \
		&& (apt-get update -qq && apt-get install -y -qq poppler-utils xvfb) >/dev/null 2>&1; } \
		|| echo "note: poppler-utils or xvfb not installed: the PDF page-rendering or GUI test will be skipped"
	$(BIN)/python -m pytest -q

bench: $(BIN)/crane-advisor
	$(BIN)/python benchmarks/run_all.py

clean:
	rm -rf $(VENV) .pytest_cache .mypy_cache .ruff_cache
