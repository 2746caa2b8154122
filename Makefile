# Two commands on a fresh machine with Python 3.11+ and make:
#   make run    creates .venv, installs hoistcable, writes the paper case report to report/
#   make test   creates .venv, installs with the test extras, runs ruff and pytest
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin

.PHONY: run test layers format clean

$(BIN)/python:
	$(PYTHON) -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11) else "hoistcable needs Python 3.11 or newer")'
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(VENV)/.installed: pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e .
	touch $@

$(VENV)/.installed-test: pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $@ $(VENV)/.installed

run: $(VENV)/.installed
	$(BIN)/hoistcable run --force

test: $(VENV)/.installed-test
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(MAKE) layers
	$(BIN)/python -m pytest -n 2 --dist loadfile

# The layer contract is checked on the installed package (the layers live in three folders
# that only the install joins under hoistcable), away from the source tree.
layers: $(VENV)/.installed-test
	rm -rf $(VENV)/layers
	$(BIN)/python -m pip install --quiet --no-deps --target $(VENV)/layers .
	cd $(VENV)/layers && PYTHONPATH=. ../bin/lint-imports --config $(CURDIR)/pyproject.toml

format: $(VENV)/.installed-test
	$(BIN)/ruff format .
	$(BIN)/ruff check --fix .

clean:
	rm -rf $(VENV) build *.egg-info
