# The two commands of the README: `make serve` (WORKERS=4 for several server processes) and `make test`
# (ruff's lint, configured in pyproject.toml, then pytest). Both create .venv/ when missing.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
HOST   ?= 127.0.0.1
PORT   ?= 8000
# server processes (each with its own heavy-work pool; see app/multiworker.py and app/settings.py)
WORKERS ?= 1

.PHONY: serve test bench install clean

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

install: $(STAMP)

serve: $(STAMP)
	SCREWZMP_HOST=$(HOST) SCREWZMP_PORT=$(PORT) SCREWZMP_WORKERS=$(WORKERS) $(PY) -m app

test: $(STAMP)
	$(PY) -m ruff check .
	$(PY) -m pytest $(PYTEST_ARGS)

bench: $(STAMP)
	$(PY) -m bench

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis test-artifacts
