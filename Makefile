# The suite's entry points. Each target creates .venv and installs the project
# into it when that is missing, so any of them works first on a fresh machine.
# OpenFOAM (Debian's v1912), Gerris (1.3.2) and Chromium (for the report test) come
# from apt-get when they are missing and apt-get can run; without them the interFoam and
# Gerris runs use their committed summaries and the browser check is reported as not run.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
export WM_PROJECT_DIR ?= /usr/share/openfoam

.PHONY: test validate bench docs openfoam-refs gerris-refs regression-update ledger lint clean tools

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e ".[test]"
	touch $(STAMP)

tools:
	@command -v interFoam >/dev/null || ./.ci/install-tools openfoam || \
		echo "note: OpenFOAM could not be installed; interFoam runs will use the committed summary"
	@command -v gerris2D >/dev/null || ./.ci/install-tools gerris || \
		echo "note: Gerris could not be installed; Gerris runs will use the committed summary"
	@command -v chromium >/dev/null || ./.ci/install-tools chromium || \
		echo "note: Chromium could not be installed; the report's browser check will not run"

test: $(STAMP) tools
	$(PY) -m ruff check sph validation cases tests
	$(PY) -m pytest -q

# the peer SPH codes (PySPH, SPlisHSPlasH) go into their own .venv-peers, installed from
# PyPI by the first validate that runs them; SPH_SUITE_PEERS=none leaves them out
# CASES="a b" validates those cases only (their report in reports/a+b/)
validate: $(STAMP) tools
	$(PY) -m validation validate $(if $(QUICK),--quick,) $(if $(FULL),--full,) \
		$(if $(CASES),--case $(CASES),)

# PySPH goes into its own .venv-peers (created by the benchmark), never into .venv.
bench: $(STAMP)
	$(PY) -m validation bench $(if $(QUICK),--quick,)

# after a validate (and a bench): the measured tables of docs/results.md, the generated
# blocks of the README and the docs, and the summary picture, from reports/
docs: $(STAMP)
	$(PY) -m validation report --markdown docs/results.md \
		--blocks README.md docs/schemes.md docs/bench.md --picture docs/summary.png

openfoam-refs: $(STAMP) tools
	$(PY) -m validation openfoam-refs

gerris-refs: $(STAMP) tools
	$(PY) -m validation gerris-refs

# after an intended change of results: rerun the regression runs, rewrite
# cases/<case>/regression.json (git diff shows what moved)
regression-update: $(STAMP)
	$(PY) -m validation regression-update

# after a validate whose failures are understood: rewrite each case's known_failures.toml
# from reports/results.json, the spreads measured in the other builds
ledger: $(STAMP)
	$(PY) -m validation ledger

lint: $(STAMP)
	$(PY) -m ruff check sph validation cases tests

clean:
	rm -rf runs reports/*.html reports/*.png reports/*.json
