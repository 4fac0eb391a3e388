# Two commands do all the set-up on a fresh machine (Python 3.11+):
#   make demo   - builds .venv and writes the lab-crane advisory
#   make test   - builds .venv and runs the checks and the test suite
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin

.PHONY: demo test lint bench docs lock clean

# The environment is built from the committed lock (the runtime and the test, mujoco, dask and docs
# extras), every package pinned with its hashes, so that it is the same on any day; the check fails
# when pyproject.toml and the lock disagree.
$(BIN)/crane-advisor: pyproject.toml requirements.lock
	$(PYTHON) tests/lockfile.py check
	rm -rf $(VENV)
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --require-hashes --no-deps -r requirements.lock
	$(BIN)/python -m pip install --quiet --no-deps --no-build-isolation -e .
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
	@# the package's bytecode once (where PYTHONDONTWRITEBYTECODE is set, every command the tests run
	@# would compile it again: 0.07-0.3 s each); the slowest tests listed at the end
	$(BIN)/python -m compileall -q crane_advisor
	$(BIN)/python -m pytest -q --durations=25

bench: $(BIN)/crane-advisor
	$(BIN)/python benchmarks/run_all.py

# The documentation site (docs/, Sphinx + MyST + numpydoc) into docs/_build/html, warnings as errors;
# the API pages are generated afresh into docs/api from the package's docstrings.
docs: $(BIN)/crane-advisor
	rm -rf docs/api docs/_build
	$(BIN)/sphinx-build -W --keep-going -j auto -b html docs docs/_build/html
	@echo "open docs/_build/html/index.html"

# Refresh the lock after changing the dependencies in pyproject.toml (UPGRADE=1: newest releases).
UV_VERSION := 0.13.15
lock:
	$(PYTHON) -m venv .lock-venv
	.lock-venv/bin/python -m pip install --quiet uv==$(UV_VERSION)
	$(PYTHON) tests/lockfile.py refresh .lock-venv/bin/uv $(if $(UPGRADE),--upgrade)
	rm -rf .lock-venv

clean:
	rm -rf $(VENV) .pytest_cache .mypy_cache .ruff_cache docs/_build docs/api
