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

NOTEBOOKS := $(sort $(wildcard notebooks/[0-9][0-9]_*.py))
NBVAL     := --nbval --nbval-sanitize-with notebooks/sanitize.cfg --nbval-current-env

test: $(STAMP)  ## Run the unit and property tests, and strict nbval over the notebooks
	SCARA_RESULTS_DIR=$$(mktemp -d) $(PY) -m pytest tests $(if $(NOTEBOOKS),$(NBVAL) $(NOTEBOOKS:.py=.ipynb))

reproduce: $(STAMP)  ## Run every notebook in order, regenerating results/ and the executed notebooks
	@i=0; n=$(words $(NOTEBOOKS)); for nb in $(NOTEBOOKS); do \
	  i=$$((i+1)); echo "[$$i/$$n] $$nb"; \
	  $(VENV)/bin/jupytext --quiet --to ipynb --update $$nb || exit 1; \
	  $(VENV)/bin/jupyter nbconvert --to notebook --execute --inplace \
	    --ExecutePreprocessor.timeout=600 --ExecutePreprocessor.record_timing=False \
	    --NotebookExporter.preprocessors='["nbconvert.preprocessors.CoalesceStreamsPreprocessor"]' \
	    $${nb%.py}.ipynb || exit 1; \
	done
	$(PY) -m scara.replication.results_index
	@echo "results/ regenerated: see results/README.md"

bench: $(STAMP)  ## Time the PRM (n = 100 ... 100 000, 20 repetitions) against a minimal floor pipeline
	$(PY) -m scara.bench

clean:  ## Remove the virtual environment and caches
	rm -rf $(VENV) .pytest_cache .hypothesis
