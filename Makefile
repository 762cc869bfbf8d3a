# `make up` and `make test` work on a fresh clone: they create .venv and install the pinned
# environment (pyproject.toml + constraints.txt) first.
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-stamp

.PHONY: venv up test test-fast lint schemas compose-check bench clean

$(STAMP): pyproject.toml constraints.txt
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --disable-pip-version-check -c constraints.txt -e '.[dev]'
	touch $(STAMP)

venv: $(STAMP)

up: venv
	$(BIN)/tactex up

test: venv
	$(BIN)/ruff check .
	$(BIN)/python -m pytest -q -ra

test-fast: venv
	$(BIN)/python -m pytest -q -m "not slow"

lint: venv
	$(BIN)/ruff check .

schemas: venv
	$(BIN)/tactex schemas dump

compose-check:
	docker-compose -f compose.yaml config -q

bench: venv
	$(BIN)/python -m benchmarks.bus
	$(BIN)/python -m benchmarks.rig
	$(BIN)/python -m benchmarks.contact

clean:
	rm -rf $(VENV) var .pytest_cache
