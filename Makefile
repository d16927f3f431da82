# The suite's entry points. Each target creates .venv and installs the project
# into it when that is missing, so any of them works first on a fresh machine.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: test validate lint clean

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e ".[test]"
	touch $(STAMP)

test: $(STAMP)
	$(PY) -m ruff check sph validation cases tests
	$(PY) -m pytest -q

validate: $(STAMP)
	$(PY) -m validation validate $(if $(QUICK),--quick,)

lint: $(STAMP)
	$(PY) -m ruff check sph validation cases tests

clean:
	rm -rf runs reports/*.html reports/*.json
