# Two commands matter: `make reproduce` regenerates results/, `make test` checks everything.
# Both create the virtual environment in .venv from requirements.txt if it is missing.

PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.DEFAULT_GOAL := help

.PHONY: help venv test reproduce bench clean

help:  ## List the targets
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | awk -F':.*## ' '{printf "  make %-10s %s\n", $$1, $$2}'

$(STAMP): requirements.txt pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements.txt
	$(PY) -m pip install --quiet --no-deps -e .
	touch $@

venv: $(STAMP)  ## Create .venv and install requirements.txt and the package

test: $(STAMP)  ## Run the unit and property tests (and nbval over the notebooks)
	$(PY) -m pytest

reproduce: $(STAMP)  ## Regenerate every figure and table in results/
	@echo "no notebooks yet: nothing to reproduce"

bench: $(STAMP)  ## Time the PRM (n = 100 ... 100 000, 20 repetitions) against a minimal floor pipeline
	$(PY) -m scara.bench

clean:  ## Remove the virtual environment and caches
	rm -rf $(VENV) .pytest_cache .hypothesis
